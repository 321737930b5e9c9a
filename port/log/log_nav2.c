/*
 * The planner's cost grid in nav2's forms: the OccupancyGrid (nav2's cost
 * -> occupancy table), the nav2_msgs Costmap (the costs themselves) and a
 * map_server map (PGM + YAML) that loads back to the OccupancyGrid's
 * values; and each cell's confidence (0..100) as a grid of each kind.
 *
 * Why mode raw for the map: map_server's trinary mode keeps only free,
 * occupied and unknown, and its scale mode needs an alpha channel for
 * unknown (PGM has none). In raw mode map_server takes each pixel's value
 * as the occupancy (0..100; anything above, 255 here, is unknown), so the
 * loaded grid is exactly the OccupancyGrid of /travlearn/costmap
 * (nav2_map_server map_io.cpp, loadMapFromFile; negate and the thresholds
 * are read but not used in raw mode).
 */
#include "log_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double identity[4] = {0.0, 0.0, 0.0, 1.0};

int8_t tl_cost_to_occupancy(uint8_t cost)
{
    if (cost == 0)
        return 0;
    if (cost <= TL_COST_MAX_NONLETHAL)
        return (int8_t)(1 + (97 * (cost - 1)) / 251);
    if (cost == 253)
        return 99;
    if (cost == TL_COST_LETHAL)
        return 100;
    return -1;
}

static float resolution_m(void) { return (float)((double)TL_CELL_MM / 1000.0); }

/* An OccupancyGrid of the map (values already translated, or NULL: the
 * cost grid through nav2's table). */
static int encode_grid(tl_cdr_writer_t *w, const tl_output_t *out, const uint8_t *values)
{
    uint8_t *dst;
    uint32_t i;
    tl_cdr_writer_begin(w);
    tl_msg_put_header(w, out->t_ns, TL_FRAME_ID_WORLD);
    /* MapMetaData */
    tl_msg_put_stamp(w, out->t_ns);                     /* map_load_time */
    tl_cdr_put_f32(w, resolution_m());                  /* resolution, m/cell */
    tl_cdr_put_u32(w, TL_MAP_SIZE);                     /* width */
    tl_cdr_put_u32(w, TL_MAP_SIZE);                     /* height */
    tl_msg_put_pose(w, tl_mm_to_m(out->origin_x_mm), tl_mm_to_m(out->origin_y_mm), 0.0, identity);
    /* Same layout as tl_output_t.cost: row-major, row 0 southernmost. */
    tl_cdr_put_seq_len(w, TL_MAP_CELLS);
    dst = tl_cdr_put_space(w, TL_MAP_CELLS);
    if (dst)
        for (i = 0; i < TL_MAP_CELLS; i++)
            dst[i] = values ? values[i] : (uint8_t)tl_cost_to_occupancy(out->cost[i]);
    return tl_cdr_writer_status(w);
}

/* A nav2_msgs Costmap of the map: the bytes as they are. */
static int encode_costmap(tl_cdr_writer_t *w, const tl_output_t *out, const char *layer,
                          const uint8_t *values)
{
    tl_cdr_writer_begin(w);
    tl_msg_put_header(w, out->t_ns, TL_FRAME_ID_WORLD);
    /* CostmapMetaData */
    tl_msg_put_stamp(w, out->t_ns);                     /* map_load_time */
    tl_msg_put_stamp(w, out->t_ns);                     /* update_time */
    tl_cdr_put_string(w, layer);                        /* layer */
    tl_cdr_put_f32(w, resolution_m());
    tl_cdr_put_u32(w, TL_MAP_SIZE);                     /* size_x */
    tl_cdr_put_u32(w, TL_MAP_SIZE);                     /* size_y */
    tl_msg_put_pose(w, tl_mm_to_m(out->origin_x_mm), tl_mm_to_m(out->origin_y_mm), 0.0, identity);
    tl_cdr_put_bytes(w, values, TL_MAP_CELLS);
    return tl_cdr_writer_status(w);
}

int tl_msg_encode_costmap(tl_cdr_writer_t *w, const tl_output_t *out)
{
    return encode_grid(w, out, NULL);
}

int tl_msg_encode_costmap_raw(tl_cdr_writer_t *w, const tl_output_t *out)
{
    /* The core's nav2 costs as they are, in the same layout. */
    return encode_costmap(w, out, "travlearn", out->cost);
}

void tl_confidence_values(const tl_output_t *out, int occupancy, uint8_t *dst)
{
    uint32_t i;
    for (i = 0; i < TL_MAP_CELLS; i++)
        dst[i] = out->cost[i] == TL_COST_UNKNOWN ? (occupancy ? (uint8_t)(int8_t)-1 : 255u)
                                                  : out->confidence[i];
}

int tl_msg_encode_confidence(tl_cdr_writer_t *w, const tl_output_t *out, uint8_t *scratch)
{
    tl_confidence_values(out, 1, scratch);
    return encode_grid(w, out, scratch);
}

int tl_msg_encode_confidence_raw(tl_cdr_writer_t *w, const tl_output_t *out, uint8_t *scratch)
{
    tl_confidence_values(out, 0, scratch);
    return encode_costmap(w, out, "travlearn_confidence", scratch);
}

/* ---- map_server map ------------------------------------------------------------ */

/* "-20.4" from -20400 mm: exact, no trailing zeros beyond one decimal. */
static void metres_text(int32_t mm, char *buf, size_t len)
{
    int64_t v = mm;
    uint64_t a = (uint64_t)(v < 0 ? -v : v);
    unsigned frac = (unsigned)(a % 1000u);
    char digits[8];
    size_t n;
    snprintf(digits, sizeof digits, "%03u", frac);
    n = 3;
    while (n > 1 && digits[n - 1] == '0')
        n--;
    digits[n] = '\0';
    snprintf(buf, len, "%s%llu.%s", v < 0 ? "-" : "", (unsigned long long)(a / 1000u), digits);
}

/* Through the output policy (port.h): the old file or the whole new one. */
static int write_all(const char *path, const uint8_t *data, size_t n, char *msg, size_t msg_len)
{
    tl_out_t out;
    FILE *fp = tl_out_fopen(&out, path, 0, msg, msg_len);
    if (!fp)
        return TL_ERR_IO;
    return tl_out_fclose(&out, fp, fwrite(data, 1, n, fp) == n, msg, msg_len);
}

int tl_map_write(const char *prefix, const tl_output_t *out, const char *source, char *msg,
                 size_t msg_len)
{
    char pgm_path[1024], yaml_path[1024], header[160], yaml[1024], ox[24], oy[24], res[24];
    const char *base;
    uint8_t *pgm;
    size_t hlen, n;
    uint32_t x, y;
    int rc;

    tl_msgf(msg, msg_len, "%s", "");
    if (!prefix || !out)
        return TL_ERR_NULL;
    if (snprintf(pgm_path, sizeof pgm_path, "%s.pgm", prefix) >= (int)sizeof pgm_path ||
        snprintf(yaml_path, sizeof yaml_path, "%s.yaml", prefix) >= (int)sizeof yaml_path) {
        tl_msgf(msg, msg_len, "%s: path too long", prefix);
        return TL_ERR_INPUT;
    }
    /* P5, 8 bits: map_server reads it with GraphicsMagick, as written. */
    hlen = (size_t)snprintf(header, sizeof header,
                            "P5\n# travlearn cost grid: OccupancyGrid values, 255 unknown\n%u %u\n255\n",
                            (unsigned)TL_MAP_SIZE, (unsigned)TL_MAP_SIZE);
    n = hlen + TL_MAP_CELLS;
    pgm = (uint8_t *)malloc(n);
    if (!pgm) {
        tl_msgf(msg, msg_len, "%s: out of memory", pgm_path);
        return TL_ERR_NOMEM;
    }
    memcpy(pgm, header, hlen);
    /* Image row 0 is the top, the northernmost grid row (map_server puts
     * pixel row y at grid row height - 1 - y). */
    for (y = 0; y < TL_MAP_SIZE; y++) {
        const uint8_t *row = out->cost + (size_t)(TL_MAP_SIZE - 1u - y) * TL_MAP_SIZE;
        uint8_t *dst = pgm + hlen + (size_t)y * TL_MAP_SIZE;
        for (x = 0; x < TL_MAP_SIZE; x++) {
            int8_t occ = tl_cost_to_occupancy(row[x]);
            dst[x] = occ < 0 ? 255u : (uint8_t)occ;
        }
    }
    rc = write_all(pgm_path, pgm, n, msg, msg_len);
    free(pgm);
    if (rc != TL_OK)
        return rc;

    base = strrchr(pgm_path, '/');
    base = base ? base + 1 : pgm_path;
    metres_text(out->origin_x_mm, ox, sizeof ox);
    metres_text(out->origin_y_mm, oy, sizeof oy);
    metres_text(TL_CELL_MM, res, sizeof res);
    n = (size_t)snprintf(
        yaml, sizeof yaml,
        "# nav2 map_server map of travlearn's cost grid (%s, frame %lu).\n"
        "# mode raw: each pixel is the OccupancyGrid value of /travlearn/costmap, 0 free ..\n"
        "# 100 lethal, 255 unknown (-1). negate and the thresholds are unused in raw mode but\n"
        "# map_server requires them. For a costmap StaticLayer, set trinary_costmap: false\n"
        "# (README, \"nav2\").\n"
        "image: %s\n"
        "mode: raw\n"
        "resolution: %s\n"
        "origin: [%s, %s, 0.0]\n"
        "negate: 0\n"
        "occupied_thresh: 0.65\n"
        "free_thresh: 0.196\n",
        source ? source : "travlearn", (unsigned long)out->frame, base, res, ox, oy);
    if (n >= sizeof yaml) {
        tl_msgf(msg, msg_len, "%s: the YAML does not fit", yaml_path);
        return TL_ERR_INPUT;
    }
    return write_all(yaml_path, (const uint8_t *)yaml, n, msg, msg_len);
}
