/* Arms the model tests run on: the shipped scenarios and a generated
 * 12-joint spatial chain mixing revolute and prismatic joints. */
#ifndef FIRAS_TESTS_MODEL_FIXTURES_H
#define FIRAS_TESTS_MODEL_FIXTURES_H

#include "firas/scenario.h"

#define FIXTURE_COUNT 4

/** 0 theta4, 1 rotheta2, 2 ram, 3 generated 12-joint chain. */
firas_status_t fixture_scenario(int which, firas_scenario_t *out, char *err,
                                size_t err_len);

/** JSON text of a generated n-joint chain (every third joint prismatic). */
void fixture_chain_json(int n, char *buf, size_t len);

#endif
