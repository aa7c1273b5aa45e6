/* test_heap_guard.c - the heap guard sees allocator calls made by lrv's
 * objects, and flight kernels make none. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "k_crc32_u8.h"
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

static void test_heap_guard_kernels_do_not_allocate(void **state)
{
    static uint8_t buf[4096];
    (void)state;
    memset(buf, 0x5a, sizeof buf);
    lrv_heap_guard_arm();
    assert_true(k_crc32_u8(0, buf, sizeof buf) != 0);
    assert_int_equal(lrv_heap_guard_disarm(), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heap_guard_counts_allocations),
        cmocka_unit_test(test_heap_guard_kernels_do_not_allocate),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
