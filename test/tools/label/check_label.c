/*
 * The labelling session without a window (tools/label/): the points of a
 * frame, seeded or from a --points file, and the ground-truth file: created
 * by the first record only, resumed, a last line without newline ended
 * before the next record (issue 13, defect 3), a pixel labelled again
 * replaced, undo, other labellers' rows kept.
 */
#define _POSIX_C_SOURCE 200809L
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "label/label.h"
#include "tl_check.h"
#include "tl_check_tmp.h"

static char tmpdir[256];

static void setup(void)
{
    tl_tmpdir_make(tmpdir, sizeof tmpdir, "tl_check_label");
}

static void teardown(void)
{
    tl_tmpdir_remove(tmpdir);
}

static const char *tpath(const char *name)
{
    static char p[512];
    snprintf(p, sizeof p, "%s/%s", tmpdir, name);
    return p;
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    ck_assert_ptr_nonnull(fp);
    ck_assert_uint_eq(fwrite(text, 1, strlen(text), fp), strlen(text));
    ck_assert_int_eq(fclose(fp), 0);
}

static char *read_text(const char *path)
{
    static char buf[8192];
    FILE *fp = fopen(path, "rb");
    size_t n;
    ck_assert_ptr_nonnull(fp);
    n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    fclose(fp);
    return buf;
}

static tl_gt_point_t pt(uint32_t frame, uint32_t x, uint32_t y, char label)
{
    tl_gt_point_t p;
    memset(&p, 0, sizeof p);
    p.frame = frame;
    p.x = x;
    p.y = y;
    p.label = label;
    snprintf(p.labeler, sizeof p.labeler, "someone-else");
    return p;
}

static tl_gt_limits_t limits(void)
{
    tl_gt_limits_t lim;
    lim.n_frames = 10;
    lim.width = 64;
    lim.height = 48;
    return lim;
}

/* ---- points ------------------------------------------------------------------ */

START_TEST(test_seeded_points)
{
    tl_label_points_t a, b;
    uint32_t k, i, j, x, y, x2, y2;
    tl_label_points_seeded(&a, 5, 4, 10, 64, 48);
    tl_label_points_seeded(&b, 6, 4, 10, 64, 48);
    ck_assert_uint_eq(tl_label_points_total(&a), 40);
    ck_assert_uint_eq(tl_label_points_count(&a, 9), 4);
    ck_assert_uint_eq(tl_label_points_count(&a, 10), 0);
    ck_assert_uint_eq(tl_label_points_next_frame(&a, 3), 3);
    ck_assert_uint_eq(tl_label_points_next_frame(&a, 10), 10);
    ck_assert_int_eq(tl_label_points_prev_frame(&a, 10), 9);
    ck_assert_int_eq(tl_label_points_prev_frame(&a, 0), 0);
    for (k = 0; k < 10; k++)
        for (i = 0; i < 4; i++) {
            tl_label_points_get(&a, k, i, &x, &y);
            ck_assert(x < 64 && y < 48);
            ck_assert_int_eq(tl_label_points_index(&a, k, x, y), (int)i);
            for (j = 0; j < i; j++) {
                tl_label_points_get(&a, k, j, &x2, &y2);
                ck_assert(x != x2 || y != y2);
            }
        }
    /* files labelled before depend on these exact pixels (seed 5, 64 x 48,
     * as gui_label.sh labelled them) */
    tl_label_points_get(&a, 0, 0, &x, &y);
    ck_assert(x == 60 && y == 28);
    tl_label_points_get(&a, 0, 1, &x, &y);
    ck_assert(x == 33 && y == 40);
    tl_label_points_get(&a, 1, 0, &x, &y);
    ck_assert(x == 62 && y == 31);
    /* another seed, other pixels */
    tl_label_points_get(&b, 0, 0, &x2, &y2);
    ck_assert(x2 != 60 || y2 != 28);
    tl_label_points_free(&a);
    tl_label_points_free(&b);
}
END_TEST

START_TEST(test_points_from_file)
{
    tl_label_points_t p;
    char msg[512];
    uint32_t x, y;
    /* frames out of order, a pixel twice (two labellers), frames 1, 4 and 6
     * without points, a CRLF line */
    write_text(tpath("gt.csv"), "frame,x,y,label,labeler\n"
                                "3,10,11,G,sim\n"
                                "0,5,6,O,sim\n"
                                "3,1,2,U,sim\r\n"
                                "3,10,11,O,person\n"
                                "5,63,47,G,sim\n"
                                "0,7,8,G,sim\n"
                                "2,0,0,G,sim\n");
    ck_assert_int_eq(tl_label_points_read(&p, tpath("gt.csv"), 7, 64, 48, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(tl_label_points_total(&p), 6);
    ck_assert_uint_eq(tl_label_points_count(&p, 0), 2);
    ck_assert_uint_eq(tl_label_points_count(&p, 1), 0);
    ck_assert_uint_eq(tl_label_points_count(&p, 3), 2);
    ck_assert_uint_eq(tl_label_points_count(&p, 6), 0);
    /* within a frame, the file's order */
    tl_label_points_get(&p, 0, 0, &x, &y);
    ck_assert(x == 5 && y == 6);
    tl_label_points_get(&p, 0, 1, &x, &y);
    ck_assert(x == 7 && y == 8);
    tl_label_points_get(&p, 3, 0, &x, &y);
    ck_assert(x == 10 && y == 11);
    tl_label_points_get(&p, 3, 1, &x, &y);
    ck_assert(x == 1 && y == 2);
    ck_assert_int_eq(tl_label_points_index(&p, 5, 63, 47), 0);
    ck_assert_int_eq(tl_label_points_index(&p, 5, 1, 2), -1);
    /* frames without points are skipped both ways */
    ck_assert_uint_eq(tl_label_points_next_frame(&p, 1), 2);
    ck_assert_uint_eq(tl_label_points_next_frame(&p, 4), 5);
    ck_assert_uint_eq(tl_label_points_next_frame(&p, 6), 7);
    ck_assert_int_eq(tl_label_points_prev_frame(&p, 4), 3);
    ck_assert_int_eq(tl_label_points_prev_frame(&p, 7), 5);
    tl_label_points_free(&p);

    /* checked against the log: the line and what is wrong */
    ck_assert_int_ne(tl_label_points_read(&p, tpath("gt.csv"), 5, 64, 48, msg, sizeof msg), TL_OK);
    ck_assert_ptr_nonnull(strstr(msg, "gt.csv:6"));
    ck_assert_ptr_null(p.list);
    ck_assert_int_ne(tl_label_points_read(&p, tpath("gt.csv"), 7, 63, 48, msg, sizeof msg), TL_OK);
    ck_assert_ptr_nonnull(strstr(msg, "gt.csv:6"));
    write_text(tpath("empty.csv"), "frame,x,y,label,labeler\n");
    ck_assert_int_eq(tl_label_points_read(&p, tpath("empty.csv"), 7, 64, 48, msg, sizeof msg),
                     TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "no points"));
    ck_assert_int_ne(tl_label_points_read(&p, tpath("missing.csv"), 7, 64, 48, msg, sizeof msg),
                     TL_OK);
    ck_assert_ptr_nonnull(strstr(msg, "missing.csv"));
}
END_TEST

/* ---- the file ---------------------------------------------------------------- */

START_TEST(test_file_created_by_first_record)
{
    tl_label_file_t f;
    tl_gt_limits_t lim = limits();
    tl_gt_point_t p = pt(2, 3, 4, 'G');
    struct stat sb;
    char msg[512];
    ck_assert_int_eq(tl_label_file_open(&f, tpath("new.csv"), "ann", &lim, msg, sizeof msg),
                     TL_OK);
    ck_assert_uint_eq(tl_label_file_mine(&f), 0);
    ck_assert_ptr_null(tl_label_file_last_mine(&f));
    /* a session that ends without a label leaves nothing behind */
    ck_assert_int_eq(tl_label_file_close(&f, msg, sizeof msg), TL_OK);
    ck_assert_int_ne(stat(tpath("new.csv"), &sb), 0);

    ck_assert_int_eq(tl_label_file_open(&f, tpath("new.csv"), "ann", &lim, msg, sizeof msg),
                     TL_OK);
    ck_assert_int_eq(tl_label_file_record(&f, &p, msg, sizeof msg), TL_OK);
    /* on disk at once, with the labeller's name, not the point's */
    ck_assert_str_eq(read_text(tpath("new.csv")), "frame,x,y,label,labeler\n2,3,4,G,ann\n");
    ck_assert_uint_eq(tl_label_file_mine(&f), 1);
    ck_assert_int_eq(tl_label_file_close(&f, msg, sizeof msg), TL_OK);

    /* an empty file is as good as none: the header comes with the first row */
    write_text(tpath("zero.csv"), "");
    ck_assert_int_eq(tl_label_file_open(&f, tpath("zero.csv"), "ann", &lim, msg, sizeof msg),
                     TL_OK);
    ck_assert_int_eq(tl_label_file_record(&f, &p, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_label_file_close(&f, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(read_text(tpath("zero.csv")), "frame,x,y,label,labeler\n2,3,4,G,ann\n");
}
END_TEST

/* Issue 13, defect 3: the next record was appended to a last line without
 * newline ("2,3,4,U,ann0,5,5,G,ann") and the file could not be read. */
START_TEST(test_resume_without_final_newline)
{
    tl_label_file_t f;
    tl_gt_limits_t lim = limits();
    tl_gt_point_t p = pt(0, 5, 5, 'G');
    tl_gt_set_t back;
    char msg[512];
    write_text(tpath("nonl.csv"), "frame,x,y,label,labeler\n1,1,1,O,bob\n2,3,4,U,ann");
    ck_assert_int_eq(tl_label_file_open(&f, tpath("nonl.csv"), "ann", &lim, msg, sizeof msg),
                     TL_OK);
    ck_assert_uint_eq(f.rows.n, 2);
    ck_assert_uint_eq(tl_label_file_mine(&f), 1);
    ck_assert_uint_eq(tl_label_file_last_mine(&f)->frame, 2);
    ck_assert_int_eq(tl_label_file_record(&f, &p, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_label_file_close(&f, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(read_text(tpath("nonl.csv")),
                     "frame,x,y,label,labeler\n1,1,1,O,bob\n2,3,4,U,ann\n0,5,5,G,ann\n");
    memset(&back, 0, sizeof back);
    ck_assert_int_eq(tl_gt_read_file(tpath("nonl.csv"), &lim, &back, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(back.n, 3);
    tl_gt_set_free(&back);
    /* a header alone without newline, too */
    write_text(tpath("hdr.csv"), "frame,x,y,label,labeler");
    ck_assert_int_eq(tl_label_file_open(&f, tpath("hdr.csv"), "ann", &lim, msg, sizeof msg),
                     TL_OK);
    ck_assert_int_eq(tl_label_file_record(&f, &p, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_label_file_close(&f, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(read_text(tpath("hdr.csv")), "frame,x,y,label,labeler\n0,5,5,G,ann\n");
}
END_TEST

START_TEST(test_relabel_and_undo)
{
    tl_label_file_t f;
    tl_gt_limits_t lim = limits();
    tl_gt_point_t a = pt(0, 1, 1, 'G'), b = pt(0, 2, 2, 'O'), gone;
    char msg[512];
    write_text(tpath("r.csv"), "frame,x,y,label,labeler\n0,1,1,O,bob\n");
    ck_assert_int_eq(tl_label_file_open(&f, tpath("r.csv"), "ann", &lim, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_label_file_record(&f, &a, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_label_file_record(&f, &b, msg, sizeof msg), TL_OK);
    ck_assert_ptr_nonnull(tl_label_file_find_mine(&f, 0, 1, 1));
    ck_assert_ptr_null(tl_label_file_find_mine(&f, 0, 3, 3));
    /* a pixel labelled again: the old row goes, the new one is last; bob's
     * row at the same pixel stays */
    a.label = 'U';
    ck_assert_int_eq(tl_label_file_record(&f, &a, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(read_text(tpath("r.csv")),
                     "frame,x,y,label,labeler\n0,1,1,O,bob\n0,2,2,O,ann\n0,1,1,U,ann\n");
    ck_assert_uint_eq(tl_label_file_mine(&f), 2);
    ck_assert_int_eq(tl_label_file_last_mine(&f)->label, 'U');
    /* appending goes on after the rewrite */
    ck_assert_int_eq(tl_label_file_record(&f, &(tl_gt_point_t){.frame = 1, .x = 9, .y = 9,
                                                                .label = 'G'},
                                          msg, sizeof msg),
                     TL_OK);
    ck_assert_int_eq(tl_label_file_undo(&f, &gone, msg, sizeof msg), TL_OK);
    ck_assert(gone.frame == 1 && gone.x == 9 && gone.label == 'G');
    ck_assert_int_eq(tl_label_file_undo(&f, &gone, msg, sizeof msg), TL_OK);
    ck_assert(gone.x == 1 && gone.label == 'U');
    ck_assert_int_eq(tl_label_file_undo(&f, &gone, msg, sizeof msg), TL_OK);
    ck_assert(gone.x == 2);
    /* nothing of ann's left: bob's row is not ann's to undo */
    ck_assert_int_eq(tl_label_file_undo(&f, &gone, msg, sizeof msg), 1);
    ck_assert_int_eq(tl_label_file_close(&f, msg, sizeof msg), TL_OK);
    ck_assert_str_eq(read_text(tpath("r.csv")), "frame,x,y,label,labeler\n0,1,1,O,bob\n");
}
END_TEST

START_TEST(test_bad_file_refused)
{
    tl_label_file_t f;
    tl_gt_limits_t lim = limits();
    char msg[512];
    write_text(tpath("bad.csv"), "frame,x,y,label,labeler\n0,1,1,O,bob\n0,99,1,G,ann\n");
    ck_assert_int_ne(tl_label_file_open(&f, tpath("bad.csv"), "ann", &lim, msg, sizeof msg),
                     TL_OK);
    ck_assert_ptr_nonnull(strstr(msg, "bad.csv:3"));
    ck_assert_ptr_null(f.rows.points);
    /* and left as it was */
    ck_assert_str_eq(read_text(tpath("bad.csv")),
                     "frame,x,y,label,labeler\n0,1,1,O,bob\n0,99,1,G,ann\n");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("label");
    TCase *tc = tcase_create("session");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_seeded_points);
    tcase_add_test(tc, test_points_from_file);
    tcase_add_test(tc, test_file_created_by_first_record);
    tcase_add_test(tc, test_resume_without_final_newline);
    tcase_add_test(tc, test_relabel_and_undo);
    tcase_add_test(tc, test_bad_file_refused);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
