/* lrv_heap_guard.h - catch heap use by flight code after init.
 *
 * Test binaries are linked with -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,
 * --wrap=free, so every allocator call made from lrv's own objects (flight
 * libraries, platform libraries and the test itself) goes through the
 * counters here.  Allocations inside shared libraries (libc, cmocka, zstd)
 * are not wrapped and not counted.  A test arms the guard after init, runs
 * the steps that must not allocate, and disarms it to get the count:
 *
 *     lrv_heap_guard_arm();
 *     step(&s, &in, &out);
 *     assert_int_equal(lrv_heap_guard_disarm(), 0);
 */
#ifndef LRV_HEAP_GUARD_H
#define LRV_HEAP_GUARD_H

#include <stddef.h>

void lrv_heap_guard_arm(void);
/* Stops counting; returns the allocator calls seen since lrv_heap_guard_arm(). */
unsigned lrv_heap_guard_disarm(void);
/* Allocator calls seen while armed, without disarming. */
unsigned lrv_heap_guard_count(void);

#endif
