// An arm from a URDF file (docs/urdf.md): urdfdom parses the file; this
// file walks the chain from base_link to tip_link, merges every link fixed
// to a moving one (origins composed, inertias combined about the merged
// centre of mass, collision elements carried over), and fits each moving
// link's capsule around its collision geometry (firas/capsule.h).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <sys/stat.h>

#include <Eigen/Geometry>
#include <cJSON.h>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "firas/capsule.h"
extern "C" {
#include "urdf_internal.h"
}

namespace {

using Iso = Eigen::Isometry3d;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

// Where a URDF element's message goes: "SOURCE: arm.urdf: FILE: ...".
struct Import {
  const ctx_t *c;
  const scn_urdf_arm_t *a;
  std::string file;   // the URDF, as found
  std::string folder; // its folder (relative mesh paths)
  std::vector<bool> lock_used, limits_used, capsule_used;
};

template <typename... Args>
firas_status_t fail(const Import &im, const char *fmt, Args... args)
{
  char msg[FIRAS_ERR_LEN], clean[FIRAS_ERR_LEN];
  std::snprintf(msg, sizeof msg, fmt, args...);
  scn_printable(clean, sizeof clean, msg, sizeof msg); // names from the file
  return scn_fail(im.c, "arm.urdf", "%s: %s", im.file.c_str(), clean);
}

bool is_dir(const std::string &p)
{
  struct stat sb;
  return stat(p.c_str(), &sb) == 0 && S_ISDIR(sb.st_mode);
}

std::string folder_of(const std::string &p)
{
  size_t k = p.rfind('/');
  return k == std::string::npos ? "." : k == 0 ? "/" : p.substr(0, k);
}

// The package search path: FIRAS_PACKAGE_PATH (which --package-path
// prepends to), then arm.package_path.
std::vector<std::string> package_dirs(const scn_urdf_arm_t *a)
{
  std::vector<std::string> dirs;
  const char *env = std::getenv("FIRAS_PACKAGE_PATH");
  std::stringstream ss(env != nullptr ? env : "");
  for (std::string d; std::getline(ss, d, ':');)
    if (!d.empty()) dirs.push_back(d);
  for (int i = 0; i < a->num_dirs; i++) dirs.push_back(a->dirs[i]);
  return dirs;
}

// A path or URI to a file name: package://NAME/REST through the search
// path, file://PATH, else relative to `base`. Empty + why on failure.
std::string resolve(const scn_urdf_arm_t *a, const std::string &uri,
                    const std::string &base, std::string &why)
{
  static const std::string pkg = "package://", file = "file://";
  if (uri.compare(0, file.size(), file) == 0) {
    std::string p = uri.substr(file.size());
    return p[0] == '/' ? p : base + "/" + p;
  }
  if (uri.compare(0, pkg.size(), pkg) != 0)
    return uri[0] == '/' ? uri : base + "/" + uri;
  std::string rest = uri.substr(pkg.size());
  size_t k = rest.find('/');
  std::string name = rest.substr(0, k);
  std::string tail = k == std::string::npos ? "" : rest.substr(k);
  std::vector<std::string> dirs = package_dirs(a);
  std::string tried;
  for (const std::string &d : dirs) {
    if (is_dir(d + "/" + name)) return d + "/" + name + tail;
    tried += (tried.empty() ? "" : ", ") + d + "/" + name;
  }
  why = "package '" + name + "' of '" + uri + "' not found: " +
        (dirs.empty() ? std::string("no package path (--package-path, "
                                    "FIRAS_PACKAGE_PATH, arm.package_path)")
                      : "tried " + tried);
  return "";
}

// urdfdom reports through console_bridge: keep its last error for the
// one-line message instead of printing it.
struct Capture : console_bridge::OutputHandler {
  std::string last;
  void log(const std::string &text, console_bridge::LogLevel level,
           const char *, int) override
  {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR || last.empty())
      last = text;
  }
};

firas_status_t parse_file(Import &im, urdf::ModelInterfaceSharedPtr &model)
{
  char dir[SCN_URDF_PATH_MAX];
  scn_scenario_dir(im.c, dir);
  std::string why;
  im.file = resolve(im.a, im.a->urdf, dir, why);
  if (im.file.empty())
    return scn_fail(im.c, "arm.urdf", "%s", why.c_str());
  im.folder = folder_of(im.file);
  // As the scenario's own file: a regular file, FIRAS_SCENARIO_MAX_BYTES at
  // most (a FIFO or /dev/zero named as the URDF is refused, not waited on).
  char *text = nullptr, why_io[FIRAS_ERR_LEN];
  size_t len = 0;
  if (scn_read_all(im.file.c_str(), &text, &len, why_io, sizeof why_io) != FIRAS_OK)
    return scn_fail(im.c, "arm.urdf", "%s", why_io);
  const std::string xml(text, len);
  std::free(text);
  Capture cap;
  console_bridge::useOutputHandler(&cap);
  model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    for (char &ch : cap.last)
      if (ch == '\n' || ch == '\r') ch = ' ';
    return fail(im, "expected a URDF robot, got an error from urdfdom: %s",
                cap.last.empty() ? "(no reason given)" : cap.last.c_str());
  }
  return FIRAS_OK;
}

Iso pose_iso(const urdf::Pose &p)
{
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  Iso T = Iso::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = V3(p.position.x, p.position.y, p.position.z);
  return T;
}

// R = Rz(y) Ry(p) Rx(r) to roll, pitch, yaw; stable at pitch = +-pi/2
// (yaw from the first column, roll and pitch from R with yaw taken out).
void matrix_rpy(const M3 &R, double rpy[3])
{
  double y = std::atan2(R(1, 0), R(0, 0)), cy = std::cos(y), sy = std::sin(y);
  rpy[0] = std::atan2(sy * R(0, 2) - cy * R(1, 2), cy * R(1, 1) - sy * R(0, 1));
  rpy[1] = std::atan2(-R(2, 0), cy * R(0, 0) + sy * R(1, 0));
  rpy[2] = y;
}

void iso_pose(const Iso &T, firas_pose_t *p)
{
  for (int k = 0; k < 3; k++) p->xyz[k] = T.translation()(k);
  matrix_rpy(T.linear(), p->rpy);
}

// One moving link of the chain and every link fixed (or locked) to it.
struct Body {
  urdf::JointConstSharedPtr joint; // the moving joint before it
  std::string name;                // its link (the joint's child)
  Iso origin;                      // the joint frame in the parent body's
                                   // (body 0: in base_link's)
  std::vector<std::pair<urdf::LinkConstSharedPtr, Iso>> links; // in its frame
};

struct Chain {
  std::vector<urdf::LinkConstSharedPtr> path; // base_link .. tip_link
  std::vector<Body> bodies;
  int tip_body = -1;
  Iso tip_in_body = Iso::Identity();
};

const char *type_name(int type)
{
  switch (type) {
  case urdf::Joint::REVOLUTE: return "revolute";
  case urdf::Joint::CONTINUOUS: return "continuous";
  case urdf::Joint::PRISMATIC: return "prismatic";
  case urdf::Joint::FLOATING: return "floating";
  case urdf::Joint::PLANAR: return "planar";
  case urdf::Joint::FIXED: return "fixed";
  default: return "unknown";
  }
}

firas_status_t find_path(const Import &im, const urdf::ModelInterface &m,
                         Chain &ch)
{
  const scn_urdf_arm_t *a = im.a;
  urdf::LinkConstSharedPtr base = m.getLink(a->base_link);
  urdf::LinkConstSharedPtr tip = m.getLink(a->tip_link);
  if (!base)
    return fail(im, "expected a link named '%s' (arm.base_link), got none",
                a->base_link);
  if (!tip)
    return fail(im, "expected a link named '%s' (arm.tip_link), got none",
                a->tip_link);
  for (urdf::LinkConstSharedPtr l = tip; l; l = l->getParent()) {
    ch.path.insert(ch.path.begin(), l);
    if (l == base) return FIRAS_OK;
  }
  return fail(im, "expected tip_link '%s' below base_link '%s', got no chain "
              "of joints from one to the other", a->tip_link, a->base_link);
}

bool on_path(const Chain &ch, const std::string &joint)
{
  for (size_t i = 1; i < ch.path.size(); i++)
    if (ch.path[i]->parent_joint->name == joint) return true;
  return false;
}

int find_lock(const Import &im, const std::string &name)
{
  for (int i = 0; i < im.a->num_locks; i++)
    if (name == im.a->locks[i].name) return i;
  return -1;
}

// The transform a joint off the chain is locked in: its arm.locked_joints
// value, or a mimic's multiplier * its master's + offset.
firas_status_t locked_motion(Import &im, const Chain &ch, const urdf::Joint &j,
                             Iso &T)
{
  const char *jn = j.name.c_str();
  if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR)
    return fail(im, "joint '%s': expected a revolute, continuous, prismatic or "
                "fixed joint, got a %s one", jn, type_name(j.type));
  double q;
  int k = find_lock(im, j.name);
  if (j.mimic) {
    int mk = find_lock(im, j.mimic->joint_name);
    if (mk < 0 && on_path(ch, j.mimic->joint_name))
      return fail(im, "joint '%s': expected a mimic of a locked joint off the "
                  "chain, got a mimic of '%s', a joint of the chain from '%s' "
                  "to '%s'", jn, j.mimic->joint_name.c_str(), im.a->base_link,
                  im.a->tip_link);
    if (k >= 0 || mk < 0)
      return fail(im, "joint '%s': a mimic joint off the chain from '%s' to "
                  "'%s' follows its master '%s': expected arm.locked_joints.%s "
                  "(and not arm.locked_joints.%s)", jn, im.a->base_link,
                  im.a->tip_link, j.mimic->joint_name.c_str(),
                  j.mimic->joint_name.c_str(), jn);
    q = j.mimic->multiplier * im.a->locks[mk].value + j.mimic->offset;
  } else if (k < 0) {
    return fail(im, "joint '%s': a %s joint hangs off the chain from '%s' to "
                "'%s': expected its position in arm.locked_joints.%s (or "
                "another tip_link)", jn, type_name(j.type), im.a->base_link,
                im.a->tip_link, jn);
  } else {
    q = im.a->locks[k].value;
    im.lock_used[k] = true;
  }
  if (j.type != urdf::Joint::CONTINUOUS && j.limits &&
      !(q >= j.limits->lower && q <= j.limits->upper))
    return fail(im, "joint '%s': expected a locked position within its limits "
                "[%g, %g], got %g", jn, j.limits->lower, j.limits->upper, q);
  V3 axis(j.axis.x, j.axis.y, j.axis.z);
  axis.normalize();
  T = Iso::Identity();
  if (j.type == urdf::Joint::PRISMATIC)
    T.translation() = q * axis;
  else if (j.type != urdf::Joint::FIXED)
    T.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  return FIRAS_OK;
}

// Every link below `l` (body `b`, at T in its frame): a moving joint on the
// path starts a body; a fixed or locked one keeps the link in l's.
firas_status_t walk(Import &im, Chain &ch, const urdf::LinkConstSharedPtr &l,
                    int b, const Iso &T)
{
  if (b >= 0) ch.bodies[b].links.push_back({l, T});
  if (l->name == im.a->tip_link) {
    ch.tip_body = b;
    ch.tip_in_body = T;
  }
  for (const urdf::JointSharedPtr &j : l->child_joints) {
    urdf::LinkConstSharedPtr child = nullptr;
    for (const urdf::LinkSharedPtr &cl : l->child_links)
      if (cl->name == j->child_link_name) child = cl;
    if (!child) continue;
    Iso origin = pose_iso(j->parent_to_joint_origin_transform);
    const char *jn = j->name.c_str();
    if (j->type != urdf::Joint::FIXED && on_path(ch, j->name)) {
      if (j->type != urdf::Joint::REVOLUTE &&
          j->type != urdf::Joint::CONTINUOUS &&
          j->type != urdf::Joint::PRISMATIC)
        return fail(im, "joint '%s': expected a revolute, continuous or "
                    "prismatic joint on the chain, got a %s one", jn,
                    type_name(j->type));
      if (j->mimic)
        return fail(im, "joint '%s': expected an independent joint on the "
                    "chain, got a mimic of '%s'", jn,
                    j->mimic->joint_name.c_str());
      if (ch.bodies.size() >= FIRAS_MAX_JOINTS)
        return fail(im, "joint '%s': expected at most %d moving joints from "
                    "'%s' to '%s'", jn, FIRAS_MAX_JOINTS, im.a->base_link,
                    im.a->tip_link);
      // the joint's origin in its parent body's frame (T: the link's)
      ch.bodies.push_back(Body{j, child->name, T * origin, {}});
      TRY(walk(im, ch, child, (int)ch.bodies.size() - 1, Iso::Identity()));
      continue;
    }
    Iso motion = Iso::Identity();
    if (j->type != urdf::Joint::FIXED) TRY(locked_motion(im, ch, *j, motion));
    TRY(walk(im, ch, child, b, T * origin * motion));
  }
  return FIRAS_OK;
}

} // namespace

namespace {

int find_limits(const Import &im, const std::string &name)
{
  for (int i = 0; i < im.a->num_limits; i++)
    if (name == im.a->limits[i].name) return i;
  return -1;
}

// Type, origin, axis and limits of the chain's joint i.
firas_status_t joint_spec(Import &im, const Body &b, firas_joint_spec_t *j)
{
  const urdf::Joint &u = *b.joint;
  const char *jn = u.name.c_str();
  if (u.name.size() >= FIRAS_NAME_LEN)
    return fail(im, "joint '%s': expected a name of at most %d characters",
                jn, FIRAS_NAME_LEN - 1);
  std::snprintf(j->name, sizeof j->name, "%s", jn);
  j->type = u.type == urdf::Joint::PRISMATIC ? FIRAS_JOINT_PRISMATIC
                                             : FIRAS_JOINT_REVOLUTE;
  iso_pose(b.origin, &j->origin);
  double *a = j->axis;
  a[0] = u.axis.x, a[1] = u.axis.y, a[2] = u.axis.z;
  double norm = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(norm > 1e-9))
    return fail(im, "joint '%s': expected a non-zero axis, got [%g, %g, %g]",
                jn, a[0], a[1], a[2]);
  for (int k = 0; k < 3; k++) a[k] /= norm; // as the loader does
  const bool continuous = u.type == urdf::Joint::CONTINUOUS;
  double lo = continuous ? -INFINITY : u.limits ? u.limits->lower : NAN;
  double hi = continuous ? INFINITY : u.limits ? u.limits->upper : NAN;
  if (!continuous && !(lo < hi))
    return fail(im, "joint '%s': expected limits with lower < upper, got "
                "[%g, %g]", jn, lo, hi);
  // URDFs write pi rounded (the UR5: 3.14159265359): within 1e-9 is pi
  if (std::fabs(lo + FIRAS_PI) < 1e-9) lo = -FIRAS_PI;
  if (std::fabs(hi - FIRAS_PI) < 1e-9) hi = FIRAS_PI;
  int k = find_limits(im, u.name);
  if (k >= 0) {
    im.limits_used[k] = true;
    const scn_urdf_limits_t &l = im.a->limits[k];
    if (l.lower < lo || l.upper > hi)
    {
      char p[PATH_LEN];
      scn_path_key(p, "arm.joint_limits", jn);
      return scn_fail(im.c, p, "expected [lower, upper] inside %s's [%g, %g] "
                      "for joint '%s', got [%g, %g]", im.file.c_str(), lo, hi,
                      jn, l.lower, l.upper);
    }
    lo = l.lower, hi = l.upper;
  }
  if (continuous && k < 0)
    return fail(im, "joint '%s': expected limits within [-pi, pi] for a "
                "continuous joint (the plant's hinge stops), got none: add "
                "arm.joint_limits.%s: [lower, upper]", jn, jn);
  if (j->type == FIRAS_JOINT_REVOLUTE && (lo < -FIRAS_PI || hi > FIRAS_PI))
    return fail(im, "joint '%s': expected a revolute joint's limits within "
                "[-pi, pi] (the plant's hinge stops), got [%g, %g]: add "
                "arm.joint_limits.%s: [lower, upper]", jn, lo, hi, jn);
  j->lower = lo, j->upper = hi;
  j->effort = u.limits ? u.limits->effort : 0;
  j->velocity = u.limits ? u.limits->velocity : 0;
  if (!(j->effort > 0) || !(j->velocity > 0))
    return fail(im, "joint '%s': expected <limit> effort > 0 and velocity > 0, "
                "got effort %g, velocity %g", jn, j->effort, j->velocity);
  return FIRAS_OK;
}

// Mass, centre of mass and inertia of the body (every merged link's
// inertial rotated into the body's axes, then the parallel-axis theorem
// about the merged centre of mass).
firas_status_t mass_spec(Import &im, const Body &b, firas_joint_spec_t *j)
{
  double m = 0;
  V3 mc = V3::Zero();
  for (const auto &lt : b.links)
    if (lt.first->inertial) {
      const urdf::Inertial &in = *lt.first->inertial;
      m += in.mass;
      mc += in.mass * (lt.second * pose_iso(in.origin).translation());
    }
  if (!(m > 0))
    return fail(im, "link '%s': expected a moving link with mass > 0 (its "
                "<inertial> and those of the links fixed to it), got %g",
                b.name.c_str(), m);
  const V3 com = mc / m;
  M3 I = M3::Zero();
  for (const auto &lt : b.links) {
    if (!lt.first->inertial) continue;
    const urdf::Inertial &in = *lt.first->inertial;
    Iso F = lt.second * pose_iso(in.origin);
    M3 Il;
    Il << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz,
        in.izz;
    V3 d = F.translation() - com;
    I += F.linear() * Il * F.linear().transpose() +
         in.mass * (d.squaredNorm() * M3::Identity() - d * d.transpose());
  }
  j->mass = m;
  for (int k = 0; k < 3; k++) j->com[k] = com(k);
  double *v = j->inertia;
  v[0] = I(0, 0), v[1] = I(1, 1), v[2] = I(2, 2);
  v[3] = I(0, 1), v[4] = I(0, 2), v[5] = I(1, 2);
  j->inertia_given = 1;
  char what[FIRAS_ERR_LEN];
  std::snprintf(what, sizeof what, "%s: link '%s': ", im.file.c_str(),
                b.name.c_str());
  return scn_check_inertia(im.c, "arm.urdf", what, v);
}

} // namespace

namespace {

struct Geoms {
  std::vector<firas_geom_t> g;
  std::vector<std::unique_ptr<double, decltype(&std::free)>> meshes;
};

// One collision element of a link as a firas_geom_t (a mesh read).
firas_status_t add_geom(Import &im, const Body &b, const urdf::Collision &col,
                        const Iso &T, Geoms &out)
{
  firas_geom_t g{};
  iso_pose(T * pose_iso(col.origin), &g.pose);
  const urdf::Geometry *geo = col.geometry.get();
  const char *ln = b.name.c_str();
  if (geo == nullptr) return FIRAS_OK;
  switch (geo->type) {
  case urdf::Geometry::BOX: {
    const auto *box = static_cast<const urdf::Box *>(geo);
    g.kind = FIRAS_GEOM_BOX;
    g.size[0] = box->dim.x / 2, g.size[1] = box->dim.y / 2;
    g.size[2] = box->dim.z / 2;
    break;
  }
  case urdf::Geometry::CYLINDER: {
    const auto *cyl = static_cast<const urdf::Cylinder *>(geo);
    g.kind = FIRAS_GEOM_CYLINDER;
    g.size[0] = cyl->radius, g.size[1] = cyl->length / 2;
    break;
  }
  case urdf::Geometry::SPHERE:
    g.kind = FIRAS_GEOM_SPHERE;
    g.size[0] = static_cast<const urdf::Sphere *>(geo)->radius;
    break;
  case urdf::Geometry::MESH: {
    const auto *mesh = static_cast<const urdf::Mesh *>(geo);
    std::string why;
    std::string file = resolve(im.a, mesh->filename, im.folder, why);
    if (file.empty())
      return fail(im, "link '%s': collision mesh: %s", ln, why.c_str());
    const double scale[3] = {mesh->scale.x, mesh->scale.y, mesh->scale.z};
    double *v = nullptr;
    char err[FIRAS_ERR_LEN] = "";
    firas_status_t st =
        firas_mesh_vertices(file.c_str(), scale, &v, &g.num_vertices, err,
                            sizeof err);
    if (st == FIRAS_ERR_NOMEM) return st;
    if (st != FIRAS_OK)
      return fail(im, "link '%s': collision mesh '%s': %s", ln,
                  mesh->filename.c_str(), err);
    out.meshes.emplace_back(v, &std::free);
    g.kind = FIRAS_GEOM_MESH;
    g.vertices = v;
    break;
  }
  }
  out.g.push_back(g);
  return FIRAS_OK;
}

int find_capsule(const Import &im, const std::string &name)
{
  for (int i = 0; i < im.a->num_capsules; i++)
    if (name == im.a->capsules[i].name) return i;
  return -1;
}

// The body's capsule: arm.capsules.NAME, else the one around its merged
// collision geometry.
firas_status_t capsule_spec(Import &im, const Body &b, firas_joint_spec_t *j)
{
  int k = find_capsule(im, b.name);
  if (k >= 0) {
    const scn_urdf_capsule_t &o = im.a->capsules[k];
    im.capsule_used[k] = true;
    std::memcpy(j->start, o.start, sizeof j->start);
    std::memcpy(j->tip, o.tip, sizeof j->tip);
    j->radius = o.radius;
    return FIRAS_OK;
  }
  Geoms geoms;
  for (const auto &lt : b.links)
    for (const urdf::CollisionSharedPtr &col : lt.first->collision_array)
      if (col) TRY(add_geom(im, b, *col, lt.second, geoms));
  if (geoms.g.empty())
    return fail(im, "link '%s': expected <collision> geometry on a moving link "
                "(or on a link fixed to it), got none: add arm.capsules.%s",
                b.name.c_str(), b.name.c_str());
  firas_capsule_t cap;
  if (firas_capsule_around(geoms.g.data(), geoms.g.size(), &cap) != FIRAS_OK ||
      !(cap.radius > 0))
    return fail(im, "link '%s': expected collision geometry of positive size, "
                "got none to fit a capsule around: add arm.capsules.%s",
                b.name.c_str(), b.name.c_str());
  std::memcpy(j->start, cap.a, sizeof j->start);
  std::memcpy(j->tip, cap.b, sizeof j->tip);
  j->radius = cap.radius;
  return FIRAS_OK;
}

// A name of arm.locked_joints, .joint_limits or .capsules the chain did not
// use: a typo, never silently ignored.
firas_status_t unused(const Import &im, const char *key, const char *name,
                      const char *expected)
{
  char p[PATH_LEN], path[PATH_LEN];
  std::snprintf(path, sizeof path, "arm.%s", key);
  scn_path_key(p, path, name);
  return scn_fail(im.c, p, "expected %s of %s from '%s' to '%s', got no such "
                  "one", expected, im.file.c_str(), im.a->base_link,
                  im.a->tip_link);
}

firas_status_t import(Import &im, firas_scenario_t *s)
{
  urdf::ModelInterfaceSharedPtr model;
  TRY(parse_file(im, model));
  Chain ch;
  TRY(find_path(im, *model, ch));
  TRY(walk(im, ch, ch.path.front(), -1, Iso::Identity()));
  if (ch.bodies.empty() || ch.tip_body < 0)
    return fail(im, "expected a moving joint between '%s' and '%s', got none",
                im.a->base_link, im.a->tip_link);
  s->num_joints = (int)ch.bodies.size();
  for (size_t i = 0; i < ch.bodies.size(); i++) {
    firas_joint_spec_t *j = &s->joints[i];
    TRY(joint_spec(im, ch.bodies[i], j));
    TRY(mass_spec(im, ch.bodies[i], j));
    TRY(capsule_spec(im, ch.bodies[i], j));
  }
  V3 tool = ch.tip_in_body * V3(im.a->tool[0], im.a->tool[1], im.a->tool[2]);
  for (int k = 0; k < 3; k++) s->tool[k] = tool(k);
  const scn_urdf_arm_t *a = im.a;
  for (int i = 0; i < a->num_locks; i++)
    if (!im.lock_used[i])
      return unused(im, "locked_joints", a->locks[i].name,
                        "a joint hanging off the chain");
  for (int i = 0; i < a->num_limits; i++)
    if (!im.limits_used[i])
      return unused(im, "joint_limits", a->limits[i].name,
                        "a moving joint of the chain");
  for (int i = 0; i < a->num_capsules; i++)
    if (!im.capsule_used[i])
      return unused(im, "capsules", a->capsules[i].name,
                        "a moving link of the chain (a link fixed to one "
                        "takes that one's capsule)");
  return FIRAS_OK;
}

} // namespace

extern "C" firas_status_t scn_urdf_import(const ctx_t *c,
                                          const scn_urdf_arm_t *a,
                                          firas_scenario_t *s)
{
  try {
    Import im{c, a, a->urdf, ".", {}, {}, {}};
    im.lock_used.assign(a->num_locks, false);
    im.limits_used.assign(a->num_limits, false);
    im.capsule_used.assign(a->num_capsules, false);
    return import(im, s);
  } catch (const std::bad_alloc &) {
    scn_fail(c, "arm.urdf", "out of memory");
    return FIRAS_ERR_NOMEM;
  }
}
