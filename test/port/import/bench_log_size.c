/*
 * What a frame costs in a log (the current format, TL_LOG_FORMAT_VERSION), printed per case:
 *
 *   bench_log_size [--devdata DIR] [--quick]
 *
 *  - real colour frames of ../shared/devdata (1920 x 1200 frames cut to the
 *    centre 1280 x 720, KITTI's 1242 x 375 as they are) with their sparse
 *    lidar depth as points (every return, labelled by the geometric
 *    labeller);
 *  - dense synthetic depth at 1280 x 720, every pixel with range (ground,
 *    boxes and trunks, a far background), with and without stereo-like
 *    noise, paired with a real colour frame: every pixel a point (step 1),
 *    and every 4th (the importer's default step at this width);
 * each recorded through tl_log_writer as a live run records it, read back
 * through tl_log_reader and compared bit for bit with what was written.
 * For each it prints the coded image, the points, the whole chunk, the
 * same frame in log format 2 (image and points twice, uncompressed), and
 * the CPU time to write and to read it. A benchmark: it prints numbers and
 * fails only when a frame does not read back exactly.
 *
 * --quick (the ctest smoke run): one small synthetic frame and one devdata
 * frame if the data is there.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "travlearn/image.h"
#include "travlearn/import.h"
#include "travlearn/log.h"

#define W 1280u
#define H 720u

static double cpu_ms(void)
{
    return 1000.0 * (double)clock() / (double)CLOCKS_PER_SEC;
}

typedef struct {
    uint8_t *rgb;               /* w x h x 3 */
    uint16_t *depth;            /* w x h, mm, 0 none */
    uint32_t w, h;
    tl_config_t cfg;
} scene_t;

static int failures;

/* One case: the frame through the writer and back; prints one row. */
static void run_case(const char *name, const scene_t *s, uint32_t step, const char *tmpdir)
{
    tl_depth_view_t dv;
    tl_depth_opts_t dopt;
    tl_labeler_t *lab = malloc(sizeof *lab);
    uint32_t max = tl_depth_max_points(s->w, s->h, step), n = 0;
    tl_point_t *pts = malloc((size_t)(max ? max : 1) * sizeof *pts);
    tl_log_writer_t *lw = NULL;
    tl_log_reader_t *r = NULL;
    tl_log_frame_size_t sz;
    tl_log_frame_t lf;
    tl_frame_t f;
    tl_pose_t pose;
    char path[600], msg[512];
    double t0, t1, t2;
    uint64_t v2;
    int ok;
    if (!lab || !pts) {
        fprintf(stderr, "bench_log_size: out of memory\n");
        exit(1);
    }
    memset(&dv, 0, sizeof dv);
    dv.width = s->w;
    dv.height = s->h;
    dv.stride = s->w * 2u;
    dv.kind = TL_DEPTH_U16;
    dv.data = (const uint8_t *)s->depth;
    dv.units_per_metre = 1000.0;
    tl_depth_opts_default(&dopt);
    dopt.step = step;
    memset(&pose, 0, sizeof pose);
    pose.x_mm = 1234567;
    pose.y_mm = -765432;
    pose.heading = 12000;
    tl_labeler_init(lab);
    if (tl_depth_to_points(&dv, &s->cfg, &pose, &dopt, lab, pts, max, &n, msg, sizeof msg) !=
        TL_OK) {
        fprintf(stderr, "bench_log_size: %s: %s\n", name, msg);
        exit(1);
    }
    memset(&f, 0, sizeof f);
    f.t_ns = 1700000000000000000ull;
    f.image.width = (uint16_t)s->w;
    f.image.height = (uint16_t)s->h;
    f.image.stride = s->w * 3u;
    f.image.data = s->rgb;
    f.points = pts;
    f.n_points = n;
    f.pose = pose;

    snprintf(path, sizeof path, "%s/bench.mcap", tmpdir);
    t0 = cpu_ms();
    if (tl_log_writer_open(&lw, path, &s->cfg, NULL, NULL) != TL_OK ||
        tl_log_write_frame(lw, &f, NULL, 0, NULL) != TL_OK) {
        fprintf(stderr, "bench_log_size: %s: %s\n", name, tl_log_writer_error(lw));
        exit(1);
    }
    tl_log_writer_last_frame(lw, &sz);
    if (tl_log_writer_close(lw) != TL_OK) {
        fprintf(stderr, "bench_log_size: %s: close failed\n", name);
        exit(1);
    }
    t1 = cpu_ms();
    ok = tl_log_reader_open(&r, path, NULL) == TL_OK && tl_log_read_frame(r, &lf) == 1;
    t2 = cpu_ms();
    if (ok) {
        uint32_t y;
        ok = lf.frame.n_points == n && lf.size.chunk_bytes > 0u &&
             lf.size.image_bytes == sz.image_bytes && lf.size.points_bytes == sz.points_bytes &&
             memcmp(lf.frame.points, pts, (size_t)n * sizeof *pts) == 0 &&
             memcmp(&lf.frame.pose, &pose, sizeof pose) == 0;
        for (y = 0; ok && y < s->h; y++)
            ok = memcmp(lf.frame.image.data + (size_t)y * lf.frame.image.stride,
                        s->rgb + (size_t)y * s->w * 3u, (size_t)s->w * 3u) == 0;
    }
    tl_log_reader_close(r);
    (void)unlink(path);
    /* Format 2: FrameInput (image + 20 bytes a point) and the standard
     * copies (image again, 20 bytes a point again), headers aside. */
    v2 = 2u * ((uint64_t)s->w * s->h * 3u + 20u * (uint64_t)n);
    printf("%-34s %4ux%-4u %7lu pts  image %9lu  points %9lu  frame %9lu B = %5.2f MB  "
           "(format 2: %5.2f MB, %4.1fx)  write %5.0f ms  read %5.0f ms%s\n",
           name, (unsigned)s->w, (unsigned)s->h, (unsigned long)n, (unsigned long)sz.image_bytes,
           (unsigned long)sz.points_bytes, (unsigned long)sz.chunk_bytes,
           (double)sz.chunk_bytes / 1e6, (double)v2 / 1e6,
           (double)v2 / (double)(sz.chunk_bytes ? sz.chunk_bytes : 1u), t1 - t0, t2 - t1,
           ok ? "" : "  READ BACK DIFFERS");
    if (!ok)
        failures++;
    free(pts);
    free(lab);
}

/* The default config for a w x h camera: 90 degree field of view, 1.5 m
 * high, pitched 7.5 degrees down. */
static void camera(tl_config_t *cfg, uint32_t w, uint32_t h)
{
    tl_config_default(cfg);
    cfg->image_width = (uint16_t)w;
    cfg->image_height = (uint16_t)h;
    cfg->fx_milli = (int32_t)(w * 500u);
    cfg->fy_milli = (int32_t)(w * 500u);
    cfg->cx_milli = (int32_t)(w * 500u);
    cfg->cy_milli = (int32_t)(h * 500u);
    cfg->cam_height_mm = 1500;
    cfg->cam_pitch = (uint16_t)(65536u * 75u / 3600u);
}

/* Dense depth of a synthetic scene for cfg's camera: a ground plane, two
 * boxes and a row of trunks, a background at 60 m behind everything (so
 * every pixel has range); noise (per mille of depth, deterministic) like
 * a stereo matcher's. */
static void synth_depth(scene_t *s, uint32_t noise_permille)
{
    const double fx = s->cfg.fx_milli / 1000.0, fy = s->cfg.fy_milli / 1000.0;
    const double cx = s->cfg.cx_milli / 1000.0, cy = s->cfg.cy_milli / 1000.0;
    const double h = s->cfg.cam_height_mm / 1000.0, sp = 0.1305262, cp = 0.9914449; /* 7.5 deg */
    uint32_t u, v, rng = 12345u;
    for (v = 0; v < s->h; v++) {
        for (u = 0; u < s->w; u++) {
            /* optical ray (x right, y down, z forward), then body frame */
            double xr = (u + 0.5 - cx) / fx, yr = (v + 0.5 - cy) / fy;
            double fwd = cp - sp * yr, down = sp + cp * yr; /* per unit optical z */
            double z = 60.0 / (fwd > 0.05 ? fwd : 0.05), t;
            double lat;
            if (down > 1e-6) {
                t = h / down;           /* optical z where the ray meets the ground */
                if (t * fwd < 60.0)
                    z = t;
            }
            /* boxes: faces at 8 m (lateral -3..-1 m) and 14 m (1..4 m), 1.2 m high */
            lat = xr; /* lateral per unit z */
            if (fwd > 0) {
                double zb = 8.0 / fwd, y_at = lat * zb, hgt = h - down * zb;
                if (zb < z && y_at > -3.0 && y_at < -1.0 && hgt > 0 && hgt < 1.2)
                    z = zb;
                zb = 14.0 / fwd;
                y_at = lat * zb;
                hgt = h - down * zb;
                if (zb < z && y_at > 1.0 && y_at < 4.0 && hgt > 0 && hgt < 1.2)
                    z = zb;
                /* trunks every 3 m at 25 m, 0.4 m wide, 6 m tall */
                zb = 25.0 / fwd;
                y_at = lat * zb;
                hgt = h - down * zb;
                if (zb < z && hgt > 0 && hgt < 6.0) {
                    double m = y_at - 3.0 * (double)(long)(y_at / 3.0);
                    if (m < 0)
                        m += 3.0;
                    if (m < 0.4)
                        z = zb;
                }
            }
            if (noise_permille) {
                rng = rng * 1664525u + 1013904223u;
                z *= 1.0 + ((double)(rng >> 8) / 16777216.0 - 0.5) * 2.0 * noise_permille / 1000.0;
            }
            s->depth[(size_t)v * s->w + u] = (uint16_t)(z * 1000.0 + 0.5);
        }
    }
}

/* A devdata frame: colour and depth, the centre w x h of a larger one. */
static int load_devdata(const char *dir, const char *name, unsigned idx, uint32_t maxw,
                        uint32_t maxh, scene_t *s)
{
    char path[1200], msg[512];
    tl_img_t c, d;
    tl_camera_info_t ci;
    uint32_t x0, y0, y;
    snprintf(path, sizeof path, "%s/%s/color/%04u.png", dir, name, idx);
    if (tl_img_read(path, 3, 1, 0, 0, &c, msg, sizeof msg) != TL_OK)
        return 0;
    snprintf(path, sizeof path, "%s/%s/depth/%04u.png", dir, name, idx);
    if (tl_img_read(path, 1, 2, 0, 0, &d, msg, sizeof msg) != TL_OK) {
        tl_img_free(&c);
        return 0;
    }
    snprintf(path, sizeof path, "%s/%s/camera_info.yaml", dir, name);
    if (tl_camera_info_read(path, &ci, msg, sizeof msg) != TL_OK || d.width != c.width ||
        d.height != c.height) {
        tl_img_free(&c);
        tl_img_free(&d);
        return 0;
    }
    s->w = c.width < maxw ? c.width : maxw;
    s->h = c.height < maxh ? c.height : maxh;
    x0 = (c.width - s->w) / 2u;
    y0 = (c.height - s->h) / 2u;
    ci.width = s->w;
    ci.height = s->h;
    ci.cx -= x0;
    ci.cy -= y0;
    camera(&s->cfg, s->w, s->h);
    if (tl_camera_info_to_config(&ci, &s->cfg, msg, sizeof msg) != TL_OK) {
        tl_img_free(&c);
        tl_img_free(&d);
        return 0;
    }
    s->rgb = malloc((size_t)s->w * s->h * 3u);
    s->depth = malloc((size_t)s->w * s->h * 2u);
    for (y = 0; y < s->h; y++) {
        memcpy(s->rgb + (size_t)y * s->w * 3u, c.data + (size_t)(y0 + y) * c.stride + x0 * 3u,
               (size_t)s->w * 3u);
        memcpy(s->depth + (size_t)y * s->w, d.data + (size_t)(y0 + y) * d.stride + x0 * 2u,
               (size_t)s->w * 2u);
    }
    tl_img_free(&c);
    tl_img_free(&d);
    return 1;
}

static void scene_free(scene_t *s)
{
    free(s->rgb);
    free(s->depth);
    memset(s, 0, sizeof *s);
}

int main(int argc, char **argv)
{
    static const struct {
        const char *name;
        uint32_t idx;
    } real[] = {{"rellis_example", 0}, {"monoforce_husky", 0}, {"monoforce_marv", 0},
                {"monoforce_tradr", 0}, {"kitti_0926_sfnd", 0}, {"kitti_0926_sfnd", 20}};
    const char *dev = NULL, *env = getenv("TL_SHARED_DIR");
    char devbuf[900], tmpdir[] = "/tmp/bench_log_size_XXXXXX", label[128];
    int quick = 0, a, have_dev = 0;
    size_t i;
    scene_t s, colour;
    for (a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[a], "--devdata") == 0 && a + 1 < argc)
            dev = argv[++a];
        else {
            fprintf(stderr, "usage: bench_log_size [--devdata DIR] [--quick]\n");
            return 2;
        }
    }
    if (!dev) {
        snprintf(devbuf, sizeof devbuf, "%s/devdata", env && *env ? env : "../shared");
        dev = devbuf;
    }
    if (!mkdtemp(tmpdir)) {
        perror("bench_log_size: mkdtemp");
        return 1;
    }
    printf("bytes per frame in a travlearn log (format %d); format 2 stored image and points "
           "twice, uncompressed\n",
           TL_LOG_FORMAT_VERSION);

    /* Real frames with their sparse lidar. */
    memset(&colour, 0, sizeof colour);
    for (i = 0; i < sizeof real / sizeof real[0]; i++) {
        memset(&s, 0, sizeof s);
        if (strlen(dev) > 900u || !load_devdata(dev, real[i].name, (unsigned)real[i].idx, W, H, &s))
            continue;
        have_dev = 1;
        snprintf(label, sizeof label, "real %s/%04u + lidar", real[i].name,
                 (unsigned)real[i].idx);
        run_case(label, &s, 1, tmpdir);
        if (!colour.rgb && s.w == W && s.h == H) {
            colour = s; /* the colour for the synthetic depth below */
            colour.depth = NULL;
            free(s.depth);
        } else {
            scene_free(&s);
        }
        if (quick)
            break;
    }
    if (!have_dev)
        printf("(no real frames: %s is not there)\n", dev);

    /* Dense synthetic depth. */
    memset(&s, 0, sizeof s);
    s.w = quick ? 320u : W;
    s.h = quick ? 240u : H;
    camera(&s.cfg, s.w, s.h);
    s.depth = malloc((size_t)s.w * s.h * 2u);
    if (colour.rgb && !quick) {
        s.rgb = colour.rgb;
    } else {
        uint32_t k, x = 7u;
        s.rgb = malloc((size_t)s.w * s.h * 3u);
        for (k = 0; k < s.w * s.h * 3u; k++) {
            x = x * 1103515245u + 12345u;
            s.rgb[k] = (uint8_t)(96u + ((k / 3u) % s.w) / 8u + ((x >> 16) & 15u));
        }
    }
    synth_depth(&s, 0);
    run_case("dense synthetic depth, step 1", &s, 1, tmpdir);
    if (!quick) {
        run_case("dense synthetic depth, step 4", &s, 4, tmpdir);
        synth_depth(&s, 5);
        run_case("dense depth + 0.5% noise, step 1", &s, 1, tmpdir);
        synth_depth(&s, 20);
        run_case("dense depth + 2% noise, step 1", &s, 1, tmpdir);
    }
    if (s.rgb != colour.rgb)
        free(s.rgb);
    free(s.depth);
    free(colour.rgb);
    (void)rmdir(tmpdir);
    if (failures) {
        printf("FAIL: %d frames did not read back exactly\n", failures);
        return 1;
    }
    return 0;
}
