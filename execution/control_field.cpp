// The field of forces of the control law (paper II; control.h's file
// comment): obstacle potentials at the PSPs (both forms, voids), joint-limit
// barriers and the approach-speed bound, as the steps of field_forces().

#include "control_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace {

// The one barrier of the field (obstacles, voids, joint limits): u -> k (1/u
// - 1/u0)^2 on (u_min, u0], 0 beyond u0, continued below u_min by its
// tangent line (C1: finite value and slope at and through u = 0). dV = dV/du.
// Returns 1 when u is on the continuation.
int barrier(double u, double u0, double umin, double k, double *V, double *dV)
{
  if (u >= u0) {
    *V = 0.0;
    *dV = 0.0;
    return 0;
  }
  const double uc = u > umin ? u : umin;
  const double a = 1.0 / uc - 1.0 / u0;
  const double v = k * a * a, dv = -2.0 * k * a / (uc * uc);
  *dV = dv;
  *V = u > umin ? v : v + dv * (u - umin);
  return u > umin ? 0 : 1;
}

// One primitive (sign +1) or void (sign -1) acting on one PSP sphere.
struct PairOut {
  double V;      // potential, J
  Vec3 force;    // -grad_p V, N
  int active;    // inside the influence (V > 0 or continuation)
  int clamped;   // on the barrier's linear continuation
  int penetrates;// the sphere reached the envelope / surface
};

// Level g = sign * f at x, gradient in grad.
inline double level(const firas_primitive_t *pr, double sign, const Vec3 &x,
                    Vec3 &grad)
{
  double g[3];
  const double v = firas_primitive_f(pr, x.data(), g);
  grad = sign * Vec3(g[0], g[1], g[2]);
  return sign * v;
}

// Unit direction n(p) in which the PSP sphere's worst point lies: s = p - r n
// is the point of the sphere nearest the primitive's true surface. For the
// types whose envelope is not their shape (box, cylinder, cone: the
// envelope is tight at corners and rims) it is the true distance's
// gradient, so that g(s) > 0 proves the sphere clear of the shape; for the
// others (envelope = shape) the envelope's own normal. Returns 0 if there
// is no direction (p at the core).
inline bool uses_distance(const firas_primitive_t *pr)
{
  return pr->type == FIRAS_PRIM_BOX || pr->type == FIRAS_PRIM_CYLINDER ||
         pr->type == FIRAS_PRIM_CONE;
}

inline int worst_direction(const firas_primitive_t *pr, double sign, const Vec3 &p,
                           const Vec3 &gradp, Vec3 &n, const double *dgrad = nullptr)
{
  if (uses_distance(pr)) {
    double g[3];
    if (dgrad) // the caller has firas_primitive_distance's gradient at p
      std::memcpy(g, dgrad, sizeof g);
    else
      firas_primitive_distance(pr, p.data(), g);
    n = sign * Vec3(g[0], g[1], g[2]);
  } else {
    n = gradp;
  }
  const double nn = n.norm();
  if (!(nn > 1e-12))
    return 0;
  n /= nn;
  return 1;
}

// Paper form at the sphere's worst point s(p) = p - r n(p) (see
// worst_direction): exact gradient of V(g(s(p))) (see control.h). g(p) and
// its gradient are given (the caller needed them for the void test), and
// the true distance's gradient at p if the caller has it (dgrad, or NULL).
void pair_paper(const firas_primitive_t *pr, double sign, const Vec3 &p,
                double gp, const Vec3 &gradp, double r, double f0, double k,
                double floor, PairOut *o, const double *dgrad = nullptr)
{
  o->active = o->clamped = o->penetrates = 0;
  o->V = 0.0;
  o->force.setZero();
  Vec3 s = p, gs = gradp;
  double fs = gp;
  // Deep penetration (the PSP's centre inside the envelope, or the shift
  // overshooting through the primitive's core): the level at p itself
  // gives the outward direction; V is then only continuous up to the
  // penetration, which is flagged (see control.h).
  Vec3 n = Vec3::Zero();
  bool shift = r > 0.0 && gp > 0.0 && worst_direction(pr, sign, p, gradp, n, dgrad);
  if (shift) {
    s = p - r * n;
    fs = level(pr, sign, s, gs);
    if (fs <= 0.0 && gs.dot(n) <= 0.0) { // s went past the core
      shift = false;
      gs = gradp;
    }
  }
  if (fs >= f0)
    return;
  double V, dV;
  // f is dimensionless and f0 can be >> 1 (exponent 8, influence larger
  // than the primitive): the floor is floor * f0 but never above floor
  // itself, so the barrier keeps growing until just outside the envelope.
  o->clamped = barrier(fs, f0, std::fmin(floor * f0, floor), k, &V, &dV);
  o->active = 1;
  o->penetrates = fs <= 0.0;
  o->V = V;
  Vec3 grad = gs; // d g(s(p)) / dp = (I - r dn/dp)' grad g(s)
  if (shift) {
    const double scale = std::max(pr->axes[0], std::max(pr->axes[1], pr->axes[2]));
    const double h = 1e-6 * (scale > 0 && std::isfinite(scale) ? scale : 1.0);
    if (uses_distance(pr)) {
      // n = grad d (unit): dn/dp is d's Hessian, symmetric; its product
      // with grad g(s) by a central difference of n along it.
      const double nw = gs.norm();
      const Vec3 wh = nw > 0.0 ? Vec3(gs / nw) : Vec3::Zero();
      Vec3 na, nb, ga = Vec3::Zero(), gb = Vec3::Zero(); // unused by the distance types
      if (nw > 0.0 && worst_direction(pr, sign, p + h * wh, ga, na) &&
          worst_direction(pr, sign, p - h * wh, gb, nb))
        grad -= r * ((na - nb) * (nw / (2.0 * h)));
    } else {
      // n = grad g / |grad g|: (dn/dp)' v = H (I - n n') v / |grad g|, H w
      // by a central difference of grad g along w = (I - n n') grad g(s).
      const Vec3 w = gs - n * n.dot(gs);
      const double nw = w.norm();
      if (nw > 1e-14 * (1.0 + gs.norm())) {
        const Vec3 wh = w / nw;
        Vec3 ga, gb;
        level(pr, sign, p + h * wh, ga);
        level(pr, sign, p - h * wh, gb);
        grad -= (r / gradp.norm()) * ((ga - gb) * (nw / (2.0 * h)));
      }
    }
  }
  o->force = -dV * grad;
}

inline double lower_bound(const double c[3], double R, const double x[3])
{
  return std::sqrt((x[0] - c[0]) * (x[0] - c[0]) + (x[1] - c[1]) * (x[1] - c[1]) +
                   (x[2] - c[2]) * (x[2] - c[2])) - R;
}

// Distance form: rho = sign * distance(p) - r.
void pair_distance(double dist, const Vec3 &graddist, double r, double rho0,
                   double k, double floor, PairOut *o)
{
  o->active = o->clamped = o->penetrates = 0;
  o->V = 0.0;
  o->force.setZero();
  const double rho = dist - r;
  if (rho >= rho0)
    return;
  double V, dV;
  o->clamped = barrier(rho, rho0, floor * rho0, k, &V, &dV);
  o->active = 1;
  o->penetrates = rho <= 0.0;
  o->V = V;
  o->force = -dV * graddist;
}

} // namespace

// Radius of a ball about the primitive's frame origin holding its true shape.
double bound_radius(const firas_primitive_t *p)
{
  const double *a = p->size;
  switch (p->type) {
  case FIRAS_PRIM_BOX:
  case FIRAS_PRIM_SUPERQUADRIC: // |x_i| <= a_i
    return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  case FIRAS_PRIM_CYLINDER:
  case FIRAS_PRIM_CONE:
    return std::hypot(a[0], a[1]);
  case FIRAS_PRIM_SPHERE:
    return a[0];
  default: // ellipsoid
    return std::max(a[0], std::max(a[1], a[2]));
  }
}

// The envelope level set {f <= F} (f = sum |(x_i - o_i)/s_i|^e_i - 1) is
// the superquadric of axes h_i = s_i (1 + F)^(1/e_i) about the envelope's
// centre o: into b its centre in the world, frame, axes, exponents, and
// the radius of its ball (INFINITY, never skipped, where f's clamps could
// matter).
static void level_set(const firas_primitive_t *p, double F, firas_control::ActBall *b)
{
  for (int r = 0; r < 3; r++)
    b->c[r] = p->p[r] + p->R[3 * r] * p->offset[0] + p->R[3 * r + 1] * p->offset[1] +
              p->R[3 * r + 2] * p->offset[2];
  std::memcpy(b->R, p->R, sizeof b->R);
  double s2 = 0.0;
  for (int i = 0; i < 3; i++) {
    b->e[i] = p->exponents[i];
    b->h[i] = p->axes[i] * std::pow(1.0 + F, 1.0 / p->exponents[i]);
    s2 += b->h[i] * b->h[i];
  }
  const double R = std::sqrt(s2);
  b->box = 1;
  b->r = F < 1e150 && std::isfinite(R) && R < 1e90 ? R : INFINITY;
}

void set_field_balls(firas_control_t *c, const firas_field_t *f, int slot)
{
  const bool paper = f->potential == FIRAS_POTENTIAL_PAPER;
  for (int i = 0; i < f->num_objects; i++) {
    const firas_object_t *o = &c->objbuf[slot][i];
    for (int j = 0; j < o->num_primitives + o->num_voids; j++) {
      const bool prim = j < o->num_primitives;
      const firas_primitive_t *pr = prim ? &o->primitives[j] : &o->voids[j - o->num_primitives];
      firas_control::ActBall *b = &c->act[slot][i][j];
      if (paper) { // primitive: f(s) < f0; void: f(p) < 0 (void_levels)
        level_set(pr, prim ? o->f0[j] : 0.0, b);
      } else { // primitive: within the influence of its ball; void: in its ball
        std::memcpy(b->c, c->bs_c[slot][i][j], 3 * sizeof(double));
        b->r = c->bs_r[slot][i][j] + (prim ? o->influence : 0.0);
        b->box = 0;
      }
      // slack far above the rounding of the tests on either side
      b->r = b->r * (1.0 + 1e-9) + 1e-12;
    }
  }
}

extern "C" void firas_control_internal_modes(firas_control_t *c, int full, int cold)
{
  c->full_eval = full;
  c->cold_distance = cold;
}

namespace {

// Lower bound of object i's distance at x: min over its primitives' balls.
double object_lb(const firas_control_t *c, int i, const double *x)
{
  const firas_object_t *ob = &c->objects[i];
  const int cur = c->cur;
  double lb = INFINITY;
  for (int j = 0; j < ob->num_primitives; j++)
    lb = std::min(lb, lower_bound(c->bs_c[cur][i][j], c->bs_r[cur][i][j], x));
  return lb;
}

// Joint-limit margins (always) and barriers (the paper's saturation, when
// the field has eta_q > 0): F_lim into c->tau.
void joint_limits(firas_control_t *c, const firas_field_t *f, const double *q,
                  FieldInfo *fi)
{
  const double floor = c->opt.barrier_floor;
  for (int j = 0; j < c->n; j++) {
    const double lo = q[j] - c->opt.lower[j], hi = c->opt.upper[j] - q[j];
    const double m = std::min(lo, hi);
    if (m < fi->margin) {
      fi->margin = m;
      fi->margin_joint = j;
    }
    if (!f || f->eta_q <= 0.0)
      continue;
    const double rq = f->rho_q[j];
    double V, dV;
    if (std::isfinite(lo)) { // dV/dq = dV/drho: the force -dV pushes up
      fi->clamped += barrier(lo, rq, floor * rq, f->eta_q, &V, &dV);
      fi->Vlim += V;
      c->tau(j) -= dV;
    }
    if (std::isfinite(hi)) { // dV/dq = -dV/drho: the force dV pushes down
      fi->clamped += barrier(hi, rq, floor * rq, f->eta_q, &V, &dV);
      fi->Vlim += V;
      c->tau(j) += dV;
    }
  }
}

// Every PSP's world position into c->pk.
firas_status_t psp_positions(firas_control_t *c, const firas_field_t *f)
{
  for (int k = 0; k < f->num_psps; k++) {
    const firas_psp_spec_t *ps = &f->psps[k];
    firas_status_t st =
        firas_point_position(c->model, c->data, ps->link, ps->point, c->pk[k]);
    if (st != FIRAS_OK)
      return st;
  }
  return FIRAS_OK;
}

// Exact distance of PSP k's centre x from object i (gradient into g), warm
// started from the PSP's last closest points unless the test asked cold.
double obj_distance(firas_control_t *c, int k, int i, const double *x, double g[3])
{
  if (c->cold_distance)
    return firas_object_distance(&c->objects[i], x, g);
  return firas_object_distance_warm(&c->objects[i], x, g, c->hint[k][i]);
}

// The same for element e of object i (primitives, then voids).
double elem_distance(firas_control_t *c, int k, int i, int e, const firas_primitive_t *pr,
                     const double *x, double g[3])
{
  if (c->cold_distance)
    return firas_primitive_distance(pr, x, g);
  return firas_primitive_distance_warm(pr, x, g, &c->hint[k][i][e]);
}

// Per object, the exact distance of the most promising PSP first, so the
// bound prunes the others.
void closest_first(firas_control_t *c, const firas_field_t *f, FieldInfo *fi)
{
  for (int i = 0; i < f->num_objects; i++) {
    if (c->absent[i]) // out of the world: no clearance, no force (field_forces)
      continue;
    int best = 0;
    double blb = INFINITY;
    for (int k = 0; k < f->num_psps; k++) {
      c->lb[i][k] = object_lb(c, i, c->pk[k]);
      const double lb = c->lb[i][k] - f->psps[k].radius;
      if (lb < blb) {
        blb = lb;
        best = k;
      }
    }
    c->first_k[i] = best;
    c->first_d[i] = obj_distance(c, best, i, c->pk[best], c->first_g[i]);
    fi->clearance[i] = c->first_d[i] - f->psps[best].radius;
    fi->closest_psp[i] = best;
  }
}

// One PSP this tick: where it is, its sphere, the force on it so far, its
// velocity (taken once, when the speed bound first needs it).
struct Psp {
  int k;
  const double *pw; // world position, m
  Vec3 p;
  double rad;
  Vec3 Fk = Vec3::Zero();
  Vec3 pdot = Vec3::Zero();
  bool have_pdot = false;
  bool have_J = false; // c->Jk holds this PSP's Jacobian
};

// PSP ps's point Jacobian into c->Jk, once.
firas_status_t psp_jacobian(firas_control_t *c, const firas_field_t *f, Psp &ps)
{
  if (ps.have_J)
    return FIRAS_OK;
  const firas_psp_spec_t *spec = &f->psps[ps.k];
  firas_status_t st =
      firas_point_jacobian(c->model, c->data, spec->link, spec->point, c->Jk_raw);
  if (st != FIRAS_OK)
    return st;
  const int n = c->n;
  for (int r = 0; r < 3; r++)
    for (int j = 0; j < n; j++)
      c->Jk(r, j) = c->Jk_raw[r * n + j];
  ps.have_J = true;
  return FIRAS_OK;
}

// Lower bound over the ball of radius r about the point at d (world, from
// the level set's centre) of sum |u_i / h_i|^e_i, u in the level set's
// frame: > 1 proves the whole ball outside the level set.
inline double level_lower(const firas_control::ActBall &b, const double d[3], double r)
{
  double S = 0.0;
  for (int i = 0; i < 3; i++) {
    const double u = b.R[i] * d[0] + b.R[3 + i] * d[1] + b.R[6 + i] * d[2];
    const double a = std::max(std::fabs(u) - r, 0.0) / b.h[i];
    const double a2 = a * a;
    S += b.e[i] == 2.0 ? a2 : b.e[i] == 8.0 ? (a2 * a2) * (a2 * a2) : std::pow(a, b.e[i]);
  }
  return S;
}

// Whether PSP ps can feel object i at all: its sphere reaches one of the
// broad phase's balls (set_field_balls). Where it cannot, every pair of the
// two gives V = 0 and a zero force, so skipping them changes no bit.
bool can_act(const firas_control_t *c, int i, const Psp &ps)
{
  if (c->full_eval)
    return true;
  const firas_object_t *ob = &c->objects[i];
  const int cur = c->cur;
  for (int j = 0; j < ob->num_primitives + ob->num_voids; j++) {
    const firas_control::ActBall &b = c->act[cur][i][j];
    const double d[3] = {ps.pw[0] - b.c[0], ps.pw[1] - b.c[1], ps.pw[2] - b.c[2]};
    const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double R = b.r + ps.rad;
    if (d2 <= R * R && (!b.box || level_lower(b, d, ps.rad) <= 1.0 + 1e-6))
      return true;
  }
  return false;
}

// True clearance of the PSP's sphere from object i (report, speed bound),
// exact wherever it can be the minimum or inside the influence, INFINITY
// elsewhere; its gradient into gd.
double psp_clearance(firas_control_t *c, int i, const Psp &ps, FieldInfo *fi,
                     double gd[3])
{
  const firas_object_t *ob = &c->objects[i];
  double clear = INFINITY;
  if (ps.k == c->first_k[i]) {
    clear = c->first_d[i] - ps.rad;
    std::memcpy(gd, c->first_g[i], 3 * sizeof(double));
  } else if (c->lb[i][ps.k] - ps.rad < std::max(fi->clearance[i], ob->influence)) {
    clear = obj_distance(c, ps.k, i, ps.pw, gd) - ps.rad;
    if (clear < fi->clearance[i]) {
      fi->clearance[i] = clear;
      fi->closest_psp[i] = ps.k;
    }
  }
  return clear;
}

void add_pair(const PairOut &po, Psp &ps, FieldInfo *fi)
{
  fi->Vo += po.V;
  ps.Fk += po.force;
  fi->clamped += po.clamped;
  fi->penetration |= po.penetrates;
}

// Level of each void of object i at the PSP's centre (c->void_g, > 0
// inside); true when the centre is inside one.
bool void_levels(firas_control_t *c, int i, const Psp &ps, bool paper)
{
  const firas_object_t *ob = &c->objects[i];
  const int cur = c->cur;
  bool in_void = false;
  for (int v = 0; v < ob->num_voids; v++) {
    const firas_primitive_t *pr = &ob->voids[v];
    if (paper) {
      c->void_g[v] = level(pr, -1.0, ps.p, c->void_grad[v]);
    } else if (lower_bound(c->bs_c[cur][i][ob->num_primitives + v],
                           c->bs_r[cur][i][ob->num_primitives + v], ps.pw) >= 0.0) {
      c->void_g[v] = -1.0; // outside the void's ball: outside the void
      c->void_grad[v].setZero();
    } else {
      double g[3];
      c->void_g[v] = -elem_distance(c, ps.k, i, ob->num_primitives + v, pr, ps.pw, g);
      c->void_grad[v] = -Vec3(g[0], g[1], g[2]);
    }
    if (c->void_g[v] > 0.0)
      in_void = true;
  }
  return in_void;
}

// The voids of object i that hold the PSP's centre keep it inside.
void voids_on_psp(firas_control_t *c, int i, Psp &ps, bool paper, double kpot,
                  FieldInfo *fi)
{
  const firas_object_t *ob = &c->objects[i];
  const double floor = c->opt.barrier_floor;
  PairOut po;
  for (int v = 0; v < ob->num_voids; v++) {
    if (!(c->void_g[v] > 0.0))
      continue; // outside this void: its barrier is not for this PSP
    if (paper)
      pair_paper(&ob->voids[v], -1.0, ps.p, c->void_g[v], c->void_grad[v], ps.rad,
                 ob->f0_void[v], kpot, floor, &po);
    else
      pair_distance(c->void_g[v], c->void_grad[v], ps.rad, ob->influence, kpot, floor,
                    &po);
    add_pair(po, ps, fi);
  }
}

// Level of primitive j of object i at the PSP's centre: the envelope's f
// (paper form) or the true distance (distance form), its gradient into gp;
// false when the distance form's bound shows the PSP's sphere beyond the
// influence (V = 0, and the centre outside the primitive).
bool prim_level(firas_control_t *c, int i, int j, const Psp &ps, bool paper, double *g0,
                Vec3 &gp)
{
  const firas_object_t *ob = &c->objects[i];
  const firas_primitive_t *pr = &ob->primitives[j];
  if (paper) {
    *g0 = level(pr, 1.0, ps.p, gp);
    return true;
  }
  const int cur = c->cur;
  if (lower_bound(c->bs_c[cur][i][j], c->bs_r[cur][i][j], ps.pw) - ps.rad >= ob->influence)
    return false;
  double g[3];
  *g0 = elem_distance(c, ps.k, i, j, pr, ps.pw, g);
  gp = Vec3(g[0], g[1], g[2]);
  return true;
}

// Whether the PSP's centre, inside a void of object i, is also inside one of
// the object's primitives (envelope in the paper form, shape in the
// distance form): in the cavity, where the void's surface is a wall; else
// it is in the opening, the void's part outside the material.
bool in_cavity(firas_control_t *c, int i, const Psp &ps, bool paper)
{
  const firas_object_t *ob = &c->objects[i];
  bool inside = false;
  for (int j = 0; j < ob->num_primitives; j++) {
    Vec3 gp;
    double g0;
    if (prim_level(c, i, j, ps, paper, &g0, gp) && g0 < 0.0)
      inside = true; // no early exit: each distance's warm start stays as it was
  }
  return inside;
}

// The primitives of object i push the PSP out (its centre is outside every
// void of the object). dgrad: the gradient of the true distance at the
// PSP's centre of the object's one primitive, if known (or NULL).
void prims_on_psp(firas_control_t *c, int i, Psp &ps, bool paper, double kpot,
                  const double *dgrad, FieldInfo *fi)
{
  const firas_object_t *ob = &c->objects[i];
  const double floor = c->opt.barrier_floor;
  PairOut po;
  for (int j = 0; j < ob->num_primitives; j++) {
    Vec3 gp;
    double g0;
    if (!prim_level(c, i, j, ps, paper, &g0, gp))
      continue; // beyond the influence: V = 0
    if (paper)
      pair_paper(&ob->primitives[j], 1.0, ps.p, g0, gp, ps.rad, ob->f0[j], kpot, floor,
                 &po, dgrad);
    else
      pair_distance(g0, gp, ps.rad, ob->influence, kpot, floor, &po);
    add_pair(po, ps, fi);
  }
}

// Approach-speed bound of the PSP toward object i, inside its influence:
// the damping term into c->Dv and c->tau_v (nv counts them).
firas_status_t speed_term(firas_control_t *c, const firas_field_t *f, int i,
                          double clear, const double gd[3], Psp &ps, FieldInfo *fi,
                          int *nv)
{
  const firas_object_t *ob = &c->objects[i];
  const Vec3 u(gd[0], gd[1], gd[2]);
  const double nu = u.norm();
  if (!(clear < ob->influence && nu > 1e-9))
    return FIRAS_OK;
  firas_status_t st = psp_jacobian(c, f, ps);
  if (st != FIRAS_OK)
    return st;
  if (!ps.have_pdot) {
    ps.pdot = c->Jk * c->qd;
    ps.have_pdot = true;
  }
  const Vec3 uu = u / nu;
  const double va = -uu.dot(ps.pdot);
  fi->approach_max = std::max(fi->approach_max, va);
  if (std::isfinite(f->approach_speed) && va > f->approach_speed) {
    c->b.noalias() = c->Jk.transpose() * uu;
    const double inv_m = (c->Linv * c->b).squaredNorm(); // u' J M^-1 J' u
    if (inv_m > 0.0 && std::isfinite(inv_m)) {
      const double cv = c->opt.damping_margin / (c->opt.dt_s * inv_m);
      c->Dv.noalias() += cv * (c->b * c->b.transpose());
      c->tau_v.noalias() += (cv * (va - f->approach_speed)) * c->b;
      (*nv)++;
    }
  }
  return FIRAS_OK;
}

// Object i on the PSP: its voids or its primitives, the speed bound.
firas_status_t object_on_psp(firas_control_t *c, const firas_field_t *f, int i, Psp &ps,
                             FieldInfo *fi, int *nv)
{
  const firas_object_t *ob = &c->objects[i];
  double gd[3] = {0, 0, 0};
  const double clear = psp_clearance(c, i, ps, fi, gd);
  const bool paper = f->potential == FIRAS_POTENTIAL_PAPER;
  const double kpot = paper ? ob->eta : 0.5 * ob->eta;
  if (can_act(c, i, ps)) {
    // theta = theta_p - sum theta_v: outside the voids the primitives act;
    // inside one, in the cavity its barrier does (it is held inside), in
    // the opening nothing does (neither the material nor an open face)
    if (void_levels(c, i, ps, paper)) {
      if (in_cavity(c, i, ps, paper))
        voids_on_psp(c, i, ps, paper, kpot, fi);
    } else {
      // an object of one primitive: its distance (the clearance's, when
      // taken) is that primitive's, gradient included, bit for bit
      const bool one = ob->num_primitives == 1 && ob->num_voids == 0 && std::isfinite(clear);
      prims_on_psp(c, i, ps, paper, kpot, one && !c->full_eval ? gd : nullptr, fi);
    }
  }
  return speed_term(c, f, i, clear, gd, ps, fi, nv);
}

// Whether adding J_k' F_k can change c->tau: F_k = 0 adds +-0 to each
// entry, which changes none but a -0 (J finite, the configuration being).
bool force_matters(const firas_control_t *c, const Psp &ps)
{
  if (c->full_eval || ps.Fk[0] != 0.0 || ps.Fk[1] != 0.0 || ps.Fk[2] != 0.0)
    return true;
  for (int j = 0; j < c->n; j++)
    if (c->tau(j) == 0.0 && std::signbit(c->tau(j)))
      return true;
  return false;
}

// Every object on PSP k; its force J_k' F_k into c->tau.
firas_status_t psp_forces(firas_control_t *c, const firas_field_t *f, int k,
                          FieldInfo *fi, int *nv)
{
  Psp ps;
  ps.k = k;
  ps.pw = c->pk[k];
  ps.p = Vec3(ps.pw[0], ps.pw[1], ps.pw[2]);
  ps.rad = f->psps[k].radius;
  firas_status_t st = c->full_eval ? psp_jacobian(c, f, ps) : FIRAS_OK;
  for (int i = 0; i < f->num_objects && st == FIRAS_OK; i++)
    if (!c->absent[i])
      st = object_on_psp(c, f, i, ps, fi, nv);
  if (st != FIRAS_OK || !force_matters(c, ps))
    return st;
  if ((st = psp_jacobian(c, f, ps)) != FIRAS_OK)
    return st;
  c->tau.noalias() += c->Jk.transpose() * ps.Fk;
  return FIRAS_OK;
}

// All the speed terms together, scaled so that dt lambda_max(M^-1 D_v) <=
// alpha, into c->tau.
void apply_speed_bound(firas_control_t *c, FieldInfo *fi)
{
  const double dt = c->opt.dt_s, alpha = c->opt.damping_margin;
  c->A.noalias() = c->Linv * c->Dv * c->Linv.transpose();
  double g = 1.0;
  if (dt * c->A.trace() > alpha) {
    c->eig.compute(c->A, Eigen::EigenvaluesOnly);
    const double lam = c->eig.eigenvalues().maxCoeff();
    if (dt * lam > alpha)
      g = alpha / (dt * lam);
  }
  c->tau.noalias() += g * c->tau_v;
  fi->speed_bounded = 1;
}

// The goal-aware factor applied to what the PSP loop added to c->tau since
// c->tau_o: tau = tau_o + phi (tau - tau_o) - V_o J' grad phi, the exact
// gradient of phi V_o (control.h).
void apply_goal_factor(firas_control_t *c, const GoalFactor &gf, FieldInfo *fi)
{
  c->tau = c->tau_o + gf.phi * (c->tau - c->tau_o);
  c->tau.noalias() -= fi->Vo * (c->J.transpose() * gf.grad);
  fi->Vo *= gf.phi;
}

} // namespace

GoalFactor goal_factor(const Vec3 &e, double R)
{
  GoalFactor gf;
  const double u2 = R > 0 ? e.squaredNorm() / (R * R) : 1.0;
  if (u2 >= 1.0)
    return gf; // off: phi = 1 and grad phi = 0, exactly the law without it
  const double w = 1.0 - FIRAS_GOAL_FACTOR_MIN;
  gf.on = true;
  gf.phi = FIRAS_GOAL_FACTOR_MIN + w * (1.0 - (1.0 - u2) * (1.0 - u2));
  gf.grad = (w * 4.0 * (1.0 - u2) / (R * R)) * e;
  return gf;
}

firas_status_t field_forces(firas_control_t *c, const double *q, const GoalFactor &gf,
                            FieldInfo *fi)
{
  const firas_field_t *f = c->have_field ? &c->field : nullptr;
  joint_limits(c, f, q, fi);
  if (!f)
    return FIRAS_OK;
  for (int i = 0; i < f->num_objects; i++) {
    fi->clearance[i] = FIRAS_CONTROL_FAR;
    fi->closest_psp[i] = -1;
  }
  if (f->num_psps == 0 || f->num_objects == 0)
    return FIRAS_OK;
  int nv = 0; // approach-speed terms
  c->Dv.setZero();
  c->tau_v.setZero();
  firas_status_t st = psp_positions(c, f);
  if (st != FIRAS_OK)
    return st;
  closest_first(c, f, fi);
  if (gf.on)
    c->tau_o = c->tau;
  for (int k = 0; k < f->num_psps; k++)
    if ((st = psp_forces(c, f, k, fi, &nv)) != FIRAS_OK)
      return st;
  if (gf.on)
    apply_goal_factor(c, gf, fi);
  if (nv > 0)
    apply_speed_bound(c, fi);
  return FIRAS_OK;
}
