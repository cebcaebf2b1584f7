// The environment behind include/firas/world.h: building primitives (their
// frame, size and envelope) and objects with voids (their influence
// levels). The rest of the world model, by operation, is listed in
// world_internal.hpp; docs/world.md gives every formula.
//
// Everything except the mesh builders is allocation-free and exception-free
// (Eigen fixed-size types only).
#include "world_internal.hpp"

#include <cmath>
#include <cstring>

#include "firas/model.h"

using namespace firas_world;

extern "C" {

firas_status_t firas_primitive_init(const firas_prim_spec_t *spec, firas_primitive_t *out)
{
  if (!spec || !out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (spec->type < FIRAS_PRIM_BOX || spec->type > FIRAS_PRIM_SUPERQUADRIC) return FIRAS_ERR_INVALID_ARG;
  if (!finite3(spec->pose.xyz) || !finite3(spec->pose.rpy) || !valid_size(spec)) return FIRAS_ERR_INVALID_ARG;
  if (spec->type == FIRAS_PRIM_SUPERQUADRIC)
    for (int i = 0; i < 3; i++)
      if (!std::isfinite(spec->exponents[i]) || !(spec->exponents[i] >= 2)) return FIRAS_ERR_INVALID_ARG;
  out->type = spec->type;
  firas_rpy_to_matrix(spec->pose.rpy, out->R);
  for (int i = 0; i < 3; i++) {
    out->p[i] = spec->pose.xyz[i];
    out->size[i] = spec->size[i];
  }
  set_envelope(spec, out);
  return FIRAS_OK;
}

firas_status_t firas_object_init(const firas_object_spec_t *spec, firas_object_t *out)
{
  if (!spec || !out) return FIRAS_ERR_INVALID_ARG;
  std::memset(out, 0, sizeof *out);
  if (spec->num_primitives < 1 || spec->num_primitives > FIRAS_MAX_OBJECT_PRIMS ||
      spec->num_voids < 0 || spec->num_voids > FIRAS_MAX_OBJECT_PRIMS ||
      !std::isfinite(spec->eta) || !(spec->eta > 0) || !std::isfinite(spec->influence) ||
      !(spec->influence > 0) ||
      (spec->contact != FIRAS_CONTACT_PHYSICAL && spec->contact != FIRAS_CONTACT_SENSED))
    return FIRAS_ERR_INVALID_ARG;
  for (int i = 0; i < spec->num_primitives; i++) {
    firas_status_t st = firas_primitive_init(&spec->primitives[i], &out->primitives[i]);
    if (st != FIRAS_OK) return st;
    out->f0[i] = f0_outer(&out->primitives[i], spec->influence);
    if (std::isnan(out->f0[i])) return FIRAS_ERR_INVALID_ARG;
  }
  for (int j = 0; j < spec->num_voids; j++) {
    firas_status_t st = firas_primitive_init(&spec->voids[j], &out->voids[j]);
    if (st != FIRAS_OK) return st;
    make_inner(&out->voids[j]);
    out->f0_void[j] = f0_inner(&out->voids[j], spec->influence);
    if (std::isnan(out->f0_void[j])) return FIRAS_ERR_INVALID_ARG;
  }
  out->num_primitives = spec->num_primitives;
  out->num_voids = spec->num_voids;
  out->eta = spec->eta;
  out->influence = spec->influence;
  out->contact = spec->contact;
  return FIRAS_OK;
}

} // extern "C"
