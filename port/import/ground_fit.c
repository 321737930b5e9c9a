/*
 * The camera mounting from the depth images alone: fit the ground plane.
 *
 * Points come from the lower half of the images (where a forward-looking
 * camera on a ground vehicle mostly sees ground), back-projected into the
 * optical frame (x right, y down, z forward). RANSAC draws 3-point plane
 * hypotheses with a fixed-seed splitmix64 PRNG, keeps the one with the most
 * points within inlier_m (ties: the earlier one), then refines it by least
 * squares on its inliers (three rounds of refit and re-select). The plane
 * gives the camera's height (its distance from the camera centre) and the
 * up direction, whose components in the camera body frame give pitch and
 * roll through tl_atan2 (import.h: bit-stable, no libm).
 *
 * Deterministic: the same images, config and options give the same result
 * on every machine (fixed seed, fixed summation order, IEEE basic ops).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/import.h"

typedef struct {
    double x, y, z;
} tl_vec3_t;

void tl_ground_fit_opts_default(tl_ground_fit_opts_t *o)
{
    o->iterations = 400;
    o->inlier_m = 0.04;
    o->max_samples = 20000;
    o->seed = 0x7472766c65617266ull; /* "trvlearf": any fixed value */
}

static uint64_t tl_splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static tl_vec3_t tl_sub(tl_vec3_t a, tl_vec3_t b)
{
    tl_vec3_t r;
    r.x = a.x - b.x;
    r.y = a.y - b.y;
    r.z = a.z - b.z;
    return r;
}

static tl_vec3_t tl_cross(tl_vec3_t a, tl_vec3_t b)
{
    tl_vec3_t r;
    r.x = a.y * b.z - a.z * b.y;
    r.y = a.z * b.x - a.x * b.z;
    r.z = a.x * b.y - a.y * b.x;
    return r;
}

static double tl_dot(tl_vec3_t a, tl_vec3_t b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

static double tl_absd(double x)
{
    return x < 0.0 ? -x : x;
}

/* A plane n.p + d = 0 with |n| = 1, oriented so that d > 0 (the camera,
 * at the origin, is on the side n points to). Returns 0 if degenerate or
 * implausible as ground (tilted more than 60 degrees from the image's
 * down direction). */
static int tl_plane_orient(tl_vec3_t *n, double *d)
{
    double len = sqrt(tl_dot(*n, *n));
    if (!(len > 1e-12)) {
        return 0;
    }
    n->x /= len;
    n->y /= len;
    n->z /= len;
    *d /= len;
    if (*d < 0.0) {
        n->x = -n->x;
        n->y = -n->y;
        n->z = -n->z;
        *d = -*d;
    }
    return n->y < -0.5 && *d > 0.0;
}

static uint32_t tl_count_inliers(const tl_vec3_t *p, uint32_t n, tl_vec3_t nrm, double d,
                                 double thr, uint8_t *mark)
{
    uint32_t i, c = 0;
    for (i = 0; i < n; i++) {
        int in = tl_absd(tl_dot(nrm, p[i]) + d) <= thr;
        if (mark != NULL) {
            mark[i] = (uint8_t)in;
        }
        c += (uint32_t)in;
    }
    return c;
}

/* Least squares y = a x + b z + c over the marked points (y is the image's
 * down axis, which ground never contains, so this parametrisation is safe
 * for every plane tl_plane_orient accepts). */
static int tl_refit(const tl_vec3_t *p, uint32_t n, const uint8_t *mark, tl_vec3_t *nrm,
                    double *d)
{
    double sxx = 0, sxz = 0, sx = 0, szz = 0, sz = 0, s1 = 0, sxy = 0, szy = 0, sy = 0;
    double m[3][4];
    uint32_t i;
    int r, c, k;
    for (i = 0; i < n; i++) {
        if (!mark[i]) {
            continue;
        }
        sxx += p[i].x * p[i].x;
        sxz += p[i].x * p[i].z;
        sx += p[i].x;
        szz += p[i].z * p[i].z;
        sz += p[i].z;
        s1 += 1.0;
        sxy += p[i].x * p[i].y;
        szy += p[i].z * p[i].y;
        sy += p[i].y;
    }
    if (s1 < 3.0) {
        return 0;
    }
    m[0][0] = sxx; m[0][1] = sxz; m[0][2] = sx; m[0][3] = sxy;
    m[1][0] = sxz; m[1][1] = szz; m[1][2] = sz; m[1][3] = szy;
    m[2][0] = sx;  m[2][1] = sz;  m[2][2] = s1; m[2][3] = sy;
    /* Gaussian elimination with partial pivoting (ties: the upper row). */
    for (c = 0; c < 3; c++) {
        int piv = c;
        for (r = c + 1; r < 3; r++) {
            if (tl_absd(m[r][c]) > tl_absd(m[piv][c])) {
                piv = r;
            }
        }
        if (!(tl_absd(m[piv][c]) > 1e-12)) {
            return 0;
        }
        if (piv != c) {
            for (k = 0; k < 4; k++) {
                double t = m[c][k];
                m[c][k] = m[piv][k];
                m[piv][k] = t;
            }
        }
        for (r = 0; r < 3; r++) {
            double f;
            if (r == c) {
                continue;
            }
            f = m[r][c] / m[c][c];
            for (k = c; k < 4; k++) {
                m[r][k] -= f * m[c][k];
            }
        }
    }
    {
        double a = m[0][3] / m[0][0], b = m[1][3] / m[1][1], cc = m[2][3] / m[2][2];
        /* a x - y + b z + c = 0 */
        nrm->x = a;
        nrm->y = -1.0;
        nrm->z = b;
        *d = cc;
    }
    return tl_plane_orient(nrm, d);
}

int tl_ground_fit(const tl_depth_view_t *views, uint32_t n_views, const tl_config_t *cfg,
                  const tl_ground_fit_opts_t *opts, tl_ground_fit_t *out, char *msg,
                  size_t msg_len)
{
    tl_ground_fit_opts_t o;
    tl_vec3_t *pts = NULL, best_n, cur_n;
    uint8_t *mark = NULL;
    uint32_t n = 0, cap, step = 1, it, best_in = 0, vi;
    double fx, fy, cx, cy, best_d = 0.0, cur_d, sum2 = 0.0;
    uint64_t rng;
    uint64_t pixels = 0;
    int round, have = 0, rc = TL_OK;

    if (views == NULL || cfg == NULL || out == NULL || n_views == 0) {
        tl_msgf(msg, msg_len, "ground fit: no depth images");
        return TL_ERR_NULL;
    }
    if (opts != NULL) {
        o = *opts;
    } else {
        tl_ground_fit_opts_default(&o);
    }
    if (o.iterations == 0 || !(o.inlier_m > 0.0) || o.max_samples < 3) {
        tl_msgf(msg, msg_len, "ground fit: invalid options");
        return TL_ERR_INPUT;
    }
    memset(out, 0, sizeof *out);
    fx = (double)cfg->fx_milli / 1000.0;
    fy = (double)cfg->fy_milli / 1000.0;
    cx = (double)cfg->cx_milli / 1000.0;
    cy = (double)cfg->cy_milli / 1000.0;

    /* The sampling step that keeps the points under max_samples. */
    for (vi = 0; vi < n_views; vi++) {
        pixels += (uint64_t)views[vi].width * (views[vi].height - views[vi].height / 2u);
    }
    while ((pixels / ((uint64_t)step * step)) > o.max_samples) {
        step++;
    }
    {
        uint64_t c = 0;
        for (vi = 0; vi < n_views; vi++) {
            uint32_t w = views[vi].width, hh = views[vi].height - views[vi].height / 2u;
            uint64_t nu = w > step / 2u ? (w - step / 2u + step - 1u) / step : 0u;
            uint64_t nv = (hh + step - 1u) / step;
            c += nu * nv;
        }
        if (c > 0xFFFFFFFFull - 16u) {
            tl_msgf(msg, msg_len, "ground fit: too many pixels");
            return TL_ERR_INPUT;
        }
        cap = (uint32_t)c + 1u;
    }
    pts = (tl_vec3_t *)malloc((size_t)cap * sizeof *pts);
    mark = (uint8_t *)malloc(cap);
    if (pts == NULL || mark == NULL) {
        tl_msgf(msg, msg_len, "ground fit: out of memory");
        rc = TL_ERR_NOMEM;
        goto done;
    }
    for (vi = 0; vi < n_views; vi++) {
        const tl_depth_view_t *d = &views[vi];
        uint32_t u, v;
        for (v = d->height / 2u; v < d->height; v += step) {
            for (u = step / 2u; u < d->width; u += step) {
                double z = tl_depth_at(d, u, v);
                if (z <= 0.1 || z > 50.0 || n >= cap) {
                    continue;
                }
                pts[n].x = ((double)u + 0.5 - cx) * z / fx; /* pixel centres: see */
                pts[n].y = ((double)v + 0.5 - cy) * z / fy; /* depth_points.c */
                pts[n].z = z;
                n++;
            }
        }
    }
    out->n_samples = n;
    if (n < 50) {
        tl_msgf(msg, msg_len, "ground fit: only %u depth points in the lower image half "
                      "(need 50); give the mounting with --mount", (unsigned)n);
        rc = TL_ERR_INPUT;
        goto done;
    }

    rng = o.seed;
    best_n.x = best_n.y = best_n.z = 0.0;
    for (it = 0; it < o.iterations; it++) {
        uint32_t a = (uint32_t)(tl_splitmix64(&rng) % n);
        uint32_t b = (uint32_t)(tl_splitmix64(&rng) % n);
        uint32_t c = (uint32_t)(tl_splitmix64(&rng) % n);
        uint32_t cnt;
        if (a == b || b == c || a == c) {
            continue;
        }
        cur_n = tl_cross(tl_sub(pts[b], pts[a]), tl_sub(pts[c], pts[a]));
        cur_d = -tl_dot(cur_n, pts[a]);
        if (!tl_plane_orient(&cur_n, &cur_d)) {
            continue;
        }
        cnt = tl_count_inliers(pts, n, cur_n, cur_d, o.inlier_m, NULL);
        if (cnt > best_in) {
            best_in = cnt;
            best_n = cur_n;
            best_d = cur_d;
            have = 1;
        }
    }
    if (!have) {
        tl_msgf(msg, msg_len, "ground fit: no plane below the camera in %u points; give the "
                      "mounting with --mount", (unsigned)n);
        rc = TL_ERR_INPUT;
        goto done;
    }
    for (round = 0; round < 3; round++) {
        tl_vec3_t rn;
        double rd;
        uint32_t cnt;
        tl_count_inliers(pts, n, best_n, best_d, o.inlier_m, mark);
        if (!tl_refit(pts, n, mark, &rn, &rd)) {
            break;
        }
        cnt = tl_count_inliers(pts, n, rn, rd, o.inlier_m, NULL);
        if (cnt < best_in / 2u) {
            break; /* the refit wandered off: keep the RANSAC plane */
        }
        best_n = rn;
        best_d = rd;
        best_in = cnt;
    }
    best_in = tl_count_inliers(pts, n, best_n, best_d, o.inlier_m, mark);
    for (it = 0; it < n; it++) {
        if (mark[it]) {
            double e = tl_dot(best_n, pts[it]) + best_d;
            sum2 += e * e;
        }
    }
    out->n_inliers = best_in;
    out->rms_m = best_in > 0 ? sqrt(sum2 / (double)best_in) : 0.0;
    out->height_m = best_d;
    {
        /* Up in the camera body frame (x forward, y left, z up) is the
         * optical (z, -x, -y) of the plane normal, and equals
         * (-sin pitch, sin roll cos pitch, cos roll cos pitch). */
        double ux = best_n.z, uy = -best_n.x, uz = -best_n.y;
        out->mount.pitch = tl_atan2_d(-ux, sqrt(uy * uy + uz * uz));
        out->mount.roll = tl_atan2_d(uy, uz);
        out->mount.height_mm = tl_round_i32(best_d * 1000.0);
        out->mount.forward_mm = 0;
        out->mount.left_mm = 0;
    }
    if ((uint64_t)best_in * 10u < (uint64_t)n * 3u) {
        tl_msgf(msg, msg_len, "ground fit: the best plane holds only %u of %u points "
                      "(under 30%%): no clear ground; give the mounting with --mount",
                      (unsigned)best_in, (unsigned)n);
        rc = TL_ERR_INPUT;
        goto done;
    }
    {
        int16_t p = (int16_t)out->mount.pitch, r = (int16_t)out->mount.roll;
        if (out->mount.height_mm < 50 || out->mount.height_mm > 10000 || p < -14563 ||
            p > 14563 || r < -8192 || r > 8192) {
            tl_msgf(msg, msg_len, "ground fit: implausible plane (height %.3f m, pitch %.1f, "
                          "roll %.1f degrees); give the mounting with --mount", best_d,
                          tl_angle_to_deg(out->mount.pitch), tl_angle_to_deg(out->mount.roll));
            rc = TL_ERR_INPUT;
            goto done;
        }
    }
done:
    free(pts);
    free(mark);
    return rc;
}
