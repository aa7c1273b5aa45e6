/* lrv_heap_guard.c - the --wrap allocator counters; see lrv_heap_guard.h. */
#include "lrv_heap_guard.h"

#include <stddef.h>

void *__real_malloc(size_t n);
void *__real_calloc(size_t n, size_t m);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t n, size_t m);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);

static int guard_armed;
static unsigned guard_calls;

void lrv_heap_guard_arm(void) { guard_calls = 0; guard_armed = 1; }
unsigned lrv_heap_guard_count(void) { return guard_calls; }

unsigned lrv_heap_guard_disarm(void)
{
    guard_armed = 0;
    return guard_calls;
}

static void note(void) { if (guard_armed) guard_calls++; }

void *__wrap_malloc(size_t n) { note(); return __real_malloc(n); }
void *__wrap_calloc(size_t n, size_t m) { note(); return __real_calloc(n, m); }
void *__wrap_realloc(void *p, size_t n) { note(); return __real_realloc(p, n); }
void __wrap_free(void *p) { note(); __real_free(p); }
