/* Integer trigonometry: exact at the axes, within one unit elsewhere. */
#include "tl_check.h"
#include "tl_internal.h"

START_TEST(test_sin_cos_axes)
{
    ck_assert_int_eq(tl_sin_q16(0), 0);
    ck_assert_int_eq(tl_sin_q16(16384), 65536);
    ck_assert_int_eq(tl_sin_q16(32768), 0);
    ck_assert_int_eq(tl_sin_q16(49152), -65536);
    ck_assert_int_eq(tl_cos_q16(0), 65536);
    ck_assert_int_eq(tl_cos_q16(32768), -65536);
    /* sin 30 degrees = 0.5 (binary angle 5461.33: take 5461, sin = 0.49998) */
    ck_assert_int_le(abs(tl_sin_q16(5461) - 32767), 1);
    /* sin 45 degrees = 0.70711 -> 46341 */
    ck_assert_int_le(abs(tl_sin_q16(8192) - 46341), 1);
}
END_TEST

START_TEST(test_sin_symmetry)
{
    uint32_t a;
    for (a = 0; a < 65536u; a += 7u) {
        int32_t s = tl_sin_q16((uint16_t)a), c = tl_cos_q16((uint16_t)a);
        int64_t norm = (int64_t)s * s + (int64_t)c * c; /* ~ 2^32 */
        ck_assert_int_eq(tl_sin_q16((uint16_t)(65536u - a)), a == 0 ? 0 : -s);
        ck_assert_int_le(llabs(norm - (1LL << 32)), 1LL << 18);
    }
}
END_TEST

static int tl_angle_error(uint16_t a, uint32_t b)
{
    return abs((int)(int16_t)(uint16_t)(a - b));
}

START_TEST(test_atan2)
{
    ck_assert_uint_eq(tl_atan2(0, 0), 0);
    ck_assert_int_le(tl_angle_error(tl_atan2(0, 1000), 0), 2);
    ck_assert_int_le(tl_angle_error(tl_atan2(1000, 0), 16384), 2);
    ck_assert_int_le(tl_angle_error(tl_atan2(0, -1000), 32768), 2);
    ck_assert_int_le(tl_angle_error(tl_atan2(-1000, 0), 49152), 2);
    ck_assert_int_le(tl_angle_error(tl_atan2(1000, 1000), 8192), 2);
    /* round trip through sin/cos at a large radius */
    {
        uint32_t a;
        for (a = 0; a < 65536u; a += 97u) {
            int32_t x = tl_cos_q16((uint16_t)a) * 300, y = tl_sin_q16((uint16_t)a) * 300;
            ck_assert_int_le(tl_angle_error(tl_atan2(y, x), a), 2);
        }
    }
}
END_TEST

TL_SUITE("trig", test_sin_cos_axes, test_sin_symmetry, test_atan2)
