/*
 * firas-scenario-check FILE...: validates scenario files the way every
 * firas process loads them, one line per file.
 * firas-scenario-check --json [FILE|-]: the loaded scenario, normalised
 * (defaults filled in, PSPs placed), as JSON on stdout: what the Python
 * tools read instead of the raw file (docs/scenarios.md).
 */
#include <cJSON.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/proc.h"
#include "firas/scenario.h"
#include "firas/urdf.h"

/* ---- the dump: firas_scenario_t as JSON, field by field ---------------- */

static cJSON *vec(const double *v, int n) { return cJSON_CreateDoubleArray(v, n); }

static cJSON *pose(const firas_pose_t *p)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddItemToObject(o, "xyz", vec(p->xyz, 3));
  cJSON_AddItemToObject(o, "rpy", vec(p->rpy, 3));
  return o;
}

static cJSON *joint(const firas_joint_spec_t *j)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "name", j->name);
  cJSON_AddStringToObject(o, "type", j->type == FIRAS_JOINT_PRISMATIC ? "prismatic" : "revolute");
  cJSON_AddItemToObject(o, "origin", pose(&j->origin));
  cJSON_AddItemToObject(o, "axis", vec(j->axis, 3));
  cJSON_AddNumberToObject(o, "lower", j->lower);
  cJSON_AddNumberToObject(o, "upper", j->upper);
  cJSON_AddNumberToObject(o, "effort", j->effort);
  cJSON_AddNumberToObject(o, "velocity", j->velocity);
  cJSON_AddNumberToObject(o, "mass", j->mass);
  cJSON_AddItemToObject(o, "com", vec(j->com, 3));
  cJSON_AddItemToObject(o, "inertia", vec(j->inertia, 6));
  cJSON_AddBoolToObject(o, "inertia_given", j->inertia_given);
  cJSON_AddItemToObject(o, "start", vec(j->start, 3));
  cJSON_AddItemToObject(o, "tip", vec(j->tip, 3));
  cJSON_AddNumberToObject(o, "radius", j->radius);
  return o;
}

static const char *const PRIM_NAMES[] = {"box", "cylinder", "cone", "sphere",
                                         "ellipsoid", "superquadric"};

static cJSON *prims(const firas_prim_spec_t *p, int n)
{
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; i < n; i++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", PRIM_NAMES[p[i].type]);
    cJSON_AddItemToObject(o, "pose", pose(&p[i].pose));
    cJSON_AddItemToObject(o, "size", vec(p[i].size, 3));
    cJSON_AddItemToObject(o, "exponents", vec(p[i].exponents, 3));
    cJSON_AddItemToArray(a, o);
  }
  return a;
}

static cJSON *motion(const firas_motion_spec_t *m)
{
  static const char *const kinds[] = {"none", "linear", "periodic", "waypoints"};
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "type", kinds[m->kind]);
  cJSON_AddItemToObject(o, "velocity", vec(m->velocity, 3));
  cJSON_AddNumberToObject(o, "start_s", m->start_s);
  if (isfinite(m->duration_s))
    cJSON_AddNumberToObject(o, "duration_s", m->duration_s);
  else
    cJSON_AddNullToObject(o, "duration_s");
  cJSON_AddItemToObject(o, "axis", vec(m->axis, 3));
  cJSON_AddNumberToObject(o, "amplitude", m->amplitude);
  cJSON_AddNumberToObject(o, "period_s", m->period_s);
  cJSON_AddNumberToObject(o, "phase", m->phase);
  cJSON *w = cJSON_AddArrayToObject(o, "waypoints");
  for (int k = 0; k < m->num_waypoints; k++) {
    cJSON *p = cJSON_CreateObject();
    cJSON_AddNumberToObject(p, "t", m->waypoint_t[k]);
    cJSON_AddItemToObject(p, "xyz", vec(m->waypoint_d[k], 3));
    cJSON_AddItemToArray(w, p);
  }
  return o;
}

static cJSON *object(const firas_object_spec_t *ob)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "name", ob->name);
  cJSON_AddItemToObject(o, "primitives", prims(ob->primitives, ob->num_primitives));
  cJSON_AddItemToObject(o, "voids", prims(ob->voids, ob->num_voids));
  cJSON_AddNumberToObject(o, "eta", ob->eta);
  cJSON_AddNumberToObject(o, "influence", ob->influence);
  cJSON_AddStringToObject(o, "contact", ob->contact == FIRAS_CONTACT_SENSED ? "sensed" : "physical");
  cJSON_AddItemToObject(o, "motion", motion(&ob->motion));
  cJSON_AddNumberToObject(o, "appears_at", ob->appears_at);
  cJSON_AddNumberToObject(o, "disappears_at", ob->disappears_at);
  return o;
}

static cJSON *control(const firas_control_spec_t *c, int n)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddItemToObject(o, "kp", vec(c->kp, 3));
  cJSON_AddNumberToObject(o, "xi1", c->xi1);
  cJSON_AddNumberToObject(o, "xi2", c->xi2);
  cJSON_AddNumberToObject(o, "stall_time_s", c->stall_time_s);
  cJSON_AddStringToObject(o, "potential", c->potential == FIRAS_POTENTIAL_DISTANCE ? "distance" : "paper");
  cJSON_AddNumberToObject(o, "eta", c->eta);
  cJSON_AddNumberToObject(o, "influence", c->influence);
  cJSON_AddNumberToObject(o, "eta_q", c->eta_q);
  cJSON_AddItemToObject(o, "rho_q", vec(c->rho_q, n));
  cJSON_AddNumberToObject(o, "approach_speed", c->approach_speed);
  return o;
}

static cJSON *psps(const firas_scenario_t *sc)
{
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; i < sc->num_psps; i++) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "link", sc->psps[i].link);
    cJSON_AddItemToObject(o, "point", vec(sc->psps[i].point, 3));
    cJSON_AddNumberToObject(o, "radius", sc->psps[i].radius);
    cJSON_AddItemToArray(a, o);
  }
  return a;
}

static const char *const OP_NAMES[] = {"move", "path", "hold"};
static const char *const ATTITUDE_NAMES[] = {"none", "axis", "frame"};

static cJSON *attitude(const firas_attitude_spec_t *a)
{
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "kind", ATTITUDE_NAMES[a->kind]);
  cJSON_AddItemToObject(o, "tool_axis", vec(a->tool_axis, 3));
  cJSON_AddItemToObject(o, "direction", vec(a->direction, 3));
  cJSON_AddItemToObject(o, "rpy", vec(a->rpy, 3));
  cJSON_AddNumberToObject(o, "angle", a->angle);
  cJSON_AddNumberToObject(o, "gain", a->gain);
  return o;
}

/* path (num_path points), path_tolerance, via (each with its posture). */
static void op_arrays(const firas_plan_op_t *p, int n, cJSON *o)
{
  cJSON *path = cJSON_AddArrayToObject(o, "path");
  for (int k = 0; k < p->num_path; k++)
    cJSON_AddItemToArray(path, vec(p->path[k], 3));
  cJSON_AddItemToObject(o, "path_tolerance", vec(p->path_tolerance, p->num_path));
  cJSON *via = cJSON_AddArrayToObject(o, "via");
  for (int k = 0; k < p->num_via; k++) {
    cJSON *v = cJSON_CreateObject();
    cJSON_AddItemToObject(v, "point", vec(p->via[k].point, 3));
    cJSON_AddBoolToObject(v, "has_q", p->via[k].has_q);
    cJSON_AddItemToObject(v, "q", vec(p->via[k].q, p->via[k].has_q ? n : 0));
    cJSON_AddItemToArray(via, v);
  }
}

static cJSON *plan(const firas_scenario_t *sc)
{
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; i < sc->num_ops; i++) {
    const firas_plan_op_t *p = &sc->plan[i];
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "op", OP_NAMES[p->op]);
    cJSON_AddItemToObject(o, "goal", vec(p->goal, 3));
    cJSON_AddNumberToObject(o, "tolerance", p->tolerance);
    cJSON_AddNumberToObject(o, "rest_speed", p->rest_speed);
    cJSON_AddNumberToObject(o, "timeout_s", p->timeout_s);
    cJSON_AddNumberToObject(o, "hold_s", p->hold_s);
    op_arrays(p, sc->num_joints, o);
    cJSON_AddItemToObject(o, "attitude", attitude(&p->attitude));
    cJSON_AddNumberToObject(o, "posture_gain", p->posture_gain);
    cJSON_AddNumberToObject(o, "unlock_attempts", p->unlock_attempts);
    cJSON_AddNumberToObject(o, "unlock_time_s", p->unlock_time_s);
    cJSON_AddNumberToObject(o, "retries", p->retries);
    cJSON_AddItemToArray(a, o);
  }
  return a;
}

static cJSON *sim_and_camera(const firas_scenario_t *sc, cJSON *root)
{
  cJSON *s = cJSON_AddObjectToObject(root, "sim");
  cJSON_AddNumberToObject(s, "dt_s", sc->sim.dt_s);
  cJSON_AddNumberToObject(s, "watchdog_s", sc->sim.watchdog_s);
  cJSON *c = cJSON_AddObjectToObject(root, "camera");
  cJSON_AddBoolToObject(c, "given", sc->camera.given);
  cJSON_AddItemToObject(c, "eye", vec(sc->camera.eye, 3));
  cJSON_AddItemToObject(c, "target", vec(sc->camera.target, 3));
  cJSON_AddNumberToObject(c, "fov_deg", sc->camera.fov_deg);
  return root;
}

/* The whole of sc, in the field names of firas_scenario_t (scenario.h). */
static cJSON *scenario_json(const firas_scenario_t *sc)
{
  cJSON *root = cJSON_CreateObject();
  cJSON_AddStringToObject(root, "name", sc->name);
  cJSON_AddItemToObject(root, "gravity", vec(sc->gravity, 3));
  cJSON_AddItemToObject(root, "base", pose(&sc->base));
  cJSON *joints = cJSON_AddArrayToObject(root, "joints");
  for (int i = 0; i < sc->num_joints; i++)
    cJSON_AddItemToArray(joints, joint(&sc->joints[i]));
  cJSON_AddItemToObject(root, "tool", vec(sc->tool, 3));
  cJSON_AddItemToObject(root, "q0", vec(sc->q0, sc->num_joints));
  cJSON_AddItemToObject(root, "control", control(&sc->control, sc->num_joints));
  cJSON *objects = cJSON_AddArrayToObject(root, "objects");
  for (int i = 0; i < sc->num_objects; i++)
    cJSON_AddItemToArray(objects, object(&sc->objects[i]));
  cJSON_AddBoolToObject(root, "psps_given", sc->psps_given);
  cJSON_AddItemToObject(root, "psps", psps(sc));
  cJSON_AddItemToObject(root, "plan", plan(sc));
  static const char *const policies[] = {"stop", "skip", "hold"};
  cJSON *mi = cJSON_AddObjectToObject(root, "mission");
  cJSON_AddStringToObject(mi, "on_failure", policies[sc->mission.on_failure]);
  cJSON_AddNumberToObject(mi, "hold_s", sc->mission.hold_s);
  cJSON_AddNumberToObject(mi, "plan_time_s", sc->mission.plan_time_s);
  cJSON_AddNumberToObject(mi, "plan_margin_m", sc->mission.plan_margin_m);
  cJSON_AddNumberToObject(mi, "posture_gain", sc->mission.posture_gain);
  cJSON_AddNumberToObject(mi, "plan_seed", sc->mission.plan_seed);
  return sim_and_camera(sc, root);
}

static const char usage[] =
    "usage: firas-scenario-check [--set KEY=VALUE]... FILE...\n"
    "       firas-scenario-check --json [--set KEY=VALUE]... [FILE|-]\n"
    "       firas-scenario-check --effective [--set KEY=VALUE]... FILE\n"
    "Loads and validates each scenario file (docs/scenarios.md).\n"
    "Prints \"FILE: ok (N joints, M ops)\" on stdout for a valid file and\n"
    "one error line \"FILE: JSON.PATH: expected ...\" on stderr otherwise.\n"
    "--set KEY=VALUE  (repeatable) overrides a value of every FILE before it\n"
    "                 is validated: KEY a JSON path in the file's syntax\n"
    "                 (control.kp, plan[0].goal), VALUE JSON (80, [0.6,0,0.4],\n"
    "                 '\"paper\"'); a bad one: one line naming it, exit 2.\n"
    "--json: prints the loaded scenario (defaults filled in, PSPs placed)\n"
    "as JSON instead; FILE '-' or none reads the scenario from stdin.\n"
    "--effective: prints FILE with the --set overrides applied, in the\n"
    "scenario's own syntax, once it is valid (what ./firas run runs; a\n"
    "URDF arm as the chain it was imported into, docs/urdf.md).\n"
    FIRAS_PROC_PACKAGE_PATH_USAGE
    "Exit status: 0 if every file is valid, 2 otherwise or on bad usage.\n";

/* The --set overrides of the command line (taken out of argv). */
#define MAX_SETS 64
static const char *sets[MAX_SETS];
static int num_sets;

/* The scenario on stdin, read whole (at most FIRAS_SCENARIO_MAX_BYTES:
 * the loader itself refuses a pipe, which could be endless), parsed and
 * named "/dev/stdin" in its errors. */
static firas_status_t load_stdin(firas_scenario_t *sc, char *err, size_t err_len)
{
  static char text[FIRAS_SCENARIO_MAX_BYTES + 2];
  size_t n = fread(text, 1, sizeof text - 1, stdin);
  if (ferror(stdin) || n > FIRAS_SCENARIO_MAX_BYTES) {
    snprintf(err, err_len, "/dev/stdin: cannot read: %s",
             ferror(stdin) ? "read error" : "larger than 4 MiB");
    return FIRAS_ERR_IO;
  }
  text[n] = '\0';
  if (memchr(text, '\0', n) != NULL) {
    snprintf(err, err_len, "/dev/stdin: a NUL byte: not JSON text");
    return FIRAS_ERR_SCENARIO;
  }
  if (num_sets == 0)
    return firas_scenario_parse(text, "/dev/stdin", sc, err, err_len);
  char *merged = NULL;
  firas_status_t st = firas_scenario_override(text, sets, num_sets, &merged, err, err_len);
  if (st == FIRAS_ERR_SCENARIO) /* not JSON: the loader's line and column */
    return firas_scenario_parse(text, "/dev/stdin", sc, err, err_len);
  if (st == FIRAS_OK)
    st = firas_scenario_parse(merged, "/dev/stdin (with --set)", sc, err, err_len);
  free(merged);
  return st;
}

/* Loads `path` ("-": stdin) with the --set overrides, printing the
 * loader's line on failure; *effective (if non-NULL) as
 * firas_scenario_load_set. */
static firas_status_t load(const char *path, firas_scenario_t *sc, char **effective)
{
  char err[FIRAS_ERR_LEN];
  firas_status_t st = strcmp(path, "-") == 0
                          ? load_stdin(sc, err, sizeof err)
                          : firas_scenario_load_set(path, sets, num_sets, sc,
                                                    effective, err, sizeof err);
  if (st != FIRAS_OK)
    fprintf(stderr, "%s\n", err);
  return st;
}

static int dump(const char *path)
{
  static firas_scenario_t sc; /* large: keep it off the stack */
  if (load(path, &sc, NULL) != FIRAS_OK)
    return 2;
  cJSON *root = scenario_json(&sc);
  char *text = root ? cJSON_Print(root) : NULL;
  cJSON_Delete(root);
  if (!text || puts(text) < 0 || fflush(stdout) != 0) {
    fprintf(stderr, "firas-scenario-check: cannot write the dump\n");
    free(text);
    return 2;
  }
  free(text);
  return 0;
}

/* The text that validated, in the file's own syntax, on stdout; a URDF
 * arm written out as the chain it was imported into, so that the text
 * reads the same from any folder (./firas run runs it from the run's). */
static int effective(const char *path)
{
  static firas_scenario_t sc;
  char *text = NULL, *whole = NULL, err[FIRAS_ERR_LEN];
  if (load(path, &sc, &text) != FIRAS_OK)
    return 2;
  if (firas_scenario_self_contained(text, &sc, &whole, err, sizeof err) != FIRAS_OK) {
    fprintf(stderr, "firas-scenario-check: %s\n", err);
    free(text);
    return 2;
  }
  int ok = puts(whole ? whole : text) >= 0 && fflush(stdout) == 0;
  free(whole);
  free(text);
  if (!ok)
    fprintf(stderr, "firas-scenario-check: cannot write the scenario\n");
  return ok ? 0 : 2;
}

/* Takes every --set KEY=VALUE (or --set=KEY=VALUE) out of argv into sets;
 * returns the new argc, or -1 after an error line. */
static int take_sets(int argc, char **argv)
{
  int n = 1;
  for (int i = 1; i < argc; i++) {
    const char *v = NULL;
    if (strcmp(argv[i], "--set") == 0) {
      if (i + 1 >= argc) {
        fprintf(stderr, "firas-scenario-check: option '--set' needs KEY=VALUE\n");
        return -1;
      }
      v = argv[++i];
    } else if (strncmp(argv[i], "--set=", 6) == 0) {
      v = argv[i] + 6;
    } else {
      argv[n++] = argv[i];
      continue;
    }
    if (num_sets == MAX_SETS) {
      fprintf(stderr, "firas-scenario-check: more than %d --set\n", MAX_SETS);
      return -1;
    }
    sets[num_sets++] = v;
  }
  argv[n] = NULL;
  return n;
}

static int check(char **files, int n)
{
  static firas_scenario_t sc;
  int bad = 0;
  for (int i = 0; i < n; i++) {
    if (load(files[i], &sc, NULL) == FIRAS_OK)
      printf("%s: ok (%d joint%s, %d op%s)\n", files[i], sc.num_joints,
             sc.num_joints == 1 ? "" : "s", sc.num_ops, sc.num_ops == 1 ? "" : "s");
    else
      bad = 1;
  }
  return bad ? 2 : 0;
}

int main(int argc, char **argv)
{
  int json = 0, eff = 0;
  const firas_flag_t flags[] = {
      {.name = "json", .kind = FIRAS_FLAG_SWITCH, .out = &json, .value = 1},
      {.name = "effective", .kind = FIRAS_FLAG_SWITCH, .out = &eff, .value = 1},
      {0}};
  if ((argc = take_sets(argc, argv)) < 0)
    return 2;
  const firas_proc_spec_t spec = {.program = "firas-scenario-check",
                                  .usage = usage, .flags = flags,
                                  .common = FIRAS_PROC_PACKAGE_PATH,
                                  .max_args = INT_MAX, .args_name = "FILE"};
  firas_proc_t p;
  firas_status_t st = firas_proc_parse(&spec, argc, argv, &p);
  if (st != FIRAS_OK || p.exit_now)
    return firas_proc_exit_code(st);
  if (json && eff) {
    fprintf(stderr, "firas-scenario-check: --json or --effective, not both\n");
    return 2;
  }
  if (json && p.num_args > 1) {
    fprintf(stderr, "firas-scenario-check: --json takes one FILE (or -), got %d\n",
            p.num_args);
    return 2;
  }
  if (json)
    return dump(p.num_args == 1 ? p.args[0] : "-");
  if (eff) {
    if (p.num_args != 1) {
      fprintf(stderr, "firas-scenario-check: --effective takes one FILE, got %d\n", p.num_args);
      return 2;
    }
    return effective(p.args[0]);
  }
  if (p.num_args == 0) {
    fprintf(stderr, "firas-scenario-check: FILE... is required (see --help)\n");
    return 2;
  }
  return check(p.args, p.num_args);
}
