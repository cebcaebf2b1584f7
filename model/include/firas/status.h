/**
 * @file status.h
 * @brief Status codes returned by every firas function.
 */
#ifndef FIRAS_STATUS_H
#define FIRAS_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  FIRAS_OK = 0,
  FIRAS_ERR_INVALID_ARG, /**< NULL pointer or out-of-range index/argument */
  FIRAS_ERR_SIZE,        /**< array size does not match the model */
  FIRAS_ERR_NONFINITE,   /**< a NaN or infinity where a number was needed */
  FIRAS_ERR_SCENARIO,    /**< scenario file invalid (details in the error text) */
  FIRAS_ERR_IO,          /**< file could not be read or written */
  FIRAS_ERR_NOMEM,       /**< allocation failed */
  FIRAS_ERR_LCM,         /**< LCM could not be created or failed */
  FIRAS_ERR_UNSTABLE,    /**< simulation state non-finite or exploding */
  FIRAS_ERR_STALE        /**< message older than one already seen */
} firas_status_t;

/** Human-readable text for a status; never NULL. */
const char *firas_strerror(firas_status_t status);

#ifdef __cplusplus
}
#endif
#endif
