// Meshes (world.h: firas_primitive_mesh, firas_envelope_mesh,
// firas_object_mesh): std::vector inside a try block, handed back as
// malloc'd arrays (freed by firas_mesh_free).
#include "world_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace firas_world {

// ---- meshes ---------------------------------------------------------------

struct MeshBuf {
  std::vector<double> v;
  std::vector<int> t;
  int add(const Vec3 &p)
  {
    v.push_back(p[0]);
    v.push_back(p[1]);
    v.push_back(p[2]);
    return (int)(v.size() / 3 - 1);
  }
  void tri(int a, int b, int c)
  {
    if (a == b || b == c || a == c) return;
    t.push_back(a);
    t.push_back(b);
    t.push_back(c);
  }
};

// A closed cube-lattice surface (N x N quads per face, seams shared): map
// takes a point of the cube [-1, 1]^3 surface to the surface point (local).
template <class Map>
void cube_surface(int N, Map &&map, MeshBuf &m)
{
  std::vector<int> idx((size_t)(N + 1) * (N + 1) * (N + 1), -1);
  auto vid = [&](int i, int j, int k) {
    int &id = idx[((size_t)i * (N + 1) + j) * (N + 1) + k];
    if (id < 0) id = m.add(map(Vec3(2.0 * i / N - 1, 2.0 * j / N - 1, 2.0 * k / N - 1)));
    return id;
  };
  for (int ax = 0; ax < 3; ax++)
    for (int side = 0; side < 2; side++) {
      int u = (ax + 1) % 3, w = (ax + 2) % 3;
      for (int a = 0; a < N; a++)
        for (int b = 0; b < N; b++) {
          int c[4][3];
          int uv[4][2] = {{a, b}, {a + 1, b}, {a + 1, b + 1}, {a, b + 1}};
          for (int q = 0; q < 4; q++) {
            c[q][ax] = side ? 0 : N;
            c[q][u] = uv[q][0];
            c[q][w] = uv[q][1];
          }
          int id[4];
          for (int q = 0; q < 4; q++) id[q] = vid(c[q][0], c[q][1], c[q][2]);
          if (side == 0) { // outward +ax: (u, w) order is counter-clockwise
            m.tri(id[0], id[1], id[2]);
            m.tri(id[0], id[2], id[3]);
          } else {
            m.tri(id[0], id[2], id[1]);
            m.tri(id[0], id[3], id[2]);
          }
        }
    }
}

// Equal-angle warp of a cube point, normalised to a direction.
Vec3 cube_dir(const Vec3 &c)
{
  Vec3 w(std::tan(kPi / 4 * c[0]), std::tan(kPi / 4 * c[1]), std::tan(kPi / 4 * c[2]));
  return w.normalized();
}

// A surface of revolution about z from a meridian profile (r_k, z_k) going
// from the top (r = 0 there: a single pole vertex) to the bottom pole.
void revolution(const std::vector<double> &pr, const std::vector<double> &pz, int M,
                MeshBuf &m)
{
  size_t K = pr.size();
  std::vector<int> first(K);
  for (size_t k = 0; k < K; k++) {
    if (pr[k] == 0) {
      first[k] = m.add(Vec3(0, 0, pz[k]));
    } else {
      first[k] = -1;
      for (int j = 0; j < M; j++) {
        double ph = 2 * kPi * j / M;
        int id = m.add(Vec3(pr[k] * std::cos(ph), pr[k] * std::sin(ph), pz[k]));
        if (j == 0) first[k] = id;
      }
    }
  }
  auto at = [&](size_t k, int j) { return pr[k] == 0 ? first[k] : first[k] + (j % M); };
  for (size_t k = 0; k + 1 < K; k++)
    for (int j = 0; j < M; j++) {
      int A = at(k, j), B = at(k + 1, j), C = at(k + 1, j + 1), D = at(k, j + 1);
      m.tri(A, B, C);
      m.tri(A, C, D);
    }
}

int lattice_n(int resolution) { return std::max(2, resolution / 4); }

// True surface in the primitive frame.
void true_mesh_local(const firas_primitive_t *p, int res, MeshBuf &m)
{
  const double *sz = p->size;
  int N = lattice_n(res);
  switch (p->type) {
  case FIRAS_PRIM_BOX:
    cube_surface(N, [&](const Vec3 &c) { return Vec3(c[0] * sz[0], c[1] * sz[1], c[2] * sz[2]); }, m);
    break;
  case FIRAS_PRIM_CYLINDER:
  case FIRAS_PRIM_CONE: {
    double R = sz[0], h = sz[1];
    int nr = std::max(1, res / 8);
    double seg = 2 * kPi * R / res; // arc length of one segment
    std::vector<double> pr, pz;
    if (p->type == FIRAS_PRIM_CYLINDER) {
      int nz = std::max(1, std::min(4 * res, (int)std::ceil(2 * h / seg)));
      for (int k = 0; k <= nr; k++) { pr.push_back(R * k / nr); pz.push_back(h); }
      for (int k = 1; k <= nz; k++) { pr.push_back(R); pz.push_back(h - 2 * h * k / nz); }
    } else {
      int ns = std::max(1, std::min(4 * res, (int)std::ceil(std::hypot(R, 2 * h) / seg)));
      for (int k = 0; k <= ns; k++) {
        pr.push_back(k == ns ? R : R * k / ns);
        pz.push_back(k == ns ? -h : h - 2 * h * k / ns);
      }
    }
    for (int k = 1; k <= nr; k++) { pr.push_back(R * (nr - k) / nr); pz.push_back(-h); }
    revolution(pr, pz, res, m);
    break;
  }
  default: {
    SQ q = true_sq(p);
    cube_surface(N, [&](const Vec3 &c) {
      Vec3 w = cube_dir(c);
      return Vec3(sq_radial(q, w, 1.0) * w);
    }, m);
    break;
  }
  }
}

firas_status_t export_mesh(const firas_primitive_t *p, MeshBuf &m, firas_mesh_t *out)
{
  if (p) { // local -> world
    Mat3 R = rot(p);
    Vec3 t = Eigen::Map<const Vec3>(p->p);
    for (size_t i = 0; i < m.v.size(); i += 3) {
      Vec3 w = R * Vec3(m.v[i], m.v[i + 1], m.v[i + 2]) + t;
      m.v[i] = w[0];
      m.v[i + 1] = w[1];
      m.v[i + 2] = w[2];
    }
  }
  size_t nv = m.v.size() / 3, nt = m.t.size() / 3;
  double *v = (double *)std::malloc(std::max<size_t>(1, m.v.size()) * sizeof(double));
  int *t = (int *)std::malloc(std::max<size_t>(1, m.t.size()) * sizeof(int));
  if (!v || !t) {
    std::free(v);
    std::free(t);
    return FIRAS_ERR_NOMEM;
  }
  if (!m.v.empty()) std::memcpy(v, m.v.data(), m.v.size() * sizeof(double));
  if (!m.t.empty()) std::memcpy(t, m.t.data(), m.t.size() * sizeof(int));
  out->num_vertices = (int)nv;
  out->vertices = v;
  out->num_triangles = (int)nt;
  out->triangles = t;
  return FIRAS_OK;
}

bool valid_res(int r) { return r >= 8 && r <= 512; }

} // namespace firas_world

using namespace firas_world;

extern "C" {

firas_status_t firas_primitive_mesh(const firas_primitive_t *prim, int resolution, firas_mesh_t *out)
{
  if (!out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (!prim || !valid_res(resolution)) return FIRAS_ERR_INVALID_ARG;
  try {
    MeshBuf m;
    true_mesh_local(prim, resolution, m);
    return export_mesh(prim, m, out);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
}

firas_status_t firas_envelope_mesh(const firas_primitive_t *prim, double level, int resolution,
                                   firas_mesh_t *out)
{
  if (!out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (!prim || !valid_res(resolution) || !std::isfinite(level) || !(level > -1))
    return FIRAS_ERR_INVALID_ARG;
  try {
    MeshBuf m;
    SQ q = envelope_sq(prim);
    Vec3 o = Eigen::Map<const Vec3>(prim->offset);
    cube_surface(lattice_n(resolution), [&](const Vec3 &c) {
      Vec3 w = cube_dir(c);
      return Vec3(o + sq_radial(q, w, 1 + level) * w);
    }, m);
    return export_mesh(prim, m, out);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
}

firas_status_t firas_object_mesh(const firas_object_t *obj, int resolution, firas_mesh_t *out)
{
  if (!out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (!obj || !valid_res(resolution) || obj->num_primitives < 1 ||
      obj->num_primitives > FIRAS_MAX_OBJECT_PRIMS || obj->num_voids < 0 ||
      obj->num_voids > FIRAS_MAX_OBJECT_PRIMS)
    return FIRAS_ERR_INVALID_ARG;
  constexpr double eps = 1e-9; // m: a face flush with another surface is dropped
  try {
    MeshBuf all;
    int np = obj->num_primitives, nv = obj->num_voids;
    for (int s = 0; s < np + nv; s++) {
      bool is_void = s >= np;
      const firas_primitive_t *p = is_void ? &obj->voids[s - np] : &obj->primitives[s];
      MeshBuf m;
      true_mesh_local(p, resolution, m);
      Mat3 R = rot(p);
      Vec3 t = Eigen::Map<const Vec3>(p->p);
      std::vector<int> remap(m.v.size() / 3, -1);
      for (size_t k = 0; k < m.t.size(); k += 3) {
        Vec3 c = Vec3::Zero();
        for (int a = 0; a < 3; a++) {
          int vi = m.t[k + a];
          c += R * Vec3(m.v[3 * vi], m.v[3 * vi + 1], m.v[3 * vi + 2]) + t;
        }
        c /= 3;
        bool keep;
        if (!is_void) {
          // outside every void, not inside another primitive
          keep = true;
          for (int j = 0; j < nv && keep; j++)
            keep = firas_primitive_distance(&obj->voids[j], c.data(), nullptr) > eps;
          for (int i = 0; i < np && keep; i++)
            if (i != s) keep = firas_primitive_distance(&obj->primitives[i], c.data(), nullptr) >= -eps;
        } else {
          // inside the material: inside some primitive, not inside another void
          keep = false;
          for (int i = 0; i < np && !keep; i++)
            keep = firas_primitive_distance(&obj->primitives[i], c.data(), nullptr) < -eps;
          for (int j = 0; j < nv && keep; j++)
            if (j != s - np) keep = firas_primitive_distance(&obj->voids[j], c.data(), nullptr) >= -eps;
        }
        if (!keep) continue;
        int id[3];
        for (int a = 0; a < 3; a++) {
          int vi = m.t[k + a];
          if (remap[vi] < 0)
            remap[vi] = all.add(R * Vec3(m.v[3 * vi], m.v[3 * vi + 1], m.v[3 * vi + 2]) + t);
          id[a] = remap[vi];
        }
        if (is_void)
          all.tri(id[0], id[2], id[1]); // turned inward: a cavity
        else
          all.tri(id[0], id[1], id[2]);
      }
    }
    return export_mesh(nullptr, all, out);
  } catch (...) {
    return FIRAS_ERR_NOMEM;
  }
}

void firas_mesh_free(firas_mesh_t *mesh)
{
  if (!mesh) return;
  std::free(mesh->vertices);
  std::free(mesh->triangles);
  std::memset(mesh, 0, sizeof *mesh);
}

} // extern "C"
