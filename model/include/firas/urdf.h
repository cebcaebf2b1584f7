/**
 * @file urdf.h
 * @brief A scenario whose arm is imported from a URDF file, made
 * self-contained (docs/urdf.md).
 *
 * The loader (scenario.h) imports `"arm": {"urdf": ...}` into the plain
 * chain of firas_scenario_t. What the plant publishes on SCENARIO, and a
 * log therefore keeps, must not need the URDF or its meshes to be read
 * back: this writes the imported chain in the hand-written syntax.
 */
#ifndef FIRAS_URDF_H
#define FIRAS_URDF_H

#include <stddef.h>

#include "firas/scenario.h"
#include "firas/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The scenario text `text` (what sc was loaded from) with a URDF arm
 * replaced by the chain sc holds, in the hand-written syntax ("base",
 * "joints", "tool"; every number %.17g), so that parsing the result gives
 * a firas_scenario_t identical to sc; the URDF's file name is kept as the
 * comment key "arm._urdf". The other sections are kept as they are (the
 * JSON rewritten, numbers exact).
 * @param out  receives the malloc'ed text (the caller frees it), or NULL
 *             when the arm is already hand-written (use text as it is).
 * @return FIRAS_OK; FIRAS_ERR_INVALID_ARG for NULL pointers or a text
 *   that is not a JSON object (one line in err); FIRAS_ERR_NOMEM.
 */
firas_status_t firas_scenario_self_contained(const char *text,
                                             const firas_scenario_t *sc,
                                             char **out, char *err,
                                             size_t err_len);

#ifdef __cplusplus
}
#endif

#endif
