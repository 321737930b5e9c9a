/*
 * The geometric labeller (tl_label_points) against a person, on real
 * frames: the points of test/data/devdata/labeller.csv (the person's G/O
 * points with a lidar return within 4 px) in ../shared/devdata, imported
 * as scripts/devdata_eval.sh imports them (resized to the capacity, the
 * same mounting) but with every depth pixel (step 1). For each point, the
 * labeller's label of the range point at the mapped pixel is compared with
 * the person's; so is a plane-fit height threshold: the importer's RANSAC
 * ground plane, OBSTACLE above the labeller's own
 * label_obstacle_height_mm (nothing tuned), the plane fitted to the
 * folder's first five depth images as the importer fits its mounting.
 *
 * It prints both figures per folder and in total, checks the scoring
 * itself (every point is found in the import, and the figures are the
 * counts' ratios) and that the labeller agrees with the person at least as
 * often as the plane fit, and on at least 90% of the points.
 */
#define _POSIX_C_SOURCE 200809L
#include "devdata_check.h"
#include "tl_check_shared.h"
#include "travlearn/import.h"

static char devdata_dir[1024];

typedef struct {
    unsigned n, lab_agree, plane_agree;
    unsigned lab_m[3][3], plane_m[3][3]; /* [person][said]: 1 G, 2 O (said 0: unlabelled) */
} score_t;

static unsigned cls(char c)
{
    return c == 'G' ? TL_LABEL_GROUND : TL_LABEL_OBSTACLE;
}

/* The frame's points at step 1 with a mounting, labelled; idx[v * w + u]
 * is the point at that pixel or -1. */
static tl_point_t *frame_points(const tl_depth_view_t *view, const tl_config_t *cfg,
                                uint32_t *n, int32_t **idx)
{
    tl_depth_opts_t dopt;
    tl_pose_t pose;
    tl_labeler_t *lab = malloc(sizeof *lab);
    uint32_t max = tl_depth_max_points(view->width, view->height, 1), i;
    tl_point_t *pts = malloc((size_t)max * sizeof *pts);
    char msg[512];
    ck_assert_ptr_nonnull(lab);
    ck_assert_ptr_nonnull(pts);
    tl_depth_opts_default(&dopt);
    dopt.step = 1;
    memset(&pose, 0, sizeof pose);
    tl_labeler_init(lab);
    ck_assert_msg(tl_depth_to_points(view, cfg, &pose, &dopt, lab, pts, max, n, msg,
                                     sizeof msg) == TL_OK, "%s", msg);
    *idx = malloc((size_t)view->width * view->height * sizeof **idx);
    ck_assert_ptr_nonnull(*idx);
    for (i = 0; i < view->width * view->height; i++)
        (*idx)[i] = -1;
    for (i = 0; i < *n; i++)
        (*idx)[(size_t)pts[i].v * view->width + pts[i].u] = (int32_t)i;
    free(lab);
    return pts;
}

static void score_folder(const devdata_folder_t *fd, const devdata_row_t *rows, size_t n_rows,
                         score_t *sc)
{
    char dir[1200], path[1400], msg[1024];
    tl_camera_info_t ci;
    tl_resize_t rz;
    tl_config_t cfg, plane_cfg;
    tl_ground_fit_opts_t fo;
    tl_ground_fit_t fit;
    tl_mount_t mount;
    unsigned frame = (unsigned)-1;
    tl_img_t img;
    tl_depth_view_t view;
    tl_point_t *pts = NULL, *ppts = NULL;
    int32_t *idx = NULL, *pidx = NULL;
    uint32_t n_pts = 0, n_ppts = 0;
    size_t i;
    memset(&img, 0, sizeof img);
    snprintf(dir, sizeof dir, "%s/%s", devdata_dir, fd->name);
    snprintf(path, sizeof path, "%s/camera_info.yaml", dir);
    ck_assert_msg(tl_camera_info_read(path, &ci, msg, sizeof msg) == TL_OK, "%s", msg);
    ck_assert_int_eq(tl_resize_plan(ci.width, ci.height, 0, 0, &rz, msg, sizeof msg), TL_OK);
    tl_resize_camera_info(&rz, &ci);
    tl_config_default(&cfg);
    ck_assert_msg(tl_camera_info_to_config(&ci, &cfg, msg, sizeof msg) == TL_OK, "%s", msg);
    tl_ground_fit_opts_default(&fo);
    {
        /* the plane: fitted to the first (up to) 5 depth images of the
         * folder, as the importer fits its mounting */
        tl_img_t fimg[5];
        tl_depth_view_t fview[5];
        uint32_t k, nv = 0;
        FILE *probe;
        memset(fimg, 0, sizeof fimg);
        for (k = 0; k < 5; k++) {
            snprintf(path, sizeof path, "%s/depth/%04u.png", dir, k);
            if ((probe = fopen(path, "rb")) == NULL)
                break;
            fclose(probe);
            ck_assert_msg(tl_import_read_depth(path, 1000.0, &rz, &fimg[k], &fview[k], msg,
                                               sizeof msg) == TL_OK, "%s", msg);
            nv++;
        }
        ck_assert_msg(tl_ground_fit(fview, nv, &cfg, &fo, &fit, msg, sizeof msg) == TL_OK,
                      "%s: %s", fd->name, msg);
        for (k = 0; k < nv; k++)
            tl_img_free(&fimg[k]);
    }
    if (fd->mount != NULL)
        ck_assert_int_eq(tl_mount_parse(fd->mount, &mount, msg, sizeof msg), TL_OK);
    else
        mount = fit.mount;
    tl_mount_to_config(&mount, &cfg);
    plane_cfg = cfg;
    tl_mount_to_config(&fit.mount, &plane_cfg);
    for (i = 0; i < n_rows; i++) {
        const devdata_row_t *r = &rows[i];
        uint32_t u, v;
        int32_t k, pk;
        unsigned person = cls(r->label), said, plane;
        if (strcmp(r->folder, fd->name) != 0)
            continue;
        if (r->frame != frame) {
            char stem[16];
            free(pts);
            free(ppts);
            free(idx);
            free(pidx);
            tl_img_free(&img);
            snprintf(stem, sizeof stem, "%04u", r->frame);
            snprintf(path, sizeof path, "%s/depth/%s.png", dir, stem);
            ck_assert_msg(tl_import_read_depth(path, 1000.0, &rz, &img, &view, msg,
                                               sizeof msg) == TL_OK, "%s", msg);
            pts = frame_points(&view, &cfg, &n_pts, &idx);
            ppts = frame_points(&view, &plane_cfg, &n_ppts, &pidx);
            frame = r->frame;
        }
        tl_resize_pixel(&rz, r->u, r->v, &u, &v);
        k = idx[(size_t)v * view.width + u];
        pk = pidx[(size_t)v * view.width + u];
        ck_assert_msg(k >= 0 && pk >= 0, "%s frame %u: no range point at (%u, %u) from (%u, %u)",
                      fd->name, r->frame, u, v, r->u, r->v);
        said = pts[k].label;
        plane = ppts[pk].z_mm > cfg.label_obstacle_height_mm ? TL_LABEL_OBSTACLE
                                                              : TL_LABEL_GROUND;
        sc->n++;
        sc->lab_agree += said == person;
        sc->plane_agree += plane == person;
        sc->lab_m[person][said]++;
        sc->plane_m[person][plane]++;
    }
    free(pts);
    free(ppts);
    free(idx);
    free(pidx);
    tl_img_free(&img);
}

static void print_row(const char *name, const score_t *s)
{
    printf("%-20s %6u %9.1f %9.1f   %4u %4u %4u %4u   %4u %4u %4u %4u\n", name, s->n,
           s->n ? 100.0 * s->lab_agree / s->n : 0.0, s->n ? 100.0 * s->plane_agree / s->n : 0.0,
           s->lab_m[1][1], s->lab_m[1][2], s->lab_m[2][1], s->lab_m[2][2], s->plane_m[1][1],
           s->plane_m[1][2], s->plane_m[2][1], s->plane_m[2][2]);
}

START_TEST(test_labeller_against_person)
{
    size_t n, f;
    devdata_row_t *rows = devdata_read("labeller.csv", 1, &n);
    score_t total;
    unsigned a, b;
    memset(&total, 0, sizeof total);
    printf("labeller against the person (labeller.csv, range within 4 px; plane: RANSAC fit, "
           "OBSTACLE above label_obstacle_height_mm)\n");
    printf("%-20s %6s %9s %9s   %-19s   %-19s\n", "folder", "points", "labeller", "plane",
           "labeller GG GO OG OO", "plane GG GO OG OO");
    for (f = 0; f < N_DEVDATA; f++) {
        score_t s;
        memset(&s, 0, sizeof s);
        score_folder(&devdata_folders[f], rows, n, &s);
        print_row(devdata_folders[f].name, &s);
        total.n += s.n;
        total.lab_agree += s.lab_agree;
        total.plane_agree += s.plane_agree;
        for (a = 0; a < 3; a++)
            for (b = 0; b < 3; b++) {
                total.lab_m[a][b] += s.lab_m[a][b];
                total.plane_m[a][b] += s.plane_m[a][b];
            }
    }
    print_row("all", &total);
    /* every point of the set was scored, each by both */
    ck_assert_uint_eq(total.n, n);
    ck_assert_uint_eq(total.lab_agree, total.lab_m[1][1] + total.lab_m[2][2]);
    ck_assert_uint_eq(total.plane_agree, total.plane_m[1][1] + total.plane_m[2][2]);
    /* an unlabelled point (the foot of an obstacle, tl_label_points) counts
     * as a disagreement */
    ck_assert_uint_eq(total.lab_m[1][0] + total.lab_m[1][1] + total.lab_m[1][2] +
                          total.lab_m[2][0] + total.lab_m[2][1] + total.lab_m[2][2], n);
    printf("labeller: %u of %u points unlabelled\n", total.lab_m[1][0] + total.lab_m[2][0], total.n);
    /* The labeller is at least as good as the plane fit on the same
     * points (issue 9), and keeps the 90% it reached (93.4%, 141 of 151,
     * when heights became heights above the local ground; 141 before too:
     * the 10 it misses are ground-level returns beside an obstacle and far
     * ground behind one, which no height rule calls obstacle). */
    ck_assert_msg(total.lab_agree >= total.plane_agree, "labeller %u < plane fit %u of %u",
                  total.lab_agree, total.plane_agree, total.n);
    ck_assert_msg(total.lab_agree * 10u >= total.n * 9u, "labeller %u of %u, under 90%%",
                  total.lab_agree, total.n);
    free(rows);
}
END_TEST

TL_SUITE_NEEDING_SHARED("devdata_labeller", "devdata", devdata_dir, test_labeller_against_person)
