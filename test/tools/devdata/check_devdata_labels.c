/*
 * The person's labels on the development frames (test/data/devdata/) are
 * what the learner and the labeller are judged by: check that they are
 * what their README says (needs no ../shared): the counts per folder, both
 * classes well represented, and a labeller set whose every row is a
 * labelled point with a range pixel within the stated radius.
 */
#define _POSIX_C_SOURCE 200809L
#include "devdata_check.h"

START_TEST(test_label_files)
{
    size_t f, i, usable = 0, g = 0, o = 0;
    /* the README's per-frame counts: 5 per KITTI frame (40 frames), 36 per
     * single frame */
    static const size_t want[N_DEVDATA] = {200, 36, 36, 36, 36, 36};
    for (f = 0; f < N_DEVDATA; f++) {
        char file[128];
        size_t n;
        devdata_row_t *r;
        snprintf(file, sizeof file, "%s.csv", devdata_folders[f].name);
        r = devdata_read(file, 0, &n);
        ck_assert_uint_eq(n, want[f]);
        for (i = 0; i < n; i++) {
            g += r[i].label == 'G';
            o += r[i].label == 'O';
            /* frames in the importer's order; 5 points per KITTI frame */
            ck_assert_uint_eq(r[i].frame, f == 0 ? i / 5 : 0);
        }
        free(r);
    }
    usable = g + o;
    ck_assert_uint_ge(usable, 300);
    ck_assert_uint_ge(g, 80);
    ck_assert_uint_ge(o, 80);
}
END_TEST

START_TEST(test_labeller_set)
{
    size_t n, i, f, g = 0, o = 0;
    devdata_row_t *r = devdata_read("labeller.csv", 1, &n);
    ck_assert_uint_ge(n, 140);
    for (i = 0; i < n; i++) {
        char file[128];
        size_t m, k;
        devdata_row_t *lab;
        int found = 0;
        long du = (long)r[i].u - (long)r[i].x, dv = (long)r[i].v - (long)r[i].y;
        for (f = 0; f < N_DEVDATA && strcmp(devdata_folders[f].name, r[i].folder) != 0; f++)
            ;
        ck_assert_msg(f < N_DEVDATA, "labeller.csv row %zu: folder %s", i + 2, r[i].folder);
        /* the range pixel is within the README's radius of 4 px */
        ck_assert_int_le(du * du + dv * dv, 16);
        ck_assert_uint_gt(r[i].depth_mm, 0);
        /* the same point with the same label in the folder's labels */
        snprintf(file, sizeof file, "%s.csv", r[i].folder);
        lab = devdata_read(file, 0, &m);
        for (k = 0; k < m; k++)
            found |= lab[k].frame == r[i].frame && lab[k].x == r[i].x && lab[k].y == r[i].y &&
                     lab[k].label == r[i].label;
        free(lab);
        ck_assert_msg(found, "labeller.csv row %zu is not a labelled point", i + 2);
        ck_assert(r[i].label != 'U');
        g += r[i].label == 'G';
        o += r[i].label == 'O';
    }
    ck_assert_uint_ge(g, 40);
    ck_assert_uint_ge(o, 40);
    free(r);
}
END_TEST

TL_SUITE("devdata_labels", test_label_files, test_labeller_set)
