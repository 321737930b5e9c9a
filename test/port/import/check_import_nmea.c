/*
 * `travlearn import --folder DIR --nmea FILE`: poses from an NMEA log.
 * Four frames named by their UTC time against a log of a drive east at
 * 55.8 N (10 kn, RMC + GGA at 1 Hz) with a comment, an ignored GSV, a
 * line with a bad checksum, a junk latitude, a stationary epoch without a
 * course and, 100 s later, a fix 12 km away. The log's frames must carry
 * the interpolated positions, the held heading, and the re-centre of the
 * far frame in its FrameInput; the result counts every line's outcome.
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "travlearn/image.h"
#include "travlearn/import.h"
#include "travlearn/log.h"
#include "tl_check.h"
#include "tl_check_tmp.h"

#define W 32
#define H 24

static const char *const nmea_log =
    "# a drive east at 55.8 N, 10 kn\n"
    "$GPGSV,1,1,01,10,40,083,46*44\n"
    "$GPRMC,152500.00,A,5548.0000000,N,02336.0000000,E,10.000,90.00,091209,,,A*00\n"
    "$GPRMC,152500.00,A,5548.0000000,N,02336.0000000,E,10.000,90.00,091209,,,A*6E\n"
    "$GPGGA,152500.00,5548.0000000,N,02336.0000000,E,1,08,1.0,37.0,M,26.9,M,,*57\n"
    "$GPRMC,152501.00,A,5548.0000000,N,02336.0049331,E,10.000,90.00,091209,,,A*63\n"
    "$GPGGA,152501.00,5548.0000000,N,02336.0049331,E,1,08,1.0,37.0,M,26.9,M,,*5A\n"
    "$GPRMC,152502.00,A,5548.0000000,N,02336.0098661,E,10.000,90.00,091209,,,A*6C\n"
    "$GPGGA,152502.00,5548.0000000,N,02336.0098661,E,1,08,1.0,37.0,M,26.9,M,,*55\n"
    "$GPRMC,152503.00,A,5548.0000000,N,02336.0098661,E,0.000,,091209,,,A*7B\n"
    "$GPGGA,152503.00,8960.000000,N,02336.0098661,E,1,08,1.0,37.0,M,26.9,M,,*6F\n"
    "$GPGGA,152503.00,5548.0000000,N,02336.0098661,E,1,08,1.0,37.0,M,26.9,M,,*54\n"
    "$GPRMC,152640.00,A,5548.0000000,N,02347.5069058,E,10.000,90.00,091209,,,A*68\n"
    "$GPGGA,152640.00,5548.0000000,N,02347.5069058,E,1,08,1.0,37.0,M,26.9,M,,*51\n"
    "$GPRMC,152641.00,A,5548.0000000,N,02347.5118388,E,10.000,90.00,091209,,,A*60\n"
    "$GPGGA,152641.00,5548.0000000,N,02347.5118388,E,1,08,1.0,37.0,M,26.9,M,,*59\n";

/* 2009-12-09 15:25:00 UTC and three later frame times. */
static const char *const stems[4] = {"1260372300.000000", "1260372301.500000",
                                     "1260372303.000000", "1260372400.000000"};

static const char *camera_yaml =
    "image_width: 32\n"
    "image_height: 24\n"
    "camera_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [50.0, 0.0, 15.5, 0.0, 50.0, 11.5, 0.0, 0.0, 1.0]\n";

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(fputs(text, f) >= 0, 1);
    ck_assert_int_eq(fclose(f), 0);
}

static void write_folder(const char *dir)
{
    char p[600], msg[256];
    tl_img_t c, d;
    uint32_t k;
    memset(&c, 0, sizeof c);
    memset(&d, 0, sizeof d);
    c.width = d.width = W;
    c.height = d.height = H;
    c.channels = 3;
    c.depth_bytes = 1;
    c.stride = W * 3;
    d.channels = 1;
    d.depth_bytes = 2;
    d.stride = W * 2;
    c.data = calloc(W * H * 3, 1);
    d.data = calloc(W * H * 2, 1); /* no depth: no points, the poses are what is tested */
    ck_assert_ptr_nonnull(c.data);
    ck_assert_ptr_nonnull(d.data);
    snprintf(p, sizeof p, "%s/color", dir);
    ck_assert_int_eq(mkdir(p, 0700), 0);
    snprintf(p, sizeof p, "%s/depth", dir);
    ck_assert_int_eq(mkdir(p, 0700), 0);
    for (k = 0; k < 4; k++) {
        memset(c.data, (int)(40 * k), W * H * 3);
        snprintf(p, sizeof p, "%s/color/%s.png", dir, stems[k]);
        ck_assert_int_eq(tl_img_write_png(p, &c, msg, sizeof msg), TL_OK);
        snprintf(p, sizeof p, "%s/depth/%s.png", dir, stems[k]);
        ck_assert_int_eq(tl_img_write_png(p, &d, msg, sizeof msg), TL_OK);
    }
    free(c.data);
    free(d.data);
    snprintf(p, sizeof p, "%s/camera.yaml", dir);
    write_text(p, camera_yaml);
    snprintf(p, sizeof p, "%s/gps.nmea", dir);
    write_text(p, nmea_log);
}

/* A scratch folder with the frames, the camera and the NMEA log, and the
 * options that import it. */
typedef struct {
    char dir[256], yaml[300], nmea[300], out[300];
    tl_mount_t m;
} tl_fixture_t;

static void folder_opts(tl_fixture_t *f, tl_import_folder_opts_t *o)
{
    tl_tmpdir_make(f->dir, sizeof f->dir, "tl_import_nmea");
    write_folder(f->dir);
    snprintf(f->yaml, sizeof f->yaml, "%s/camera.yaml", f->dir);
    snprintf(f->nmea, sizeof f->nmea, "%s/gps.nmea", f->dir);
    snprintf(f->out, sizeof f->out, "%s/out.mcap", f->dir);
    memset(&f->m, 0, sizeof f->m);
    f->m.height_mm = 1000;
    memset(o, 0, sizeof *o);
    tl_import_common_default(&o->c);
    o->c.out_path = f->out;
    o->c.mount = &f->m;
    o->dir = f->dir;
    o->camera_info = f->yaml;
    o->depth_scale = 1000.0;
    o->nmea = f->nmea;
}

START_TEST(test_folder_nmea_poses)
{
    char msg[1024];
    tl_fixture_t f;
    tl_import_folder_opts_t o;
    tl_import_result_t res;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t lf;
    tl_nmea_origin_t origin;
    double at15[3], at2[3];
    folder_opts(&f, &o);
    ck_assert_msg(tl_import_folder(&o, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_uint_eq(res.frames, 4);
    /* Where the fixes are: 0.0049331 minutes of longitude a second. */
    tl_nmea_origin_clear(&origin);
    ck_assert_int_eq(tl_nmea_origin_set(&origin, 55.8, 23.6, 37.0, 1, msg, sizeof msg), TL_OK);
    tl_nmea_frame_coords(&origin, 55.8, 23.6 + 1.5 * 0.0049331 / 60.0, 37.0, at15);
    tl_nmea_frame_coords(&origin, 55.8, 23.6 + 0.0098661 / 60.0, 37.0, at2);
    ck_assert(res.has_nmea);
    /* What became of the 16 lines. */
    ck_assert_uint_eq(res.nmea.lines, 16);
    ck_assert_uint_eq(res.nmea.outcome[TL_NMEA_ACCEPTED], 12);
    ck_assert_uint_eq(res.nmea.outcome[TL_NMEA_ACCEPTED_PARTIAL], 1);
    ck_assert_uint_eq(res.nmea.outcome[TL_NMEA_UNREAD], 1);
    ck_assert_uint_eq(res.nmea.outcome[TL_NMEA_REJ_CHECKSUM], 1);
    ck_assert_uint_eq(res.nmea.outcome[TL_NMEA_NOT_SENTENCE], 1);
    ck_assert_str_eq(res.nmea.ignored[0].address, "GPGSV");
    ck_assert_uint_eq(res.nmea_fixes, 6);
    ck_assert_uint_eq(res.nmea_held, 1);
    ck_assert_uint_eq(res.nmea_recentres, 1);

    ck_assert_int_eq(tl_log_reader_open(&r, f.out, NULL), TL_OK);
    ck_assert_ptr_nonnull(strstr(tl_log_meta_get(r, "source"), "poses from NMEA"));
    /* Frame 0: the origin, facing east. */
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
    ck_assert_int_eq(lf.frame.pose.x_mm, 0);
    ck_assert_int_eq(lf.frame.pose.y_mm, 0);
    ck_assert_int_eq(lf.frame.pose.z_mm, 0);
    ck_assert_uint_eq(lf.frame.pose.heading, 0);
    ck_assert_int_eq(lf.frame.recentre_x, 0);
    /* Frame 1, 1.5 s later: halfway between the fixes of 1 and 2 s. */
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
    ck_assert_msg(fabs(lf.frame.pose.x_mm - 1000.0 * at15[0]) <= 1.0, "x %d, %.1f",
                  lf.frame.pose.x_mm, 1000.0 * at15[0]);
    ck_assert_msg(abs(lf.frame.pose.y_mm) <= 1, "y %d", lf.frame.pose.y_mm);
    ck_assert_msg(lf.frame.pose.heading <= 1 || lf.frame.pose.heading >= 65535, "%u",
                  lf.frame.pose.heading);
    /* Frame 2: standing still, the heading held. */
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
    ck_assert_msg(fabs(lf.frame.pose.x_mm - 1000.0 * at2[0]) <= 1.0, "x %d, %.1f",
                  lf.frame.pose.x_mm, 1000.0 * at2[0]);
    ck_assert_msg(lf.frame.pose.heading <= 1 || lf.frame.pose.heading >= 65535, "%u",
                  lf.frame.pose.heading);
    /* Frame 3: 12 km east, re-centred by about 12 km of whole map extents;
     * its pose is what is left. */
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 1);
    ck_assert_msg(abs(lf.frame.recentre_x * TL_MAP_EXTENT_MM - 12000000) <= TL_MAP_EXTENT_MM,
                  "recentre %d", lf.frame.recentre_x);
    ck_assert_msg(abs(lf.frame.pose.x_mm) <= TL_MAP_EXTENT_MM / 2 &&
                  abs(lf.frame.pose.y_mm) <= TL_MAP_EXTENT_MM / 2, "pose %d %d",
                  lf.frame.pose.x_mm, lf.frame.pose.y_mm);
    ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
    tl_log_reader_close(r);

    /* Both pose sources at once is refused. */
    o.poses_csv = f.nmea;
    ck_assert_int_eq(tl_import_folder(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "not both"));
    tl_tmpdir_remove(f.dir);
}
END_TEST

/* A log without one usable fix says what it held. */
START_TEST(test_folder_nmea_no_fix)
{
    char msg[1024];
    tl_fixture_t f;
    tl_import_folder_opts_t o;
    folder_opts(&f, &o);
    write_text(f.nmea, "$GPRMC,,V,,,,,,,,,,N*53\n$GPGGA,,,,,,0,00,99.99,,,,,,*48\nnot nmea\n");
    ck_assert_int_eq(tl_import_folder(&o, NULL, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_msg(strstr(msg, "no NMEA fix") != NULL && strstr(msg, "3 lines") != NULL &&
                  strstr(msg, "no '$' 1") != NULL, "%s", msg);
    tl_tmpdir_remove(f.dir);
}
END_TEST

TL_SUITE("import_nmea", test_folder_nmea_poses, test_folder_nmea_no_fix)
