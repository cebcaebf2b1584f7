/**
 * @file metrics.h
 * @brief Figures of a run computed from its log with the model alone.
 *
 * Everything here is derived from what crossed the bus (ARM_STATE,
 * ARM_COMMAND, EXEC_TASK), never from what a process says about itself.
 */
#ifndef FIRAS_METRICS_H
#define FIRAS_METRICS_H

#include "firas/log.h"
#include "firas/model.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FIRAS_METRICS_MAX_TASKS 64

/** One task's segment of the run: the states whose command carried it. */
typedef struct {
  int64_t task_id;
  int64_t first_tick, last_tick; /**< states of the segment, inclusive */
  double goal[3];                /**< m */
  double start[3], end[3];       /**< tool at first and last state, m */
  double straight;               /**< |goal - start|, m */
  double path_length;            /**< tool path over the segment, m */
  double final_distance;         /**< |end - goal|, m */
  double final_speed;            /**< tool speed at the last state, m/s */
  double final_joint_speed;      /**< max |qd_i| at the last state */
  double time_to_tolerance_s;    /**< first time within tolerance (-1: never) */
  double settling_time_s;        /**< from then on within tolerance (-1: not settled) */
  double overshoot;              /**< furthest travel past the goal along start->goal, m */
  double max_deviation;          /**< furthest distance from the straight line, m */
  double max_energy_rise;        /**< max over ticks of H(k+1)-H(k), H = T + V_a,
                                      on ticks without saturation, J */
  double energy_start;           /**< H at the first state, J */
  int saturated_ticks;           /**< commands with some |tau_i| at effort */
} firas_task_metrics_t;

typedef struct {
  int num_states;
  int64_t first_tick, last_tick;
  int tick_gaps;          /**< missing ticks between consecutive states */
  int watchdog_ticks;     /**< states braked by the watchdog after control started */
  int64_t commands_dropped; /**< plant's count at the last state */
  int64_t deadline_misses;  /**< plant's count at the last state */
  double sim_time_s;
  double min_limit_margin;  /**< min over states and joints of the distance to a limit */
  int min_limit_joint;
  double max_effort_ratio;  /**< max |tau_i| / effort_i in ARM_STATE */
  /* Ground truth from the plant's collision detection (ARM_STATE). */
  int contact_ticks;        /**< states with at least one link-object contact */
  int max_contacts;         /**< most contact points in one state */
  double max_penetration;   /**< deepest penetration, m */
  double min_distance;      /**< smallest true link-object distance, m (1e9: no object) */
  int min_distance_link, min_distance_object; /**< where (-1: no object) */
  double min_distance_time_s; /**< when */
  int num_tasks;
  firas_task_metrics_t tasks[FIRAS_METRICS_MAX_TASKS];
} firas_run_metrics_t;

/** Computes the run's figures. data is a workspace of model. */
firas_status_t firas_run_metrics(const firas_scenario_t *sc,
                                 const firas_model_t *model, firas_data_t *data,
                                 const firas_log_t *log, firas_run_metrics_t *out);

#ifdef __cplusplus
}
#endif
#endif
