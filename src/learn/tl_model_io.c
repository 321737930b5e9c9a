/*
 * Model sets: the learned models saved to bytes and restored, so learning
 * carries over from one run to the next (the paper's Test 7: learn the
 * barrier on run 1, avoid it on run 2).
 *
 * The bytes are a canonical serialisation of the counts, never a copy of
 * tl_model_t: every field is written explicitly as little-endian integers,
 * so a set is the same bytes on every compiler and architecture and does
 * not change when the in-memory layout does. Derived values (the feature
 * vector and the obstacle ratio) are not stored: tl_model_refresh
 * recomputes them from the counts on load, exactly as learning does.
 *
 * Format version 1 (all integers little-endian):
 *
 *   offset  size  field
 *   0       8     magic "TLMODELS"
 *   8       4     format version (1)
 *   12      4     header size in bytes (40 in version 1): slots start here
 *   16      4     slots: TL_MAX_MODELS of the build that saved the set
 *   20      2     histograms per model (4: R/G, G/B, intensity, LBP)
 *   22      2     bins per histogram (8)
 *   24      4     feature fingerprint (below)
 *   28      2     models in use
 *   30      2     reserved, 0
 *   32      4     total size in bytes, CRC included
 *   36      4     reserved, 0
 *   40      ...   one record per slot, slot 0 first:
 *                   1  flags: bit 0 = in use (other bits 0)
 *                   2  generation (the slot's reuse counter)
 *                 and, for a slot in use, 4 bytes each:
 *                   last_used (frame + 1 of its last use), n_points,
 *                   n_ground, n_obstacle, contrast_sum,
 *                   then hist[h][b] for h = 0..3, b = 0..7
 *   size-4  4     CRC-32 (IEEE 802.3, as zlib's crc32) of every byte before it
 *
 * The feature fingerprint is a CRC-32 of the per-pixel features (four bins
 * and the contrast) this build computes on a fixed 16 x 16 probe image: a
 * build whose feature definitions differ (bin edges, LBP classes) gives
 * another fingerprint, and its models would mean something else, so a set
 * saved by it is refused rather than silently misread.
 *
 * A set is refused as a whole (the state is untouched) when anything is
 * off: magic, version, size, CRC, capacity, feature layout or fingerprint,
 * flags, a count at or beyond the limit learning keeps counts under, or a
 * model count that differs from the slots in use. tl_models_info_t says
 * which, with the values, so the port layer can print a clear message.
 *
 * A slot's generation and last use are restored as saved, so a restored
 * table is bit for bit the saved one (tl_state_digest sees the same
 * models). The new run's frame numbers start again at 1, so until it has
 * run as many frames as the saved run, eviction (least recently used)
 * prefers the models the new run made to the restored ones.
 */
#include "tl_internal.h"

/* The file's first 8 bytes, "TLMODELS" (no NUL: bytes, not a string). */
static const uint8_t tl_models_magic[8] = {'T', 'L', 'M', 'O', 'D', 'E', 'L', 'S'};
#define TL_MODELS_HEADER 40u
#define TL_MODELS_SLOT_FIXED 3u                 /* flags, generation */
#define TL_MODELS_SLOT_COUNTS (5u * 4u + 32u * 4u) /* counts of a slot in use */
#define TL_MODELS_CRC_SIZE 4u
#define TL_PROBE_EDGE 16u

/* A field added to tl_model_t must be saved here too (with a new format
 * version). This trips when the struct changes, so that cannot be missed:
 * 32 + 6 uint32 (histograms, contrast, three counts, ratio, last use), gen,
 * used and a reserved byte, 33 + 1 uint16 (vector and padding). */
TL_STATIC_ASSERT(sizeof(tl_model_t) == (32u + 6u) * 4u + 4u + 34u * 2u,
                 tl_model_t_changed_update_tl_model_io_c);
TL_STATIC_ASSERT(TL_MAX_MODELS <= 65535, model_ids_fit_u16);

/* CRC-32, reflected polynomial 0xEDB88320, bit by bit: a set is a few tens
 * of kilobytes, read once per run, so no table is worth its 1 KiB. */
static uint32_t tl_crc32_update(uint32_t crc, const uint8_t *p, size_t n)
{
    size_t i;
    uint32_t k;
    crc = ~crc;
    for (i = 0; i < n; i++) {
        crc ^= p[i];
        for (k = 0; k < 8u; k++) {
            crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
    }
    return ~crc;
}

uint32_t tl_models_fingerprint(const tl_state_t *st)
{
    uint8_t rgb[TL_PROBE_EDGE * TL_PROBE_EDGE * 3u];
    tl_image_t img;
    uint32_t i, u, v, x = 0x2545F491u, crc = 0;
    /* Pseudo-random colours (a fixed LCG) cover every ratio bin, every
     * intensity bin and both kinds of LBP code. */
    for (i = 0; i < sizeof(rgb); i++) {
        x = x * 1664525u + 1013904223u;
        rgb[i] = (uint8_t)(x >> 24);
    }
    img.width = TL_PROBE_EDGE;
    img.height = TL_PROBE_EDGE;
    img.stride = TL_PROBE_EDGE * 3u;
    img.data = rgb;
    for (v = 0; v < TL_PROBE_EDGE; v++) {
        for (u = 0; u < TL_PROBE_EDGE; u++) {
            tl_pixel_features_t pf;
            uint8_t b[5];
            tl_pixel_features(st, &img, u, v, &pf);
            b[0] = pf.bin[0];
            b[1] = pf.bin[1];
            b[2] = pf.bin[2];
            b[3] = pf.bin[3];
            b[4] = pf.contrast;
            crc = tl_crc32_update(crc, b, sizeof(b));
        }
    }
    return crc;
}

size_t tl_models_size(const tl_state_t *st)
{
    size_t n = TL_MODELS_HEADER + (size_t)TL_MAX_MODELS * TL_MODELS_SLOT_FIXED + TL_MODELS_CRC_SIZE;
    uint32_t i;
    if (st == NULL) {
        return 0;
    }
    for (i = 0; i < TL_MAX_MODELS; i++) {
        if (st->models[i].used) {
            n += TL_MODELS_SLOT_COUNTS;
        }
    }
    return n;
}

int tl_models_save(const tl_state_t *st, uint8_t *buf, size_t cap, size_t *len)
{
    size_t need, at;
    uint32_t i, f, b;
    if (st == NULL || buf == NULL || len == NULL) {
        return TL_ERR_NULL;
    }
    *len = 0;
    if (st->magic != TL_STATE_MAGIC) {
        return TL_ERR_STATE;
    }
    need = tl_models_size(st);
    if (cap < need || need > 0xFFFFFFFFu) {
        *len = need;
        return TL_ERR_BUFFER;
    }
    memset(buf, 0, TL_MODELS_HEADER);
    memcpy(buf, tl_models_magic, sizeof tl_models_magic);
    tl_put_le32(buf + 8, TL_MODELS_FORMAT_VERSION);
    tl_put_le32(buf + 12, TL_MODELS_HEADER);
    tl_put_le32(buf + 16, TL_MAX_MODELS);
    tl_put_le16(buf + 20, 4u);
    tl_put_le16(buf + 22, 8u);
    tl_put_le32(buf + 24, tl_models_fingerprint(st));
    tl_put_le16(buf + 28, st->n_models);
    tl_put_le32(buf + 32, (uint32_t)need);
    at = TL_MODELS_HEADER;
    for (i = 0; i < TL_MAX_MODELS; i++) {
        const tl_model_t *m = &st->models[i];
        buf[at] = m->used ? 1u : 0u;
        tl_put_le16(buf + at + 1, m->gen);
        at += TL_MODELS_SLOT_FIXED;
        if (!m->used) {
            continue;
        }
        tl_put_le32(buf + at, m->last_used);
        tl_put_le32(buf + at + 4, m->n_points);
        tl_put_le32(buf + at + 8, m->n_ground);
        tl_put_le32(buf + at + 12, m->n_obstacle);
        tl_put_le32(buf + at + 16, m->contrast_sum);
        at += 20u;
        for (f = 0; f < 4u; f++) {
            for (b = 0; b < 8u; b++) {
                tl_put_le32(buf + at, m->hist[f][b]);
                at += 4u;
            }
        }
    }
    tl_put_le32(buf + at, tl_crc32_update(0, buf, at));
    *len = at + TL_MODELS_CRC_SIZE;
    return TL_OK;
}

static void tl_info_clear(tl_models_info_t *info)
{
    memset(info, 0, sizeof(*info));
    info->bad_slot = 0xFFFFFFFFu;
}

/* Everything but the feature fingerprint, which needs a state: the header,
 * the size, the CRC, then every slot record. With `into` the slots are
 * also decoded into it (a table of TL_MAX_MODELS models, zeroed here). */
static int tl_models_parse(const uint8_t *buf, size_t len, tl_models_info_t *info,
                           tl_model_t *into)
{
    size_t at, total;
    uint32_t i, f, b, used = 0, header;
    info->bytes = len;
    if (memcmp(buf, tl_models_magic, len < 8u ? len : 8u) != 0) {
        return TL_ERR_MODELS_FORMAT;
    }
    if (len < 16u) {
        return TL_ERR_MODELS_TRUNCATED;
    }
    info->version = tl_get_le32(buf + 8);
    header = tl_get_le32(buf + 12);
    if (info->version != TL_MODELS_FORMAT_VERSION) {
        return TL_ERR_MODELS_VERSION;
    }
    if (len < TL_MODELS_HEADER) {
        return TL_ERR_MODELS_TRUNCATED;
    }
    info->slots = tl_get_le32(buf + 16);
    info->hists = tl_get_le16(buf + 20);
    info->bins = tl_get_le16(buf + 22);
    info->fingerprint = tl_get_le32(buf + 24);
    info->n_models = tl_get_le16(buf + 28);
    total = tl_get_le32(buf + 32);
    info->bytes = total;
    if (header != TL_MODELS_HEADER || tl_get_le16(buf + 30) != 0u || tl_get_le32(buf + 36) != 0u) {
        return TL_ERR_MODELS_CORRUPT;
    }
    if (len < total) {
        return TL_ERR_MODELS_TRUNCATED;
    }
    if (len > total || total < TL_MODELS_HEADER + TL_MODELS_CRC_SIZE) {
        return TL_ERR_MODELS_CORRUPT;
    }
    info->crc_stored = tl_get_le32(buf + total - TL_MODELS_CRC_SIZE);
    info->crc_computed = tl_crc32_update(0, buf, total - TL_MODELS_CRC_SIZE);
    if (info->crc_stored != info->crc_computed) {
        return TL_ERR_MODELS_CORRUPT;
    }
    /* A sound file from a build with other capacities or features. */
    if (info->slots != TL_MAX_MODELS || info->hists != 4u || info->bins != 8u) {
        return TL_ERR_MODELS_COMPAT;
    }
    if (into != NULL) {
        memset(into, 0, (size_t)TL_MAX_MODELS * sizeof(*into));
    }
    at = TL_MODELS_HEADER;
    for (i = 0; i < TL_MAX_MODELS; i++) {
        uint32_t flags, v[5];
        if (total - TL_MODELS_CRC_SIZE - at < TL_MODELS_SLOT_FIXED) {
            info->bad_slot = i;
            return TL_ERR_MODELS_CORRUPT;
        }
        flags = buf[at];
        if (flags > 1u) {
            info->bad_slot = i;
            return TL_ERR_MODELS_CORRUPT;
        }
        if (into != NULL) {
            into[i].gen = (uint16_t)tl_get_le16(buf + at + 1);
            into[i].used = (uint8_t)flags;
        }
        at += TL_MODELS_SLOT_FIXED;
        if (flags == 0u) {
            continue;
        }
        used++;
        if (total - TL_MODELS_CRC_SIZE - at < TL_MODELS_SLOT_COUNTS) {
            info->bad_slot = i;
            return TL_ERR_MODELS_CORRUPT;
        }
        for (f = 0; f < 5u; f++) {
            v[f] = tl_get_le32(buf + at + 4u * f);
        }
        /* Learning keeps counts below the limit (halving before they
         * would pass it): a larger one could overflow once more is added. */
        if (v[1] >= TL_MODEL_COUNT_LIMIT || v[2] >= TL_MODEL_COUNT_LIMIT ||
            v[3] >= TL_MODEL_COUNT_LIMIT) {
            info->bad_slot = i;
            return TL_ERR_MODELS_CORRUPT;
        }
        at += 20u;
        for (f = 0; f < 4u; f++) {
            for (b = 0; b < 8u; b++) {
                uint32_t c = tl_get_le32(buf + at);
                if (c >= TL_MODEL_COUNT_LIMIT) {
                    info->bad_slot = i;
                    return TL_ERR_MODELS_CORRUPT;
                }
                if (into != NULL) {
                    into[i].hist[f][b] = c;
                }
                at += 4u;
            }
        }
        if (into != NULL) {
            into[i].last_used = v[0];
            into[i].n_points = v[1];
            into[i].n_ground = v[2];
            into[i].n_obstacle = v[3];
            into[i].contrast_sum = v[4];
        }
    }
    if (at != total - TL_MODELS_CRC_SIZE || used != info->n_models) {
        return TL_ERR_MODELS_CORRUPT;
    }
    return TL_OK;
}

int tl_models_check(const tl_state_t *st, const uint8_t *buf, size_t len, tl_models_info_t *info)
{
    tl_models_info_t local;
    int err;
    if (info == NULL) {
        info = &local;
    }
    tl_info_clear(info);
    if (buf == NULL) {
        return TL_ERR_NULL;
    }
    if (st != NULL && st->magic != TL_STATE_MAGIC) {
        return TL_ERR_STATE;
    }
    err = tl_models_parse(buf, len, info, NULL);
    if (err == TL_OK && st != NULL) {
        info->fingerprint_here = tl_models_fingerprint(st);
        if (info->fingerprint != info->fingerprint_here) {
            err = TL_ERR_MODELS_COMPAT;
        }
    }
    return err;
}

int tl_models_load(tl_state_t *st, const uint8_t *buf, size_t len, tl_models_info_t *info)
{
    tl_models_info_t local;
    uint32_t i;
    int err;
    if (info == NULL) {
        info = &local;
    }
    tl_info_clear(info);
    if (st == NULL || buf == NULL) {
        return TL_ERR_NULL;
    }
    /* A set is where a run starts: the map of a state that has stepped
     * holds references to its own models (id and generation). */
    if (st->magic != TL_STATE_MAGIC || st->frame != 0u) {
        return TL_ERR_STATE;
    }
    /* Check everything first (the fingerprint included) so that a refused
     * set leaves the state untouched; then decode into the table. */
    err = tl_models_check(st, buf, len, info);
    if (err != TL_OK) {
        return err;
    }
    (void)tl_models_parse(buf, len, info, st->models);
    for (i = 0; i < TL_MAX_MODELS; i++) {
        if (st->models[i].used) {
            tl_model_refresh(st, (uint16_t)i);
        }
    }
    st->n_models = (uint16_t)info->n_models;
    return TL_OK;
}
