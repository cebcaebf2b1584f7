/* firas-summary: the one-screen summary of a run and its summary.json,
 * computed from the run's log with the model (tools/metrics.c). */
#include <cJSON.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/log.h"
#include "firas/metrics.h"

static void usage(FILE *f)
{
  fprintf(f, "usage: firas-summary --scenario FILE --log RUN.lcmlog [--prefix P] [--json OUT]\n"
             "Prints the outcome and figures of a run, computed from its log;\n"
             "--json also writes them to OUT. Exit 0 if every task of the plan\n"
             "was reached and the arm is at rest, 1 if not, 2 on bad input.\n");
}

static cJSON *vec3(const double v[3]) { return cJSON_CreateDoubleArray(v, 3); }

/* Reached: within tolerance and at rest, at the end of the task's segment. */
static int task_reached(const firas_task_metrics_t *t, const firas_exec_task_t *task)
{
  return task && t->final_distance <= task->tolerance && t->final_speed <= task->rest_speed;
}

int main(int argc, char **argv)
{
  const char *scenario = NULL, *log_path = NULL, *prefix = "", *json_path = NULL;
  static const struct option opts[] = {{"scenario", required_argument, 0, 's'},
                                       {"log", required_argument, 0, 'l'},
                                       {"prefix", required_argument, 0, 'p'},
                                       {"json", required_argument, 0, 'j'},
                                       {"help", no_argument, 0, 'h'},
                                       {0, 0, 0, 0}};
  int c;
  while ((c = getopt_long(argc, argv, "", opts, NULL)) != -1) {
    switch (c) {
    case 's': scenario = optarg; break;
    case 'l': log_path = optarg; break;
    case 'p': prefix = optarg; break;
    case 'j': json_path = optarg; break;
    case 'h': usage(stdout); return 0;
    default: usage(stderr); return 2;
    }
  }
  if (!scenario || !log_path || optind != argc) {
    usage(stderr);
    return 2;
  }
  static firas_scenario_t sc;
  char err[FIRAS_ERR_LEN];
  if (firas_scenario_load(scenario, &sc, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  firas_log_t *log = NULL;
  firas_status_t st = firas_log_load(log_path, prefix, &log);
  if (st != FIRAS_OK) {
    fprintf(stderr, "firas-summary: %s: %s\n", log_path, firas_strerror(st));
    return 2;
  }
  firas_model_t *model = NULL;
  firas_data_t *data = NULL;
  static firas_run_metrics_t m;
  if ((st = firas_model_create(&sc, &model)) != FIRAS_OK ||
      (st = firas_data_create(model, &data)) != FIRAS_OK ||
      (st = firas_run_metrics(&sc, model, data, log, &m)) != FIRAS_OK) {
    fprintf(stderr, "firas-summary: %s: %s\n", log_path, firas_strerror(st));
    return 2;
  }

  int all_reached = m.num_tasks == sc.num_ops;
  cJSON *root = cJSON_CreateObject(), *tasks = cJSON_AddArrayToObject(root, "tasks");
  printf("run %s: %d states (%.3f s sim), %d tasks of %d planned\n", sc.name,
         m.num_states, m.sim_time_s, m.num_tasks, sc.num_ops);
  for (int i = 0; i < m.num_tasks; i++) {
    const firas_task_metrics_t *t = &m.tasks[i];
    const firas_exec_task_t *task = firas_log_task(log, t->task_id);
    int ok = task_reached(t, task);
    all_reached &= ok;
    printf("  task %lld -> [%.3f %.3f %.3f]: %s, final error %.2f mm, speed %.4f m/s,\n"
           "    time to tolerance %.3f s, settled %.3f s, path %.3f m / straight %.3f m"
           " (x%.3f), overshoot %.1f mm, deviation %.1f mm\n",
           (long long)t->task_id, t->goal[0], t->goal[1], t->goal[2],
           ok ? "REACHED" : "NOT REACHED", 1e3 * t->final_distance, t->final_speed,
           t->time_to_tolerance_s, t->settling_time_s, t->path_length, t->straight,
           t->straight > 0 ? t->path_length / t->straight : 0, 1e3 * t->overshoot,
           1e3 * t->max_deviation);
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "task_id", (double)t->task_id);
    cJSON_AddBoolToObject(o, "reached", ok);
    cJSON_AddItemToObject(o, "goal", vec3(t->goal));
    cJSON_AddItemToObject(o, "start", vec3(t->start));
    cJSON_AddItemToObject(o, "end", vec3(t->end));
    cJSON_AddNumberToObject(o, "final_distance_m", t->final_distance);
    cJSON_AddNumberToObject(o, "final_speed_mps", t->final_speed);
    cJSON_AddNumberToObject(o, "time_to_tolerance_s", t->time_to_tolerance_s);
    cJSON_AddNumberToObject(o, "settling_time_s", t->settling_time_s);
    cJSON_AddNumberToObject(o, "path_length_m", t->path_length);
    cJSON_AddNumberToObject(o, "straight_m", t->straight);
    cJSON_AddNumberToObject(o, "overshoot_m", t->overshoot);
    cJSON_AddNumberToObject(o, "max_deviation_m", t->max_deviation);
    cJSON_AddNumberToObject(o, "max_energy_rise_J", t->max_energy_rise);
    cJSON_AddNumberToObject(o, "saturated_ticks", t->saturated_ticks);
    cJSON_AddItemToArray(tasks, o);
  }
  if (m.min_limit_joint >= 0) {
    const firas_joint_spec_t *j = &sc.joints[m.min_limit_joint];
    printf("  limits: closest approach %.4f %s (joint %s); peak torque %.0f%% of effort\n",
           m.min_limit_margin, j->type == FIRAS_JOINT_PRISMATIC ? "m" : "rad", j->name,
           100 * m.max_effort_ratio);
  }
  if (sc.num_objects > 0) {
    printf("  obstacles (plant's collision detection): %d states in contact (max %d points, "
           "deepest %.2f mm); closest approach %.1f mm",
           m.contact_ticks, m.max_contacts, 1e3 * m.max_penetration, 1e3 * m.min_distance);
    if (m.min_distance_object >= 0 && m.min_distance_object < sc.num_objects &&
        m.min_distance_link >= 0 && m.min_distance_link < sc.num_joints)
      printf(" (link %s to %s at %.3f s)", sc.joints[m.min_distance_link].name,
             sc.objects[m.min_distance_object].name, m.min_distance_time_s);
    printf("\n");
  }
  printf("  plant: %d watchdog ticks, %lld commands dropped, %lld deadline misses, %d tick gaps\n",
         m.watchdog_ticks, (long long)m.commands_dropped, (long long)m.deadline_misses,
         m.tick_gaps);
  printf("outcome: %s\n", all_reached ? "plan done" : "plan NOT done");
  cJSON_AddStringToObject(root, "scenario", sc.name);
  cJSON_AddStringToObject(root, "outcome", all_reached ? "done" : "failed");
  cJSON_AddNumberToObject(root, "states", m.num_states);
  cJSON_AddNumberToObject(root, "sim_time_s", m.sim_time_s);
  cJSON_AddNumberToObject(root, "tick_gaps", m.tick_gaps);
  cJSON_AddNumberToObject(root, "watchdog_ticks", m.watchdog_ticks);
  cJSON_AddNumberToObject(root, "commands_dropped", (double)m.commands_dropped);
  cJSON_AddNumberToObject(root, "deadline_misses", (double)m.deadline_misses);
  cJSON_AddNumberToObject(root, "min_limit_margin", m.min_limit_margin);
  cJSON_AddNumberToObject(root, "max_effort_ratio", m.max_effort_ratio);
  cJSON_AddNumberToObject(root, "contact_ticks", m.contact_ticks);
  cJSON_AddNumberToObject(root, "max_contacts", m.max_contacts);
  cJSON_AddNumberToObject(root, "max_penetration_m", m.max_penetration);
  if (m.min_distance_object >= 0 && m.min_distance_object < sc.num_objects &&
      m.min_distance_link >= 0 && m.min_distance_link < sc.num_joints) {
    cJSON_AddNumberToObject(root, "min_distance_m", m.min_distance);
    cJSON_AddStringToObject(root, "min_distance_link", sc.joints[m.min_distance_link].name);
    cJSON_AddStringToObject(root, "min_distance_object", sc.objects[m.min_distance_object].name);
  }
  cJSON_AddNumberToObject(root, "min_limit_joint", m.min_limit_joint);
  int rc = all_reached ? 0 : 1;
  if (json_path) {
    char *text = cJSON_Print(root);
    FILE *f = fopen(json_path, "w");
    if (!f || fputs(text, f) < 0 || fputc('\n', f) < 0 || fclose(f) != 0) {
      fprintf(stderr, "firas-summary: cannot write %s\n", json_path);
      rc = 2;
    }
    free(text);
  }
  cJSON_Delete(root);
  firas_data_destroy(data);
  firas_model_destroy(model);
  firas_log_destroy(log);
  return rc;
}
