/* The arm as ODE rigid bodies and joints: build, step, read back, check. */
#include "plant.h"

#include <math.h>
#include <stdbool.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <ode/ode.h>

#include "firas/model.h"
#include "firas/motion.h"
#include "firas/world.h"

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

/*
 * Contacts (link against object). Each contact point becomes an ODE contact
 * joint for the next step:
 * - no bounce: an arm hitting an obstacle stops, it does not rebound
 *   (restitution of padded metal is small, and a rebound would only add an
 *   impulse the controller never commanded);
 * - Coulomb friction mu = 0.5 with ODE's pyramid approximation
 *   (dContactApprox1: the friction bound follows the normal force), a
 *   plausible metal-on-metal/plastic value; the links slide along a surface
 *   under a large tangential push rather than sticking for ever;
 * - soft_erp 0.2, soft_cfm 1e-6: with dt = 1 ms that is a contact spring of
 *   ERP / (dt CFM) = 2e8 N/m (a 1 kN push sinks 5 um) and damping (1 - ERP)
 *   / CFM = 8e5 N.s/m, i.e. practically rigid, yet the small CFM keeps the
 *   LCP well posed when several contact points and the joint chain over-
 *   constrain a link (contact points on one face are redundant);
 * - surface layer 0.5 mm: contacts may sink that deep before ODE corrects
 *   them, which removes the make/break chatter of a resting contact; the
 *   correcting velocity is capped at 0.5 m/s, so an arm that starts inside
 *   an object is pushed out, not shot out.
 * At most PLANT_PAIR_CONTACTS points per link-geom pair and
 * PLANT_MAX_CONTACTS joints per step (beyond that points are still counted).
 */
#define PLANT_CONTACT_MU 0.5
#define PLANT_CONTACT_ERP 0.2
#define PLANT_CONTACT_CFM 1e-6
#define PLANT_SURFACE_LAYER 0.0005
#define PLANT_MAX_CORRECTING_VEL 0.5
#define PLANT_PAIR_CONTACTS 8
#define PLANT_MAX_CONTACTS 64
/* Segments around a circle for the meshed primitives and objects. */
#define PLANT_MESH_RES 32
/* The same for an object with an open void (one poking out through its
 * primitives' surface): its material mesh is cut along triangle boundaries
 * (firas_object_mesh), so the rim of the opening is jagged by up to one
 * lattice cell; at the finest resolution (a box: 128 x 128 quads a face)
 * that is 1/128 of the box's width, not 1/8. */
#define PLANT_OPEN_VOID_MESH_RES 512
#define PLANT_MAX_OBJ_GEOMS (FIRAS_MAX_OBJECTS * FIRAS_MAX_OBJECT_PRIMS)
/* dWorldStep's working memory, reserved at creation (see reserve_memory). */
#define PLANT_STEP_MEMORY (4u << 20)

/* What a geom stands for: a link (object = -1) or an object (link = -1). */
typedef struct {
  int link, object;
} geom_tag_t;

struct firas_plant {
  firas_scenario_t sc;
  firas_model_t *model;
  firas_data_t *data;
  int n;
  int64_t tick;

  dWorldID world;
  dSpaceID space;          /* the links' capsules */
  dSpaceID obj_space;      /* the objects' geoms (static: no body) */
  dJointGroupID contacts;  /* contact joints, emptied after every step */
  dBodyID body[FIRAS_MAX_JOINTS];
  dGeomID link_geom[FIRAS_MAX_JOINTS];
  geom_tag_t link_tag[FIRAS_MAX_JOINTS];
  int num_obj_geoms;
  dGeomID obj_geom[PLANT_MAX_OBJ_GEOMS];
  geom_tag_t obj_tag[PLANT_MAX_OBJ_GEOMS];
  dTriMeshDataID tri_data[PLANT_MAX_OBJ_GEOMS];
  firas_mesh_t mesh[PLANT_MAX_OBJ_GEOMS];
  dTriIndex *tri_index[PLANT_MAX_OBJ_GEOMS];
  firas_object_t *obj; /* sc.num_objects world-model objects at their
                          current pose (distances) */

  /* The evolving world (motion.h): per object, its kinematic body (0: it
   * never moves nor appears nor disappears: static geoms), its geoms
   * obj_geom[geom_first..geom_end), and its current displacement, velocity
   * and presence. live[0..num_live) are the present objects (copies of
   * obj, for the clearance), live_index their scenario indices. */
  dBodyID obj_body[FIRAS_MAX_OBJECTS];
  int geom_first[FIRAS_MAX_OBJECTS], geom_end[FIRAS_MAX_OBJECTS];
  firas_object_poses_t objs;
  int changing; /* an object moved, appeared or disappeared in the last step */
  firas_object_t *live;
  int live_index[FIRAS_MAX_OBJECTS], num_live;

  /* Collision results of the current state: the physical contact points
   * (made joints at the next step), the counts, the distances. */
  int num_joint_contacts;
  dContact contact[PLANT_MAX_CONTACTS];
  dContactGeom scratch[PLANT_PAIR_CONTACTS];
  firas_plant_truth_t truth;
  firas_plant_costs_t costs;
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

static firas_status_t build_bodies(firas_plant_t *p, char *err,
                                   size_t err_len);
static void attach_kinematic(firas_plant_t *p, int j);
static void move_objects(firas_plant_t *p, double t_s, int all);
static firas_status_t build_joints(firas_plant_t *p, char *err,
                                   size_t err_len);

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

static int64_t now_ns(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* World and collision spaces: links in one, objects in the other, so that
 * dSpaceCollide2 pairs links with objects only (never link-link). */
static void world_setup(firas_plant_t *p)
{
  p->world = dWorldCreate();
  dWorldSetGravity(p->world, p->sc.gravity[0], p->sc.gravity[1],
                   p->sc.gravity[2]);
  /* Set before the joints exist: each joint's stop ERP/CFM start from these. */
  dWorldSetERP(p->world, PLANT_ERP);
  dWorldSetCFM(p->world, PLANT_CFM);
  dWorldSetAutoDisableFlag(p->world, 0);
  dWorldSetContactSurfaceLayer(p->world, PLANT_SURFACE_LAYER);
  dWorldSetContactMaxCorrectingVel(p->world, PLANT_MAX_CORRECTING_VEL);
  p->space = dSimpleSpaceCreate(0);
  p->obj_space = dSimpleSpaceCreate(0);
  p->contacts = dJointGroupCreate(0);
}

/*
 * Allocation happens here, never in a step: dWorldStep's working memory is
 * reserved for the largest system (all joints plus PLANT_MAX_CONTACTS
 * contact joints) and the world's stepper synchronisation objects are made
 * by one throwaway step (the caller puts the bodies back at rest where they
 * were), and the contact group's storage is grown to PLANT_MAX_CONTACTS
 * joints once (dJointGroupEmpty keeps its arenas).
 */
static void reserve_memory(firas_plant_t *p)
{
  dWorldStepReserveInfo ri = {.struct_size = sizeof ri,
                              .reserve_factor = 1.2f,
                              .reserve_minimum = PLANT_STEP_MEMORY};
  dWorldSetStepMemoryReservationPolicy(p->world, &ri);
  dWorldStep(p->world, p->sc.sim.dt_s);
  dContact c;
  memset(&c, 0, sizeof c);
  for (int k = 0; k < PLANT_MAX_CONTACTS; k++)
    dJointCreateContact(p->world, p->contacts, &c);
  dJointGroupEmpty(p->contacts);
}

/*
 * ODE's trimesh colliders (OPCODE) collect the triangles a query touches in
 * a per-thread container that grows on demand and keeps its size: one query
 * per mesh by a capsule and a sphere (the links' shapes) enclosing the whole
 * mesh grows it to the largest mesh now, so that no step ever has to.
 */
static void warm_colliders(firas_plant_t *p)
{
  for (int k = 0; k < p->num_obj_geoms; k++) {
    if (!p->tri_data[k])
      continue;
    dReal bb[6];
    dGeomGetAABB(p->obj_geom[k], bb);
    double c[3], r = 0;
    for (int i = 0; i < 3; i++) {
      c[i] = 0.5 * (bb[2 * i] + bb[2 * i + 1]);
      r += 0.25 * (bb[2 * i + 1] - bb[2 * i]) * (bb[2 * i + 1] - bb[2 * i]);
    }
    r = sqrt(r) + 0.01;
    dGeomID probe[2] = {dCreateCapsule(0, r, 0.01), dCreateSphere(0, r)};
    for (int i = 0; i < 2; i++) {
      dGeomSetPosition(probe[i], c[0], c[1], c[2]);
      dCollide(probe[i], p->obj_geom[k], PLANT_PAIR_CONTACTS, p->scratch,
               sizeof p->scratch[0]);
      dGeomDestroy(probe[i]);
    }
  }
}

/* Near callback: one link geom against one object geom. */
static void near_cb(void *data, dGeomID g1, dGeomID g2)
{
  firas_plant_t *p = data;
  if (dGeomIsSpace(g1) || dGeomIsSpace(g2)) {
    dSpaceCollide2(g1, g2, data, near_cb);
    return;
  }
  const geom_tag_t *t1 = dGeomGetData(g1), *t2 = dGeomGetData(g2);
  /* dSpaceCollide2 skips a disabled geom of one space only: an absent
   * object's geoms are skipped here */
  if (!t1 || !t2 || !dGeomIsEnabled(g1) || !dGeomIsEnabled(g2))
    return;
  if (t1->link < 0) { /* make g1 the link */
    dGeomID g = g1;
    g1 = g2, g2 = g;
    const geom_tag_t *t = t1;
    t1 = t2, t2 = t;
  }
  if (t1->link < 0 || t2->object < 0)
    return;
  int physical = p->sc.objects[t2->object].contact == FIRAS_CONTACT_PHYSICAL;
  int room = PLANT_MAX_CONTACTS - p->num_joint_contacts;
  int n;
  if (physical && room >= PLANT_PAIR_CONTACTS) {
    dContact *c = &p->contact[p->num_joint_contacts];
    n = dCollide(g1, g2, PLANT_PAIR_CONTACTS, &c[0].geom, sizeof(dContact));
    for (int k = 0; k < n; k++) {
      dSurfaceParameters *s = &c[k].surface;
      memset(s, 0, sizeof *s);
      s->mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      s->mu = PLANT_CONTACT_MU;
      s->soft_erp = PLANT_CONTACT_ERP;
      s->soft_cfm = PLANT_CONTACT_CFM;
      if (c[k].geom.depth > p->truth.max_penetration)
        p->truth.max_penetration = c[k].geom.depth;
    }
    p->num_joint_contacts += n;
  } else {
    n = dCollide(g1, g2, PLANT_PAIR_CONTACTS, p->scratch, sizeof p->scratch[0]);
    for (int k = 0; k < n; k++)
      if (p->scratch[k].depth > p->truth.max_penetration)
        p->truth.max_penetration = p->scratch[k].depth;
  }
  p->truth.num_contacts += n;
}

/* Collision detection at the current state. */
static void collide(firas_plant_t *p)
{
  p->num_joint_contacts = 0;
  p->truth.num_contacts = 0;
  p->truth.max_penetration = 0;
  if (p->num_obj_geoms > 0)
    dSpaceCollide2((dGeomID)p->space, (dGeomID)p->obj_space, p, near_cb);
}

/* The contact joints for the next step, from the last collide(). */
static void make_contact_joints(firas_plant_t *p)
{
  for (int k = 0; k < p->num_joint_contacts; k++) {
    dJointID j = dJointCreateContact(p->world, p->contacts, &p->contact[k]);
    /* g2 is the object's: 0 when static, its kinematic body when it moves */
    dJointAttach(j, dGeomGetBody(p->contact[k].geom.g1),
                 dGeomGetBody(p->contact[k].geom.g2));
  }
}

/* World position of link i's capsule ends (shape start and tip), from its
 * ODE body. */
static void link_segment(const firas_plant_t *p, int i, double a[3],
                         double b[3])
{
  const firas_joint_spec_t *js = &p->sc.joints[i];
  const dReal *R = dBodyGetRotation(p->body[i]);
  const dReal *c = dBodyGetPosition(p->body[i]);
  for (int k = 0; k < 3; k++) {
    double rc = R[4 * k] * js->com[0] + R[4 * k + 1] * js->com[1] +
                R[4 * k + 2] * js->com[2];
    double rs = R[4 * k] * js->start[0] + R[4 * k + 1] * js->start[1] +
                R[4 * k + 2] * js->start[2];
    double rt = R[4 * k] * js->tip[0] + R[4 * k + 1] * js->tip[1] +
                R[4 * k + 2] * js->tip[2];
    double origin = c[k] - rc;
    a[k] = origin + rs;
    b[k] = origin + rt;
  }
}

/* min_distance: the clearance of every link capsule (from its ODE body)
 * from every object, by the model's one capsule-object clearance, resolved
 * to FIRAS_PLANT_DISTANCE_SPACING along the axes. */
static void min_distance(firas_plant_t *p)
{
  firas_plant_truth_t *t = &p->truth;
  t->min_distance = FIRAS_PLANT_NO_DISTANCE;
  t->closest_link = t->closest_object = -1;
  if (p->sc.num_objects == 0)
    return;
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  for (int i = 0; i < p->n; i++) {
    link_segment(p, i, caps[i].a, caps[i].b);
    caps[i].radius = p->sc.joints[i].radius;
  }
  firas_clearance_t c;
  firas_capsules_clearance(caps, p->n, p->live, p->num_live,
                           FIRAS_PLANT_DISTANCE_SPACING, &c);
  p->costs.distance_evals += c.evals;
  t->min_distance = c.distance;
  t->closest_link = c.capsule;
  t->closest_object = c.object >= 0 ? p->live_index[c.object] : -1;
}

/* Contacts and distances of the current state, timed (the costs count
 * only the measures of steps: the first, at creation, pays the cold start). */
static void measure(firas_plant_t *p, int in_step)
{
  int64_t e0 = p->costs.distance_evals;
  int64_t t0 = now_ns();
  collide(p);
  int64_t t1 = now_ns();
  min_distance(p);
  int64_t t2 = now_ns();
  if (!in_step) {
    p->costs.distance_evals = e0;
    return;
  }
  p->costs.measures++;
  if (p->costs.distance_evals - e0 > p->costs.distance_evals_max)
    p->costs.distance_evals_max = p->costs.distance_evals - e0;
  p->costs.collide_s += (double)(t1 - t0) * 1e-9;
  double ds = (double)(t2 - t1) * 1e-9;
  p->costs.distance_s += ds;
  if (ds > p->costs.distance_max_s)
    p->costs.distance_max_s = ds;
}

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

/* Rotation (ODE layout) taking z onto the unit vector u. */
static void rot_z_to(const double u[3], dMatrix3 m)
{
  /* Rodrigues about z x u; u = -z: a half turn about x. */
  double c = u[2], ax = -u[1], ay = u[0]; /* z x u = (-uy, ux, 0) */
  double R[9];
  if (c < -1.0 + 1e-12) {
    double h[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};
    memcpy(R, h, sizeof R);
  } else {
    double k = 1.0 / (1.0 + c);
    double K[9] = {0, 0, ay, 0, 0, -ax, -ay, ax, 0};
    double KK[9];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        KK[3 * i + j] = 0;
        for (int l = 0; l < 3; l++)
          KK[3 * i + j] += K[3 * i + l] * K[3 * l + j];
      }
    for (int i = 0; i < 9; i++)
      R[i] = (i % 4 == 0 ? 1.0 : 0.0) + K[i] + k * KK[i];
  }
  to_ode_rot(R, m);
}

/* Every link: a capsule from shape.start to shape.tip (a sphere if they
 * meet), on its body; ODE offsets are in the body's frame, whose origin is
 * the link's centre of mass. */
static firas_status_t build_links(firas_plant_t *p, char *err, size_t err_len)
{
  for (int i = 0; i < p->n; i++) {
    const firas_joint_spec_t *js = &p->sc.joints[i];
    const double *s = js->start, *t = js->tip;
    double e[3] = {t[0] - s[0], t[1] - s[1], t[2] - s[2]};
    double len = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    dGeomID g;
    double mid[3];
    if (len > 1e-9) {
      g = dCreateCapsule(p->space, js->radius, len);
      double u[3] = {e[0] / len, e[1] / len, e[2] / len};
      dMatrix3 m;
      rot_z_to(u, m);
      dGeomSetBody(g, p->body[i]);
      dGeomSetOffsetRotation(g, m);
      for (int k = 0; k < 3; k++)
        mid[k] = 0.5 * (s[k] + t[k]) - js->com[k];
    } else {
      g = dCreateSphere(p->space, js->radius);
      dGeomSetBody(g, p->body[i]);
      for (int k = 0; k < 3; k++)
        mid[k] = s[k] - js->com[k];
    }
    if (!g) {
      set_err(err, err_len, "plant: link of joint %s: ODE refused its capsule",
              js->name);
      return FIRAS_ERR_INVALID_ARG;
    }
    dGeomSetOffsetPosition(g, mid[0], mid[1], mid[2]);
    p->link_tag[i] = (geom_tag_t){i, -1};
    dGeomSetData(g, &p->link_tag[i]);
    p->link_geom[i] = g;
  }
  return FIRAS_OK;
}

/* A static trimesh in the object space from a world-frame mesh (owned by
 * the plant from here on, even on failure). */
static firas_status_t add_trimesh(firas_plant_t *p, firas_mesh_t *mesh,
                                  int object, const char *what, char *err,
                                  size_t err_len)
{
  int k = p->num_obj_geoms;
  p->mesh[k] = *mesh;
  memset(mesh, 0, sizeof *mesh);
  p->num_obj_geoms++;
  const firas_mesh_t *m = &p->mesh[k];
  if (m->num_vertices < 4 || m->num_triangles < 4 || !m->vertices ||
      !m->triangles) {
    set_err(err, err_len, "plant: object %s: %s: empty mesh",
            p->sc.objects[object].name, what);
    return FIRAS_ERR_INVALID_ARG;
  }
  p->tri_index[k] = malloc(sizeof(dTriIndex) * 3 * (size_t)m->num_triangles);
  if (!p->tri_index[k]) {
    set_err(err, err_len, "plant: out of memory");
    return FIRAS_ERR_NOMEM;
  }
  for (int i = 0; i < 3 * m->num_triangles; i++) {
    if (m->triangles[i] < 0 || m->triangles[i] >= m->num_vertices) {
      set_err(err, err_len, "plant: object %s: %s: bad mesh index",
              p->sc.objects[object].name, what);
      return FIRAS_ERR_INVALID_ARG;
    }
    p->tri_index[k][i] = (dTriIndex)m->triangles[i];
  }
  p->tri_data[k] = dGeomTriMeshDataCreate();
  dGeomTriMeshDataBuildDouble(p->tri_data[k], m->vertices, 3 * sizeof(double),
                              m->num_vertices, p->tri_index[k],
                              3 * m->num_triangles, 3 * sizeof(dTriIndex));
  /* No dGeomTriMeshDataPreprocess2 (BUILD_CONCAVE_EDGES): with it ODE's
   * capsule-trimesh collider dropped the first ~1.4 mm of penetration into
   * a meshed cone (no contact until then), without it contacts start at
   * the surface with the right depth (measured). */
  p->obj_geom[k] = dCreateTriMesh(p->obj_space, p->tri_data[k], 0, 0, 0);
  return FIRAS_OK;
}

/* Primitive k of object j: box, cylinder and sphere as ODE's own geoms at
 * the primitive's pose, the other shapes as a trimesh of the true surface. */
static firas_status_t add_primitive(firas_plant_t *p, int j, int k, char *err,
                                    size_t err_len)
{
  const firas_prim_spec_t *ps = &p->sc.objects[j].primitives[k];
  const double *sz = ps->size;
  dGeomID g = 0;
  switch (ps->type) {
  case FIRAS_PRIM_BOX:
    g = dCreateBox(p->obj_space, 2 * sz[0], 2 * sz[1], 2 * sz[2]);
    break;
  case FIRAS_PRIM_CYLINDER:
    g = dCreateCylinder(p->obj_space, sz[0], 2 * sz[1]);
    break;
  case FIRAS_PRIM_SPHERE:
    g = dCreateSphere(p->obj_space, sz[0]);
    break;
  default: {
    firas_mesh_t m = {0};
    firas_status_t st =
        firas_primitive_mesh(&p->obj[j].primitives[k], PLANT_MESH_RES, &m);
    if (st == FIRAS_OK)
      return add_trimesh(p, &m, j, "primitive surface", err, err_len);
    set_err(err, err_len, "plant: object %s: primitive %d: no mesh of its "
            "surface: %s", p->sc.objects[j].name, k, firas_strerror(st));
    return st; /* a mesh is in world coordinates already */
  }
  }
  int n = p->num_obj_geoms++;
  p->obj_geom[n] = g;
  double R[9];
  dMatrix3 m;
  firas_rpy_to_matrix(ps->pose.rpy, R);
  to_ode_rot(R, m);
  dGeomSetRotation(g, m);
  dGeomSetPosition(g, ps->pose.xyz[0], ps->pose.xyz[1], ps->pose.xyz[2]);
  return FIRAS_OK;
}

/* Object j's geoms onto a kinematic body of its own at the origin (each
 * geom keeps its world pose as its offset, a trimesh its world-frame
 * vertices): moving the body translates them all, nothing is rebuilt. */
static void attach_kinematic(firas_plant_t *p, int j)
{
  dBodyID b = dBodyCreate(p->world);
  dBodySetKinematic(b);
  dBodySetPosition(b, 0, 0, 0);
  for (int k = p->geom_first[j]; k < p->geom_end[j]; k++) {
    dGeomID g = p->obj_geom[k];
    dVector3 pos;
    dMatrix3 R;
    dGeomCopyPosition(g, pos);
    dGeomCopyRotation(g, R);
    dGeomSetBody(g, b);
    dGeomSetOffsetWorldPosition(g, pos[0], pos[1], pos[2]);
    dGeomSetOffsetWorldRotation(g, R);
  }
  p->obj_body[j] = b;
}

/* The moving objects at sim time t_s (motion.h): bodies, world-model
 * objects, presence (geoms enabled or not), the list of present objects.
 * `all`: refresh every object's copy in live (after a presence change, and
 * at creation). Allocation-free. */
static void move_objects(firas_plant_t *p, double t_s, int all)
{
  firas_object_poses_t *o = &p->objs;
  p->changing = 0;
  for (int j = 0; j < p->sc.num_objects; j++) {
    if (!p->obj_body[j])
      continue;
    double d[3], v[3], delta[3];
    int present;
    firas_object_motion_at(&p->sc.objects[j], t_s, d, v, &present);
    for (int i = 0; i < 3; i++)
      delta[i] = d[i] - o->displacement[j][i];
    firas_object_translate(&p->obj[j], delta);
    dBodySetPosition(p->obj_body[j], d[0], d[1], d[2]);
    dBodySetLinearVel(p->obj_body[j], v[0], v[1], v[2]);
    if (present != o->present[j]) {
      for (int k = p->geom_first[j]; k < p->geom_end[j]; k++)
        (present ? dGeomEnable : dGeomDisable)(p->obj_geom[k]);
      all = 1;
    }
    p->changing |= present != o->present[j] || delta[0] != 0 || delta[1] != 0 ||
                   delta[2] != 0;
    memcpy(o->displacement[j], d, sizeof d);
    memcpy(o->velocity[j], v, sizeof v);
    o->present[j] = present;
  }
  if (all)
    p->num_live = 0;
  for (int j = 0, k = 0; j < p->sc.num_objects; j++) {
    if (!o->present[j])
      continue;
    if (all || p->obj_body[j])
      p->live[k] = p->obj[j];
    p->live_index[k++] = j;
    if (all)
      p->num_live = k;
  }
}

/* PLANT_OPEN_VOID_MESH_RES when a void of the object has a vertex of its
 * surface mesh outside every primitive (an opening), else PLANT_MESH_RES
 * (a closed void's walls are the void's own surface: no cut). */
static int object_mesh_res(const firas_object_t *o)
{
  for (int v = 0; v < o->num_voids; v++) {
    firas_mesh_t m = {0};
    if (firas_primitive_mesh(&o->voids[v], PLANT_MESH_RES, &m) != FIRAS_OK)
      return PLANT_OPEN_VOID_MESH_RES;
    int open = 0;
    for (int k = 0; k < m.num_vertices && !open; k++) {
      open = 1;
      for (int i = 0; i < o->num_primitives && open; i++)
        open = firas_primitive_distance(&o->primitives[i], &m.vertices[3 * k],
                                        NULL) > 1e-9;
    }
    firas_mesh_free(&m);
    if (open)
      return PLANT_OPEN_VOID_MESH_RES;
  }
  return PLANT_MESH_RES;
}

/*
 * Every object: box, cylinder and sphere as ODE's own geoms; cone,
 * ellipsoid and superquadric as a trimesh of the true surface; an object
 * with voids as one trimesh of its material surface (voids are cavities
 * turned inward, and ODE's trimesh collides one-sided, from the side the
 * triangles face, so a link inside a void meets its inner walls), finer
 * for an open void (object_mesh_res).
 */
static firas_status_t build_objects(firas_plant_t *p, char *err,
                                    size_t err_len)
{
  int no = p->sc.num_objects;
  if (no < 0 || no > FIRAS_MAX_OBJECTS) {
    set_err(err, err_len, "plant: %d objects (at most %d)", no,
            FIRAS_MAX_OBJECTS);
    return FIRAS_ERR_INVALID_ARG;
  }
  if (no == 0)
    return FIRAS_OK;
  p->obj = calloc((size_t)no, sizeof *p->obj);
  if (!p->obj) {
    set_err(err, err_len, "plant: out of memory");
    return FIRAS_ERR_NOMEM;
  }
  for (int j = 0; j < no; j++) {
    const firas_object_spec_t *os = &p->sc.objects[j];
    firas_status_t st = firas_object_init(os, &p->obj[j]);
    if (st != FIRAS_OK) {
      set_err(err, err_len, "plant: object %s: rejected by the world model: %s",
              os->name, firas_strerror(st));
      return st;
    }
    int first = p->num_obj_geoms;
    if (os->num_voids > 0) {
      firas_mesh_t m = {0};
      st = firas_object_mesh(&p->obj[j], object_mesh_res(&p->obj[j]), &m);
      if (st == FIRAS_OK)
        st = add_trimesh(p, &m, j, "material surface", err, err_len);
      else
        set_err(err, err_len, "plant: object %s: no mesh of its material "
                "surface: %s", os->name, firas_strerror(st));
      if (st != FIRAS_OK)
        return st;
    } else {
      for (int k = 0; k < os->num_primitives && st == FIRAS_OK; k++)
        st = add_primitive(p, j, k, err, err_len);
      if (st != FIRAS_OK)
        return st;
    }
    for (int k = first; k < p->num_obj_geoms; k++) {
      p->obj_tag[k] = (geom_tag_t){-1, j};
      dGeomSetData(p->obj_geom[k], &p->obj_tag[k]);
    }
    p->geom_first[j] = first;
    p->geom_end[j] = p->num_obj_geoms;
    if (firas_object_evolves(os))
      attach_kinematic(p, j);
  }
  p->live = calloc((size_t)no, sizeof *p->live);
  if (!p->live) {
    set_err(err, err_len, "plant: out of memory");
    return FIRAS_ERR_NOMEM;
  }
  p->objs.num_objects = no;
  for (int j = 0; j < no; j++)
    p->objs.present[j] = 1, p->objs.quaternion[j][0] = 1;
  move_objects(p, 0.0, 1);
  return FIRAS_OK;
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
    /* The colliders' per-thread caches (trimesh), now rather than at the
     * first contact. */
    dAllocateODEDataForThread(dAllocateMaskAll);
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
  st = build_bodies(p, err, err_len);
  if (st == FIRAS_OK)
    st = build_joints(p, err, err_len);
  if (st == FIRAS_OK)
    st = build_links(p, err, err_len);
  if (st == FIRAS_OK)
    st = build_objects(p, err, err_len);
  if (st != FIRAS_OK) {
    firas_plant_destroy(p);
    return st;
  }
  warm_colliders(p);
  reserve_memory(p); /* steps once: before placing the arm at q0 */
  move_objects(p, 0.0, 1); /* ... and the objects back at t = 0 */
  st = place_bodies(p, sc->q0);
  if (st != FIRAS_OK) {
    set_err(err, err_len, "plant: forward kinematics failed: %s",
            firas_strerror(st));
    firas_plant_destroy(p);
    return st;
  }
  memcpy(p->q, sc->q0, sizeof(double) * (size_t)p->n);
  read_state(p);
  measure(p, 0);
  *out = p;
  return FIRAS_OK;
}

/* One ODE body per link, with the link's mass and inertia. */
static firas_status_t build_bodies(firas_plant_t *p, char *err, size_t err_len)
{
  for (int i = 0; i < p->n; i++) {
    const firas_joint_spec_t *js = &p->sc.joints[i];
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
      return FIRAS_ERR_INVALID_ARG;
    }
    dBodySetMass(p->body[i], &m);
  }
  return FIRAS_OK;
}

/* End stops. ODE's hinge angle wraps at +-pi, so stops only work inside
 * (-pi, pi); a revolute joint with a wider range gets none (the execution
 * level's barrier must keep it in range). */
static void set_stops(firas_plant_t *p, int i)
{
  const firas_joint_spec_t *js = &p->sc.joints[i];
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
}

/* One hinge or slider per joint, with its end stops. */
static firas_status_t build_joints(firas_plant_t *p, char *err, size_t err_len)
{
  const firas_scenario_t *sc = &p->sc;
  /* Zero reference: ODE measures a hinge angle / slider position from the
   * pose the bodies have when the axis is set. Build at q = 0, attach, set
   * the axes, then move to q0: ODE's joint coordinate is then the model's q.
   * dJointAttach(j, child, parent): ODE's angle is body 1 (the child)
   * relative to body 2 about the axis, and dJointAddHingeTorque(t) puts +t
   * on body 1 and -t on body 2, so both signs match the model's (checked in
   * tests/plant/test_plant_unit.c). */
  double zero[FIRAS_MAX_JOINTS] = {0};
  firas_status_t st = place_bodies(p, zero);
  if (st != FIRAS_OK) {
    set_err(err, err_len, "plant: forward kinematics failed: %s",
            firas_strerror(st));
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

    set_stops(p, i);

    double c[3];
    mat_vec(R, js->com, c);
    for (int k = 0; k < 3; k++)
      cprev[k] = o[k] + c[k];
    memcpy(Rprev, R, sizeof Rprev);
  }
  return FIRAS_OK;
}

void firas_plant_destroy(firas_plant_t *p)
{
  if (!p)
    return;
  if (p->contacts)
    dJointGroupDestroy(p->contacts);
  if (p->space)
    dSpaceDestroy(p->space); /* destroys the geoms in it */
  if (p->obj_space)
    dSpaceDestroy(p->obj_space);
  for (int k = 0; k < p->num_obj_geoms; k++) {
    if (p->tri_data[k])
      dGeomTriMeshDataDestroy(p->tri_data[k]);
    free(p->tri_index[k]);
    firas_mesh_free(&p->mesh[k]);
  }
  free(p->obj);
  free(p->live);
  if (p->world)
    dWorldDestroy(p->world); /* also destroys its bodies and joints */
  firas_data_destroy(p->data);
  firas_model_destroy(p->model);
  free(p);
}

int firas_plant_num_joints(const firas_plant_t *p) { return p ? p->n : 0; }

int64_t firas_plant_tick(const firas_plant_t *p) { return p ? p->tick : 0; }

int firas_plant_objects(const firas_plant_t *p, firas_object_poses_t *out)
{
  if (!out)
    return 0;
  if (!p) {
    memset(out, 0, sizeof *out);
    return 0;
  }
  *out = p->objs;
  return p->changing;
}

void firas_plant_ground_truth(const firas_plant_t *p, firas_plant_truth_t *out)
{
  if (!out)
    return;
  if (!p) {
    *out = (firas_plant_truth_t){0, 0, FIRAS_PLANT_NO_DISTANCE, -1, -1};
    return;
  }
  *out = p->truth;
}

void firas_plant_costs(const firas_plant_t *p, firas_plant_costs_t *out)
{
  if (!out)
    return;
  if (!p) {
    memset(out, 0, sizeof *out);
    return;
  }
  *out = p->costs;
}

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

static bool all_finite(const double *v, int n)
{
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i]))
      return false;
  return true;
}

firas_status_t firas_plant_debug_displace(firas_plant_t *p, int link,
                                          double dx, double dy, double dz)
{
  if (!p || link < 0 || link >= p->n)
    return FIRAS_ERR_INVALID_ARG;
  const dReal *b = dBodyGetPosition(p->body[link]);
  dBodySetPosition(p->body[link], b[0] + dx, b[1] + dy, b[2] + dz);
  if (isfinite(dx) && isfinite(dy) && isfinite(dz))
    measure(p, 0);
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
  make_contact_joints(p);
  dWorldStep(p->world, p->sc.sim.dt_s);
  dJointGroupEmpty(p->contacts);
  p->tick++;
  move_objects(p, (double)p->tick * p->sc.sim.dt_s, 0);
  read_state(p);
  firas_status_t st = firas_plant_check(p, err, err_len);
  if (st == FIRAS_OK)
    measure(p, 1); /* never on a non-finite state: ODE's colliders assert */
  return st;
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
