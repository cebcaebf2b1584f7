#include "firas/status.h"

const char *firas_strerror(firas_status_t status)
{
  switch (status) {
  case FIRAS_OK: return "ok";
  case FIRAS_ERR_INVALID_ARG: return "invalid argument";
  case FIRAS_ERR_SIZE: return "size does not match the model";
  case FIRAS_ERR_NONFINITE: return "non-finite value";
  case FIRAS_ERR_SCENARIO: return "invalid scenario";
  case FIRAS_ERR_IO: return "input/output error";
  case FIRAS_ERR_NOMEM: return "out of memory";
  case FIRAS_ERR_LCM: return "LCM error";
  case FIRAS_ERR_UNSTABLE: return "simulation unstable";
  case FIRAS_ERR_STALE: return "stale message";
  case FIRAS_ERR_TIMEOUT: return "peer silent too long";
  }
  return "unknown status";
}
