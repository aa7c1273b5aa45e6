/* test_crc32.c - k_crc32_u8 against zlib's crc32 and a bitwise reference,
 * and lrv_status_str.
 *
 * Golden values were computed with Python's zlib.crc32.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "k_crc32_u8.h"
#include "lrv_status.h"

#define BIG_LEN ((size_t)1 << 20)

/* 1 MiB pattern: byte i = ((i * 2654435761) mod 2^32) >> 24 xor (i mod 256).
 * Python: bytes((((i*2654435761) & 0xffffffff) >> 24) ^ (i & 0xff)
 *               for i in range(1 << 20)) */
#define BIG_CRC   0xb66189ecu
/* zlib.crc32(bytes(1 << 20)), one MiB of zero bytes */
#define ZERO_CRC  0xa738ea1cu

static uint8_t big[BIG_LEN];

static void fill_big(void)
{
    size_t i;
    for (i = 0; i < BIG_LEN; i++)
        big[i] = (uint8_t)((((uint32_t)i * 2654435761u) >> 24) ^ (uint32_t)(i & 0xffu));
}

/* Bit-at-a-time CRC-32, no table: an independent model of the kernel. */
static uint32_t ref_crc32(uint32_t crc, const uint8_t *p, size_t n)
{
    uint32_t c = ~crc;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        c ^= p[i];
        for (k = 0; k < 8; k++)
            c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

static uint32_t crc_str(const char *s)
{
    return k_crc32_u8(0, (const uint8_t *)s, strlen(s));
}

static void test_crc32_check_value(void **state)
{
    (void)state;
    assert_int_equal(crc_str("123456789"), 0xcbf43926u);
}

static void test_crc32_golden_strings(void **state)
{
    static const uint8_t zero1[1] = { 0x00 }, ff1[1] = { 0xff };
    static const uint8_t zero4[4] = { 0, 0, 0, 0 }, ff4[4] = { 0xff, 0xff, 0xff, 0xff };
    (void)state;
    assert_int_equal(crc_str(""), 0u);
    assert_int_equal(k_crc32_u8(0, zero1, 1), 0xd202ef8du);
    assert_int_equal(k_crc32_u8(0, ff1, 1), 0xff000000u);
    assert_int_equal(k_crc32_u8(0, zero4, 4), 0x2144df1cu);
    assert_int_equal(k_crc32_u8(0, ff4, 4), 0xffffffffu);
    assert_int_equal(crc_str("a"), 0xe8b7be43u);
    assert_int_equal(crc_str("The quick brown fox jumps over the lazy dog"), 0x414fa339u);
}

static void test_crc32_empty(void **state)
{
    static const uint8_t one[1] = { 0x5a };
    (void)state;
    assert_int_equal(k_crc32_u8(0, one, 0), 0u);
    /* an empty buffer continues a running CRC unchanged */
    assert_int_equal(k_crc32_u8(0xcbf43926u, one, 0), 0xcbf43926u);
    assert_int_equal(k_crc32_u8(0xffffffffu, one, 0), 0xffffffffu);
}

static void test_crc32_null_data(void **state)
{
    (void)state;
    assert_int_equal(k_crc32_u8(0, NULL, 0), 0u);
    assert_int_equal(k_crc32_u8(0, NULL, 10), 0u);
    assert_int_equal(k_crc32_u8(0x12345678u, NULL, 10), 0x12345678u);
    assert_int_equal(k_crc32_u8(0xffffffffu, NULL, (size_t)-1), 0xffffffffu);
    /* in the middle of a chain */
    assert_int_equal(k_crc32_u8(k_crc32_u8(crc_str("1234"), NULL, 5),
                                (const uint8_t *)"56789", 5), 0xcbf43926u);
}

/* Every table entry: the CRC of each single byte against the bitwise model,
 * and all 256 bytes in a row against zlib. */
static void test_crc32_every_byte(void **state)
{
    uint8_t all[256];
    unsigned b;
    (void)state;
    for (b = 0; b < 256; b++) {
        uint8_t one = (uint8_t)b;
        uint32_t got = k_crc32_u8(0, &one, 1), want = ref_crc32(0, &one, 1);
        if (got != want)
            fail_msg("byte 0x%02x: 0x%08x, want 0x%08x", b, (unsigned)got, (unsigned)want);
        all[b] = (uint8_t)b;
    }
    assert_int_equal(k_crc32_u8(0, all, sizeof all), 0x29058c73u);
}

static void test_crc32_one_mib(void **state)
{
    (void)state;
    fill_big();
    assert_int_equal(big[1], 0x9f);                 /* the pattern is the one hashed */
    assert_int_equal(big[15], 0x4a);
    assert_int_equal(k_crc32_u8(0, big, BIG_LEN), BIG_CRC);
    memset(big, 0, BIG_LEN);
    assert_int_equal(k_crc32_u8(0, big, BIG_LEN), ZERO_CRC);
}

static void test_crc32_chaining(void **state)
{
    static const size_t cuts[] = {
        0, 1, 2, 3, 4, 255, 256, 4095, 4096, 65537, BIG_LEN / 2, BIG_LEN - 1, BIG_LEN,
    };
    size_t i;
    uint32_t c;
    (void)state;
    fill_big();
    for (i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        size_t k = cuts[i];
        c = k_crc32_u8(k_crc32_u8(0, big, k), big + k, BIG_LEN - k);
        if (c != BIG_CRC)
            fail_msg("split at %zu: 0x%08x, want 0x%08x", k, (unsigned)c, BIG_CRC);
    }
    /* three pieces, and one byte at a time over a short string */
    c = k_crc32_u8(0, big, 1000);
    c = k_crc32_u8(c, big + 1000, 300000);
    c = k_crc32_u8(c, big + 301000, BIG_LEN - 301000);
    assert_int_equal(c, BIG_CRC);
    for (c = 0, i = 0; i < 9; i++)
        c = k_crc32_u8(c, (const uint8_t *)"123456789" + i, 1);
    assert_int_equal(c, 0xcbf43926u);
}

/* Random buffers and start values against the bitwise model (xorshift32). */
static void test_crc32_random_vs_bitwise(void **state)
{
    uint8_t buf[300];
    uint32_t s = 0x1234567u;
    int iter;
    (void)state;
    for (iter = 0; iter < 400; iter++) {
        size_t n, i;
        uint32_t init, got, want;
        s ^= s << 13; s ^= s >> 17; s ^= s << 5;
        n = s % (sizeof buf + 1u);
        init = (iter & 1) ? s : 0u;
        for (i = 0; i < n; i++) {
            s ^= s << 13; s ^= s >> 17; s ^= s << 5;
            buf[i] = (uint8_t)(s >> 11);
        }
        got = k_crc32_u8(init, buf, n);
        want = ref_crc32(init, buf, n);
        if (got != want)
            fail_msg("iter %d, len %zu: 0x%08x, want 0x%08x", iter, n,
                     (unsigned)got, (unsigned)want);
    }
}

/* ---- lrv_status_str --------------------------------------------------------- */

static const lrv_status_t all_status[] = {
    LRV_END, LRV_OK, LRV_ERR_ARG, LRV_ERR_SIZE, LRV_ERR_RANGE, LRV_ERR_STATE,
    LRV_ERR_IO, LRV_ERR_FORMAT, LRV_ERR_VERSION, LRV_ERR_CRC, LRV_ERR_TRUNCATED,
    LRV_ERR_UNKNOWN_TYPE, LRV_ERR_CODEC, LRV_ERR_TIMEOUT, LRV_ERR_NOT_FOUND, LRV_ERR_UNSUPPORTED,
};
#define N_STATUS (sizeof all_status / sizeof all_status[0])

static void test_status_str_distinct(void **state)
{
    size_t i, j;
    (void)state;
    for (i = 0; i < N_STATUS; i++) {
        const char *s = lrv_status_str(all_status[i]);
        assert_non_null(s);
        if (s[0] == '\0')
            fail_msg("status %d has an empty name", (int)all_status[i]);
        if (strcmp(s, "unknown status") == 0)
            fail_msg("status %d has no name of its own", (int)all_status[i]);
        for (j = 0; j < i; j++)
            if (strcmp(s, lrv_status_str(all_status[j])) == 0)
                fail_msg("statuses %d and %d share the name \"%s\"",
                         (int)all_status[i], (int)all_status[j], s);
    }
}

static void test_status_str_names(void **state)
{
    (void)state;
    assert_string_equal(lrv_status_str(LRV_OK), "ok");
    assert_string_equal(lrv_status_str(LRV_ERR_CRC), "crc mismatch");
}

static void test_status_values(void **state)
{
    size_t i;
    (void)state;
    assert_int_equal(LRV_OK, 0);
    assert_true(LRV_END > 0);
    for (i = 2; i < N_STATUS; i++)              /* every error is negative */
        if ((int)all_status[i] >= 0)
            fail_msg("error status %d is not negative", (int)all_status[i]);
}

static void test_status_str_unknown(void **state)
{
    static const int bad[] = { 2, 3, 42, 1000, -15, -16, -100, -1000, INT32_MIN + 1 };
    size_t i;
    int v;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++)
        assert_string_equal(lrv_status_str((lrv_status_t)bad[i]), "unknown status");
    /* around the enum: every value not in the list is unknown */
    for (v = -64; v <= 64; v++) {
        int known = 0;
        for (i = 0; i < N_STATUS; i++)
            known |= (int)all_status[i] == v;
        if (!known && strcmp(lrv_status_str((lrv_status_t)v), "unknown status") != 0)
            fail_msg("value %d is not a status but is named \"%s\"", v,
                     lrv_status_str((lrv_status_t)v));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crc32_check_value),
        cmocka_unit_test(test_crc32_golden_strings),
        cmocka_unit_test(test_crc32_empty),
        cmocka_unit_test(test_crc32_null_data),
        cmocka_unit_test(test_crc32_every_byte),
        cmocka_unit_test(test_crc32_one_mib),
        cmocka_unit_test(test_crc32_chaining),
        cmocka_unit_test(test_crc32_random_vs_bitwise),
        cmocka_unit_test(test_status_str_distinct),
        cmocka_unit_test(test_status_str_names),
        cmocka_unit_test(test_status_values),
        cmocka_unit_test(test_status_str_unknown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
