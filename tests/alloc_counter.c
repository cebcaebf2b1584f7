/* Counts every allocation made by the code linked into a test binary that
 * is linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc (see
 * FIRAS_WRAP_ALLOC in tests/model/model.cmake): the "no allocation per tick"
 * tests compare the count before and after. */
#include <stddef.h>

long alloc_counter;
void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);

void *__wrap_malloc(size_t size)
{
  alloc_counter++;
  return __real_malloc(size);
}
void *__wrap_calloc(size_t n, size_t size)
{
  alloc_counter++;
  return __real_calloc(n, size);
}
void *__wrap_realloc(void *p, size_t size)
{
  alloc_counter++;
  return __real_realloc(p, size);
}
