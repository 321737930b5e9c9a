/*
 * The outputs for Foxglove and nav2 beyond what test/interop decodes: the
 * map_server export loaded the way nav2_map_server loads it (its documented
 * rules, implemented here) and checked cell by cell against the grid; the
 * class images; the camera mount's quaternion; an output file with the
 * inputs read back by our own reader.
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>

#include "log_check.h"

#define PI 3.14159265358979323846

/* ------------------------------------------------------------------------ */
/* map_server's loader (nav2_map_server/src/map_io.cpp, loadMapYaml and      */
/* loadMapFromFile), as documented: written here from those rules, not from  */
/* our writer.                                                               */
/* ------------------------------------------------------------------------ */

typedef enum { MODE_TRINARY, MODE_SCALE, MODE_RAW } map_mode_t;

typedef struct {
    char image[512];
    map_mode_t mode;
    double resolution, origin[3], occupied_thresh, free_thresh;
    int negate;
    int have_resolution, have_origin, have_occupied, have_free, have_negate;
} map_yaml_t;

typedef struct {
    uint32_t width, height;
    double resolution, origin_x, origin_y;
    int8_t *data;               /* OccupancyGrid: row 0 south */
} map_grid_t;

static char *trim(char *s)
{
    char *e;
    while (*s == ' ' || *s == '\t')
        s++;
    e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n'))
        *--e = '\0';
    return s;
}

/* A flat YAML map of scalars and one flow sequence (origin), as map files
 * are; '#' starts a comment. Keys map_server requires must all be there. */
static void load_map_yaml(const char *path, map_yaml_t *y)
{
    size_t len;
    char *text = (char *)read_file(path, &len), *line, *save = NULL;
    const char *slash;
    char image[256] = "";
    text[len] = '\0';
    memset(y, 0, sizeof *y);
    y->mode = MODE_TRINARY; /* "mode" absent: trinary */
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char *hash = strchr(line, '#'), *colon, *key, *val;
        if (hash)
            *hash = '\0';
        colon = strchr(line, ':');
        if (!colon)
            continue;
        *colon = '\0';
        key = trim(line);
        val = trim(colon + 1);
        if (strcmp(key, "image") == 0) {
            snprintf(image, sizeof image, "%s", val);
        } else if (strcmp(key, "mode") == 0) {
            ck_assert_msg(strcmp(val, "trinary") == 0 || strcmp(val, "scale") == 0 ||
                              strcmp(val, "raw") == 0,
                          "map_server: invalid mode '%s'", val);
            y->mode = val[0] == 't' ? MODE_TRINARY : val[0] == 's' ? MODE_SCALE : MODE_RAW;
        } else if (strcmp(key, "resolution") == 0) {
            y->resolution = strtod(val, NULL);
            y->have_resolution = 1;
        } else if (strcmp(key, "origin") == 0) {
            char *p = val, *end;
            int n = 0;
            ck_assert_msg(*p == '[', "origin is not a sequence: %s", val);
            p++;
            while (n < 3) {
                y->origin[n++] = strtod(p, &end);
                ck_assert_ptr_ne(end, p);
                p = end;
                while (*p == ' ')
                    p++;
                if (*p == ',')
                    p++;
                else
                    break;
            }
            ck_assert_msg(n == 3 && *p == ']', "origin should have 3 elements: %s", val);
            y->have_origin = 1;
        } else if (strcmp(key, "negate") == 0) {
            /* an int, else a bool */
            y->negate = strcmp(val, "true") == 0 ? 1 : strcmp(val, "false") == 0 ? 0 : atoi(val);
            y->have_negate = 1;
        } else if (strcmp(key, "occupied_thresh") == 0) {
            y->occupied_thresh = strtod(val, NULL);
            y->have_occupied = 1;
        } else if (strcmp(key, "free_thresh") == 0) {
            y->free_thresh = strtod(val, NULL);
            y->have_free = 1;
        }
    }
    ck_assert_msg(image[0], "map_server: the image tag is missing or empty");
    ck_assert_msg(y->have_resolution && y->have_origin && y->have_negate && y->have_occupied &&
                      y->have_free,
                  "map_server requires resolution, origin, negate, occupied_thresh, free_thresh");
    /* A relative image is relative to the YAML's folder. */
    slash = strrchr(path, '/');
    if (image[0] == '/' || !slash)
        snprintf(y->image, sizeof y->image, "%s", image);
    else
        snprintf(y->image, sizeof y->image, "%.*s/%s", (int)(slash - path), path, image);
    free(text);
}

/* Binary or plain PGM, 8-bit; comments allowed in the header. */
static uint8_t *load_pgm(const char *path, uint32_t *w, uint32_t *h)
{
    size_t len, at = 2;
    uint8_t *buf = read_file(path, &len), *px;
    unsigned long v[3];
    int k, plain;
    ck_assert_msg(len > 2 && buf[0] == 'P' && (buf[1] == '5' || buf[1] == '2'), "%s: not a PGM",
                  path);
    plain = buf[1] == '2';
    for (k = 0; k < 3; k++) {
        for (;;) {
            while (at < len && (buf[at] == ' ' || buf[at] == '\t' || buf[at] == '\n' ||
                                buf[at] == '\r'))
                at++;
            if (at < len && buf[at] == '#') {
                while (at < len && buf[at] != '\n')
                    at++;
                continue;
            }
            break;
        }
        v[k] = 0;
        ck_assert(at < len && buf[at] >= '0' && buf[at] <= '9');
        while (at < len && buf[at] >= '0' && buf[at] <= '9')
            v[k] = v[k] * 10u + (unsigned long)(buf[at++] - '0');
    }
    ck_assert_msg(v[2] == 255u, "%s: maxval %lu (8-bit expected)", path, v[2]);
    at++; /* the one whitespace byte after maxval */
    *w = (uint32_t)v[0];
    *h = (uint32_t)v[1];
    px = (uint8_t *)malloc((size_t)*w * *h);
    ck_assert_ptr_nonnull(px);
    if (plain) {
        size_t i;
        char *end = (char *)buf + at;
        buf[len] = '\0';
        for (i = 0; i < (size_t)*w * *h; i++)
            px[i] = (uint8_t)strtoul(end, &end, 10);
    } else {
        ck_assert_uint_eq(len - at, (size_t)*w * *h);
        memcpy(px, buf + at, len - at);
    }
    free(buf);
    return px;
}

/* loadMapFromFile: each pixel's shade (0 black .. 1 white), its
 * occupancy by the mode, row y of the image into grid row height - 1 - y. */
static void map_server_load(const char *yaml_path, map_grid_t *g)
{
    map_yaml_t y;
    uint8_t *px;
    uint32_t row, col;
    load_map_yaml(yaml_path, &y);
    px = load_pgm(y.image, &g->width, &g->height);
    g->resolution = y.resolution;
    g->origin_x = y.origin[0];
    g->origin_y = y.origin[1];
    g->data = (int8_t *)malloc((size_t)g->width * g->height);
    ck_assert_ptr_nonnull(g->data);
    for (row = 0; row < g->height; row++) {
        for (col = 0; col < g->width; col++) {
            double shade = (double)px[(size_t)row * g->width + col] / 255.0;
            double occ = y.negate ? shade : 1.0 - shade;
            int8_t cell;
            switch (y.mode) {
            case MODE_TRINARY:
                cell = y.occupied_thresh < occ ? 100 : occ < y.free_thresh ? 0 : -1;
                break;
            case MODE_SCALE: /* PGM has no alpha: every pixel is opaque */
                if (y.occupied_thresh < occ)
                    cell = 100;
                else if (occ < y.free_thresh)
                    cell = 0;
                else
                    cell = (int8_t)rint((occ - y.free_thresh) /
                                        (y.occupied_thresh - y.free_thresh) * 100.0);
                break;
            default: { /* raw: the shade itself, 0..100, else unknown */
                double pct = round(shade * 255.0);
                cell = pct >= 0.0 && pct <= 100.0 ? (int8_t)pct : -1;
                break;
            }
            }
            g->data[(size_t)g->width * (g->height - row - 1u) + col] = cell;
        }
    }
    free(px);
}

/* nav2_costmap_2d StaticLayer::interpretValue with the defaults
 * lethal_cost_threshold 100, unknown_cost_value 255 (-1) and (nav2 after
 * PR 5781; before it 99 became 251) inscribed_obstacle_cost_value 99. */
static uint8_t static_layer_cost(int8_t occupancy, int trinary, int track_unknown)
{
    uint8_t value = (uint8_t)occupancy;
    if (value == 255u)
        return track_unknown ? 255u : 0u;
    if (value == 99u)
        return 253u;
    if (value >= 100u)
        return 254u;
    if (trinary)
        return 0u;
    return (uint8_t)((double)value / 100.0 * 254.0);
}

START_TEST(test_map_server_loads_the_grid)
{
    tl_output_t *out = (tl_output_t *)calloc(1, sizeof *out);
    map_grid_t g;
    char prefix[512], msg[512];
    size_t len;
    uint8_t *yaml;
    uint32_t i, differ = 0, graded = 0;
    ck_assert_ptr_nonnull(out);
    make_tmp_dir();
    /* Every cost value, in a pattern that is not symmetric north-south or
     * east-west, so a flipped or transposed image is caught. */
    for (i = 0; i < TL_MAP_CELLS; i++)
        out->cost[i] = (uint8_t)((i * 7u + i / TL_MAP_SIZE * 3u) % 256u);
    out->cost[0] = TL_COST_LETHAL;                /* south-west corner */
    out->cost[TL_MAP_CELLS - 1] = TL_COST_UNKNOWN; /* north-east corner */
    out->origin_x_mm = -20400;
    out->origin_y_mm = 3600;
    out->frame = 7;
    snprintf(prefix, sizeof prefix, "%s/run_map", tmp_dir);
    ck_assert_msg(tl_map_write(prefix, out, "check_log_outputs", msg, sizeof msg) == TL_OK, "%s",
                  msg);

    map_server_load(tmp_path("run_map.yaml"), &g);
    ck_assert_uint_eq(g.width, TL_MAP_SIZE);
    ck_assert_uint_eq(g.height, TL_MAP_SIZE);
    ck_assert(fabs(g.resolution - TL_CELL_MM / 1000.0) < 1e-12);
    ck_assert(fabs(g.origin_x - -20.4) < 1e-12);
    ck_assert(fabs(g.origin_y - 3.6) < 1e-12);
    for (i = 0; i < TL_MAP_CELLS; i++) {
        int8_t want = tl_cost_to_occupancy(out->cost[i]);
        if (g.data[i] != want && differ++ < 5)
            fprintf(stderr, "cell %u: map_server %d, OccupancyGrid %d\n", i, g.data[i], want);
        graded += want > 0 && want < 99;
    }
    ck_assert_msg(differ == 0, "%u cells differ from the OccupancyGrid", differ);
    ck_assert_int_eq(g.data[0], 100);
    ck_assert_int_eq(g.data[TL_MAP_CELLS - 1], -1);
    ck_assert_uint_gt(graded, 1000);

    /* What a costmap's StaticLayer makes of them (the README's table):
     * trinary_costmap true (nav2's default) flattens every graded cell to
     * free; false keeps them, in order. */
    for (i = 0; i < TL_MAP_CELLS; i++) {
        int8_t occ = g.data[i];
        if (occ > 0 && occ < 99)
            ck_assert_uint_eq(static_layer_cost(occ, 1, 1), 0);
        if (occ == -1)
            ck_assert_uint_eq(static_layer_cost(occ, 0, 0), 0); /* track_unknown_space false */
    }
    ck_assert_uint_eq(static_layer_cost(tl_cost_to_occupancy(1), 0, 1), 2);
    ck_assert_uint_eq(static_layer_cost(tl_cost_to_occupancy(252), 0, 1), 248);
    ck_assert_uint_eq(static_layer_cost(tl_cost_to_occupancy(253), 0, 1), 253);
    ck_assert_uint_eq(static_layer_cost(tl_cost_to_occupancy(254), 0, 1), 254);
    ck_assert_uint_eq(static_layer_cost(tl_cost_to_occupancy(255), 0, 1), 255);
    ck_assert_uint_eq(static_layer_cost(tl_cost_to_occupancy(0), 0, 1), 0);
    for (i = 1; i < 254; i++)
        ck_assert_uint_le(static_layer_cost(tl_cost_to_occupancy((uint8_t)i), 0, 1),
                          static_layer_cost(tl_cost_to_occupancy((uint8_t)(i + 1)), 0, 1));

    /* The YAML says raw (trinary would keep 3 values) and names the PGM
     * beside it by its file name, so the pair can be moved together. */
    yaml = read_file(tmp_path("run_map.yaml"), &len);
    yaml[len] = '\0';
    ck_assert_ptr_nonnull(strstr((char *)yaml, "\nmode: raw\n"));
    ck_assert_ptr_nonnull(strstr((char *)yaml, "\nimage: run_map.pgm\n"));
    ck_assert_ptr_nonnull(strstr((char *)yaml, "origin: [-20.4, 3.6, 0.0]"));
    free(yaml);
    free(g.data);

    /* A folder that is not there: the error names the file. */
    snprintf(prefix, sizeof prefix, "%s/missing/run_map", tmp_dir);
    ck_assert_int_eq(tl_map_write(prefix, out, NULL, msg, sizeof msg), TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "missing/run_map.pgm: cannot create"));
    remove_tmp_dir();
    free(out);
}
END_TEST

/* The loader itself: a hand-made trinary map, negated, with a comment in
 * the PGM header, loads as map_server's rules say. */
START_TEST(test_map_server_rules)
{
    static const uint8_t pgm[] = "P5\n# c\n3 2\n255\n\x00\x80\xff\xfe\x01\x66";
    FILE *fp;
    map_grid_t g;
    make_tmp_dir();
    fp = fopen(tmp_path("t.pgm"), "wb");
    ck_assert_ptr_nonnull(fp);
    fwrite(pgm, 1, sizeof pgm - 1, fp);
    fclose(fp);
    fp = fopen(tmp_path("t.yaml"), "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp, "image: t.pgm\nresolution: 0.05\norigin: [1.0, -2.5, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    fclose(fp);
    map_server_load(tmp_path("t.yaml"), &g);
    /* top row (0, 128, 255) is grid row 1: black occupied, grey unknown, white free */
    ck_assert_int_eq(g.data[3], 100);
    ck_assert_int_eq(g.data[4], -1);
    ck_assert_int_eq(g.data[5], 0);
    ck_assert_int_eq(g.data[0], 0);   /* 254: free */
    ck_assert_int_eq(g.data[1], 100); /* 1: occupied */
    ck_assert_int_eq(g.data[2], -1);  /* 102: occ 0.6, between the thresholds */
    free(g.data);
    remove_tmp_dir();
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Class images, mount, with-inputs                                         */
/* ------------------------------------------------------------------------ */

START_TEST(test_class_images)
{
    tl_output_t *out = (tl_output_t *)calloc(1, sizeof *out);
    uint8_t ids[37 * 21], rgb[37 * 21 * 3];
    ck_assert_ptr_nonnull(out);
    /* 37 x 21 with 8-pixel windows from row 5: 5 columns (the last at
     * x 29..36, over the 5-pixel remainder) and 2 rows (the lower at 13..20,
     * the top one at 5..12); the rows above 5 are no window. */
    out->window = 8;
    out->win_cols = 5;
    out->win_rows = 2;
    out->win_top = 5;
    out->image_width = 37;
    out->image_height = 21;
    out->windows[0].cls = TL_CLASS_GROUND;
    out->windows[3].cls = TL_CLASS_OBSTACLE;
    out->windows[4].cls = TL_CLASS_GROUND;
    out->windows[6].cls = TL_CLASS_UNKNOWN;
    tl_class_ids_image(out, 37, 21, ids);
    ck_assert_uint_eq(ids[0], TL_CLASS_IMAGE_NONE);            /* above the grid */
    ck_assert_uint_eq(ids[5 * 37 + 0], TL_CLASS_GROUND);
    ck_assert_uint_eq(ids[12 * 37 + 7], TL_CLASS_GROUND);
    ck_assert_uint_eq(ids[5 * 37 + 31], TL_CLASS_OBSTACLE);
    ck_assert_uint_eq(ids[5 * 37 + 32], TL_CLASS_GROUND);      /* the last column */
    ck_assert_uint_eq(ids[13 * 37 + 10], TL_CLASS_UNKNOWN);
    ck_assert_uint_eq(ids[20 * 37 + 10], TL_CLASS_UNKNOWN);
    tl_class_colors_image(ids, sizeof ids, rgb);
    ck_assert(memcmp(rgb + (5 * 37 + 0) * 3, "\xff\xff\x00", 3) == 0);
    ck_assert(memcmp(rgb + (5 * 37 + 31) * 3, "\xff\x00\xff", 3) == 0);
    ck_assert(memcmp(rgb + (13 * 37 + 10) * 3, "\x80\x80\x80", 3) == 0);
    ck_assert(memcmp(rgb, "\x00\x00\x00", 3) == 0);
    free(out);
}
END_TEST

START_TEST(test_mount_quaternion)
{
    double q[4];
    tl_mount_quaternion(0, 0, q);
    ck_assert(q[0] == 0.0 && q[1] == 0.0 && q[2] == 0.0 && q[3] == 1.0);
    /* pitch alone: about +y, down positive; a negative pitch stays small */
    tl_mount_quaternion(TL_DEG(-10), 0, q);
    ck_assert(fabs(q[1] - sin(-5.0 * PI / 180.0)) < 1e-4 && q[3] > 0.99);
    tl_mount_quaternion(0, TL_DEG(20), q);
    ck_assert(fabs(q[0] - sin(10.0 * PI / 180.0)) < 1e-4 && fabs(q[1]) < 1e-12);
}
END_TEST

START_TEST(test_with_inputs_reads_back)
{
    seq_t q;
    tl_config_t cfg;
    tl_output_t *out = (tl_output_t *)calloc(1, sizeof *out);
    tl_log_outputs_t *o = NULL;
    tl_log_outputs_opts_t opts = {1};
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_log_status_t st;
    tl_step_digest_t d = {1, 2, 3};
    char msg[512];
    uint32_t k, i;
    ck_assert_ptr_nonnull(out);
    make_tmp_dir();
    small_config(&cfg, 24, 16);
    seq_make(&q, 4, 24, 16, 10);
    ck_assert_int_eq(tl_log_outputs_open(&o, tmp_path("all.mcap"), &cfg, NULL, &opts, msg,
                                         sizeof msg),
                     TL_OK);
    for (k = 0; k < q.n; k++) {
        memset(&lf, 0, sizeof lf);
        lf.index = k;
        lf.frame = q.s[k].f;
        lf.can = q.s[k].can;
        lf.n_can = q.s[k].n_can;
        out->frame = k;
        out->t_ns = q.s[k].f.t_ns;
        ck_assert_int_eq(tl_log_outputs_write(o, &lf, out, &d), TL_OK);
    }
    ck_assert_int_eq(tl_log_outputs_close(o, msg, sizeof msg), TL_OK);
    /* Our reader: an output log with every channel, no frames to replay,
     * nothing taken for damage. */
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("all.mcap"), NULL), TL_OK);
    ck_assert_str_eq(tl_log_meta_get(r, "log_kind"), "replay_output");
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
    tl_log_reader_status(r, &st);
    ck_assert(st.complete);
    ck_assert_uint_eq(st.damage_reports, 0);
    ck_assert_uint_eq(tl_log_channel_count(r), 17); /* with the two confidence grids */
    for (i = 0; i < tl_log_channel_count(r); i++) {
        tl_log_channel_info_t c;
        ck_assert_int_eq(tl_log_channel_get(r, i, &c), TL_OK);
        if (strcmp(c.topic, "/tf_static") == 0)
            ck_assert_uint_eq(c.messages, 1);
        else if (strcmp(c.topic, "/vehicle/bumper_can") != 0)
            ck_assert_msg(c.messages == q.n, "%s: %lu messages", c.topic,
                          (unsigned long)c.messages);
    }
    tl_log_reader_close(r);
    seq_free(&q);
    remove_tmp_dir();
    free(out);
}
END_TEST

/* The confidence grids: each cell's 0..100 where its cost is known, the
 * unknown ones -1 in the OccupancyGrid and 255 in the Costmap. */
START_TEST(test_confidence_values)
{
    tl_output_t *out = (tl_output_t *)calloc(1, sizeof *out);
    static uint8_t occ[TL_MAP_CELLS], raw[TL_MAP_CELLS];
    ck_assert_ptr_nonnull(out);
    memset(out->cost, TL_COST_UNKNOWN, sizeof out->cost);
    out->cost[0] = 0;
    out->confidence[0] = 75;
    out->cost[1] = TL_COST_LETHAL;
    out->confidence[1] = 100;
    out->cost[2] = 120;
    out->confidence[2] = 0;
    tl_confidence_values(out, 1, occ);
    tl_confidence_values(out, 0, raw);
    ck_assert_uint_eq(occ[0], 75);
    ck_assert_uint_eq(occ[1], 100);
    ck_assert_uint_eq(occ[2], 0);
    ck_assert_int_eq((int8_t)occ[3], -1);
    ck_assert_uint_eq(raw[0], 75);
    ck_assert_uint_eq(raw[3], 255);
    ck_assert_uint_eq(raw[TL_MAP_CELLS - 1u], 255);
    free(out);
}
END_TEST

LOG_SUITE("log outputs", test_map_server_loads_the_grid, test_map_server_rules,
          test_class_images, test_mount_quaternion, test_with_inputs_reads_back,
          test_confidence_values)
