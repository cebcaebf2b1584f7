/* The arm as ODE rigid bodies and joints: build, step, read back, check. */
#include "plant.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ode/ode.h>

#include "firas/model.h"

/*
 * Constraint parameters. dWorldStep solves the joint constraints directly
 * (no iterations), so CFM only has to regularise the LCP, not make it
 * converge: 1e-10 (ODE's double-precision default) keeps the joints and end
 * stops rigid to well below a micrometre under the largest efforts here,
 * which is what lets model-based gravity compensation hold the arm still.
 * ERP 0.2 removes a constraint error in ~5 steps: fast enough that drift
 * never accumulates, slow enough that the correction impulse after an
 * end-stop impact does not inject a visible velocity spike.
 */
#define PLANT_ERP 0.2
#define PLANT_CFM 1e-10

struct firas_plant {
  firas_scenario_t sc;
  firas_model_t *model;
  firas_data_t *data;
  int n;
  int64_t tick;

  dWorldID world;
  dSpaceID space;          /* collision space: empty until contacts exist */
  dJointGroupID contacts;  /* contact joints, emptied after every step */
  dBodyID body[FIRAS_MAX_JOINTS];
  dJointID joint[FIRAS_MAX_JOINTS];
  int brake_on;

  double q[FIRAS_MAX_JOINTS];
  double qd[FIRAS_MAX_JOINTS];
  double tau[FIRAS_MAX_JOINTS];

  /* Constraint-error bookkeeping, from the q = 0 build: the joint origin
   * and axis in the parent body's frame (the world's for joint 0), and the
   * link origin in the child body frame (= -com). */
  double anchor_parent[FIRAS_MAX_JOINTS][3];
  double axis_parent[FIRAS_MAX_JOINTS][3];
  double axis_child[FIRAS_MAX_JOINTS][3];
};

static int ode_initialised;

static void set_err(char *err, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void set_err(char *err, size_t len, const char *fmt, ...)
{
  if (!err || len == 0)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, len, fmt, ap);
  va_end(ap);
}

/* y = R x and y = R' x, R 3x3 row-major. */
static void mat_vec(const double R[9], const double x[3], double y[3])
{
  for (int i = 0; i < 3; i++)
    y[i] = R[3 * i] * x[0] + R[3 * i + 1] * x[1] + R[3 * i + 2] * x[2];
}
static void mat_t_vec(const double R[9], const double x[3], double y[3])
{
  for (int i = 0; i < 3; i++)
    y[i] = R[i] * x[0] + R[3 + i] * x[1] + R[6 + i] * x[2];
}

static void to_ode_rot(const double R[9], dMatrix3 m)
{
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++)
      m[4 * i + j] = R[3 * i + j];
    m[4 * i + 3] = 0;
  }
}
static void from_ode_rot(const dReal *m, double R[9])
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      R[3 * i + j] = m[4 * i + j];
}

/* Places every body where the model's FK at q puts its link, at rest. */
static firas_status_t place_bodies(firas_plant_t *p, const double *q)
{
  firas_status_t st = firas_fk(p->model, p->data, q);
  if (st != FIRAS_OK)
    return st;
  for (int i = 0; i < p->n; i++) {
    double R[9], o[3], c[3];
    st = firas_link_pose(p->model, p->data, i, R, o);
    if (st != FIRAS_OK)
      return st;
    mat_vec(R, p->sc.joints[i].com, c);
    dMatrix3 m;
    to_ode_rot(R, m);
    dBodySetPosition(p->body[i], o[0] + c[0], o[1] + c[1], o[2] + c[2]);
    dBodySetRotation(p->body[i], m);
    dBodySetLinearVel(p->body[i], 0, 0, 0);
    dBodySetAngularVel(p->body[i], 0, 0, 0);
  }
  return FIRAS_OK;
}

/*
 * World and collision space. Contacts (obstacles, self-collision) are a
 * later issue: collide() is where a dSpaceCollide into p->contacts goes.
 */
static void world_setup(firas_plant_t *p)
{
  p->world = dWorldCreate();
  dWorldSetGravity(p->world, p->sc.gravity[0], p->sc.gravity[1],
                   p->sc.gravity[2]);
  /* Set before the joints exist: each joint's stop ERP/CFM start from these. */
  dWorldSetERP(p->world, PLANT_ERP);
  dWorldSetCFM(p->world, PLANT_CFM);
  dWorldSetAutoDisableFlag(p->world, 0);
  p->space = dSimpleSpaceCreate(0);
  p->contacts = dJointGroupCreate(0);
}

static void collide(firas_plant_t *p) { (void)p; }

static void set_param(firas_plant_t *p, int i, int param, double v)
{
  if (p->sc.joints[i].type == FIRAS_JOINT_REVOLUTE)
    dJointSetHingeParam(p->joint[i], param, v);
  else
    dJointSetSliderParam(p->joint[i], param, v);
}

static void set_brake(firas_plant_t *p, int on)
{
  if (on == p->brake_on)
    return;
  for (int i = 0; i < p->n; i++) {
    set_param(p, i, dParamVel, 0.0);
    set_param(p, i, dParamFMax, on ? p->sc.joints[i].effort : 0.0);
  }
  p->brake_on = on;
}

/* ODE's dJointGetSliderPositionRate is ax . (v1 - v2), which misses the
 * parent's rotation carrying the child along (w2 x (p1 - p2)): right only
 * when the parent is the world. The rate of the position ODE reports is
 * ax . (v1 - v2 - w2 x (p1 - p2)) (the two bodies share w). */
static double slider_rate(const firas_plant_t *p, int i)
{
  dVector3 ax;
  dJointGetSliderAxis(p->joint[i], ax);
  const dReal *v1 = dBodyGetLinearVel(p->body[i]);
  if (i == 0)
    return ax[0] * v1[0] + ax[1] * v1[1] + ax[2] * v1[2];
  const dReal *v2 = dBodyGetLinearVel(p->body[i - 1]);
  const dReal *w2 = dBodyGetAngularVel(p->body[i - 1]);
  const dReal *p1 = dBodyGetPosition(p->body[i]);
  const dReal *p2 = dBodyGetPosition(p->body[i - 1]);
  double r[3] = {p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]};
  double wr[3] = {w2[1] * r[2] - w2[2] * r[1], w2[2] * r[0] - w2[0] * r[2],
                  w2[0] * r[1] - w2[1] * r[0]};
  double s = 0;
  for (int k = 0; k < 3; k++)
    s += ax[k] * (v1[k] - v2[k] - wr[k]);
  return s;
}

/* Reads q, qd from ODE. Hinge angles come back wrapped to [-pi, pi]:
 * unwrap against the previous q so a joint may turn past pi. */
static void read_state(firas_plant_t *p)
{
  for (int i = 0; i < p->n; i++) {
    if (p->sc.joints[i].type == FIRAS_JOINT_REVOLUTE) {
      double a = dJointGetHingeAngle(p->joint[i]);
      p->q[i] += remainder(a - p->q[i], 2.0 * M_PI);
      p->qd[i] = dJointGetHingeAngleRate(p->joint[i]);
    } else {
      p->q[i] = dJointGetSliderPosition(p->joint[i]);
      p->qd[i] = slider_rate(p, i);
    }
  }
}

firas_status_t firas_plant_create(const firas_scenario_t *sc,
                                  firas_plant_t **out, char *err,
                                  size_t err_len)
{
  if (!sc || !out || sc->num_joints < 1 || sc->num_joints > FIRAS_MAX_JOINTS ||
      !(sc->sim.dt_s > 0)) {
    set_err(err, err_len, "plant: invalid scenario or output pointer");
    return FIRAS_ERR_INVALID_ARG;
  }
  *out = NULL;
  if (!ode_initialised) {
    dInitODE2(0);
    ode_initialised = 1;
  }
  firas_plant_t *p = calloc(1, sizeof *p);
  if (!p) {
    set_err(err, err_len, "plant: out of memory");
    return FIRAS_ERR_NOMEM;
  }
  p->sc = *sc;
  p->n = sc->num_joints;
  firas_status_t st = firas_model_create(sc, &p->model);
  if (st == FIRAS_OK)
    st = firas_data_create(p->model, &p->data);
  if (st != FIRAS_OK) {
    set_err(err, err_len, "plant: cannot build the arm model: %s",
            firas_strerror(st));
    firas_plant_destroy(p);
    return st;
  }
  world_setup(p);

  for (int i = 0; i < p->n; i++) {
    const firas_joint_spec_t *js = &sc->joints[i];
    p->body[i] = dBodyCreate(p->world);
    dMass m;
    dMassSetParameters(&m, js->mass, 0, 0, 0, js->inertia[0], js->inertia[1],
                       js->inertia[2], js->inertia[3], js->inertia[4],
                       js->inertia[5]);
    if (!dMassCheck(&m)) {
      set_err(err, err_len,
              "plant: link of joint %s: mass/inertia rejected by ODE "
              "(inertia must be positive definite and satisfy the triangle "
              "inequality)",
              js->name);
      firas_plant_destroy(p);
      return FIRAS_ERR_INVALID_ARG;
    }
    dBodySetMass(p->body[i], &m);
  }

  /* Zero reference: ODE measures a hinge angle / slider position from the
   * pose the bodies have when the axis is set. Build at q = 0, attach, set
   * the axes, then move to q0: ODE's joint coordinate is then the model's q.
   * dJointAttach(j, child, parent): ODE's angle is body 1 (the child)
   * relative to body 2 about the axis, and dJointAddHingeTorque(t) puts +t
   * on body 1 and -t on body 2, so both signs match the model's (checked in
   * tests/test_plant_unit.c). */
  double zero[FIRAS_MAX_JOINTS] = {0};
  st = place_bodies(p, zero);
  if (st != FIRAS_OK) {
    set_err(err, err_len, "plant: forward kinematics failed: %s",
            firas_strerror(st));
    firas_plant_destroy(p);
    return st;
  }
  double Rprev[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, cprev[3] = {0, 0, 0};
  for (int i = 0; i < p->n; i++) {
    const firas_joint_spec_t *js = &sc->joints[i];
    double R[9], o[3], ax[3];
    firas_link_pose(p->model, p->data, i, R, o);
    mat_vec(R, js->axis, ax); /* the motion leaves the axis fixed */
    dBodyID parent = i > 0 ? p->body[i - 1] : 0;
    if (js->type == FIRAS_JOINT_REVOLUTE) {
      p->joint[i] = dJointCreateHinge(p->world, 0);
      dJointAttach(p->joint[i], p->body[i], parent);
      dJointSetHingeAnchor(p->joint[i], o[0], o[1], o[2]);
      dJointSetHingeAxis(p->joint[i], ax[0], ax[1], ax[2]);
    } else {
      p->joint[i] = dJointCreateSlider(p->world, 0);
      dJointAttach(p->joint[i], p->body[i], parent);
      dJointSetSliderAxis(p->joint[i], ax[0], ax[1], ax[2]);
    }
    double rel[3] = {o[0] - cprev[0], o[1] - cprev[1], o[2] - cprev[2]};
    mat_t_vec(Rprev, rel, p->anchor_parent[i]);
    mat_t_vec(Rprev, ax, p->axis_parent[i]);
    memcpy(p->axis_child[i], js->axis, sizeof p->axis_child[i]);

    /* End stops. ODE's hinge angle wraps at +-pi, so stops only work inside
     * (-pi, pi); a revolute joint with a wider range gets none (the
     * execution level's barrier must keep it in range). */
    double lo = js->lower, hi = js->upper;
    if (js->type == FIRAS_JOINT_REVOLUTE && (lo <= -M_PI || hi >= M_PI)) {
      fprintf(stderr,
              "firas-plant: joint %s: range [%g, %g] rad reaches past "
              "+-pi: no mechanical end stops for it\n",
              js->name, lo, hi);
      lo = -dInfinity;
      hi = dInfinity;
    }
    /* Setting HiStop first avoids ODE rejecting lo > current hi. */
    set_param(p, i, dParamHiStop, hi);
    set_param(p, i, dParamLoStop, lo);
    set_param(p, i, dParamBounce, 0.0);
    set_param(p, i, dParamVel, 0.0);
    set_param(p, i, dParamFMax, 0.0);

    double c[3];
    mat_vec(R, js->com, c);
    for (int k = 0; k < 3; k++)
      cprev[k] = o[k] + c[k];
    memcpy(Rprev, R, sizeof Rprev);
  }

  st = place_bodies(p, sc->q0);
  if (st != FIRAS_OK) {
    set_err(err, err_len, "plant: forward kinematics failed: %s",
            firas_strerror(st));
    firas_plant_destroy(p);
    return st;
  }
  memcpy(p->q, sc->q0, sizeof(double) * (size_t)p->n);
  read_state(p);
  *out = p;
  return FIRAS_OK;
}

void firas_plant_destroy(firas_plant_t *p)
{
  if (!p)
    return;
  if (p->contacts)
    dJointGroupDestroy(p->contacts);
  if (p->space)
    dSpaceDestroy(p->space);
  if (p->world)
    dWorldDestroy(p->world); /* also destroys its bodies and joints */
  firas_data_destroy(p->data);
  firas_model_destroy(p->model);
  free(p);
}

int firas_plant_num_joints(const firas_plant_t *p) { return p ? p->n : 0; }

int64_t firas_plant_tick(const firas_plant_t *p) { return p ? p->tick : 0; }

void firas_plant_state(const firas_plant_t *p, double *q, double *qd,
                       double *tau)
{
  size_t sz = sizeof(double) * (size_t)p->n;
  if (q)
    memcpy(q, p->q, sz);
  if (qd)
    memcpy(qd, p->qd, sz);
  if (tau)
    memcpy(tau, p->tau, sz);
}

firas_status_t firas_plant_body_pose(const firas_plant_t *p, int link,
                                     double R[9], double pos[3])
{
  if (!p || link < 0 || link >= p->n || !R || !pos)
    return FIRAS_ERR_INVALID_ARG;
  from_ode_rot(dBodyGetRotation(p->body[link]), R);
  const dReal *b = dBodyGetPosition(p->body[link]);
  for (int k = 0; k < 3; k++)
    pos[k] = b[k];
  return FIRAS_OK;
}

static int all_finite(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return 0;
  return 1;
}

firas_status_t firas_plant_debug_displace(firas_plant_t *p, int link,
                                          double dx, double dy, double dz)
{
  if (!p || link < 0 || link >= p->n)
    return FIRAS_ERR_INVALID_ARG;
  const dReal *b = dBodyGetPosition(p->body[link]);
  dBodySetPosition(p->body[link], b[0] + dx, b[1] + dy, b[2] + dz);
  return FIRAS_OK;
}

static double clamp(double v, double lim)
{
  return v > lim ? lim : (v < -lim ? -lim : v);
}

firas_status_t firas_plant_step(firas_plant_t *p, const double *tau_cmd,
                                int brake, char *err, size_t err_len)
{
  if (!p || (!brake && !tau_cmd))
    return FIRAS_ERR_INVALID_ARG;
  if (!brake && !all_finite(tau_cmd, p->n)) {
    set_err(err, err_len, "plant: non-finite torque command refused");
    return FIRAS_ERR_NONFINITE;
  }
  if (brake) {
    /* Gravity support from the model at the current q: the motors then only
     * have to absorb the motion, not carry the weight. */
    if (firas_fk(p->model, p->data, p->q) != FIRAS_OK ||
        firas_gravity_torque(p->model, p->data, p->tau) != FIRAS_OK)
      memset(p->tau, 0, sizeof p->tau);
    for (int i = 0; i < p->n; i++)
      p->tau[i] = isfinite(p->tau[i]) ? clamp(p->tau[i], p->sc.joints[i].effort)
                                      : 0.0;
  } else {
    for (int i = 0; i < p->n; i++)
      p->tau[i] = clamp(tau_cmd[i], p->sc.joints[i].effort);
  }
  set_brake(p, brake);
  for (int i = 0; i < p->n; i++) {
    if (p->sc.joints[i].type == FIRAS_JOINT_REVOLUTE)
      dJointAddHingeTorque(p->joint[i], p->tau[i]);
    else
      dJointAddSliderForce(p->joint[i], p->tau[i]);
  }
  collide(p);
  dWorldStep(p->world, p->sc.sim.dt_s);
  dJointGroupEmpty(p->contacts);
  p->tick++;
  read_state(p);
  return firas_plant_check(p, err, err_len);
}

static const char *unit_pos(const firas_joint_spec_t *js)
{
  return js->type == FIRAS_JOINT_REVOLUTE ? "rad" : "m";
}

firas_status_t firas_plant_check(const firas_plant_t *p, char *err,
                                 size_t err_len)
{
  if (!p)
    return FIRAS_ERR_INVALID_ARG;
  for (int i = 0; i < p->n; i++) {
    const firas_joint_spec_t *js = &p->sc.joints[i];
    if (!isfinite(p->q[i]) || !isfinite(p->qd[i])) {
      set_err(err, err_len,
              "unstable at tick %lld: joint %d (%s) state not finite: "
              "q = %g %s, qd = %g %s/s",
              (long long)p->tick, i, js->name, p->q[i], unit_pos(js),
              p->qd[i], unit_pos(js));
      return FIRAS_ERR_UNSTABLE;
    }
    double vmax = FIRAS_PLANT_VEL_FACTOR * js->velocity;
    if (fabs(p->qd[i]) > vmax) {
      set_err(err, err_len,
              "unstable at tick %lld: joint %d (%s) velocity %g %s/s exceeds "
              "%g x its limit (%g %s/s)",
              (long long)p->tick, i, js->name, p->qd[i], unit_pos(js),
              FIRAS_PLANT_VEL_FACTOR, js->velocity, unit_pos(js));
      return FIRAS_ERR_UNSTABLE;
    }
  }
  /* Joint constraints: the joint origin seen from the child (the link
   * origin, moved back along the axis by q for a slider) must coincide
   * with the one seen from the parent, and the axes must agree. */
  for (int i = 0; i < p->n; i++) {
    const firas_joint_spec_t *js = &p->sc.joints[i];
    double Rc[9], pc[3], Rp[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, pp[3] = {0};
    firas_plant_body_pose(p, i, Rc, pc);
    if (i > 0)
      firas_plant_body_pose(p, i - 1, Rp, pp);
    double a_c[3], a_p[3], ax_c[3], ax_p[3], mcom[3] = {-js->com[0],
                                                        -js->com[1],
                                                        -js->com[2]};
    mat_vec(Rc, mcom, a_c);
    mat_vec(Rp, p->anchor_parent[i], a_p);
    mat_vec(Rc, p->axis_child[i], ax_c);
    mat_vec(Rp, p->axis_parent[i], ax_p);
    double slide = js->type == FIRAS_JOINT_PRISMATIC ? p->q[i] : 0.0;
    double d2 = 0, e2 = 0;
    for (int k = 0; k < 3; k++) {
      double d = (pc[k] + a_c[k]) - (pp[k] + a_p[k] + slide * ax_p[k]);
      double e = ax_c[k] - ax_p[k];
      d2 += d * d;
      e2 += e * e;
    }
    double d = sqrt(d2), e = sqrt(e2);
    if (!(d <= FIRAS_PLANT_MAX_ANCHOR_ERR)) {
      set_err(err, err_len,
              "unstable at tick %lld: joint %d (%s) constraint broken: "
              "anchors %g mm apart (limit %g mm)",
              (long long)p->tick, i, js->name, d * 1e3,
              FIRAS_PLANT_MAX_ANCHOR_ERR * 1e3);
      return FIRAS_ERR_UNSTABLE;
    }
    if (!(e <= FIRAS_PLANT_MAX_AXIS_ERR)) {
      set_err(err, err_len,
              "unstable at tick %lld: joint %d (%s) constraint broken: "
              "axes %g rad apart (limit %g rad)",
              (long long)p->tick, i, js->name, e, FIRAS_PLANT_MAX_AXIS_ERR);
      return FIRAS_ERR_UNSTABLE;
    }
  }
  return FIRAS_OK;
}
