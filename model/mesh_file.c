/*
 * A mesh file's vertices through assimp (capsule.h: firas_mesh_vertices).
 * Every vertex of every mesh of the scene, placed by the scene's node
 * transforms (aiProcess_PreTransformVertices) and kept as read (an STL's
 * three per triangle, shared ones repeated). A COLLADA file's unit is
 * applied, its up axis is not: URDF places a mesh's own coordinates in the
 * link frame, as ROS tools read them.
 */
#include <assimp/cimport.h>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "firas/capsule.h"

static firas_status_t io_error(char *err, size_t len, const char *file, const char *why)
{
  if (err != NULL && len > 0) snprintf(err, len, "%s: %s", file, why);
  return FIRAS_ERR_IO;
}

static int scale_ok(const double s[3])
{
  for (int k = 0; k < 3; ++k)
    if (!(isfinite(s[k]) && s[k] > 0)) return 0;
  return 1;
}

static const struct aiScene *import(const char *file)
{
  struct aiPropertyStore *props = aiCreatePropertyStore();
  aiSetImportPropertyInteger(props, AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, 1);
  const struct aiScene *scene = aiImportFileExWithProperties(
      file, aiProcess_PreTransformVertices, NULL, props);
  aiReleasePropertyStore(props);
  return scene;
}

firas_status_t firas_mesh_vertices(const char *file, const double scale[3],
                                   double **vertices, size_t *num, char *err,
                                   size_t err_len)
{
  if (file == NULL || scale == NULL || vertices == NULL || num == NULL || !scale_ok(scale))
    return FIRAS_ERR_INVALID_ARG;
  *vertices = NULL;
  *num = 0;
  const struct aiScene *scene = import(file);
  if (scene == NULL) return io_error(err, err_len, file, aiGetErrorString());
  size_t n = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) n += scene->mMeshes[m]->mNumVertices;
  if (n == 0) {
    aiReleaseImport(scene);
    return io_error(err, err_len, file, "no vertex in the mesh");
  }
  double *v = malloc(3 * n * sizeof *v);
  if (v == NULL) {
    aiReleaseImport(scene);
    return FIRAS_ERR_NOMEM;
  }
  size_t i = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const struct aiMesh *mesh = scene->mMeshes[m];
    for (unsigned k = 0; k < mesh->mNumVertices; ++k, ++i) {
      v[3 * i] = scale[0] * mesh->mVertices[k].x;
      v[3 * i + 1] = scale[1] * mesh->mVertices[k].y;
      v[3 * i + 2] = scale[2] * mesh->mVertices[k].z;
    }
  }
  aiReleaseImport(scene);
  *vertices = v;
  *num = n;
  return FIRAS_OK;
}
