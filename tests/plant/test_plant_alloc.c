/*
 * Counts every malloc/calloc/realloc of the whole process, shared libraries
 * included (ODE, its trimesh collider, libstdc++'s operator new): a
 * definition of malloc in the executable takes precedence over libc's for
 * every library, and forwards to glibc's own entry points. Linked into
 * test_plant_unit for its "no allocation in a step" test.
 */
#include <stddef.h>

long plant_alloc_count;

void *__libc_malloc(size_t size);
void *__libc_calloc(size_t n, size_t size);
void *__libc_realloc(void *p, size_t size);
void __libc_free(void *p);

void *malloc(size_t size);
void *calloc(size_t n, size_t size);
void *realloc(void *p, size_t size);
void free(void *p);

void *malloc(size_t size)
{
  __atomic_add_fetch(&plant_alloc_count, 1, __ATOMIC_RELAXED);
  return __libc_malloc(size);
}
void *calloc(size_t n, size_t size)
{
  __atomic_add_fetch(&plant_alloc_count, 1, __ATOMIC_RELAXED);
  return __libc_calloc(n, size);
}
void *realloc(void *p, size_t size)
{
  __atomic_add_fetch(&plant_alloc_count, 1, __ATOMIC_RELAXED);
  return __libc_realloc(p, size);
}
void free(void *p) { __libc_free(p); }
