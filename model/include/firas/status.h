/**
 * @file status.h
 * @brief Status codes returned by every firas function.
 *
 * The one return convention of the libraries: a function that can fail
 * returns a firas_status_t (FIRAS_OK = 0) and its results through pointers;
 * each function's documentation lists the codes it returns.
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
  FIRAS_ERR_STALE,       /**< message older than one already seen */
  FIRAS_ERR_TIMEOUT      /**< a peer stayed silent past its limit */
} firas_status_t;

/** Human-readable text for a status (a static string, never NULL; unknown
 *  values give "unknown status"). Does not allocate. */
const char *firas_strerror(firas_status_t status);

#ifdef __cplusplus
}
#endif
#endif
