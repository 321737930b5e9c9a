/*
 * Ground truth from the simulator: the paper's sampling protocol
 * (tl_sim_gt_points), and the ground-truth CSV it is written to and read
 * back from (tools/common/gt_csv.c), with every refusal of a bad file.
 */
#define _POSIX_C_SOURCE 200809L   /* mkstemp, close */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "sim_fixtures.h"
#include "common/gt_csv.h"

/* ---- ground-truth sampling ------------------------------------------------ */

START_TEST(test_gt_points)
{
    tl_sim_world_t *w = make_world("posts", 8, 320, 240);
    tl_sim_frame_t f;
    tl_gt_point_t a[64], b[64];
    uint32_t i, flipped = 0;
    make_frame(w, &f);
    ck_assert_int_eq(tl_sim_render(w, 12, &f), TL_OK);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 0, a), TL_OK);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 0, b), TL_OK);
    ck_assert_mem_eq(a, b, sizeof(a));
    for (i = 0; i < 64u; i++) {
        ck_assert_uint_eq(a[i].frame, 12u);
        ck_assert_uint_lt(a[i].x, 320u);
        ck_assert_uint_lt(a[i].y, 240u);
        ck_assert_str_eq(a[i].labeler, "sim");
        ck_assert_int_eq(a[i].label, tl_sim_truth_char(tl_sim_truth_at(&f, a[i].x, a[i].y)));
    }
    /* Noise 1: every label is another; 0.25: about a quarter. */
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 1000000u, b), TL_OK);
    for (i = 0; i < 64u; i++) {
        ck_assert(b[i].x == a[i].x && b[i].y == a[i].y);
        ck_assert_int_ne(b[i].label, a[i].label);
        ck_assert(tl_gt_label_valid(b[i].label));
    }
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 250000u, b), TL_OK);
    for (i = 0; i < 64u; i++) {
        flipped += b[i].label != a[i].label;
    }
    ck_assert_uint_gt(flipped, 5u);
    ck_assert_uint_lt(flipped, 30u);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 4, 1000001u, b), TL_ERR_INPUT);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 4, 0, NULL), TL_ERR_NULL);
    /* another frame, other pixels */
    ck_assert_int_eq(tl_sim_render(w, 13, &f), TL_OK);
    ck_assert_int_eq(tl_sim_gt_points(w, &f, 64, 0, b), TL_OK);
    ck_assert(memcmp(a, b, sizeof(a)) != 0);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
}
END_TEST

/* ---- ground-truth CSV ----------------------------------------------------- */

static int gt_parse(const char *text, const tl_gt_limits_t *lim, tl_gt_set_t *set, char *msg,
                    size_t len)
{
    return tl_gt_parse(text, strlen(text), "gt.csv", lim, set, msg, len);
}

static void expect_gt_error(const char *text, const char *says)
{
    tl_gt_limits_t lim = {100, 320, 240};
    tl_gt_set_t set = {NULL, 0, 0};
    char msg[256] = "";
    ck_assert_msg(gt_parse(text, &lim, &set, msg, sizeof(msg)) == TL_ERR_FORMAT, "accepted: %s",
                  text);
    ck_assert_msg(strstr(msg, says) != NULL, "message '%s' lacks '%s'", msg, says);
    ck_assert_uint_eq(set.n, 0u);
    tl_gt_set_free(&set);
}

START_TEST(test_gt_csv_reader)
{
    tl_gt_limits_t lim = {100, 320, 240};
    tl_gt_set_t set = {NULL, 0, 0};
    char msg[256];
    const char *good = "\xEF\xBB\xBF" "frame,x,y,label,labeler\r\n"
                       "0,10,20,G,sim\r\n"
                       "\r\n"
                       " 99 , 319 , 239 , O , alice.b-2\n"
                       "5,0,0,U,bob";
    ck_assert_int_eq(gt_parse(good, &lim, &set, msg, sizeof(msg)), TL_OK);
    ck_assert_uint_eq(set.n, 3u);
    ck_assert_uint_eq(set.points[0].frame, 0u);
    ck_assert_uint_eq(set.points[0].x, 10u);
    ck_assert_uint_eq(set.points[0].y, 20u);
    ck_assert_int_eq(set.points[0].label, 'G');
    ck_assert_str_eq(set.points[0].labeler, "sim");
    ck_assert_uint_eq(set.points[1].frame, 99u);
    ck_assert_int_eq(set.points[1].label, 'O');
    ck_assert_str_eq(set.points[1].labeler, "alice.b-2");
    ck_assert_str_eq(set.points[2].labeler, "bob");
    /* only a header: no points; no limits: anything goes */
    ck_assert_int_eq(gt_parse("frame,x,y,label,labeler\n", &lim, &set, msg, sizeof(msg)), TL_OK);
    ck_assert_uint_eq(set.n, 0u);
    ck_assert_int_eq(gt_parse("frame,x,y,label,labeler\n7000,9000,9000,G,x\n", NULL, &set, msg,
                              sizeof(msg)),
                     TL_OK);
    ck_assert_uint_eq(set.n, 1u);
    tl_gt_set_free(&set);

    expect_gt_error("", "empty");
    expect_gt_error("frame,x,y,label\n0,1,2,G\n", "gt.csv:1: expected the header");
    expect_gt_error("x,y,frame,label,labeler\n", "gt.csv:1:");
    expect_gt_error("frame,x,y,label,labeler\n0,1,2,G,sim\n100,1,2,G,sim\n",
                    "gt.csv:3: frame 100 is out of range (the log has 100 frames, 0..99)");
    expect_gt_error("frame,x,y,label,labeler\n0,320,2,G,sim\n",
                    "gt.csv:2: point (320, 2) is outside the 320x240 image");
    expect_gt_error("frame,x,y,label,labeler\n0,3,240,G,sim\n", "gt.csv:2: point (3, 240)");
    expect_gt_error("frame,x,y,label,labeler\n\n0,3,4,X,sim\n",
                    "gt.csv:3: unknown label 'X' (expected G, O or U)");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,g,sim\n", "unknown label 'g'");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,GO,sim\n", "unknown label 'GO'");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G\n", "gt.csv:2: expected 5 fields");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G,sim,extra\n", "found 6");
    expect_gt_error("frame,x,y,label,labeler\n-1,3,4,G,sim\n", "frame '-1' is not");
    expect_gt_error("frame,x,y,label,labeler\n0,3.5,4,G,sim\n", "x '3.5' is not");
    expect_gt_error("frame,x,y,label,labeler\n0,3,,G,sim\n", "y '' is not");
    expect_gt_error("frame,x,y,label,labeler\n0,3,99999999999,G,sim\n", "y '99999999999'");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G,\n", "labeler '' must have");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G,a b\n", "labeler 'a b' may only");
    expect_gt_error("frame,x,y,label,labeler\n0,3,4,G,abcdefghijklmnopqrstuvwxyz0123456\n",
                    "must have 1 to 31");
    {
        static const char nul[] = "frame,x,y,label,labeler\n0,1,2,G,s\0m\n";
        tl_gt_set_t s2 = {NULL, 0, 0};
        ck_assert_int_eq(tl_gt_parse(nul, sizeof(nul) - 1u, "gt.csv", &lim, &s2, msg, sizeof(msg)),
                         TL_ERR_FORMAT);
        ck_assert_ptr_nonnull(strstr(msg, "gt.csv:2: holds a NUL byte"));
        tl_gt_set_free(&s2);
    }
    ck_assert_int_eq(tl_gt_parse(NULL, 3, "x", NULL, &set, msg, sizeof(msg)), TL_ERR_NULL);
    ck_assert_int_eq(tl_gt_read_file("/nonexistent/gt.csv", NULL, &set, msg, sizeof(msg)),
                     TL_ERR_IO);
    ck_assert_ptr_nonnull(strstr(msg, "/nonexistent/gt.csv"));
}
END_TEST

START_TEST(test_gt_csv_round_trip)
{
    tl_sim_world_t *w = make_world("barrier", 6, 160, 120);
    tl_sim_frame_t f;
    tl_gt_point_t pts[40];
    tl_gt_set_t set = {NULL, 0, 0};
    tl_gt_limits_t lim = {20, 160, 120};
    char path[] = "/tmp/check_sim_gt_XXXXXX";
    char msg[256];
    uint32_t k, i;
    FILE *fp;
    int fd;
    make_frame(w, &f);
    for (k = 0; k < 10u; k++) {
        ck_assert_int_eq(tl_sim_render(w, k * 2u, &f), TL_OK);
        ck_assert_int_eq(tl_sim_gt_points(w, &f, 4, 100000u, pts + 4u * k), TL_OK);
    }
    fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    close(fd);
    ck_assert_int_eq(tl_gt_write_file(path, pts, 40, msg, sizeof(msg)), TL_OK);
    ck_assert_int_eq(tl_gt_read_file(path, &lim, &set, msg, sizeof(msg)), TL_OK);
    ck_assert_uint_eq(set.n, 40u);
    for (i = 0; i < 40u; i++) {
        ck_assert_uint_eq(set.points[i].frame, pts[i].frame);
        ck_assert_uint_eq(set.points[i].x, pts[i].x);
        ck_assert_uint_eq(set.points[i].y, pts[i].y);
        ck_assert_int_eq(set.points[i].label, pts[i].label);
        ck_assert_str_eq(set.points[i].labeler, pts[i].labeler);
    }
    /* the reader applies the log's limits */
    lim.n_frames = 10;
    ck_assert_int_eq(tl_gt_read_file(path, &lim, &set, msg, sizeof(msg)), TL_ERR_FORMAT);
    ck_assert_ptr_nonnull(strstr(msg, "out of range"));
    ck_assert_ptr_nonnull(strstr(msg, path));
    /* writers refuse what the reader would */
    pts[3].label = 'X';
    ck_assert_int_eq(tl_gt_write_file(path, pts, 40, msg, sizeof(msg)), TL_ERR_FORMAT);
    fp = fopen(path, "rb");
    ck_assert_ptr_nonnull(fp);
    ck_assert_int_eq(tl_gt_write_point(fp, &pts[3]), TL_ERR_FORMAT);
    fclose(fp);
    ck_assert_int_eq(tl_gt_write_file("/nonexistent/dir/gt.csv", pts, 3, msg, sizeof(msg)),
                     TL_ERR_IO);
    (void)remove(path);
    tl_gt_set_free(&set);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
}
END_TEST

/* A file is read whole with its NUL bytes kept (tl_read_file's allow_nul):
 * the parser then names the line that holds one, and an empty file is
 * called empty, both with the file's path. */
START_TEST(test_gt_csv_file_nul_and_empty)
{
    static const char nul[] = "frame,x,y,label,labeler\n0,1,2,G,sim\n0,1,2,G,s\0m\n";
    char path[] = "/tmp/check_sim_gt_XXXXXX", want[64], msg[256];
    tl_gt_set_t set = {NULL, 0, 0};
    FILE *fp;
    int fd = mkstemp(path);
    ck_assert_int_ge(fd, 0);
    close(fd);
    fp = fopen(path, "wb");
    ck_assert_ptr_nonnull(fp);
    ck_assert_uint_eq(fwrite(nul, 1, sizeof(nul) - 1u, fp), sizeof(nul) - 1u);
    ck_assert_int_eq(fclose(fp), 0);
    ck_assert_int_eq(tl_gt_read_file(path, NULL, &set, msg, sizeof(msg)), TL_ERR_FORMAT);
    snprintf(want, sizeof(want), "%s:3: holds a NUL byte", path);
    ck_assert_msg(strstr(msg, want) != NULL, "message '%s' lacks '%s'", msg, want);
    ck_assert_uint_eq(set.n, 0u);
    fp = fopen(path, "wb");
    ck_assert_ptr_nonnull(fp);
    ck_assert_int_eq(fclose(fp), 0);
    ck_assert_int_eq(tl_gt_read_file(path, NULL, &set, msg, sizeof(msg)), TL_ERR_FORMAT);
    snprintf(want, sizeof(want), "%s: empty file", path);
    ck_assert_msg(strstr(msg, want) != NULL, "message '%s' lacks '%s'", msg, want);
    (void)remove(path);
    tl_gt_set_free(&set);
}
END_TEST

TL_SUITE("sim_gt", test_gt_points, test_gt_csv_reader, test_gt_csv_round_trip,
         test_gt_csv_file_nul_and_empty)
