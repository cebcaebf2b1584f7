/* The field of forces in the control law (include/firas/control.h): the
 * obstacle potentials (paper and distance forms), voids, joint-limit
 * barriers, the clamp at and through the surface, the approach-speed bound,
 * the energy along a simulated run, no allocation per tick and the tick's
 * compute time with 10 primitives x 30 PSPs.
 *
 * The reference potential V(q) below is computed here from world.h's
 * functions alone (firas_primitive_f / _distance, firas_object_distance),
 * following the definitions in control.h; the controller's torques are
 * checked against its finite differences.
 *
 * Linked with --wrap=malloc/calloc/realloc (tests/alloc_counter.c): the
 * no-allocation checks count every allocation between two points. */
#include "check_main.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firas/control.h"
#include "joint_sim.h"
#include "firas/model.h"
#include "firas/scenario.h"
#include "firas/world.h"

#define N FIRAS_MAX_JOINTS

extern long alloc_counter; /* tests/alloc_counter.c (linked with --wrap) */

/* ---- fixtures */
static firas_scenario_t sc;
static firas_model_t *model;
static firas_data_t *data;
static firas_control_t *ctl;
static firas_field_t field; /* what the controller was given */
static firas_object_t objs[FIRAS_MAX_OBJECTS]; /* built here, for the reference */
static double g_floor = 0.01;

static void load_file(const char *name)
{
  char path[512], err[FIRAS_ERR_LEN];
  snprintf(path, sizeof path, "%s/%s", FIRAS_SCENARIO_DIR, name);
  firas_status_t st = firas_scenario_load(path, &sc, err, sizeof err);
  ck_assert_msg(st == FIRAS_OK, "scenario: %s", err);
  ck_assert_int_eq(firas_model_create(&sc, &model), FIRAS_OK);
  ck_assert_int_eq(firas_data_create(model, &data), FIRAS_OK);
  memset(&field, 0, sizeof field);
  field.approach_speed = INFINITY;
}

/* Controller with unlimited effort unless `clamp`, silent. */
static void make_ctl(int clamp)
{
  firas_control_options_t o = firas_control_options_from_scenario(&sc);
  if (!clamp)
    for (int j = 0; j < N; j++)
      o.effort[j] = INFINITY;
  o.log = NULL;
  g_floor = o.barrier_floor;
  ck_assert_int_eq(firas_control_create(model, &o, &ctl), FIRAS_OK);
}

static void unload(void)
{
  firas_control_destroy(ctl);
  firas_data_destroy(data);
  firas_model_destroy(model);
  ctl = NULL;
  data = NULL;
  model = NULL;
}

static firas_prim_spec_t prim(firas_prim_type_t type, double x, double y,
                              double z, double r, double p, double yaw,
                              double a, double b, double c)
{
  firas_prim_spec_t s;
  memset(&s, 0, sizeof s);
  s.type = type;
  s.pose.xyz[0] = x;
  s.pose.xyz[1] = y;
  s.pose.xyz[2] = z;
  s.pose.rpy[0] = r;
  s.pose.rpy[1] = p;
  s.pose.rpy[2] = yaw;
  s.size[0] = a;
  s.size[1] = b;
  s.size[2] = c;
  if (type == FIRAS_PRIM_SUPERQUADRIC)
    s.exponents[0] = s.exponents[1] = s.exponents[2] = 4;
  return s;
}

/* Adds an object of one primitive (and optionally one void). */
static int add_object(firas_prim_spec_t p, const firas_prim_spec_t *v,
                      double eta, double influence)
{
  int i = field.num_objects++;
  firas_object_spec_t *o = &field.objects[i];
  memset(o, 0, sizeof *o);
  snprintf(o->name, sizeof o->name, "o%d", i);
  o->num_primitives = 1;
  o->primitives[0] = p;
  if (v) {
    o->num_voids = 1;
    o->voids[0] = *v;
  }
  o->eta = eta;
  o->influence = influence;
  return i;
}

static void add_psp(int link, double x, double y, double z, double r)
{
  firas_psp_spec_t *p = &field.psps[field.num_psps++];
  p->link = link;
  p->point[0] = x;
  p->point[1] = y;
  p->point[2] = z;
  p->radius = r;
}

/* PSPs along every link axis (from origin to tip, `per` each) plus the tool. */
static void psps_along_links(int per)
{
  for (int l = 0; l < sc.num_joints; l++)
    for (int k = 0; k < per; k++) {
      double t = (k + 0.5) / per;
      const firas_joint_spec_t *j = &sc.joints[l];
      add_psp(l, t * j->tip[0], t * j->tip[1], t * j->tip[2], j->radius);
    }
  add_psp(sc.num_joints - 1, sc.tool[0], sc.tool[1], sc.tool[2], 0.0);
}

static void set_field(void)
{
  ck_assert_int_eq(firas_control_set_field(ctl, &field), FIRAS_OK);
  for (int i = 0; i < field.num_objects; i++) {
    ck_assert_int_eq(firas_object_init(&field.objects[i], &objs[i]), FIRAS_OK);
    objs[i].eta = field.objects[i].eta;
    objs[i].influence = field.objects[i].influence;
  }
}

/* ---- the reference potential (control.h's definitions, from world.h) */

/* The floor below which a barrier goes on linearly: floor * u0, and for
 * the dimensionless envelope level never above floor itself. */
static double ref_floor(int paper, double u0)
{
  return paper ? fmin(g_floor * u0, g_floor) : g_floor * u0;
}

static double ref_barrier(double u, double u0, double umin, double k)
{
  if (u >= u0)
    return 0;
  double uc = u > umin ? u : umin;
  double a = 1 / uc - 1 / u0, v = k * a * a;
  if (u > umin)
    return v;
  return v - 2 * k * a / (uc * uc) * (u - umin);
}

/* sign * f (paper) or sign * distance (distance form) at x. */
static double ref_level(const firas_primitive_t *pr, double sign, int paper,
                        const double x[3], double g[3])
{
  double v = paper ? firas_primitive_f(pr, x, g) : firas_primitive_distance(pr, x, g);
  for (int i = 0; i < 3; i++)
    g[i] *= sign;
  return sign * v;
}

static double ref_pair(const firas_primitive_t *pr, double sign, int paper,
                       const double p[3], double r, double u0, double eta)
{
  double g[3];
  double u = ref_level(pr, sign, paper, p, g);
  if (!paper)
    return ref_barrier(u - r, u0, ref_floor(0, u0), 0.5 * eta);
  /* The sphere's worst point: along the true distance's gradient where the
   * envelope is not the shape (box, cylinder, cone), else the envelope's. */
  double n[3] = {g[0], g[1], g[2]};
  if (pr->type == FIRAS_PRIM_BOX || pr->type == FIRAS_PRIM_CYLINDER ||
      pr->type == FIRAS_PRIM_CONE) {
    firas_primitive_distance(pr, p, n);
    for (int i = 0; i < 3; i++)
      n[i] *= sign;
  }
  double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (r > 0 && nn > 1e-12 && u > 0) {
    double s[3], gs[3];
    for (int i = 0; i < 3; i++)
      s[i] = p[i] - r * n[i] / nn;
    u = ref_level(pr, sign, paper, s, gs);
  }
  return ref_barrier(u, u0, ref_floor(1, u0), eta);
}

/* V_o at q. */
static double ref_Vo(const double *q)
{
  const int paper = field.potential == FIRAS_POTENTIAL_PAPER;
  double V = 0;
  firas_fk(model, data, q);
  for (int k = 0; k < field.num_psps; k++) {
    const firas_psp_spec_t *ps = &field.psps[k];
    double p[3], g[3];
    firas_point_position(model, data, ps->link, ps->point, p);
    for (int i = 0; i < field.num_objects; i++) {
      const firas_object_t *o = &objs[i];
      /* outside the voids: the primitives; in a void's cavity (inside a
       * primitive too): the voids holding p; in an opening: nothing */
      int in_void = 0, in_prim = 0;
      double Vv = 0;
      for (int v = 0; v < o->num_voids; v++)
        if (ref_level(&o->voids[v], -1, paper, p, g) > 0) {
          in_void = 1;
          Vv += ref_pair(&o->voids[v], -1, paper, p, ps->radius,
                         paper ? o->f0_void[v] : o->influence, o->eta);
        }
      for (int j = 0; j < o->num_primitives; j++)
        in_prim |= ref_level(&o->primitives[j], 1, paper, p, g) < 0;
      if (in_void && in_prim)
        V += Vv;
      for (int j = 0; j < o->num_primitives && !in_void; j++)
        V += ref_pair(&o->primitives[j], 1, paper, p, ps->radius,
                      paper ? o->f0[j] : o->influence, o->eta);
    }
  }
  return V;
}

/* V_lim at q. */
static double ref_Vlim(const double *q)
{
  double V = 0;
  if (field.eta_q > 0)
    for (int j = 0; j < sc.num_joints; j++) {
      V += ref_barrier(q[j] - sc.joints[j].lower, field.rho_q[j],
                       ref_floor(0, field.rho_q[j]), field.eta_q);
      V += ref_barrier(sc.joints[j].upper - q[j], field.rho_q[j],
                       ref_floor(0, field.rho_q[j]), field.eta_q);
    }
  return V;
}

/* V_o + V_lim at q. */
static double ref_V(const double *q)
{
  return ref_Vo(q) + ref_Vlim(q);
}

/* The goal-aware factor of control.h at q: phi(|x - goal| / R), x the tool. */
static double ref_phi(const double *q, const double goal[3], double R)
{
  double x[3], e2 = 0;
  firas_fk(model, data, q);
  firas_tool(model, data, x, NULL);
  for (int r = 0; r < 3; r++)
    e2 += (x[r] - goal[r]) * (x[r] - goal[r]);
  const double u2 = R > 0 ? e2 / (R * R) : 1;
  const double m = FIRAS_GOAL_FACTOR_MIN;
  return u2 >= 1 ? 1 : m + (1 - m) * (1 - (1 - u2) * (1 - u2));
}

/* phi V_o + V_lim at q: the field's potential with the goal-aware factor. */
static double ref_V_goal(const double *q, const double goal[3], double R)
{
  return ref_phi(q, goal, R) * ref_Vo(q) + ref_Vlim(q);
}

static firas_control_task_t no_task(void)
{
  firas_control_task_t t;
  memset(&t, 0, sizeof t);
  return t;
}

/* tau - F_g at (q, qd) with no attraction and no damping: F_o + F_lim + F_v. */
static void field_torque(const double *q, const double *qd, double *tf,
                         firas_control_info_t *info)
{
  firas_control_task_t t = no_task();
  double tau[N], g[N];
  ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, info), FIRAS_OK);
  firas_fk(model, data, q);
  firas_gravity_torque(model, data, g);
  for (int j = 0; j < sc.num_joints; j++)
    tf[j] = tau[j] - g[j];
}

static void sample_q(double *q, unsigned *seed, double margin)
{
  for (int j = 0; j < sc.num_joints; j++) {
    const firas_joint_spec_t *js = &sc.joints[j];
    double u = (double)rand_r(seed) / RAND_MAX;
    q[j] = js->lower + margin + u * (js->upper - js->lower - 2 * margin);
  }
}

/* theta4 inside an enclosure (a void) with a sphere, a tilted box, a
 * cylinder across the plane and a superquadric; PSPs with the link radii. */
static void theta4_world(firas_potential_form_t form)
{
  load_file("theta4.json");
  make_ctl(0);
  field.potential = form;
  const double eta = form == FIRAS_POTENTIAL_PAPER ? 0.02 : 0.002;
  add_object(prim(FIRAS_PRIM_SPHERE, 0.55, 0, 0.9, 0, 0, 0, 0.08, 0.08, 0.08), NULL,
             eta, 0.15);
  add_object(prim(FIRAS_PRIM_BOX, -0.45, 0, 0.95, 0, 0.3, 0, 0.06, 0.1, 0.05), NULL,
             eta, 0.15);
  add_object(prim(FIRAS_PRIM_CYLINDER, 0.45, 0, 0.25, M_PI / 2, 0, 0, 0.05, 0.15, 0.05),
             NULL, eta, 0.12);
  add_object(prim(FIRAS_PRIM_SUPERQUADRIC, -0.5, 0, 0.3, 0, 0.2, 0, 0.08, 0.2, 0.06),
             NULL, eta, 0.1);
  firas_prim_spec_t v = prim(FIRAS_PRIM_BOX, 0, 0, 0.6, 0, 0, 0, 1.2, 0.4, 1.1);
  add_object(prim(FIRAS_PRIM_BOX, 0, 0, 0.6, 0, 0, 0, 1.3, 0.5, 1.2), &v, eta, 0.2);
  psps_along_links(2);
  field.eta_q = 0.01;
  for (int j = 0; j < sc.num_joints; j++)
    field.rho_q[j] = 0.4;
  set_field();
}

/* ---- tests */

/* F_o + F_lim = -dV/dq by central differences of the reference V, in both
 * forms, at random configurations with active (unclamped) potentials; the
 * controller's V_o + V_lim equals the reference. */
START_TEST(forces_are_minus_gradient_of_total_potential)
{
  const firas_potential_form_t form = _i ? FIRAS_POTENTIAL_DISTANCE : FIRAS_POTENTIAL_PAPER;
  theta4_world(form);
  const int n = sc.num_joints;
  unsigned seed = 11;
  int checked = 0, tries = 0, radius_terms = 0;
  double zero[N] = {0};
  while (checked < 40 && tries < 5000) {
    tries++;
    double q[N], tf[N];
    sample_q(q, &seed, 0.05);
    firas_control_info_t info;
    field_torque(q, zero, tf, &info);
    if (info.penetration || info.num_clamped > 0 || info.obstacle_energy <= 0)
      continue;
    double V = ref_V(q);
    ck_assert_double_eq_tol(info.obstacle_energy + info.limit_energy, V,
                            1e-10 * (1 + V));
    double scale = 0;
    for (int j = 0; j < n; j++)
      scale = fmax(scale, fabs(tf[j]));
    for (int j = 0; j < n; j++) {
      const double h = 1e-6;
      double qp[N], qm[N];
      memcpy(qp, q, sizeof qp);
      memcpy(qm, q, sizeof qm);
      qp[j] += h;
      qm[j] -= h;
      double dV = (ref_V(qp) - ref_V(qm)) / (2 * h);
      ck_assert_msg(fabs(tf[j] + dV) <= 1e-5 * (1 + scale),
                    "form %d q [%g %g %g %g] joint %d: tau %.9g, -dV/dq %.9g", form,
                    q[0], q[1], q[2], q[3], j, tf[j], -dV);
    }
    checked++;
    if (scale > 1e-3)
      radius_terms++;
  }
  printf("%s form: forces = -dV/dq at %d configurations (%d tried, %d with "
         "|tau| > 1e-3)\n",
         form ? "distance" : "paper", checked, tries, radius_terms);
  ck_assert_int_ge(checked, 40);
  ck_assert_int_ge(radius_terms, 10);
  unload();
}
END_TEST

/* theta4 straight up (q = 0), PSP of radius r at the tool (1.3 m up); a
 * sphere slides in along -x toward it. Returns the PSP's world position. */
static void sweep_world(firas_potential_form_t form, double r, double eta)
{
  load_file("theta4.json");
  make_ctl(0);
  field.potential = form;
  add_object(prim(FIRAS_PRIM_SPHERE, 1, 0, 1.3, 0, 0, 0, 0.1, 0.1, 0.1), NULL, eta, 0.1);
  add_psp(3, sc.tool[0], sc.tool[1], sc.tool[2], r);
  set_field();
}

static void move_sphere(double x)
{
  field.objects[0].primitives[0].pose.xyz[0] = x;
  set_field();
}

/* One point of the sweep: the field torque with the sphere at x, its force
 * component along -x (F), and the level u the barrier sees, computed from
 * world.h directly (u0 its reach). */
static void probe(double x, double r, int paper, const double *away, const double *p,
                  const double *q, double *tf, double *F, double *u, double *u0,
                  firas_control_info_t *info)
{
  const int n = sc.num_joints;
  double zero[N] = {0};
  move_sphere(x);
  field_torque(q, zero, tf, info);
  double f = 0, nrm = 0;
  for (int j = 0; j < n; j++) {
    ck_assert(isfinite(tf[j]));
    f += tf[j] * away[j];
    nrm += away[j] * away[j];
  }
  *F = f / sqrt(nrm);
  ck_assert(isfinite(info->obstacle_energy));
  const firas_primitive_t *pr = &objs[0].primitives[0];
  double g[3];
  if (paper) {
    double fp = firas_primitive_f(pr, p, g), ng = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    double s[3] = {p[0] - r * g[0] / ng, p[1] - r * g[1] / ng, p[2] - r * g[2] / ng};
    *u = ng > 1e-12 ? firas_primitive_f(pr, s, NULL) : fp;
    *u0 = objs[0].f0[0];
  } else {
    *u = firas_primitive_distance(pr, p, g) - r;
    *u0 = objs[0].influence;
  }
}

/* The barrier along the sweep: V and the force are continuous at the
 * influence (both -> 0), grow monotonically toward the surface until the
 * floor, stay finite at and through it, keep pushing outward (-x), and the
 * penetration flag rises exactly when the PSP sphere reaches the envelope
 * (paper) / true surface (distance). Both forms. */
START_TEST(barrier_continuous_unbounded_then_clamped)
{
  const firas_potential_form_t form = _i ? FIRAS_POTENTIAL_DISTANCE : FIRAS_POTENTIAL_PAPER;
  const double r = 0.03;
  sweep_world(form, r, 0.01);
  const int n = sc.num_joints, paper = form == FIRAS_POTENTIAL_PAPER;
  double q[N] = {0}, J[3 * N], p[3];
  firas_fk(model, data, q);
  firas_tool(model, data, p, J);
  /* direction of joint space that moves the PSP along -x (away) */
  double away[N];
  for (int j = 0; j < n; j++)
    away[j] = -J[0 * n + j];
  double prevV = -1, prevF = -1, u0 = 0, x_out = NAN, x_in = NAN, Vmid = 0, Fmid = 0;
  int entered = 0, floor_seen = 0, pen_seen = 0, steps = 0;
  /* the sphere's centre stays on the +x side of the PSP: "outward" is -x */
  for (double x = p[0] + 0.45; x > p[0] + 0.002; x -= 0.0005, steps++) {
    double tf[N], F, u;
    firas_control_info_t info;
    probe(x, r, paper, away, p, q, tf, &F, &u, &u0, &info);
    const double umin = ref_floor(paper, u0);
    ck_assert_int_eq(info.penetration, u <= 0);
    pen_seen |= info.penetration;
    if (u >= u0) {
      ck_assert_double_eq(info.obstacle_energy, 0);
      ck_assert_double_eq_tol(F, 0, 1e-12);
      ck_assert(!entered);
      x_out = x;
      continue;
    }
    if (!entered) {
      entered = 1;
      x_in = x;
    }
    if (Vmid == 0 && u < 0.5 * u0) {
      Vmid = info.obstacle_energy;
      Fmid = F;
    }
    ck_assert_msg(F > 0, "x %g: force %g does not push away", x, F);
    if (u > umin) {
      /* monotone growth toward the surface */
      ck_assert_msg(info.obstacle_energy > prevV && F > prevF,
                    "x %g: V %g (prev %g) F %g (prev %g)", x, info.obstacle_energy,
                    prevV, F, prevF);
      ck_assert_int_eq(info.num_clamped, 0);
    } else {
      floor_seen = 1;
      ck_assert_int_eq(info.num_clamped, 1);
    }
    prevV = info.obstacle_energy;
    prevF = F;
  }
  ck_assert(entered && floor_seen && pen_seen && steps > 100 && Vmid > 0);
  /* continuity at the influence: bisect to the crossing, then V and F
   * just inside are negligible against their mid-influence values */
  for (int it = 0; it < 40; it++) {
    double xm = 0.5 * (x_in + x_out), tf[N], F, u;
    firas_control_info_t info;
    probe(xm, r, paper, away, p, q, tf, &F, &u, &u0, &info);
    if (u >= u0)
      x_out = xm;
    else
      x_in = xm;
  }
  double tf[N], F, u;
  firas_control_info_t info;
  probe(x_in, r, paper, away, p, q, tf, &F, &u, &u0, &info);
  printf("%s form: V and F at the influence's edge (level %.6g of %.6g): %.3g J, "
         "%.3g N; at mid-influence %.3g J, %.3g N; at the floor %.3g J, %.3g N\n",
         paper ? "paper" : "distance", u, u0, info.obstacle_energy, F, Vmid, Fmid,
         prevV, prevF);
  ck_assert(u < u0);
  ck_assert_msg(info.obstacle_energy <= 1e-12 * Vmid && F <= 1e-6 * Fmid,
                "jump at u0: V %g F %g", info.obstacle_energy, F);
  unload();
}
END_TEST

/* Value and slope of the potential along the level are continuous at u0
 * and at the floor; V' grows without bound (like 1/u^3) toward the surface. */
START_TEST(potential_shape_along_level)
{
  /* the law's V against the formula, read through one PSP on the sphere's
   * axis: distance form has u exactly = d - r (linear in x) */
  sweep_world(FIRAS_POTENTIAL_DISTANCE, 0.0, 0.01);
  double q[N] = {0}, zero[N] = {0}, p[3];
  firas_fk(model, data, q);
  firas_tool(model, data, p, NULL);
  const double R = 0.1, rho0 = 0.1, eta = 0.01, umin = g_floor * rho0;
  double worst = 0;
  for (double rho = 0.2; rho > -0.05; rho -= 0.0007) {
    move_sphere(p[0] + R + rho);
    double tf[N];
    firas_control_info_t info;
    field_torque(q, zero, tf, &info);
    double expect;
    if (rho >= rho0)
      expect = 0;
    else if (rho > umin)
      expect = 0.5 * eta * pow(1 / rho - 1 / rho0, 2);
    else {
      double a = 1 / umin - 1 / rho0;
      expect = 0.5 * eta * a * a - eta * a / (umin * umin) * (rho - umin);
    }
    worst = fmax(worst, fabs(info.obstacle_energy - expect) / (1 + expect));
  }
  ck_assert_msg(worst < 1e-9, "V off the formula by %g", worst);
  /* one-sided slopes at u0 and at the floor agree (C1) */
  const double h = 1e-8;
  double at[] = {rho0, umin};
  for (int w = 0; w < 2; w++) {
    double V[4];
    double xs[4] = {at[w] - 2 * h, at[w] - h, at[w] + h, at[w] + 2 * h};
    for (int i = 0; i < 4; i++) {
      move_sphere(p[0] + R + xs[i]);
      double tf[N];
      firas_control_info_t info;
      field_torque(q, zero, tf, &info);
      V[i] = info.obstacle_energy;
    }
    double left = (V[1] - V[0]) / h, right = (V[3] - V[2]) / h;
    ck_assert_msg(fabs(left - right) <= 1e-4 * (1 + fabs(left)),
                  "slope jump at %g: %g vs %g", at[w], left, right);
  }
  unload();
}
END_TEST

/* A PSP inside an enclosure's void near its wall is pushed inward, and the
 * primitive the void is carved from does not act on it. */
START_TEST(void_pushes_psp_inward)
{
  for (int form = 0; form < 2; form++) {
    load_file("theta4.json");
    make_ctl(0);
    field.potential = form;
    /* walls: x from -0.8 to 1.45 (the void's +x wall at 1.4); tool at (0, 0, 1.3) */
    firas_prim_spec_t v = prim(FIRAS_PRIM_BOX, 0.3, 0, 0.6, 0, 0, 0, 1.1, 0.4, 1.0);
    add_object(prim(FIRAS_PRIM_BOX, 0.3, 0, 0.6, 0, 0, 0, 1.15, 0.45, 1.05), &v,
               form ? 0.002 : 0.02, 0.25);
    add_psp(3, sc.tool[0], sc.tool[1], sc.tool[2], 0.02);
    set_field();
    const int n = sc.num_joints;
    /* lean the arm toward +x so the tool nears the void's +x wall */
    double q[N] = {1.0, 0.2, 0.1, 0}, zero[N] = {0}, J[3 * N], p[3], tf[N];
    firas_fk(model, data, q);
    firas_tool(model, data, p, J);
    double d = objs[0].voids[0].p[0] + 1.1 - p[0]; /* to the +x wall */
    firas_control_info_t info;
    field_torque(q, zero, tf, &info);
    ck_assert_msg(d > 0.02 && d < 0.25, "tool at x %g: %g from the wall", p[0], d);
    ck_assert_int_eq(info.penetration, 0);
    ck_assert(info.obstacle_energy > 0);
    /* tau = J' F with F along -x: tau parallel to J'(-x), positive factor */
    double dot = 0, na = 0, nb = 0;
    for (int j = 0; j < n; j++) {
      double a = -J[0 * n + j];
      dot += a * tf[j];
      na += a * a;
      nb += tf[j] * tf[j];
    }
    double cosang = dot / sqrt(na * nb);
    printf("void, %s form: tool %.3f m from the wall, V %.3g J, cos(tau, J'(-x)) %.6f\n",
           form ? "distance" : "paper", d, info.obstacle_energy, cosang);
    ck_assert_msg(cosang > 0.95, "force not inward: cos %g", cosang);
    /* the clearance the law reports is the true one */
    ck_assert_double_eq_tol(info.clearance[0], d - 0.02, 1e-9);
    ck_assert_int_eq(info.closest_psp[0], 0);
    unload();
  }
}
END_TEST

/* An open box around x = cx: a box 0.4 m wide and deep whose top face is at
 * z = top, minus a void 0.3 m wide (walls 0.05 m thick) that pokes 0.12 m
 * out through that face: the opening. Influence 0.15 m. */
static void open_box(double cx, double top, int form)
{
  firas_prim_spec_t v = prim(FIRAS_PRIM_BOX, cx, 0, top - 0.08, 0, 0, 0, 0.15, 0.15, 0.2);
  add_object(prim(FIRAS_PRIM_BOX, cx, 0, top - 0.2, 0, 0, 0, 0.2, 0.2, 0.2), &v,
             form ? 0.002 : 0.02, 0.15);
  add_psp(3, sc.tool[0], sc.tool[1], sc.tool[2], 0.02);
  set_field();
}

/* The tool PSP's potential from one element (primitive: sign 1, void: -1)
 * of object 0, as the reference defines a pair. */
static double ref_elem_V(const double *q, int paper, double sign)
{
  const firas_object_t *o = &objs[0];
  const firas_psp_spec_t *ps = &field.psps[0];
  double p[3];
  firas_fk(model, data, q);
  firas_point_position(model, data, ps->link, ps->point, p);
  const firas_primitive_t *pr = sign > 0 ? &o->primitives[0] : &o->voids[0];
  double u0 = !paper ? o->influence : sign > 0 ? o->f0[0] : o->f0_void[0];
  return ref_pair(pr, sign, paper, p, ps->radius, u0, o->eta);
}

/* tau = -dV/dq (central differences) for V = that one element's potential
 * (> 0), which is also the controller's obstacle energy. */
static void check_only_elem(const double *q, int paper, double sign,
                            const char *what)
{
  const int n = sc.num_joints;
  double zero[N] = {0}, tf[N];
  firas_control_info_t info;
  field_torque(q, zero, tf, &info);
  const double V = ref_elem_V(q, paper, sign);
  ck_assert_msg(V > 0, "%s: the element does not act (V %g)", what, V);
  ck_assert_int_eq(info.penetration, 0);
  ck_assert_msg(fabs(info.obstacle_energy - V) <= 1e-10 * (1 + V),
                "%s: energy %.9g, the element's alone %.9g", what,
                info.obstacle_energy, V);
  double scale = 0;
  for (int j = 0; j < n; j++)
    scale = fmax(scale, fabs(tf[j]));
  ck_assert_msg(scale > 1e-6, "%s: no torque", what);
  for (int j = 0; j < n; j++) {
    const double h = 1e-6;
    double qp[N], qm[N];
    memcpy(qp, q, sizeof qp);
    memcpy(qm, q, sizeof qm);
    qp[j] += h;
    qm[j] -= h;
    double dV = (ref_elem_V(qp, paper, sign) - ref_elem_V(qm, paper, sign)) / (2 * h);
    ck_assert_msg(fabs(tf[j] + dV) <= 1e-5 * (1 + scale),
                  "%s: joint %d: tau %.9g, -dV/dq of the element alone %.9g",
                  what, j, tf[j], -dV);
  }
}

/* cos of the angle between tau and J'(dir): tau = J' F with F along dir. */
static double cos_tau_dir(const double *q, const double dir[3])
{
  const int n = sc.num_joints;
  double zero[N] = {0}, tf[N], J[3 * N], p[3];
  firas_control_info_t info;
  field_torque(q, zero, tf, &info);
  firas_fk(model, data, q);
  firas_tool(model, data, p, J);
  double dot = 0, na = 0, nb = 0;
  for (int j = 0; j < n; j++) {
    double a = dir[0] * J[j] + dir[1] * J[n + j] + dir[2] * J[2 * n + j];
    dot += a * tf[j];
    na += a * a;
    nb += tf[j] * tf[j];
  }
  return dot / sqrt(na * nb);
}

/* Field of forces for a fresh open box, the tool PSP at q: tool at p. */
static void open_box_case(const double *q, int form, double dx, double dz, double p[3])
{
  double J[3 * N];
  load_file("theta4.json");
  make_ctl(0);
  field.potential = form;
  firas_fk(model, data, q);
  firas_tool(model, data, p, J);
  open_box(p[0] + dx, p[2] + dz, form);
}

/* An open box (a void through its top face). In the opening (inside the
 * void, above the box): nothing of the object acts, though both the top
 * face and the void's open top face are within the influence. In the
 * cavity (inside the void and the box): the void alone, pushing inward. Above the
 * wall beside the opening, outside the void: the box alone, repelling. */
START_TEST(open_void_lets_psp_through_opening)
{
  const double q[N] = {0.3, 0.4, 0.3, 0}, zero[N] = {0};
  const double up[3] = {0, 0, 1}, in_x[3] = {1, 0, 0};
  for (int form = 0; form < 2; form++) {
    const int paper = form == FIRAS_POTENTIAL_PAPER;
    double p[3], tf[N];
    firas_control_info_t info;
    /* opening: 0.08 m above the top face (beyond the box's envelope), 0.04 m
     * under the void's top */
    open_box_case(q, form, 0, -0.08, p);
    ck_assert(firas_primitive_distance(&objs[0].voids[0], p, NULL) < -0.039);
    ck_assert(firas_primitive_f(&objs[0].primitives[0], p, NULL) > 0);
    /* both would act: the test fails under a rule that lets either */
    ck_assert_msg(ref_elem_V(q, paper, 1) > 0, "the top face is out of reach");
    ck_assert_msg(ref_elem_V(q, paper, -1) > 0, "the void's top is out of reach");
    field_torque(q, zero, tf, &info);
    ck_assert_double_eq(info.obstacle_energy, 0);
    for (int j = 0; j < sc.num_joints; j++)
      ck_assert_double_eq(tf[j], 0);
    unload();
    /* cavity: 0.06 m under the top face, 0.03 m from the void's -x wall */
    open_box_case(q, form, 0.12, 0.06, p);
    ck_assert(firas_primitive_distance(&objs[0].primitives[0], p, NULL) < -0.059);
    ck_assert_msg(ref_elem_V(q, paper, 1) > 0 || paper,
                  "the box's top face is out of reach");
    check_only_elem(q, paper, -1, "in the cavity");
    double cin = cos_tau_dir(q, in_x);
    ck_assert_msg(cin > 0.95, "in the cavity: not pushed inward, cos %g", cin);
    unload();
    /* beside the opening, above the wall: 0.06 m over the top face, 0.03 m
     * outside the void's -x wall */
    open_box_case(q, form, 0.18, -0.06, p);
    ck_assert(firas_primitive_distance(&objs[0].voids[0], p, NULL) > 0.029);
    check_only_elem(q, paper, 1, "above the rim");
    double cup = cos_tau_dir(q, up);
    printf("open void, %s form: in the cavity cos(tau, J'(+x)) %.4f; above the "
           "rim cos(tau, J'(+z)) %.4f\n", form ? "distance" : "paper", cin, cup);
    ck_assert_msg(cup > 0.7, "above the rim: not repelled upward, cos %g", cup);
    unload();
  }
}
END_TEST

/* Joint-limit barriers: zero beyond rho_q, pushing away from the limit
 * inside it, on that joint only; the margin is reported. */
START_TEST(limit_barriers_point_away)
{
  load_file("theta4.json");
  make_ctl(0);
  field.eta_q = 0.05;
  for (int j = 0; j < sc.num_joints; j++)
    field.rho_q[j] = 0.3;
  set_field();
  const int n = sc.num_joints;
  double zero[N] = {0};
  for (int j = 0; j < n; j++)
    for (int side = 0; side < 2; side++)
      for (int step = 0; step <= 52; step++) {
        /* margins 0.505 .. 0.005, then on and through the limit */
        const double m = step <= 50 ? 0.505 - 0.01 * step : (step == 51 ? 0.0 : -0.01);
        double q[N] = {0.1, -0.2, 0.3, 0.1}, tf[N];
        const firas_joint_spec_t *js = &sc.joints[j];
        q[j] = side ? js->upper - m : js->lower + m;
        firas_control_info_t info;
        field_torque(q, zero, tf, &info);
        for (int i = 0; i < n; i++)
          if (i != j)
            ck_assert_double_eq_tol(tf[i], 0, 1e-9);
        ck_assert(isfinite(tf[j]));
        if (m >= 0.3)
          ck_assert_double_eq_tol(tf[j], 0, 1e-12);
        else
          ck_assert_msg(side ? tf[j] < 0 : tf[j] > 0,
                        "joint %d %s margin %g: tau %g", j, side ? "upper" : "lower",
                        m, tf[j]);
        ck_assert_double_eq_tol(info.min_limit_margin, m, 1e-9);
        ck_assert_int_eq(info.limit_joint, j);
      }
  /* without eta_q: no barrier, margin still reported */
  field.eta_q = 0;
  set_field();
  double q[N] = {2.55, 0, 0, 0}, tf[N];
  firas_control_info_t info;
  field_torque(q, zero, tf, &info);
  ck_assert_double_eq_tol(tf[0], 0, 1e-12);
  ck_assert_double_eq_tol(info.min_limit_margin, 0.05, 1e-12);
  unload();
}
END_TEST

/* A PSP at and through the surface (and at the primitive's centre): finite
 * torques, the penetration flag, clamped effort, outward push. */
START_TEST(clamp_through_surface)
{
  for (int form = 0; form < 2; form++) {
    sweep_world(form, 0.02, 1.0);
    const int n = sc.num_joints;
    double q[N] = {0}, zero[N] = {0}, p[3], J[3 * N];
    firas_fk(model, data, q);
    firas_tool(model, data, p, J);
    const double xs[] = {0.1 + 0.02 - 1e-6, 0.1, 0.05, 0.001, 0.0, -0.05};
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
      move_sphere(p[0] + xs[i]);
      double tf[N];
      firas_control_info_t info;
      field_torque(q, zero, tf, &info);
      for (int j = 0; j < n; j++)
        ck_assert_msg(isfinite(tf[j]), "offset %g joint %d: %g", xs[i], j, tf[j]);
      ck_assert(isfinite(info.obstacle_energy));
      ck_assert_int_eq(info.penetration, 1);
      ck_assert(info.clearance[0] <= 1e-12);
      double F = 0;
      for (int j = 0; j < n; j++)
        F -= J[0 * n + j] * tf[j];
      if (xs[i] > 0.0) /* off centre: pushed toward -x, out of the sphere */
        ck_assert_msg(F > 0, "%s offset %g: F %g", form ? "distance" : "paper", xs[i], F);
    }
    /* with the scenario's efforts: clamped, finite */
    firas_control_destroy(ctl);
    make_ctl(1);
    set_field();
    move_sphere(p[0] + 0.05);
    double tau[N];
    firas_control_task_t t = no_task();
    firas_control_info_t info;
    ck_assert_int_eq(firas_control_step(ctl, &t, q, zero, tau, &info), FIRAS_OK);
    ck_assert(info.num_saturated > 0 && info.saturated_mask != 0);
    for (int j = 0; j < n; j++)
      ck_assert(fabs(tau[j]) <= sc.joints[j].effort);
    unload();
  }
}
END_TEST

/* Approach-speed bound: acts only approaching, faster than the bound,
 * inside the influence; it only dissipates; and in a simulated loop the
 * approach speed falls to the bound within a few ticks. */
static void sim_step(const double *tau, double *q, double *qd, double dt);

START_TEST(approach_speed_bound)
{
  load_file("theta4.json");
  make_ctl(0);
  field.potential = FIRAS_POTENTIAL_DISTANCE;
  add_object(prim(FIRAS_PRIM_SPHERE, 1, 0, 1.3, 0, 0, 0, 0.1, 0.1, 0.1), NULL,
             1e-9, 0.2); /* barely any barrier: the speed term alone */
  add_psp(3, sc.tool[0], sc.tool[1], sc.tool[2], 0.0);
  field.approach_speed = 0.1;
  set_field();
  const int n = sc.num_joints;
  double q[N] = {0}, J[3 * N], p[3];
  firas_fk(model, data, q);
  firas_tool(model, data, p, J);
  /* joint velocity moving the tool along +x at 1 m/s: qd = J' x / |J' x|^2-ish */
  double qd_dir[N], jx2 = 0;
  for (int j = 0; j < n; j++) {
    qd_dir[j] = J[0 * n + j];
    jx2 += qd_dir[j] * qd_dir[j];
  }
  struct { double sphere_x, speed; int expect; } cases[] = {
      {p[0] + 0.1 + 0.1, 1.0, 1},   /* inside influence, approaching fast */
      {p[0] + 0.1 + 0.1, 0.05, 0},  /* approaching below the bound */
      {p[0] + 0.1 + 0.1, -1.0, 0},  /* receding */
      {p[0] + 0.1 + 0.35, 1.0, 0},  /* outside the influence */
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    move_sphere(cases[c].sphere_x);
    double qd[N], tf_on[N], tf_off[N];
    for (int j = 0; j < n; j++)
      qd[j] = cases[c].speed * qd_dir[j] / jx2; /* xdot_x = speed */
    firas_control_info_t info, info_off;
    field_torque(q, qd, tf_on, &info);
    field.approach_speed = INFINITY;
    set_field();
    field_torque(q, qd, tf_off, &info_off);
    field.approach_speed = 0.1;
    set_field();
    ck_assert_int_eq(info.speed_bounded, cases[c].expect);
    double power = 0, diff = 0;
    for (int j = 0; j < n; j++) {
      power += (tf_on[j] - tf_off[j]) * qd[j];
      diff = fmax(diff, fabs(tf_on[j] - tf_off[j]));
    }
    if (cases[c].expect) {
      ck_assert_msg(power < 0, "speed term power %g >= 0", power);
      ck_assert_double_eq_tol(info.approach_speed_max, cases[c].speed, 1e-9);
    } else {
      ck_assert_double_eq_tol(diff, 0, 1e-12);
    }
  }
  /* loop: the tool heads for the sphere at 1 m/s inside the influence */
  move_sphere(p[0] + 0.1 + 0.19);
  double qd[N];
  for (int j = 0; j < n; j++)
    qd[j] = qd_dir[j] / jx2;
  double v = 0;
  int k;
  for (k = 0; k < 40; k++) {
    double tau[N];
    firas_control_task_t t = no_task();
    firas_control_info_t info;
    ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
    v = info.approach_speed_max;
    if (k >= 15)
      ck_assert_msg(v <= 0.1 * 1.02, "tick %d: approach %g m/s", k, v);
    sim_step(tau, q, qd, sc.sim.dt_s);
  }
  printf("approach-speed bound: 1 m/s -> %.4f m/s (bound 0.1) within 15 ticks\n", v);
  unload();
}
END_TEST

/* ---- joint-space dynamics (tests/execution/joint_sim.c) */
static void sim_step(const double *tau, double *q, double *qd, double dt)
{
  ck_assert_int_eq(test_joint_sim_step(model, data, tau, q, qd, dt), 0);
}

static double energy(const firas_control_task_t *t, const double *q, const double *qd)
{
  double T, x[3], va = 0;
  double V = ref_V(q);
  firas_fk(model, data, q);
  firas_kinetic_energy(model, data, qd, &T);
  firas_tool(model, data, x, NULL);
  for (int r = 0; r < 3; r++)
    va += 0.5 * t->kp[r] * (x[r] - t->goal[r]) * (x[r] - t->goal[r]);
  return T + va + V;
}

/* T + V_a + V_o + V_lim never increases along a simulated run of theta4
 * toward a goal behind a sphere, with the approach-speed bound, joint
 * barriers and both potential forms. */
START_TEST(energy_never_increases_with_obstacles)
{
  const firas_potential_form_t form = _i ? FIRAS_POTENTIAL_DISTANCE : FIRAS_POTENTIAL_PAPER;
  load_file("theta4.json");
  make_ctl(0);
  field.potential = form;
  /* the tool's way from q0 to the goal passes by this sphere */
  /* tool from (0.895, 0.778) to (0.7, 0.5): the sphere sits beside that line */
  add_object(prim(FIRAS_PRIM_SPHERE, 0.80, 0, 0.62, 0, 0, 0, 0.05, 0.05, 0.05), NULL,
             form ? 0.002 : 0.05, 0.1);
  psps_along_links(2);
  field.approach_speed = 0.3;
  field.eta_q = 0.01;
  for (int j = 0; j < sc.num_joints; j++)
    field.rho_q[j] = 0.3;
  set_field();
  firas_control_task_t t;
  memset(&t, 0, sizeof t);
  memcpy(t.goal, sc.plan[0].goal, sizeof t.goal);
  memcpy(t.kp, sc.control.kp, sizeof t.kp);
  t.xi1 = sc.control.xi1;
  t.xi2 = sc.control.xi2;
  double q[N], qd[N] = {0}, tau[N];
  memcpy(q, sc.q0, sizeof q);
  firas_control_info_t info;
  double E0 = energy(&t, q, qd), Eprev = E0, worst = 0, minclear = 1e9, Vmax = 0;
  int bounded = 0;
  for (int k = 0; k < 5000; k++) {
    ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
    ck_assert_msg(!info.penetration, "tick %d: penetration, clearance %g psp %d, V %g",
                  k, info.clearance[0], info.closest_psp[0], info.obstacle_energy);
    minclear = fmin(minclear, info.clearance[0]);
    Vmax = fmax(Vmax, info.obstacle_energy);
    bounded |= info.speed_bounded;
    sim_step(tau, q, qd, sc.sim.dt_s);
    double E = energy(&t, q, qd);
    worst = fmax(worst, (E - Eprev) / E0);
    Eprev = E;
  }
  printf("%s form run: E %.4g J -> %.4g J, worst step increase %.2g of E0, "
         "V_o max %.3g J, min clearance %.4f m, speed bound %s, distance %.4f m\n",
         form ? "distance" : "paper", E0, Eprev, worst, Vmax, minclear,
         bounded ? "acted" : "idle", info.distance);
  ck_assert_msg(Vmax > 0, "the obstacle was never felt");
  ck_assert_msg(worst < 1e-6, "energy rose by %g of E0 in one tick", worst);
  ck_assert(minclear > 0);
  unload();
}
END_TEST

/* ---- the goal-aware repulsion (control.h: phi V_o, task.goal_radius) */

/* tau - F_g at (q, 0) with the goal-aware factor (goal, R), no attraction. */
static void goal_field_torque(const double *q, const double goal[3], double R, double *tf,
                              firas_control_info_t *info)
{
  firas_control_task_t t = no_task();
  memcpy(t.goal, goal, sizeof t.goal);
  t.goal_radius = R;
  double tau[N], g[N], zero[N] = {0};
  ck_assert_int_eq(firas_control_step(ctl, &t, q, zero, tau, info), FIRAS_OK);
  firas_fk(model, data, q);
  firas_gravity_torque(model, data, g);
  for (int j = 0; j < sc.num_joints; j++)
    tf[j] = tau[j] - g[j];
}

/* A goal at `frac` R from the tool at q, in a direction drawn from seed. */
static void goal_near_tool(const double *q, double R, double frac, unsigned *seed,
                           double goal[3])
{
  double x[3], d[3], n = 0;
  firas_fk(model, data, q);
  firas_tool(model, data, x, NULL);
  for (int r = 0; r < 3; r++) {
    d[r] = (double)rand_r(seed) / RAND_MAX - 0.5;
    n += d[r] * d[r];
  }
  for (int r = 0; r < 3; r++)
    goal[r] = x[r] + frac * R * d[r] / sqrt(n);
}

/* With the goal-aware factor on (tool within R of the goal), the field's
 * torque is -d(phi V_o + V_lim)/dq by central differences of the reference,
 * in both forms, and the reported energy and factor are the reference's: a
 * wrong product rule (e.g. phi F_o alone, without -V_o J' grad phi) fails.
 * With the tool beyond R, or R = 0, the torque is bit for bit the law
 * without it. */
START_TEST(goal_aware_forces_are_minus_gradient)
{
  const firas_potential_form_t form = _i ? FIRAS_POTENTIAL_DISTANCE : FIRAS_POTENTIAL_PAPER;
  theta4_world(form);
  const int n = sc.num_joints;
  const double R = 0.2;
  unsigned seed = 23;
  int checked = 0, tries = 0, product_terms = 0;
  while (checked < 30 && tries < 5000) {
    tries++;
    double q[N], tf[N], tf0[N], goal[3], zero[N] = {0};
    sample_q(q, &seed, 0.05);
    firas_control_info_t info, info0;
    field_torque(q, zero, tf0, &info0);
    if (info0.penetration || info0.num_clamped > 0 || info0.obstacle_energy <= 0)
      continue;
    goal_near_tool(q, R, 0.2 + 0.7 * (double)rand_r(&seed) / RAND_MAX, &seed, goal);
    goal_field_torque(q, goal, R, tf, &info);
    const double phi = ref_phi(q, goal, R), V = ref_V_goal(q, goal, R);
    ck_assert(phi > 0 && phi < 1);
    ck_assert_double_eq_tol(info.goal_factor, phi, 1e-12);
    ck_assert_double_eq_tol(info.obstacle_energy + info.limit_energy, V, 1e-10 * (1 + V));
    double scale = 0;
    for (int j = 0; j < n; j++)
      scale = fmax(scale, fabs(tf[j]));
    for (int j = 0; j < n; j++) {
      const double h = 1e-6;
      double qp[N], qm[N];
      memcpy(qp, q, sizeof qp);
      memcpy(qm, q, sizeof qm);
      qp[j] += h;
      qm[j] -= h;
      const double dV = (ref_V_goal(qp, goal, R) - ref_V_goal(qm, goal, R)) / (2 * h);
      ck_assert_msg(fabs(tf[j] + dV) <= 1e-5 * (1 + scale),
                    "form %d joint %d: tau %.9g, -d(phi V)/dq %.9g", form, j, tf[j], -dV);
    }
    /* where the barriers are idle: phi F_o alone would be off by the
     * product rule's -V_o J' grad phi */
    double off = 0;
    for (int j = 0; j < n && info0.limit_energy == 0; j++)
      off = fmax(off, fabs(tf[j] - phi * tf0[j]));
    product_terms += off > 1e-6 * (1 + scale);
    /* beyond R from the goal, and with R = 0: the law without it, bit for bit */
    double far[3] = {goal[0] + 10, goal[1], goal[2]}, tf1[N], tf2[N];
    goal_field_torque(q, far, R, tf1, &info);
    ck_assert_double_eq(info.goal_factor, 1);
    goal_field_torque(q, goal, 0, tf2, NULL);
    for (int j = 0; j < n; j++) {
      ck_assert(memcmp(&tf1[j], &tf0[j], sizeof tf0[j]) == 0);
      ck_assert(memcmp(&tf2[j], &tf0[j], sizeof tf0[j]) == 0);
    }
    checked++;
  }
  printf("%s form: goal-aware forces = -d(phi V)/dq at %d configurations (%d tried, "
         "%d where the product rule's V_o term shows)\n",
         form ? "distance" : "paper", checked, tries, product_terms);
  ck_assert_int_ge(checked, 30);
  ck_assert_int_ge(product_terms, 10);
  unload();
}
END_TEST

/* At the goal the factor is phi_min with a zero gradient: the field's
 * torque that holds the arm off the goal (PSPs inside an influence) is
 * exactly phi_min times the law's without it, no more, no less (a factor
 * left at 1, or a stray gradient term, fails). */
START_TEST(goal_factor_at_goal)
{
  theta4_world(FIRAS_POTENTIAL_PAPER);
  const int n = sc.num_joints;
  unsigned seed = 5;
  int found = 0;
  for (int tries = 0; tries < 5000 && found < 10; tries++) {
    double q[N], tf0[N], tf[N], goal[3], zero[N] = {0};
    sample_q(q, &seed, 0.05);
    firas_control_info_t info0, info;
    field_torque(q, zero, tf0, &info0);
    if (info0.penetration || info0.num_clamped > 0 || info0.obstacle_energy <= 0)
      continue;
    if (info0.limit_energy > 0)
      continue; /* the joint barriers are not scaled: keep them out */
    firas_fk(model, data, q);
    firas_tool(model, data, goal, NULL);
    double f0 = 0;
    for (int j = 0; j < n; j++)
      f0 = fmax(f0, fabs(tf0[j]));
    goal_field_torque(q, goal, 0.1, tf, &info);
    ck_assert_double_eq(info.goal_factor, FIRAS_GOAL_FACTOR_MIN);
    ck_assert_double_eq_tol(info.obstacle_energy,
                            FIRAS_GOAL_FACTOR_MIN * info0.obstacle_energy,
                            1e-12 * info0.obstacle_energy);
    for (int j = 0; j < n; j++)
      ck_assert_msg(fabs(tf[j] - FIRAS_GOAL_FACTOR_MIN * tf0[j]) <= 1e-12 * (1 + f0),
                    "joint %d: %g at the goal, phi_min times %g expected", j, tf[j],
                    tf0[j]);
    ck_assert(f0 > 1e-6); /* without the factor the field pushes off the goal */
    found++;
  }
  ck_assert_int_ge(found, 10);
  unload();
}
END_TEST

/* T + V_a + phi V_o + V_lim never increases along a simulated run of theta4
 * to a goal near a sphere with the goal-aware factor on (both forms), the
 * tool within R of the goal for most of it with PSPs inside the sphere's
 * influence; no penetration; and the goal is reached closer than without. */
START_TEST(energy_never_increases_goal_aware)
{
  const firas_potential_form_t form = _i ? FIRAS_POTENTIAL_DISTANCE : FIRAS_POTENTIAL_PAPER;
  load_file("theta4.json");
  make_ctl(0);
  field.potential = form;
  add_object(prim(FIRAS_PRIM_SPHERE, 0.80, 0, 0.62, 0, 0, 0, 0.05, 0.05, 0.05), NULL,
             form ? 0.002 : 0.05, 0.15);
  psps_along_links(2);
  field.approach_speed = 0.3;
  field.eta_q = 0.01;
  for (int j = 0; j < sc.num_joints; j++)
    field.rho_q[j] = 0.3;
  set_field();
  double final[2];
  for (int on = 0; on < 2; on++) {
    firas_control_task_t t = no_task();
    memcpy(t.goal, sc.plan[0].goal, sizeof t.goal);
    memcpy(t.kp, sc.control.kp, sizeof t.kp);
    t.xi1 = sc.control.xi1;
    t.xi2 = sc.control.xi2;
    t.goal_radius = on ? 0.15 : 0;
    double q[N], qd[N] = {0}, tau[N], x[3];
    memcpy(q, sc.q0, sizeof q);
    firas_control_info_t info;
    double T, va;
    double E0 = 0, Eprev = 0, worst = 0;
    int scaled = 0;
    for (int k = 0; k <= 6000; k++) {
      firas_fk(model, data, q);
      firas_kinetic_energy(model, data, qd, &T);
      firas_tool(model, data, x, NULL);
      va = 0;
      for (int r = 0; r < 3; r++)
        va += 0.5 * t.kp[r] * (x[r] - t.goal[r]) * (x[r] - t.goal[r]);
      const double E = T + va + ref_V_goal(q, t.goal, t.goal_radius);
      if (k == 0)
        E0 = Eprev = E;
      worst = fmax(worst, (E - Eprev) / E0);
      Eprev = E;
      if (k == 6000)
        break;
      ck_assert_int_eq(firas_control_step(ctl, &t, q, qd, tau, &info), FIRAS_OK);
      ck_assert(!info.penetration);
      scaled += info.goal_factor < 1 && info.obstacle_energy > 0;
      sim_step(tau, q, qd, sc.sim.dt_s);
    }
    final[on] = info.distance;
    printf("%s form, goal-aware %s: E %.4g -> %.4g J, worst step increase %.2g of E0, "
           "%d ticks scaled with V_o > 0, final distance %.3g mm\n",
           form ? "distance" : "paper", on ? "on" : "off", E0, Eprev, worst, scaled,
           1e3 * info.distance);
    ck_assert_msg(worst < 1e-6, "energy rose by %g of E0 in one tick", worst);
    if (on)
      ck_assert_int_ge(scaled, 100);
  }
  ck_assert_double_le(final[1], final[0] + 1e-6);
  unload();
}
END_TEST

/* ram with 10 primitives (5 objects of 2) x 30 PSPs: box, cylinder, cone,
 * sphere, ellipsoid each with a superquadric on top, or (`cheap`) only the
 * shapes whose true distance is closed-form (ellipsoid -> sphere,
 * superquadric -> box). */
static void ram_world(int cheap)
{
  load_file("ram.json");
  make_ctl(1);
  field.potential = FIRAS_POTENTIAL_PAPER;
  const firas_prim_type_t types[] = {FIRAS_PRIM_BOX, FIRAS_PRIM_CYLINDER, FIRAS_PRIM_CONE,
                                     FIRAS_PRIM_SPHERE, FIRAS_PRIM_ELLIPSOID};
  for (int i = 0; i < 5; i++) {
    double a = 2 * M_PI * i / 5;
    firas_prim_spec_t p = prim(cheap && types[i] == FIRAS_PRIM_ELLIPSOID ? FIRAS_PRIM_SPHERE : types[i], 0.45 * cos(a), 0.45 * sin(a), 0.35 + 0.05 * i, 0.1,
                               0.2, a, 0.07, 0.08, 0.06);
    if (p.type == FIRAS_PRIM_SPHERE)
      p.size[1] = p.size[2] = p.size[0];
    if (types[i] == FIRAS_PRIM_CYLINDER || types[i] == FIRAS_PRIM_CONE)
      p.size[2] = p.size[0];
    int o = add_object(p, NULL, 0.02, 0.15);
    /* second primitive: a superquadric on top */
    field.objects[o].primitives[1] =
        prim(cheap ? FIRAS_PRIM_BOX : FIRAS_PRIM_SUPERQUADRIC, 0.45 * cos(a), 0.45 * sin(a), 0.5 + 0.05 * i, 0, 0,
             a, 0.05, 0.05, 0.05);
    field.objects[o].num_primitives = 2;
  }
  psps_along_links(5); /* 6 links x 5 = 30 ... */
  field.num_psps = 30;  /* ... keep 30: the tool is the 31st */
  field.psps[29] = field.psps[30];
  field.approach_speed = 0.25;
  field.eta_q = 0.01;
  for (int j = 0; j < sc.num_joints; j++)
    field.rho_q[j] = 0.2;
  set_field();
}

START_TEST(no_allocation_per_tick_with_field)
{
  ram_world(0);
  double q[N], qd[N], tau[N];
  unsigned seed = 5;
  firas_control_task_t t;
  memset(&t, 0, sizeof t);
  memcpy(t.goal, sc.plan[0].goal, sizeof t.goal);
  memcpy(t.kp, sc.control.kp, sizeof t.kp);
  t.xi1 = sc.control.xi1;
  t.xi2 = sc.control.xi2;
  firas_control_info_t info;
  int active = 0, bounded = 0;
  const long allocs0 = alloc_counter;
  for (int k = 0; k < 300; k++) {
    sample_q(q, &seed, 0.1);
    for (int j = 0; j < sc.num_joints; j++)
      qd[j] = 2.0 * ((double)rand_r(&seed) / RAND_MAX - 0.5);
    firas_control_step(ctl, &t, q, qd, tau, &info);
    active += info.obstacle_energy > 0;
    bounded += info.speed_bounded;
  }
  /* set_field too (asserted after the count: Check's asserts allocate) */
  firas_status_t st = firas_control_set_field(ctl, &field);
  const long allocs = alloc_counter - allocs0;
  ck_assert_int_eq(st, FIRAS_OK);
  ck_assert_int_eq(allocs, 0);
  ck_assert_msg(active > 20 && bounded > 5, "field barely exercised: %d active, %d bounded",
                active, bounded);
  unload();
}
END_TEST

/* firas_control_set_field's checks; a rejected field leaves the old one. */
START_TEST(set_field_rejects_bad_fields)
{
  theta4_world(FIRAS_POTENTIAL_PAPER);
  static firas_field_t good, b;
  good = field;
  double q[N] = {0.3, 0.5, 0.4, 0.2}, zero[N] = {0}, tf0[N], tf1[N];
  field_torque(q, zero, tf0, NULL);
#define BAD(mod, code)                                                       \
  do {                                                                       \
    b = good;                                                                \
    mod;                                                                     \
    ck_assert_int_eq(firas_control_set_field(ctl, &b), code);                \
  } while (0)
  BAD(b.potential = 2, FIRAS_ERR_INVALID_ARG);
  BAD(b.num_objects = FIRAS_MAX_OBJECTS + 1, FIRAS_ERR_INVALID_ARG);
  BAD(b.num_psps = -1, FIRAS_ERR_INVALID_ARG);
  BAD(b.psps[0].link = 4, FIRAS_ERR_INVALID_ARG);
  BAD(b.psps[1].radius = -0.01, FIRAS_ERR_INVALID_ARG);
  BAD(b.psps[1].point[2] = NAN, FIRAS_ERR_NONFINITE);
  BAD(b.objects[0].eta = 0, FIRAS_ERR_INVALID_ARG);
  BAD(b.objects[1].influence = NAN, FIRAS_ERR_NONFINITE);
  BAD(b.objects[2].num_primitives = 0, FIRAS_ERR_INVALID_ARG);
  BAD(b.objects[2].primitives[0].size[0] = 0, FIRAS_ERR_INVALID_ARG);
  BAD(b.approach_speed = 0, FIRAS_ERR_INVALID_ARG);
  BAD(b.eta_q = -1, FIRAS_ERR_INVALID_ARG);
  BAD(b.rho_q[2] = 0, FIRAS_ERR_INVALID_ARG);
  field_torque(q, zero, tf1, NULL);
  for (int j = 0; j < sc.num_joints; j++)
    ck_assert_double_eq(tf1[j], tf0[j]); /* the good field still acts */
  ck_assert_int_eq(firas_control_set_field(NULL, &good), FIRAS_ERR_INVALID_ARG);
  ck_assert_int_eq(firas_control_set_field(ctl, NULL), FIRAS_OK); /* no field */
  field_torque(q, zero, tf1, NULL);
  for (int j = 0; j < sc.num_joints; j++)
    ck_assert_double_eq_tol(tf1[j], 0, 1e-12);
  unload();
}
END_TEST

const firas_tcase_t firas_tcases[] = {
    {"control_field", "field", 300, NULL, NULL,
     {FIRAS_TEST_LOOP(forces_are_minus_gradient_of_total_potential, 0, 2),
      FIRAS_TEST_LOOP(barrier_continuous_unbounded_then_clamped, 0, 2),
      FIRAS_TEST(potential_shape_along_level), FIRAS_TEST(void_pushes_psp_inward),
      FIRAS_TEST(open_void_lets_psp_through_opening),
      FIRAS_TEST(limit_barriers_point_away), FIRAS_TEST(clamp_through_surface),
      FIRAS_TEST(approach_speed_bound),
      FIRAS_TEST_LOOP(energy_never_increases_with_obstacles, 0, 2),
      FIRAS_TEST_LOOP(goal_aware_forces_are_minus_gradient, 0, 2),
      FIRAS_TEST(goal_factor_at_goal),
      FIRAS_TEST_LOOP(energy_never_increases_goal_aware, 0, 2),
      FIRAS_TEST(no_allocation_per_tick_with_field),
      FIRAS_TEST(set_field_rejects_bad_fields)}},
    {NULL}};
