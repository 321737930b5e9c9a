/*
 * Deterministic randomness for the simulator: a splitmix64 generator, a
 * stateless coordinate hash, value noise and trigonometry on turns. Every
 * value is a function of integers and exact double operations, so a world
 * looks the same on every machine.
 *
 * May call: no other sim_*.c (the bottom layer; only the core's trigonometry).
 */
#include "sim_internal.h"

uint64_t tl_sim_mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* One mix of a linear combination with large odd constants: cheap, and
 * distinct small coordinates never collide in practice. */
uint64_t tl_sim_hash(uint64_t seed, int64_t a, int64_t b, int64_t c)
{
    uint64_t z = seed + (uint64_t)a * 0x9E3779B97F4A7C15ull + (uint64_t)b * 0xC2B2AE3D27D4EB4Full +
                 (uint64_t)c * 0x165667B19E3779F9ull;
    return tl_sim_mix64(z);
}

double tl_sim_unit(uint64_t h)
{
    return (double)(h >> 11) * (1.0 / 9007199254740992.0);
}

double tl_sim_signed(uint64_t h)
{
    return tl_sim_unit(h) * 2.0 - 1.0;
}

int64_t tl_sim_floor(double x)
{
    int64_t i = (int64_t)x;
    if ((double)i > x) {
        i--;
    }
    return i;
}

void tl_sim_rng_seed(tl_sim_rng_t *r, uint64_t seed, uint64_t stream)
{
    r->state = tl_sim_mix64(seed ^ tl_sim_mix64(stream + 0x632BE59BD9B4E019ull));
}

uint64_t tl_sim_rng_u64(tl_sim_rng_t *r)
{
    r->state += 0x9E3779B97F4A7C15ull;
    return tl_sim_mix64(r->state);
}

double tl_sim_rng_unit(tl_sim_rng_t *r)
{
    return tl_sim_unit(tl_sim_rng_u64(r));
}

double tl_sim_rng_range(tl_sim_rng_t *r, double lo, double hi)
{
    return lo + (hi - lo) * tl_sim_rng_unit(r);
}

/* sqrt(3): the Irwin-Hall sum of four uniforms has variance 1/3. */
#define TL_SIM_SQRT3 1.7320508075688772

double tl_sim_hash_gauss(uint64_t h)
{
    double s = 0.0;
    int i;
    for (i = 0; i < 4; i++) {
        s += ((double)((h >> (16 * i)) & 0xFFFFu) + 0.5) * (1.0 / 65536.0);
    }
    return (s - 2.0) * TL_SIM_SQRT3;
}

double tl_sim_rng_gauss(tl_sim_rng_t *r)
{
    return tl_sim_hash_gauss(tl_sim_rng_u64(r));
}

static double tl_sim_smooth(double t)
{
    return t * t * (3.0 - 2.0 * t);
}

/* The lattice hashes of a cell's corners differ from the first by adding
 * the constants of tl_sim_hash, so they share one multiply-add (mod 2^64:
 * the same values tl_sim_hash gives). */
#define TL_SIM_KX 0x9E3779B97F4A7C15ull
#define TL_SIM_KY 0xC2B2AE3D27D4EB4Full
#define TL_SIM_KZ 0x165667B19E3779F9ull

double tl_sim_vnoise2(uint64_t seed, double x, double y)
{
    int64_t ix = tl_sim_floor(x), iy = tl_sim_floor(y);
    double fx = tl_sim_smooth(x - (double)ix), fy = tl_sim_smooth(y - (double)iy);
    uint64_t b = seed + (uint64_t)ix * TL_SIM_KX + (uint64_t)iy * TL_SIM_KY;
    double v00 = tl_sim_signed(tl_sim_mix64(b));
    double v10 = tl_sim_signed(tl_sim_mix64(b + TL_SIM_KX));
    double v01 = tl_sim_signed(tl_sim_mix64(b + TL_SIM_KY));
    double v11 = tl_sim_signed(tl_sim_mix64(b + TL_SIM_KX + TL_SIM_KY));
    double a = v00 + (v10 - v00) * fx;
    double c = v01 + (v11 - v01) * fx;
    return a + (c - a) * fy;
}

double tl_sim_vnoise3(uint64_t seed, double x, double y, double z)
{
    int64_t ix = tl_sim_floor(x), iy = tl_sim_floor(y), iz = tl_sim_floor(z);
    double fx = tl_sim_smooth(x - (double)ix), fy = tl_sim_smooth(y - (double)iy);
    double fz = tl_sim_smooth(z - (double)iz);
    uint64_t b = seed + (uint64_t)ix * TL_SIM_KX + (uint64_t)iy * TL_SIM_KY + (uint64_t)iz * TL_SIM_KZ;
    double v[2];
    int k;
    for (k = 0; k < 2; k++, b += TL_SIM_KZ) {
        double v00 = tl_sim_signed(tl_sim_mix64(b));
        double v10 = tl_sim_signed(tl_sim_mix64(b + TL_SIM_KX));
        double v01 = tl_sim_signed(tl_sim_mix64(b + TL_SIM_KY));
        double v11 = tl_sim_signed(tl_sim_mix64(b + TL_SIM_KX + TL_SIM_KY));
        double a = v00 + (v10 - v00) * fx;
        double c = v01 + (v11 - v01) * fx;
        v[k] = a + (c - a) * fy;
    }
    return v[0] + (v[1] - v[0]) * fz;
}

double tl_sim_cell2(uint64_t seed, double x, double y)
{
    return tl_sim_signed(tl_sim_hash(seed, tl_sim_floor(x), tl_sim_floor(y), 7));
}

double tl_sim_cell3(uint64_t seed, double x, double y, double z)
{
    return tl_sim_signed(tl_sim_hash(seed, tl_sim_floor(x), tl_sim_floor(y), tl_sim_floor(z)));
}

uint16_t tl_sim_bangle(double turns)
{
    double t = turns - (double)tl_sim_floor(turns);
    return (uint16_t)((uint64_t)tl_sim_floor(t * 65536.0 + 0.5) & 0xFFFFu);
}

double tl_sim_sin(double turns)
{
    return (double)tl_sin_q16(tl_sim_bangle(turns)) * (1.0 / 65536.0);
}

double tl_sim_cos(double turns)
{
    return (double)tl_cos_q16(tl_sim_bangle(turns)) * (1.0 / 65536.0);
}

double tl_sim_atan2_turns(double y, double x)
{
    double ax = x < 0.0 ? -x : x, ay = y < 0.0 ? -y : y;
    double m = ax > ay ? ax : ay, s;
    if (m == 0.0) {
        return 0.0;
    }
    s = 1.0e9 / m;
    return (double)tl_atan2((int32_t)(y * s), (int32_t)(x * s)) * (1.0 / 65536.0);
}

double tl_sim_wrap_half(double turns)
{
    return turns - (double)tl_sim_floor(turns + 0.5);
}
