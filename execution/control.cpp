// The execution level's control law (paper §I) behind include/firas/control.h.
//
// Every matrix has a compile-time maximum size (FIRAS_MAX_JOINTS), so Eigen
// keeps them inline: nothing here touches the heap after create. The
// decompositions are members for the same reason.

#include "firas/control.h"
#include "firas/world.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>

namespace {

constexpr int kMax = FIRAS_MAX_JOINTS;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
using Mat3N = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMax>;
using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using RowMajorN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                Eigen::RowMajor, kMax, kMax>;

bool finite3(const double v[3])
{
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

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
                           const Vec3 &gradp, Vec3 &n)
{
  if (uses_distance(pr)) {
    double g[3];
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
// its gradient are given (the caller needed them for the void test).
void pair_paper(const firas_primitive_t *pr, double sign, const Vec3 &p,
                double gp, const Vec3 &gradp, double r, double f0, double k,
                double floor, PairOut *o)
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
  bool shift = r > 0.0 && gp > 0.0 && worst_direction(pr, sign, p, gradp, n);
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

struct firas_control {
  const firas_model_t *model = nullptr;
  firas_data_t *data = nullptr;
  int n = 0;
  firas_control_options_t opt{};

  // Raw buffers in the model API's row-major layout.
  double J_raw[3 * kMax];
  double M_raw[kMax * kMax];
  double tau_g[kMax];
  double Jk_raw[3 * kMax];

  MatN M, Linv, D, A, Dv;
  Mat3N J, Jk;
  VecN qd, s, tau, tau_v, b;

  // The field of forces (copied in by firas_control_set_field), its objects
  // built in one of two buffers (the other one receives the next field, so
  // a rejected field leaves the current one intact).
  firas_field_t field{};
  int have_field = 0;
  firas_object_t objbuf[2][FIRAS_MAX_OBJECTS];
  int cur = 0;
  const firas_object_t *objects = nullptr;
  // Bounding spheres of the true shapes (centre, radius) per object of the
  // current field: primitives, then voids. d(x) >= |x - c| - R prunes the
  // exact distances, some of which are costly (ellipsoid, superquadric).
  double bs_c[2][FIRAS_MAX_OBJECTS][2 * FIRAS_MAX_OBJECT_PRIMS][3];
  double bs_r[2][FIRAS_MAX_OBJECTS][2 * FIRAS_MAX_OBJECT_PRIMS];
  // PSP world positions this tick; per object, the PSP whose exact distance
  // was taken first (and that distance, gradient).
  double pk[FIRAS_MAX_PSPS][3];
  int first_k[FIRAS_MAX_OBJECTS];
  double first_d[FIRAS_MAX_OBJECTS], first_g[FIRAS_MAX_OBJECTS][3];
  // Per void of the object being evaluated: level and gradient at p.
  double void_g[FIRAS_MAX_OBJECT_PRIMS];
  Vec3 void_grad[FIRAS_MAX_OBJECT_PRIMS];
  Eigen::LLT<MatN> llt;
  Eigen::SelfAdjointEigenSolver<MatN> eig;
  Eigen::SelfAdjointEigenSolver<Mat3> eig3;

  int damping_bounded = 0;
  int stiffness_bounded = 0;
  int damping_logged = 0;
  int stiffness_logged = 0;

  explicit firas_control(int nj)
      : n(nj), M(nj, nj), Linv(nj, nj), D(nj, nj), A(nj, nj), Dv(nj, nj),
        J(3, nj), Jk(3, nj), qd(nj), s(nj), tau(nj), tau_v(nj), b(nj),
        llt(nj), eig(nj)
  {
  }
};

extern "C" firas_control_options_t firas_control_options_default(void)
{
  firas_control_options_t o;
  o.dt_s = 0.001;
  o.damping_margin = 0.5;
  o.stiffness_margin = 1.0;
  for (int j = 0; j < FIRAS_MAX_JOINTS; j++) {
    o.effort[j] = INFINITY;
    o.lower[j] = -INFINITY;
    o.upper[j] = INFINITY;
  }
  o.barrier_floor = 0.01;
  o.log = stderr;
  return o;
}

extern "C" firas_control_options_t firas_control_options_from_scenario(
    const firas_scenario_t *sc)
{
  firas_control_options_t o = firas_control_options_default();
  if (!sc)
    return o;
  o.dt_s = sc->sim.dt_s;
  for (int j = 0; j < sc->num_joints && j < FIRAS_MAX_JOINTS; j++) {
    o.effort[j] = sc->joints[j].effort;
    o.lower[j] = sc->joints[j].lower;
    o.upper[j] = sc->joints[j].upper;
  }
  return o;
}

extern "C" firas_status_t firas_control_create(const firas_model_t *model,
                                               const firas_control_options_t *opt,
                                               firas_control_t **out)
{
  if (out)
    *out = nullptr;
  if (!model || !out)
    return FIRAS_ERR_INVALID_ARG;
  firas_control_options_t o = opt ? *opt : firas_control_options_default();
  int n = firas_model_num_joints(model);
  if (n < 1 || n > kMax)
    return FIRAS_ERR_SIZE;
  if (!(o.dt_s > 0.0) || !std::isfinite(o.dt_s) || !(o.damping_margin > 0.0) ||
      !(o.damping_margin < 2.0) || !(o.stiffness_margin > 0.0) ||
      !(o.stiffness_margin < 3.0))
    return FIRAS_ERR_INVALID_ARG;
  for (int j = 0; j < n; j++)
    if (!(o.effort[j] > 0.0) || !(o.lower[j] < o.upper[j])) // rejects NaN too
      return FIRAS_ERR_INVALID_ARG;
  if (!(o.barrier_floor > 0.0) || !(o.barrier_floor < 1.0))
    return FIRAS_ERR_INVALID_ARG;

  firas_control_t *c;
  try {
    c = new firas_control(n);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
  c->model = model;
  c->opt = o;
  firas_status_t st = firas_data_create(model, &c->data);
  if (st != FIRAS_OK) {
    delete c;
    return st;
  }
  *out = c;
  return FIRAS_OK;
}

extern "C" void firas_control_destroy(firas_control_t *ctl)
{
  if (!ctl)
    return;
  firas_data_destroy(ctl->data);
  delete ctl;
}

static bool pos_finite(double v) { return std::isfinite(v) && v > 0.0; }

// The field's objects built into `built` (firas_field_check passed): each
// one firas_object_init accepts, with f0 > 0 for every primitive and void.
static firas_status_t build_objects(const firas_field_t *f, firas_object_t *built)
{
  for (int i = 0; i < f->num_objects; i++) {
    const firas_object_spec_t *os = &f->objects[i];
    firas_object_t *o = &built[i];
    if (firas_object_init(os, o) != FIRAS_OK)
      return FIRAS_ERR_INVALID_ARG;
    // the law reads eta and influence from the spec's values
    o->eta = os->eta;
    o->influence = os->influence;
    if (o->num_primitives != os->num_primitives || o->num_voids != os->num_voids)
      return FIRAS_ERR_INVALID_ARG;
    for (int j = 0; j < o->num_primitives; j++)
      if (!pos_finite(o->f0[j]))
        return FIRAS_ERR_INVALID_ARG;
    for (int j = 0; j < o->num_voids; j++)
      if (!pos_finite(o->f0_void[j]))
        return FIRAS_ERR_INVALID_ARG;
  }
  return FIRAS_OK;
}

extern "C" firas_status_t firas_control_set_field(firas_control_t *ctl,
                                                  const firas_field_t *field)
{
  if (!ctl)
    return FIRAS_ERR_INVALID_ARG;
  if (!field) {
    ctl->have_field = 0;
    return FIRAS_OK;
  }
  const int next = 1 - ctl->cur;
  firas_status_t st = firas_field_check(field, ctl->n, nullptr, 0);
  if (st == FIRAS_OK)
    st = build_objects(field, ctl->objbuf[next]);
  if (st != FIRAS_OK)
    return st;
  for (int i = 0; i < field->num_objects; i++) {
    const firas_object_t *o = &ctl->objbuf[next][i];
    for (int j = 0; j < o->num_primitives + o->num_voids; j++) {
      const firas_primitive_t *pr =
          j < o->num_primitives ? &o->primitives[j] : &o->voids[j - o->num_primitives];
      std::memcpy(ctl->bs_c[next][i][j], pr->p, sizeof pr->p);
      ctl->bs_r[next][i][j] = bound_radius(pr);
    }
  }
  std::memcpy(&ctl->field, field, sizeof *field);
  ctl->cur = next;
  ctl->objects = ctl->objbuf[next];
  ctl->have_field = 1;
  return FIRAS_OK;
}

// What the field adds this tick (torques into tau_field, figures into *fi).
struct FieldInfo {
  double clearance[FIRAS_MAX_OBJECTS];
  int closest_psp[FIRAS_MAX_OBJECTS];
  int penetration = 0, clamped = 0, speed_bounded = 0;
  double approach_max = 0.0, Vo = 0.0, Vlim = 0.0;
  double margin = FIRAS_CONTROL_FAR;
  int margin_joint = -1;
};

// F_o, F_lim and F_v at the current configuration (fk done, M factored into
// c->Linv). Adds them to c->tau.
static firas_status_t field_forces(firas_control_t *c, const double *q,
                                   FieldInfo *fi)
{
  const int n = c->n;
  const double dt = c->opt.dt_s;
  const double floor = c->opt.barrier_floor;
  const double alpha = c->opt.damping_margin;

  // --- joint-limit margins and barriers (the paper's saturation)
  const firas_field_t *f = c->have_field ? &c->field : nullptr;
  for (int j = 0; j < n; j++) {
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
  if (!f)
    return FIRAS_OK;
  for (int i = 0; i < f->num_objects; i++) {
    fi->clearance[i] = FIRAS_CONTROL_FAR;
    fi->closest_psp[i] = -1;
  }
  if (f->num_psps == 0 || f->num_objects == 0)
    return FIRAS_OK;

  const bool paper = f->potential == FIRAS_POTENTIAL_PAPER;
  const bool bound_speed = std::isfinite(f->approach_speed);
  int nv = 0; // approach-speed terms
  c->Dv.setZero();
  c->tau_v.setZero();
  const int cur = c->cur;
  // lower bound of object i's distance at x: min over its primitives
  auto obj_lb = [c, cur](int i, const double *x) {
    const firas_object_t *ob = &c->objects[i];
    double lb = INFINITY;
    for (int j = 0; j < ob->num_primitives; j++)
      lb = std::min(lb, lower_bound(c->bs_c[cur][i][j], c->bs_r[cur][i][j], x));
    return lb;
  };
  for (int k = 0; k < f->num_psps; k++) {
    const firas_psp_spec_t *ps = &f->psps[k];
    firas_status_t st =
        firas_point_position(c->model, c->data, ps->link, ps->point, c->pk[k]);
    if (st != FIRAS_OK)
      return st;
  }
  // per object, the exact distance of the most promising PSP first, so the
  // bound prunes the others
  for (int i = 0; i < f->num_objects; i++) {
    int best = 0;
    double blb = INFINITY;
    for (int k = 0; k < f->num_psps; k++) {
      const double lb = obj_lb(i, c->pk[k]) - f->psps[k].radius;
      if (lb < blb) {
        blb = lb;
        best = k;
      }
    }
    c->first_k[i] = best;
    c->first_d[i] = firas_object_distance(&c->objects[i], c->pk[best], c->first_g[i]);
    fi->clearance[i] = c->first_d[i] - f->psps[best].radius;
    fi->closest_psp[i] = best;
  }
  for (int k = 0; k < f->num_psps; k++) {
    const firas_psp_spec_t *ps = &f->psps[k];
    const double *pw = c->pk[k];
    firas_status_t st =
        firas_point_jacobian(c->model, c->data, ps->link, ps->point, c->Jk_raw);
    if (st != FIRAS_OK)
      return st;
    for (int r = 0; r < 3; r++)
      for (int j = 0; j < n; j++)
        c->Jk(r, j) = c->Jk_raw[r * n + j];
    const Vec3 p(pw[0], pw[1], pw[2]);
    const double rad = ps->radius;
    Vec3 Fk = Vec3::Zero();
    Vec3 pdot = Vec3::Zero();
    bool have_pdot = false;

    for (int i = 0; i < f->num_objects; i++) {
      const firas_object_t *ob = &c->objects[i];
      // true clearance of the sphere (report, speed bound), exact wherever
      // it can be the minimum or inside the influence
      double gd[3] = {0, 0, 0}, clear = INFINITY;
      if (k == c->first_k[i]) {
        clear = c->first_d[i] - rad;
        std::memcpy(gd, c->first_g[i], sizeof gd);
      } else if (obj_lb(i, pw) - rad < std::max(fi->clearance[i], ob->influence)) {
        clear = firas_object_distance(ob, pw, gd) - rad;
        if (clear < fi->clearance[i]) {
          fi->clearance[i] = clear;
          fi->closest_psp[i] = k;
        }
      }
      const double kpot = paper ? ob->eta : 0.5 * ob->eta;
      PairOut po;
      // voids first: is the centre inside one?
      bool in_void = false;
      for (int v = 0; v < ob->num_voids; v++) {
        const firas_primitive_t *pr = &ob->voids[v];
        if (paper) {
          c->void_g[v] = level(pr, -1.0, p, c->void_grad[v]);
        } else if (lower_bound(c->bs_c[cur][i][ob->num_primitives + v],
                               c->bs_r[cur][i][ob->num_primitives + v], pw) >= 0.0) {
          c->void_g[v] = -1.0; // outside the void's ball: outside the void
          c->void_grad[v].setZero();
        } else {
          double g[3];
          c->void_g[v] = -firas_primitive_distance(pr, pw, g);
          c->void_grad[v] = -Vec3(g[0], g[1], g[2]);
        }
        if (c->void_g[v] > 0.0)
          in_void = true;
      }
      for (int v = 0; v < ob->num_voids; v++) {
        if (!(c->void_g[v] > 0.0))
          continue; // outside this void: its barrier is not for this PSP
        if (paper)
          pair_paper(&ob->voids[v], -1.0, p, c->void_g[v], c->void_grad[v], rad,
                     ob->f0_void[v], kpot, floor, &po);
        else
          pair_distance(c->void_g[v], c->void_grad[v], rad, ob->influence, kpot,
                        floor, &po);
        fi->Vo += po.V;
        Fk += po.force;
        fi->clamped += po.clamped;
        fi->penetration |= po.penetrates;
      }
      for (int j = 0; j < ob->num_primitives; j++) {
        const firas_primitive_t *pr = &ob->primitives[j];
        Vec3 gp;
        double g0;
        if (paper) {
          g0 = level(pr, 1.0, p, gp);
        } else {
          if (lower_bound(c->bs_c[cur][i][j], c->bs_r[cur][i][j], pw) - rad >=
              ob->influence)
            continue; // beyond the influence: V = 0
          double g[3];
          g0 = firas_primitive_distance(pr, pw, g);
          gp = Vec3(g[0], g[1], g[2]);
        }
        if (in_void && g0 < 0.0)
          continue; // carved out by the void the centre is in
        if (paper)
          pair_paper(pr, 1.0, p, g0, gp, rad, ob->f0[j], kpot, floor, &po);
        else
          pair_distance(g0, gp, rad, ob->influence, kpot, floor, &po);
        fi->Vo += po.V;
        Fk += po.force;
        fi->clamped += po.clamped;
        fi->penetration |= po.penetrates;
      }

      // approach-speed bound, inside the object's influence
      const Vec3 u(gd[0], gd[1], gd[2]);
      const double nu = u.norm();
      if (clear < ob->influence && nu > 1e-9) {
        if (!have_pdot) {
          pdot = c->Jk * c->qd;
          have_pdot = true;
        }
        const Vec3 uu = u / nu;
        const double va = -uu.dot(pdot);
        fi->approach_max = std::max(fi->approach_max, va);
        if (bound_speed && va > f->approach_speed) {
          c->b.noalias() = c->Jk.transpose() * uu;
          const double inv_m = (c->Linv * c->b).squaredNorm(); // u' J M^-1 J' u
          if (inv_m > 0.0 && std::isfinite(inv_m)) {
            const double cv = alpha / (dt * inv_m);
            c->Dv.noalias() += cv * (c->b * c->b.transpose());
            c->tau_v.noalias() += (cv * (va - f->approach_speed)) * c->b;
            nv++;
          }
        }
      }
    }
    c->tau.noalias() += c->Jk.transpose() * Fk;
  }
  if (nv > 0) {
    // all the speed terms together: dt lambda_max(M^-1 D_v) <= alpha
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
  return FIRAS_OK;
}

static firas_status_t step(firas_control_t *c, const firas_control_task_t *task,
                           const double *q, const double *qd_in, double *tau_out,
                           firas_control_info_t *info)
{
  const int n = c->n;
  const double dt = c->opt.dt_s;

  if (!finite3(task->goal) || !finite3(task->kp) || !std::isfinite(task->xi1) ||
      !std::isfinite(task->xi2))
    return FIRAS_ERR_NONFINITE;
  if (task->kp[0] < 0 || task->kp[1] < 0 || task->kp[2] < 0 || task->xi1 < 0 ||
      task->xi2 < 0)
    return FIRAS_ERR_INVALID_ARG;
  for (int j = 0; j < n; j++)
    if (!std::isfinite(q[j]) || !std::isfinite(qd_in[j]))
      return FIRAS_ERR_NONFINITE;

  // --- model quantities at q
  double x[3];
  firas_status_t st = firas_fk(c->model, c->data, q);
  if (st == FIRAS_OK)
    st = firas_tool(c->model, c->data, x, c->J_raw);
  if (st == FIRAS_OK)
    st = firas_gravity_torque(c->model, c->data, c->tau_g);
  if (st == FIRAS_OK)
    st = firas_mass_matrix(c->model, c->data, c->M_raw);
  if (st != FIRAS_OK)
    return st;

  for (int r = 0; r < 3; r++)
    for (int j = 0; j < n; j++)
      c->J(r, j) = c->J_raw[r * n + j];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++)
      c->M(i, j) = c->M_raw[i * n + j];
  for (int j = 0; j < n; j++)
    c->qd(j) = qd_in[j];

  const Vec3 xv(x[0], x[1], x[2]);
  const Vec3 e = xv - Vec3(task->goal[0], task->goal[1], task->goal[2]);
  const Vec3 kp(task->kp[0], task->kp[1], task->kp[2]);
  const Vec3 xd = c->J * c->qd;

  // M = L L'; L^-1 gives both (M^-1)_jj = |col_j(L^-1)|^2 and the symmetric
  // form L^-1 X L^-T of M^-1 X, whose eigenvalues are those of M^-1 X.
  c->llt.compute(c->M);
  if (c->llt.info() != Eigen::Success)
    return FIRAS_ERR_UNSTABLE;
  c->Linv.setIdentity();
  c->llt.matrixL().solveInPlace(c->Linv);

  // --- attraction, with its stiffness guard.
  // F_a is a spring of joint stiffness K = J' Kp J; integrated explicitly it
  // is stable for dt omega < 2 (omega^2 = lambda_max(M^-1 K); with the
  // damping bound below the combined condition of semi-implicit Euler, a + 2b
  // < 4 with a = (dt omega)^2, b = dt d/m <= alpha, still leaves margin at
  // a <= beta = 1). That is omega <= 1/dt: 1000 rad/s at 1 kHz, far beyond
  // any gain a user means, so unlike the damping this guard never acts in
  // practice; it is here so that no gain can make the loop diverge. The
  // nonzero eigenvalues of M^-1 J'KpJ are those of the 3x3
  // Kp^1/2 (J M^-1 J') Kp^1/2, so the check is cheap.
  const Mat3N JLt = c->J * c->Linv.transpose(); // J L^-T
  const Vec3 kps = kp.cwiseSqrt();
  const Mat3 K3 = kps.asDiagonal() * (JLt * JLt.transpose()) * kps.asDiagonal();
  double stiff_scale = 1.0;
  const double trK = K3.trace(); // >= lambda_max: skips the solve when small
  if (dt * dt * trK > c->opt.stiffness_margin) {
    c->eig3.computeDirect(K3, Eigen::EigenvaluesOnly);
    const double lam = c->eig3.eigenvalues().maxCoeff();
    if (dt * dt * lam > c->opt.stiffness_margin)
      stiff_scale = c->opt.stiffness_margin / (dt * dt * lam);
  }
  const Vec3 fx = -stiff_scale * kp.cwiseProduct(e); // Cartesian force on the tool
  const double Va = 0.5 * stiff_scale * e.dot(kp.cwiseProduct(e));

  // --- damping D = xi1 I + xi2 J'J, bounded (see control.h).
  // Per joint first, so one light wrist does not take the damping away from
  // the heavy joints; then a common factor for what the coupling adds,
  // because the diagonal bound alone allows lambda_max(M^-1 D') up to
  // n^2 alpha / dt. With dt lambda <= alpha = 0.5 each damped mode keeps a
  // per-tick factor 1 - dt lambda in [0.5, 1): it decays monotonically, as the
  // continuous damping would, instead of flipping sign, and it stays stable
  // even if the plant applies a command one tick late (v+ = v - a v-, stable
  // for a < 1).
  c->D.noalias() = task->xi2 * (c->J.transpose() * c->J);
  c->D.diagonal().array() += task->xi1;
  const double alpha = c->opt.damping_margin;
  double smin = 1.0;
  int jmin = -1;
  for (int j = 0; j < n; j++) {
    const double djj = c->D(j, j);
    const double mj = 1.0 / c->Linv.col(j).squaredNorm(); // 1 / (M^-1)_jj
    double sj = 1.0;
    if (djj * dt > alpha * mj)
      sj = std::sqrt(alpha * mj / (dt * djj));
    c->s(j) = sj;
  }
  c->D = c->s.asDiagonal() * c->D * c->s.asDiagonal();
  // trace(M^-1 D') >= lambda_max (all eigenvalues are >= 0): the eigen solve
  // only runs when the cheap bound does not already settle it.
  c->A.noalias() = c->Linv * c->D * c->Linv.transpose();
  const double trA = c->A.trace();
  if (dt * trA > alpha) {
    c->eig.compute(c->A, Eigen::EigenvaluesOnly);
    const double lam = c->eig.eigenvalues().maxCoeff();
    if (dt * lam > alpha) {
      const double g = alpha / (dt * lam);
      c->D *= g;
      c->s *= std::sqrt(g);
    }
  }
  for (int j = 0; j < n; j++)
    if (c->s(j) < smin) {
      smin = c->s(j);
      jmin = j;
    }

  // --- tau = F_a + F_g + F_d, then the outgoing check.
  c->tau.noalias() = c->J.transpose() * fx;
  c->tau.noalias() -= c->D * c->qd;
  for (int j = 0; j < n; j++)
    c->tau(j) += c->tau_g[j];
  FieldInfo fi;
  st = field_forces(c, q, &fi); // + F_o + F_lim + F_v
  if (st != FIRAS_OK)
    return st;
  for (int j = 0; j < n; j++)
    if (!std::isfinite(c->tau(j)))
      return FIRAS_ERR_NONFINITE;
  // Saturation keeps the direction: gravity support in full, everything
  // else (attraction, field, damping) scaled by one factor so that every
  // joint is within its effort. Clamping each joint alone would turn the
  // command, e.g. against one barrier while two of them push (a link
  // squeezed between two objects). What still exceeds an effort (gravity
  // alone beyond it) is then clamped.
  int nsat = 0;
  unsigned satmask = 0;
  double scale = 1.0;
  for (int j = 0; j < n; j++) {
    const double lim = c->opt.effort[j], g = c->tau_g[j], r = c->tau(j) - g;
    if (std::fabs(c->tau(j)) > lim) {
      nsat++;
      satmask |= 1u << j;
      if (r != 0.0)
        scale = std::fmin(scale, std::fmax(0.0, ((r > 0 ? lim : -lim) - g) / r));
    }
  }
  for (int j = 0; j < n; j++) {
    const double lim = c->opt.effort[j], g = c->tau_g[j];
    const double t = g + scale * (c->tau(j) - g);
    tau_out[j] = t > lim ? lim : t < -lim ? -lim : t;
  }

  // --- report
  if (jmin >= 0) {
    c->damping_bounded = 1;
    if (!c->damping_logged && c->opt.log) {
      c->damping_logged = 1;
      std::fprintf(c->opt.log,
                   "firas_control: damping bounded for stability at dt %g s: "
                   "joint %d (0-based) damping scaled by %.3g (xi1 %g, xi2 %g "
                   "too large for its effective inertia %.3g kg.m^2 or kg); said once\n",
                   dt, jmin, smin, task->xi1, task->xi2,
                   1.0 / c->Linv.col(jmin).squaredNorm());
    }
  }
  if (stiff_scale < 1.0) {
    c->stiffness_bounded = 1;
    if (!c->stiffness_logged && c->opt.log) {
      c->stiffness_logged = 1;
      std::fprintf(c->opt.log,
                   "firas_control: attraction stiffness too high for dt %g s, "
                   "F_a scaled by %.3g; said once\n",
                   dt, stiff_scale);
    }
  }
  if (info) {
    for (int r = 0; r < 3; r++) {
      info->tool[r] = x[r];
      info->tool_velocity[r] = xd(r);
    }
    info->distance = e.norm();
    info->speed = xd.norm();
    info->kinetic_energy = 0.5 * c->qd.dot(c->M * c->qd);
    info->attraction_energy = Va;
    info->damping_scale_min = smin;
    info->damping_joint = jmin;
    info->stiffness_scale = stiff_scale;
    info->damping_bounded = c->damping_bounded;
    info->stiffness_bounded = c->stiffness_bounded;
    info->num_saturated = nsat;
    info->saturated_mask = satmask;
    const int no = c->have_field ? c->field.num_objects : 0;
    info->num_objects = no;
    for (int i = 0; i < no; i++) {
      info->clearance[i] = fi.clearance[i];
      info->closest_psp[i] = fi.closest_psp[i];
    }
    info->penetration = fi.penetration;
    info->num_clamped = fi.clamped;
    info->speed_bounded = fi.speed_bounded;
    info->approach_speed_max = fi.approach_max;
    info->obstacle_energy = fi.Vo;
    info->limit_energy = fi.Vlim;
    info->min_limit_margin = fi.margin;
    info->limit_joint = fi.margin_joint;
  }
  return FIRAS_OK;
}

extern "C" firas_status_t firas_control_step(firas_control_t *ctl,
                                             const firas_control_task_t *task,
                                             const double *q, const double *qd,
                                             double *tau,
                                             firas_control_info_t *info)
{
  if (!ctl || !task || !q || !qd || !tau)
    return FIRAS_ERR_INVALID_ARG;
  try {
    return step(ctl, task, q, qd, tau, info);
  } catch (...) { // Eigen does not throw with fixed-max sizes; belt and braces
    return FIRAS_ERR_NOMEM;
  }
}
