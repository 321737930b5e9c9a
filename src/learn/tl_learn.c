/*
 * Learning from labelled range points.
 *
 * Every labelled point whose pixel is in the image and whose (x, y) is in
 * the map adds the four bins and the contrast of its pixel, or of up to
 * TL_PATCH_SAMPLES x TL_PATCH_SAMPLES pixels spread over its patch (the
 * image it stands for, tl_point_t.patch), to the cell it falls in, and its
 * label once per pixel sampled, whatever its height. After the frame's points, each
 * cell they touched is tested: once it holds at least min_points points and
 * at least purity_permille per mille of one label, its content merges into
 * the nearest model (distance <= merge_distance) or becomes a new model,
 * the cell remembers that model, and its accumulator starts again, so no
 * point is ever counted into a model twice.
 */
#include "tl_internal.h"

/* Halve a cell's counts when one more point would overflow them; this
 * keeps the proportions and weights recent points a little more. */
static void tl_cell_make_room(tl_cell_acc_t *c)
{
    uint32_t f, b;
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            c->hist[f][b] = (uint16_t)(c->hist[f][b] >> 1);
        }
    }
    c->contrast_sum >>= 1;
    c->n_ground = (uint16_t)(c->n_ground >> 1);
    c->n_obstacle = (uint16_t)(c->n_obstacle >> 1);
}

static uint32_t tl_max_u32(uint32_t a, uint32_t b)
{
    return a > b ? a : b;
}

static uint32_t tl_min_u32(uint32_t a, uint32_t b)
{
    return a < b ? a : b;
}

/* The LBP code of a pixel of intensity m whose neighbours, clockwise from
 * the top-left, are n0..n7 (tl_features.c). */
static inline uint32_t tl_lbp_code(uint32_t m, uint32_t n0, uint32_t n1, uint32_t n2, uint32_t n3,
                                   uint32_t n4, uint32_t n5, uint32_t n6, uint32_t n7)
{
    return (uint32_t)(n0 >= m) | (uint32_t)(n1 >= m) << 1 | (uint32_t)(n2 >= m) << 2 |
           (uint32_t)(n3 >= m) << 3 | (uint32_t)(n4 >= m) << 4 | (uint32_t)(n5 >= m) << 5 |
           (uint32_t)(n6 >= m) << 6 | (uint32_t)(n7 >= m) << 7;
}

/* The four bins of pixel rgb, of intensity m and LBP code `code`, into
 * cell c. */
static inline void tl_learn_bins(const tl_state_t *st, tl_cell_acc_t *c, const uint8_t *rgb,
                                 uint32_t m, uint32_t code)
{
    tl_count_at(c->hist[TL_HIST_RG], tl_chroma_offset(st, rgb[0], rgb[1]));
    tl_count_at(c->hist[TL_HIST_GB], tl_chroma_offset(st, rgb[1], rgb[2]));
    c->hist[TL_HIST_INT][m >> 5]++;
    c->hist[TL_HIST_LBP][st->lbp_bin[code]]++;
}

/* Add the features of interior pixel rgb (not on the image border) to cell
 * c: tl_pixel_features, written out for the loop below so that nothing
 * goes through memory but the image and the cell. Inline, with
 * tl_learn_pixel: a call per point was a fifth of the per-point loop's
 * instructions outside the features. */
static inline void tl_learn_interior(const tl_state_t *st, tl_cell_acc_t *c, const uint8_t *rgb,
                                     size_t stride)
{
    const uint8_t *up = rgb - stride, *down = rgb + stride;
    const uint32_t n0 = tl_luma_rgb(up - 3), n1 = tl_luma_rgb(up), n2 = tl_luma_rgb(up + 3);
    const uint32_t n7 = tl_luma_rgb(rgb - 3), m = tl_luma_rgb(rgb), n3 = tl_luma_rgb(rgb + 3);
    const uint32_t n6 = tl_luma_rgb(down - 3), n5 = tl_luma_rgb(down), n4 = tl_luma_rgb(down + 3);
    const uint32_t code = tl_lbp_code(m, n0, n1, n2, n3, n4, n5, n6, n7);
    const uint32_t hi = tl_max_u32(tl_max_u32(tl_max_u32(n0, n1), tl_max_u32(n2, n3)),
                                   tl_max_u32(tl_max_u32(n4, n5), tl_max_u32(tl_max_u32(n6, n7), m)));
    const uint32_t lo = tl_min_u32(tl_min_u32(tl_min_u32(n0, n1), tl_min_u32(n2, n3)),
                                   tl_min_u32(tl_min_u32(n4, n5), tl_min_u32(tl_min_u32(n6, n7), m)));
    tl_learn_bins(st, c, rgb, m, code);
    c->contrast_sum += hi - lo;
}

/* A pixel on the image border into cell c: tl_pixel_features repeats the
 * edge. Not inline: few points are on the border. */
static void tl_learn_border(const tl_state_t *st, const tl_image_t *img, tl_cell_acc_t *c,
                            uint32_t u, uint32_t v)
{
    tl_pixel_features_t pf;
    tl_pixel_features(st, img, u, v, &pf);
    c->hist[TL_HIST_RG][pf.bin[TL_HIST_RG]]++;
    c->hist[TL_HIST_GB][pf.bin[TL_HIST_GB]]++;
    c->hist[TL_HIST_INT][pf.bin[TL_HIST_INT]]++;
    c->hist[TL_HIST_LBP][pf.bin[TL_HIST_LBP]]++;
    c->contrast_sum += pf.contrast;
}

/* The frame's image as the per-point loop reads it: its fields in a
 * struct of their own, since the cells' uint16 counters could alias the
 * image's and would make every pixel reload them. */
typedef struct {
    const tl_image_t *img;
    const uint8_t *data;
    size_t stride;
    uint32_t width, height;
} tl_learn_image_t;

/* One pixel's features into cell c: the unrolled interior path, or
 * tl_learn_border on the image border. */
static inline void tl_learn_pixel(const tl_state_t *st, const tl_learn_image_t *im,
                                  tl_cell_acc_t *c, uint32_t u, uint32_t v)
{
    if (u - 1u < im->width - 2u && v - 1u < im->height - 2u) {
        tl_learn_interior(st, c, im->data + (size_t)v * im->stride + (size_t)u * 3u, im->stride);
    } else {
        tl_learn_border(st, im->img, c, u, v);
    }
}

/* Room in cell c for `samples` more pixels: counts stay within 16 bits.
 * The contrast sum then stays within 32 bits by itself: each pixel adds at
 * most 255 to it and one to the counts, and halving keeps it at most
 * 255 (n + 2) for n = n_ground + n_obstacle (n' + 2 >= (n + 2) / 2), so it
 * never exceeds 255 * 65,537. */
TL_STATIC_ASSERT(255u * (0xFFFFu + 2u) <= 0xFFFFFFFFu - 255u * TL_PATCH_SAMPLES * TL_PATCH_SAMPLES,
                 cell_contrast_fits_uint32);
static void tl_learn_room(tl_cell_acc_t *c, uint32_t samples)
{
    if ((uint32_t)c->n_ground + c->n_obstacle + samples > 0xFFFFu) {
        tl_cell_make_room(c);
    }
}

/* The widest block of intensities tl_learn_block computes: its samples'
 * 3 x 3 neighbourhoods overlap up to patches of 8 pixels (offsets -3, 0,
 * 2: columns -4 to 3); from 9 on they are disjoint, and a block would
 * compute as many intensities as the samples one by one. */
#define TL_BLOCK_MAX 8u

/* The n x n samples at offsets o[] (increasing) from (u, v), all interior
 * pixels, into cell c: the intensities of the s x s pixels their
 * neighbourhoods cover (s = o[n - 1] - o[0] + 3 <= TL_BLOCK_MAX) computed
 * once instead of nine times a sample, and each sample row's column
 * maxima and minima once for the samples beside each other in it. The
 * same bins and contrast as tl_learn_interior sample by sample. Inline,
 * called with n and s constants. */
static inline void tl_learn_block(const tl_state_t *st, const tl_learn_image_t *im,
                                  tl_cell_acc_t *c, uint32_t u, uint32_t v, const int32_t *o,
                                  uint32_t n, uint32_t s)
{
    uint8_t lum[TL_BLOCK_MAX][TL_BLOCK_MAX], vmax[TL_BLOCK_MAX], vmin[TL_BLOCK_MAX];
    const uint32_t x0 = (uint32_t)((int32_t)u + o[0]) - 1u, y0 = (uint32_t)((int32_t)v + o[0]) - 1u;
    const uint8_t *row0 = im->data + (size_t)y0 * im->stride + (size_t)x0 * 3u;
    uint32_t contrast = 0, i, j, x, y;
    for (y = 0; y < s; y++) {
        const uint8_t *p = row0 + (size_t)y * im->stride;
        for (x = 0; x < s; x++) {
            lum[y][x] = (uint8_t)tl_luma_rgb(p + 3u * x);
        }
    }
    for (j = 0; j < n; j++) {
        const uint32_t b = (uint32_t)(o[j] - o[0]) + 1u; /* the sample row in the block */
        const uint8_t *a = lum[b - 1u], *m = lum[b], *d = lum[b + 1u];
        const uint8_t *rgb = row0 + (size_t)b * im->stride;
        for (x = 0; x < s; x++) {
            vmax[x] = (uint8_t)tl_max_u32(tl_max_u32(a[x], m[x]), d[x]);
            vmin[x] = (uint8_t)tl_min_u32(tl_min_u32(a[x], m[x]), d[x]);
        }
        for (i = 0; i < n; i++) {
            const uint32_t k = (uint32_t)(o[i] - o[0]) + 1u; /* the sample column */
            const uint32_t mc = m[k];
            const uint32_t code = tl_lbp_code(mc, a[k - 1u], a[k], a[k + 1u], m[k + 1u], d[k + 1u],
                                              d[k], d[k - 1u], m[k - 1u]);
            tl_learn_bins(st, c, rgb + 3u * k, mc, code);
            contrast += tl_max_u32(tl_max_u32(vmax[k - 1u], vmax[k]), vmax[k + 1u]) -
                        tl_min_u32(tl_min_u32(vmin[k - 1u], vmin[k]), vmin[k + 1u]);
        }
    }
    c->contrast_sum += contrast;
}

/* A point's patch of k x k pixels centred on (u, v), k clipped to the
 * window edge: n x n samples (n = min(k, TL_PATCH_SAMPLES)) at the centres
 * of an n x n split of the patch, those off the image skipped. Returns the
 * samples taken (at least the point's own pixel's row of them: u, v is in
 * the image, so the middle sample always is). A patch whose samples are
 * all interior pixels and close enough to share neighbours goes through
 * tl_learn_block. */
TL_NOINLINE static uint32_t tl_learn_patch(const tl_state_t *st, const tl_learn_image_t *im,
                               tl_cell_acc_t *c, uint32_t u, uint32_t v, uint32_t k)
{
    const uint32_t kk = k < st->win_edge ? k : st->win_edge;
    const uint32_t n = kk < TL_PATCH_SAMPLES ? kk : TL_PATCH_SAMPLES;
    const int32_t half = (int32_t)(kk / 2u);
    int32_t o[TL_PATCH_SAMPLES] = {0, 0, 0};
    uint32_t i, j, s, taken = 0;
    if (n == 0u) {
        return 0; /* a window edge of 0: no samples */
    }
    tl_learn_room(c, n * n);
    for (i = 0; i < n; i++) {
        o[i] = (int32_t)((2u * i + 1u) * kk / (2u * n)) - half;
    }
    s = (uint32_t)(o[n - 1u] - o[0]) + 3u;
    if (s <= TL_BLOCK_MAX && (int32_t)u + o[0] >= 1 && (int32_t)v + o[0] >= 1 &&
        (int32_t)u + o[n - 1u] + 1 < (int32_t)im->width &&
        (int32_t)v + o[n - 1u] + 1 < (int32_t)im->height) {
        /* s and n as constants, each size's loops unrolled: n = 3 from
         * s = 5 on (three increasing offsets span at least 2), n = 2 at 4 */
        switch (s) {
        case 4u: tl_learn_block(st, im, c, u, v, o, 2u, 4u); break;
        case 5u: tl_learn_block(st, im, c, u, v, o, 3u, 5u); break;
        case 6u: tl_learn_block(st, im, c, u, v, o, 3u, 6u); break;
        case 7u: tl_learn_block(st, im, c, u, v, o, 3u, 7u); break;
        case 8u: tl_learn_block(st, im, c, u, v, o, 3u, 8u); break;
        default: tl_learn_block(st, im, c, u, v, o, n, s); break;
        }
        return n * n;
    }
    for (j = 0; j < n; j++) {
        const int32_t y = (int32_t)v + o[j];
        if (y < 0 || y >= (int32_t)im->height) {
            continue;
        }
        for (i = 0; i < n; i++) {
            const int32_t x = (int32_t)u + o[i];
            if (x < 0 || x >= (int32_t)im->width) {
                continue;
            }
            tl_learn_pixel(st, im, c, (uint32_t)x, (uint32_t)y);
            taken++;
        }
    }
    return taken;
}

/* The per-point loop does only what each point needs: the map position
 * comes from a locator computed once (no divisions but by the constant
 * cell size), the pixel's features from its 3 x 3 neighbourhood (pixels on
 * the image border through tl_pixel_features, which repeats the edge), and
 * the counters are kept in locals until the end. */
void tl_learn_points(tl_state_t *st, const tl_frame_t *f, tl_output_t *out)
{
    const tl_image_t *img = &f->image;
    const uint32_t stamp = st->frame + 1u, width = img->width, height = img->height;
    const uint32_t n_points = f->n_points; /* a local for the reason of tl_learn_image_t */
    const tl_point_t *pts = f->points;
    tl_cell_acc_t *cells = st->cell_acc;
    tl_cell_index_t *touched = st->touched_list;
    tl_map_locator_t loc;
    tl_learn_image_t im;
    uint32_t i, n_touched = 0, used = 0, unlabelled = 0, off_image = 0, off_map = 0;
    im.img = img;
    im.data = img->data;
    im.stride = img->stride;
    im.width = width;
    im.height = height;
    tl_map_locator(st, &loc);
    for (i = 0; i < n_points; i++) {
        const tl_point_t *p = &pts[i];
        const uint32_t u = p->u, v = p->v;
        tl_cell_acc_t *c;
        int32_t idx;
        uint32_t samples;
        if (p->label != TL_LABEL_GROUND && p->label != TL_LABEL_OBSTACLE) {
            unlabelled++;
            continue;
        }
        if (u >= width || v >= height) {
            off_image++;
            continue;
        }
        idx = tl_map_locate(&loc, p->x_mm, p->y_mm);
        if (idx < 0) {
            off_map++;
            continue;
        }
        c = &cells[idx];
        if (c->touched != stamp) {
            c->touched = stamp;
            touched[n_touched++] = (tl_cell_index_t)idx;
        }
        if (p->patch <= 1u) {
            tl_learn_room(c, 1u);
            tl_learn_pixel(st, &im, c, u, v);
            samples = 1u;
        } else {
            samples = tl_learn_patch(st, &im, c, u, v, p->patch);
        }
        if (p->label == TL_LABEL_GROUND) {
            c->n_ground = (uint16_t)(c->n_ground + samples);
        } else {
            c->n_obstacle = (uint16_t)(c->n_obstacle + samples);
        }
        used++;
    }
    st->n_touched = n_touched;
    out->points_used += used;
    out->points_unlabelled += unlabelled;
    out->points_off_image += off_image;
    out->points_off_map += off_map;
}

static void tl_cell_counts(const tl_cell_acc_t *c, uint32_t hist[4][8])
{
    uint32_t f, b;
    for (f = 0; f < 4u; f++) {
        for (b = 0; b < 8u; b++) {
            hist[f][b] = c->hist[f][b];
        }
    }
}

static int tl_cell_qualifies(const tl_config_t *cfg, const tl_cell_acc_t *c)
{
    uint32_t n = (uint32_t)c->n_ground + c->n_obstacle;
    uint32_t major = c->n_ground > c->n_obstacle ? c->n_ground : c->n_obstacle;
    return n >= cfg->min_points && major * 1000u >= (uint32_t)cfg->purity_permille * n;
}

void tl_learn_models(tl_state_t *st, tl_output_t *out)
{
    const uint32_t stamp = st->frame + 1u;
    uint32_t i;
    for (i = 0; i < st->n_touched; i++) {
        tl_cell_acc_t *c = &st->cell_acc[st->touched_list[i]];
        uint32_t hist[4][8];
        uint16_t vec[TL_VEC_LEN];
        uint32_t dist;
        uint16_t id;
        tl_model_t *m;
        if (!tl_cell_qualifies(&st->cfg, c)) {
            continue;
        }
        tl_cell_counts(c, hist);
        tl_vec_from_counts((const uint32_t(*)[8])hist, c->contrast_sum, vec);
        id = tl_model_nearest(st, vec, c->model, &dist);
        if (id != TL_NO_MODEL && dist <= st->cfg.merge_distance) {
            out->models_merged++;
        } else {
            int evicted;
            id = tl_model_alloc(st, &evicted);
            if (evicted) {
                out->models_evicted++;
            }
            out->models_created++;
        }
        tl_model_add(st, id, (const uint32_t(*)[8])hist, c->contrast_sum, c->n_ground,
                     c->n_obstacle);
        m = &st->models[id];
        m->last_used = stamp;
        memset(c->hist, 0, sizeof(c->hist));
        c->contrast_sum = 0;
        c->n_ground = 0;
        c->n_obstacle = 0;
        c->model = id;
        c->model_gen = m->gen;
    }
}

uint16_t tl_cell_model(const tl_state_t *st, uint32_t idx)
{
    const tl_cell_acc_t *c = &st->cell_acc[idx];
    const tl_cell_map_t *m = &st->cell_map[idx];
    /* Enough fresh content to judge by appearance: a quarter of what a new
     * model needs. */
    uint32_t n = (uint32_t)c->n_ground + c->n_obstacle;
    uint32_t need = st->cfg.min_points / 4u;
    if (need == 0u) {
        need = 1u;
    }
    if (n >= need) {
        uint32_t hist[4][8], dist;
        uint16_t vec[TL_VEC_LEN], id;
        tl_cell_counts(c, hist);
        tl_vec_from_counts((const uint32_t(*)[8])hist, c->contrast_sum, vec);
        id = tl_model_nearest(st, vec, c->model, &dist);
        if (id != TL_NO_MODEL && dist <= st->cfg.match_distance) {
            return id;
        }
    }
    if (tl_model_valid(st, c->model, c->model_gen)) {
        return c->model;
    }
    if (tl_model_valid(st, m->seen_model, m->seen_gen)) {
        return m->seen_model;
    }
    return TL_NO_MODEL;
}
