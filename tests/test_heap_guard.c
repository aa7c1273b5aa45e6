/* test_heap_guard.c - the heap guard sees allocator calls made by lrv's
 * objects: the test's own and those inside lrv's static libraries. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log/lrv_log.h"
#include "lrv_heap_guard.h"

/* Through a volatile pointer so the compiler cannot elide the calls. */
static void *(*volatile do_malloc)(size_t) = malloc;
static void (*volatile do_free)(void *) = free;

static void test_heap_guard_counts_allocations(void **state)
{
    void *p, *q;
    (void)state;
    lrv_heap_guard_arm();
    p = do_malloc(32);
    q = calloc(4, 8);
    q = realloc(q, 64);
    do_free(p);
    free(q);
    assert_int_equal(lrv_heap_guard_disarm(), 5);
    /* Disarmed: not counted. */
    p = do_malloc(8);
    do_free(p);
    assert_int_equal(lrv_heap_guard_count(), 5);
}

/* The wrap reaches into lrv's static libraries, not only the test's own
 * object: the log writer (liblrv_platform.a) allocates its three buffers at
 * open and frees them at close, and the guard must see all six calls.  A
 * test binary linked without the --wrap flags, or a guard that only counted
 * its own translation unit, fails here; the flight suites' "no allocation
 * in the step" checks rest on this. */
static void test_heap_guard_sees_library_allocations(void **state)
{
    lrv_log_writer_t w;
    lrv_log_header_t hdr;
    FILE *f = tmpfile();
    (void)state;
    assert_non_null(f);
    memset(&hdr, 0, sizeof hdr);
    lrv_log_default_rig(&hdr);
    lrv_heap_guard_arm();
    assert_int_equal(lrv_log_writer_open_stream(&w, f, &hdr, NULL), LRV_OK);
    assert_int_equal(lrv_heap_guard_count(), 3);
    assert_int_equal(lrv_log_writer_close(&w), LRV_OK);
    assert_int_equal(lrv_heap_guard_disarm(), 6);
    fclose(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heap_guard_counts_allocations),
        cmocka_unit_test(test_heap_guard_sees_library_allocations),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
