/* Integer trigonometry on binary angles (65536 = one turn). */
#include "tl_internal.h"

/* Generated once (python: round(sin(i*pi/512)*65536), i = 0..256). */
static const int32_t tl_quarter_sin[257] = {
    0, 402, 804, 1206, 1608, 2010, 2412, 2814,
    3216, 3617, 4019, 4420, 4821, 5222, 5623, 6023,
    6424, 6824, 7224, 7623, 8022, 8421, 8820, 9218,
    9616, 10014, 10411, 10808, 11204, 11600, 11996, 12391,
    12785, 13180, 13573, 13966, 14359, 14751, 15143, 15534,
    15924, 16314, 16703, 17091, 17479, 17867, 18253, 18639,
    19024, 19409, 19792, 20175, 20557, 20939, 21320, 21699,
    22078, 22457, 22834, 23210, 23586, 23961, 24335, 24708,
    25080, 25451, 25821, 26190, 26558, 26925, 27291, 27656,
    28020, 28383, 28745, 29106, 29466, 29824, 30182, 30538,
    30893, 31248, 31600, 31952, 32303, 32652, 33000, 33347,
    33692, 34037, 34380, 34721, 35062, 35401, 35738, 36075,
    36410, 36744, 37076, 37407, 37736, 38064, 38391, 38716,
    39040, 39362, 39683, 40002, 40320, 40636, 40951, 41264,
    41576, 41886, 42194, 42501, 42806, 43110, 43412, 43713,
    44011, 44308, 44604, 44898, 45190, 45480, 45769, 46056,
    46341, 46624, 46906, 47186, 47464, 47741, 48015, 48288,
    48559, 48828, 49095, 49361, 49624, 49886, 50146, 50404,
    50660, 50914, 51166, 51417, 51665, 51911, 52156, 52398,
    52639, 52878, 53114, 53349, 53581, 53812, 54040, 54267,
    54491, 54714, 54934, 55152, 55368, 55582, 55794, 56004,
    56212, 56418, 56621, 56823, 57022, 57219, 57414, 57607,
    57798, 57986, 58172, 58356, 58538, 58718, 58896, 59071,
    59244, 59415, 59583, 59750, 59914, 60075, 60235, 60392,
    60547, 60700, 60851, 60999, 61145, 61288, 61429, 61568,
    61705, 61839, 61971, 62101, 62228, 62353, 62476, 62596,
    62714, 62830, 62943, 63054, 63162, 63268, 63372, 63473,
    63572, 63668, 63763, 63854, 63944, 64031, 64115, 64197,
    64277, 64354, 64429, 64501, 64571, 64639, 64704, 64766,
    64827, 64884, 64940, 64993, 65043, 65091, 65137, 65180,
    65220, 65259, 65294, 65328, 65358, 65387, 65413, 65436,
    65457, 65476, 65492, 65505, 65516, 65525, 65531, 65535,
    65536,
};
/* round(atan(2^-i) / (2 pi) * 2^24), i = 0..23: binary angles with 8 extra
 * bits, so the rounding of 24 steps stays below one output unit. */
static const int32_t tl_cordic_atan[24] = {
    2097152, 1238021, 654136, 332050, 166669, 83416, 41718, 20860,
    10430, 5215, 2608, 1304, 652, 326, 163, 81,
    41, 20, 10, 5, 3, 1, 1, 0
};

/* sin on [0, quarter turn) by linear interpolation between table entries
 * 64 binary-angle units apart; the error stays below one Q16 unit. */
static int32_t tl_quarter(uint32_t a) /* a in 0..16384 */
{
    uint32_t i = a >> 6;
    int32_t frac = (int32_t)(a & 63u);
    int32_t lo, hi;
    if (i >= 256u) {
        return tl_quarter_sin[256];
    }
    lo = tl_quarter_sin[i];
    hi = tl_quarter_sin[i + 1u];
    return lo + (((hi - lo) * frac + 32) >> 6);
}

int32_t tl_sin_q16(uint16_t angle)
{
    uint32_t a = angle;
    switch (a >> 14) {
    case 0: return tl_quarter(a);
    case 1: return tl_quarter(32768u - a);
    case 2: return -tl_quarter(a - 32768u);
    default: return -tl_quarter(65536u - a);
    }
}

int32_t tl_cos_q16(uint16_t angle)
{
    return tl_sin_q16((uint16_t)(angle + 16384u));
}

/* CORDIC in vectoring mode: rotate (x, y) onto the +x axis, summing the
 * rotations. The vector is first brought into the right half plane and
 * scaled to about 2^30 so that every step keeps its precision and none
 * overflows. */
uint16_t tl_atan2(int32_t y, int32_t x)
{
    int64_t vx = x, vy = y;
    uint32_t angle = 0; /* units of 2^-24 turn, modulo one turn */
    int i;
    if (x == 0 && y == 0) {
        return 0;
    }
    if (vx < 0) { /* rotate by half a turn */
        vx = -vx;
        vy = -vy;
        angle = 1u << 23;
    }
    while (vx < (1LL << 29) && vy < (1LL << 29) && vy > -(1LL << 29)) {
        vx *= 2;
        vy *= 2;
    }
    for (i = 0; i < 24; i++) {
        int64_t nx, ny;
        if (vy == 0) {
            break;
        }
        if (vy > 0) {
            nx = vx + vy / (1LL << i);
            ny = vy - vx / (1LL << i);
            angle += (uint32_t)tl_cordic_atan[i];
        } else {
            nx = vx - vy / (1LL << i);
            ny = vy + vx / (1LL << i);
            angle -= (uint32_t)tl_cordic_atan[i];
        }
        vx = nx;
        vy = ny;
    }
    return (uint16_t)(((angle + 128u) >> 8) & 0xFFFFu);
}

/* The integer square root (floor) of v >= 0, bit by bit. */
int64_t tl_isqrt64(int64_t v)
{
    int64_t x = 0, b = (int64_t)1 << 62;
    while (b > v) {
        b >>= 2;
    }
    while (b != 0) {
        if (v >= x + b) {
            v -= x + b;
            x = (x >> 1) + b;
        } else {
            x >>= 1;
        }
        b >>= 2;
    }
    return x;
}
