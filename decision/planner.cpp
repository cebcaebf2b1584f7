// The global planner (planner.h): OMPL's RRTConnect in joint space, the
// validity of a state from model/'s capsule-object clearance, the goal
// region sampled by a damped-least-squares IK. No exception leaves this
// file.
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <memory>
#include <new>

#include <Eigen/Dense>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "firas/model.h"
#include "firas/planner.h"
#include "firas/world.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct firas_planner {
  int n;
  double lower[FIRAS_MAX_JOINTS], upper[FIRAS_MAX_JOINTS];
  double start[FIRAS_MAX_JOINTS][3], tip[FIRAS_MAX_JOINTS][3], radius[FIRAS_MAX_JOINTS];
  double lever; // sqrt(sum_j r_j^2), m per rad (planner.h)
  firas_model_t *model;
  firas_data_t *data;
  int num_objects;
  firas_object_t objects[FIRAS_MAX_OBJECTS];
};

namespace {

// IK: iterations, damping (m), largest step (rad), attempts per goal sample.
constexpr int IK_ITERATIONS = 150;
constexpr double IK_DAMPING = 0.05;
constexpr double IK_MAX_STEP = 0.3;
constexpr int IK_ATTEMPTS = 8;

double now_s()
{
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double norm3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Lower bound of the smallest capsule-object clearance at q (m):
// firas_capsules_clearance is at most spacing / 2 above the truth.
double clearance_at(firas_planner *p, const double *q, double spacing)
{
  if (p->num_objects == 0)
    return INFINITY;
  firas_fk(p->model, p->data, q);
  firas_capsule_t caps[FIRAS_MAX_JOINTS];
  for (int i = 0; i < p->n; i++) {
    firas_point_position(p->model, p->data, i, p->start[i], caps[i].a);
    firas_point_position(p->model, p->data, i, p->tip[i], caps[i].b);
    caps[i].radius = p->radius[i];
  }
  firas_clearance_t c;
  if (firas_capsules_clearance(caps, p->n, p->objects, p->num_objects, spacing, &c) != FIRAS_OK)
    return -INFINITY;
  return c.distance - 0.5 * spacing;
}

bool all_finite(const double *v, int n)
{
  for (int j = 0; j < n; j++)
    if (!std::isfinite(v[j]))
      return false;
  return true;
}

bool inside_limits(const firas_planner *p, const double *q, double margin)
{
  for (int j = 0; j < p->n; j++)
    if (!(q[j] >= p->lower[j] + margin && q[j] <= p->upper[j] - margin))
      return false;
  return true;
}

bool options_ok(const firas_planner *p, const firas_planner_options_t &o)
{
  bool ok = std::isfinite(o.time_limit_s) && o.time_limit_s > 0 &&
            std::isfinite(o.margin_m) && o.margin_m >= 0 &&
            std::isfinite(o.goal_tolerance_m) && o.goal_tolerance_m > 0 &&
            std::isfinite(o.step) && o.step > 0 && std::isfinite(o.clearance_spacing_m) &&
            o.clearance_spacing_m > 0 && std::isfinite(o.joint_margin) &&
            o.joint_margin >= 0 && o.seed > 0;
  for (int j = 0; ok && j < p->n; j++)
    ok = 2 * o.joint_margin < p->upper[j] - p->lower[j];
  return ok;
}

// A state is valid when inside the shrunk bounds and `need` m clear.
class Validity : public ob::StateValidityChecker {
public:
  Validity(const ob::SpaceInformationPtr &si, firas_planner *p, double need, double spacing)
      : ob::StateValidityChecker(si), p_(p), need_(need), spacing_(spacing) {}
  bool isValid(const ob::State *s) const override
  {
    const double *q = s->as<ob::RealVectorStateSpace::StateType>()->values;
    return si_->satisfiesBounds(s) && clearance_at(p_, q, spacing_) >= need_;
  }

private:
  firas_planner *p_;
  double need_, spacing_;
};

// Uniform samples from a generator of this call's seed (planner.h).
class SeededSampler : public ob::RealVectorStateSampler {
public:
  SeededSampler(const ob::StateSpace *space, uint32_t seed) : ob::RealVectorStateSampler(space)
  {
    rng_.setLocalSeed(seed);
  }
};

// Damped least squares from q toward the tool goal, clamped to [lo, hi].
bool solve_ik(firas_planner *p, double *q, const double goal[3], double tol,
              const double *lo, const double *hi)
{
  using Mat3N = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;
  Mat3N J(3, p->n);
  for (int it = 0; it < IK_ITERATIONS; it++) {
    double x[3];
    firas_fk(p->model, p->data, q);
    firas_tool(p->model, p->data, x, J.data());
    Eigen::Vector3d e(goal[0] - x[0], goal[1] - x[1], goal[2] - x[2]);
    if (e.norm() < tol)
      return true;
    Eigen::Matrix3d A = J * J.transpose() + IK_DAMPING * IK_DAMPING * Eigen::Matrix3d::Identity();
    Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
    double len = dq.norm();
    if (len > IK_MAX_STEP)
      dq *= IK_MAX_STEP / len;
    for (int j = 0; j < p->n; j++)
      q[j] = std::fmin(hi[j], std::fmax(lo[j], q[j] + dq[j]));
  }
  return false;
}

// The configurations that put the tool within tol of the goal; samples by
// IK from q_start first (the nearest solution, for a short path), then
// from random configurations; valid ones only (an attempt that finds
// none yields a state outside the bounds, which OMPL skips).
class ToolGoal : public ob::GoalSampleableRegion {
public:
  ToolGoal(const ob::SpaceInformationPtr &si, firas_planner *p, const double goal[3],
           double tol, uint32_t seed, const double *q_start)
      : ob::GoalSampleableRegion(si), p_(p)
  {
    std::memcpy(goal_, goal, sizeof goal_);
    std::memcpy(q_start_, q_start, p->n * sizeof(double));
    setThreshold(tol);
    rng_.setLocalSeed(seed);
  }
  double distanceGoal(const ob::State *s) const override
  {
    double x[3];
    firas_fk(p_->model, p_->data, s->as<ob::RealVectorStateSpace::StateType>()->values);
    firas_tool(p_->model, p_->data, x, nullptr);
    double d[3] = {x[0] - goal_[0], x[1] - goal_[1], x[2] - goal_[2]};
    return norm3(d);
  }
  void sampleGoal(ob::State *s) const override;
  unsigned int maxSampleCount() const override { return std::numeric_limits<unsigned>::max(); }
  int valid_samples() const { return valid_; }

private:
  firas_planner *p_;
  double goal_[3], q_start_[FIRAS_MAX_JOINTS];
  mutable ompl::RNG rng_;
  mutable int valid_ = 0, calls_ = 0;
};

void ToolGoal::sampleGoal(ob::State *s) const
{
  const auto &b = si_->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
  double *q = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int a = 0; a < IK_ATTEMPTS; a++) {
    for (int j = 0; j < p_->n; j++)
      q[j] = calls_ == 0 && a == 0 ? q_start_[j] : rng_.uniformReal(b.low[j], b.high[j]);
    // 0.5 x the threshold: the region's own test then holds with room.
    if (solve_ik(p_, q, goal_, 0.5 * threshold_, b.low.data(), b.high.data()) &&
        si_->isValid(s)) {
      valid_++, calls_++;
      return;
    }
  }
  calls_++;
  q[0] = b.high[0] + 1.0;
}

// Copies the simplified path into out.
firas_status_t copy_path(const og::PathGeometric &path, int n, firas_plan_result_t *out)
{
  int m = (int)path.getStateCount();
  firas_status_t st = m > FIRAS_PLANNER_MAX_WAYPOINTS ? FIRAS_ERR_SIZE : FIRAS_OK;
  out->num_waypoints = m > FIRAS_PLANNER_MAX_WAYPOINTS ? FIRAS_PLANNER_MAX_WAYPOINTS : m;
  for (int k = 0; k < out->num_waypoints; k++)
    std::memcpy(out->q[k], path.getState(k)->as<ob::RealVectorStateSpace::StateType>()->values,
                n * sizeof(double));
  std::memcpy(out->q_goal, path.getState(m - 1)->as<ob::RealVectorStateSpace::StateType>()->values,
              n * sizeof(double));
  out->length = path.length();
  return st;
}

// OMPL's generator is seeded once per process, before its first use.
void seed_ompl_once(uint32_t seed)
{
  static bool seeded = false;
  if (!seeded)
    ompl::RNG::setSeed(seed);
  seeded = true;
}

// The search itself; out->outcome and the path.
firas_status_t search(firas_planner *p, const double *q_start, const double goal[3],
                      const firas_planner_options_t &o, firas_plan_result_t *out)
{
  const int n = p->n;
  auto space = std::make_shared<ob::RealVectorStateSpace>(n);
  ob::RealVectorBounds bounds(n);
  for (int j = 0; j < n; j++)
    bounds.setLow(j, p->lower[j] + o.joint_margin), bounds.setHigh(j, p->upper[j] - o.joint_margin);
  space->setBounds(bounds);
  const uint32_t seed = o.seed;
  space->setStateSamplerAllocator([seed](const ob::StateSpace *s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<Validity>(
      si, p, o.margin_m + out->sweep_m, o.clearance_spacing_m));
  si->setStateValidityCheckingResolution(o.step / space->getMaximumExtent());
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space);
  for (int j = 0; j < n; j++)
    start[j] = q_start[j];
  pdef->addStartState(start);
  auto region = std::make_shared<ToolGoal>(si, p, goal, o.goal_tolerance_m,
                                           seed * 2654435761u + 1u, q_start);
  pdef->setGoal(region);
  og::RRTConnect rrt(si);
  rrt.setProblemDefinition(pdef);
  rrt.setup();
  // It stops at its first solution; else at the budget: iterations (a
  // function of the seed alone) or wall time.
  ob::PlannerStatus status =
      o.max_iterations > 0
          ? rrt.solve(ob::IterationTerminationCondition(o.max_iterations))
          : rrt.solve(ob::timedPlannerTerminationCondition(o.time_limit_s));
  out->goal_samples = region->valid_samples();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    out->outcome = out->goal_samples > 0 ? FIRAS_PLAN_NO_PATH : FIRAS_PLAN_NO_GOAL;
    return FIRAS_OK;
  }
  auto *path = pdef->getSolutionPath()->as<og::PathGeometric>();
  og::PathSimplifier(si).simplifyMax(*path);
  out->outcome = FIRAS_PLAN_FOUND;
  return copy_path(*path, n, out);
}

// r_j of planner.h: the chain's length beyond joint j (1 for a prismatic one).
double lever_bound(const firas_scenario_t *sc)
{
  const int n = sc->num_joints;
  double ext[FIRAS_MAX_JOINTS], sum = 0, l2 = 0;
  for (int k = 0; k < n; k++) {
    const double *next = k + 1 < n ? sc->joints[k + 1].origin.xyz : sc->tool;
    ext[k] = std::fmax(norm3(sc->joints[k].start),
                       std::fmax(norm3(sc->joints[k].tip), norm3(next)));
  }
  for (int j = n - 1; j >= 0; j--) {
    sum += ext[j];
    double r = sc->joints[j].type == FIRAS_JOINT_PRISMATIC ? 1.0 : sum;
    l2 += r * r;
  }
  return std::sqrt(l2);
}

} // namespace

extern "C" {

firas_planner_options_t firas_planner_options_default(void)
{
  firas_planner_options_t o;
  o.time_limit_s = 2.0;
  o.max_iterations = 0;
  o.margin_m = 0.01;
  o.joint_margin = 0.01;
  o.goal_tolerance_m = 0.002;
  o.step = 0.005;
  o.clearance_spacing_m = 0.004;
  o.seed = 1;
  return o;
}

const char *firas_plan_outcome_name(firas_plan_outcome_t outcome)
{
  switch (outcome) {
  case FIRAS_PLAN_FOUND: return "found";
  case FIRAS_PLAN_START_INVALID: return "start_invalid";
  case FIRAS_PLAN_NO_GOAL: return "no_goal";
  case FIRAS_PLAN_NO_PATH: return "no_path";
  }
  return "unknown";
}

firas_status_t firas_planner_create(const firas_scenario_t *sc, firas_planner_t **out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  *out = nullptr;
  if (!sc)
    return FIRAS_ERR_INVALID_ARG;
  if (sc->num_joints < 1 || sc->num_joints > FIRAS_MAX_JOINTS)
    return FIRAS_ERR_SIZE;
  firas_planner *p = new (std::nothrow) firas_planner();
  if (!p)
    return FIRAS_ERR_NOMEM;
  p->n = sc->num_joints;
  for (int j = 0; j < p->n; j++) {
    p->lower[j] = sc->joints[j].lower, p->upper[j] = sc->joints[j].upper;
    std::memcpy(p->start[j], sc->joints[j].start, sizeof p->start[j]);
    std::memcpy(p->tip[j], sc->joints[j].tip, sizeof p->tip[j]);
    p->radius[j] = sc->joints[j].radius;
  }
  p->lever = lever_bound(sc);
  firas_status_t st = firas_model_create(sc, &p->model);
  if (st == FIRAS_OK)
    st = firas_data_create(p->model, &p->data);
  if (st == FIRAS_OK)
    st = firas_planner_set_objects(p, sc->objects, sc->num_objects);
  if (st != FIRAS_OK) {
    firas_planner_destroy(p);
    return st;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  *out = p;
  return FIRAS_OK;
}

double firas_planner_lever(const firas_planner_t *planner)
{
  return planner ? planner->lever : 0.0;
}

void firas_planner_destroy(firas_planner_t *planner)
{
  if (!planner)
    return;
  firas_data_destroy(planner->data);
  firas_model_destroy(planner->model);
  delete planner;
}

firas_status_t firas_planner_set_objects(firas_planner_t *planner,
                                         const firas_object_spec_t *objects, int num_objects)
{
  if (!planner || (num_objects > 0 && !objects))
    return FIRAS_ERR_INVALID_ARG;
  if (num_objects < 0 || num_objects > FIRAS_MAX_OBJECTS)
    return FIRAS_ERR_SIZE;
  auto built = std::unique_ptr<firas_object_t[]>(new (std::nothrow) firas_object_t[FIRAS_MAX_OBJECTS]);
  if (!built)
    return FIRAS_ERR_NOMEM;
  for (int k = 0; k < num_objects; k++)
    if (firas_object_init(&objects[k], &built[k]) != FIRAS_OK)
      return FIRAS_ERR_INVALID_ARG;
  std::memcpy(planner->objects, built.get(), num_objects * sizeof(firas_object_t));
  planner->num_objects = num_objects;
  return FIRAS_OK;
}

firas_status_t firas_planner_state_valid(firas_planner_t *planner, const double *q,
                                         const firas_planner_options_t *opt, int *valid,
                                         double *clearance_m)
{
  firas_planner_options_t o = opt ? *opt : firas_planner_options_default();
  if (!planner || !q || !valid || !options_ok(planner, o))
    return FIRAS_ERR_INVALID_ARG;
  if (!all_finite(q, planner->n))
    return FIRAS_ERR_NONFINITE;
  double c = clearance_at(planner, q, o.clearance_spacing_m);
  *valid = inside_limits(planner, q, o.joint_margin) && c >= o.margin_m;
  if (clearance_m)
    *clearance_m = c;
  return FIRAS_OK;
}

firas_status_t firas_planner_plan(firas_planner_t *planner, const double *q_start,
                                  const double goal[3], const firas_planner_options_t *opt,
                                  firas_plan_result_t *out)
{
  if (!out)
    return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  firas_planner_options_t o = opt ? *opt : firas_planner_options_default();
  if (!planner || !q_start || !goal || !options_ok(planner, o))
    return FIRAS_ERR_INVALID_ARG;
  if (!all_finite(q_start, planner->n) || !all_finite(goal, 3))
    return FIRAS_ERR_NONFINITE;
  double t0 = now_s();
  out->num_joints = planner->n;
  out->seed = o.seed;
  out->sweep_m = 0.5 * o.step * planner->lever;
  seed_ompl_once(o.seed);
  firas_status_t st = FIRAS_OK;
  if (!inside_limits(planner, q_start, o.joint_margin) ||
      clearance_at(planner, q_start, o.clearance_spacing_m) < o.margin_m + out->sweep_m) {
    out->outcome = FIRAS_PLAN_START_INVALID;
  } else {
    try {
      st = search(planner, q_start, goal, o, out);
    } catch (const std::bad_alloc &) {
      st = FIRAS_ERR_NOMEM;
    } catch (...) {
      st = FIRAS_ERR_INVALID_ARG; // OMPL refused its set-up
    }
  }
  out->planning_time_s = now_s() - t0;
  return st;
}

} // extern "C"
