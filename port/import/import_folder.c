/*
 * `travlearn import --folder DIR`: colour and depth images in two folders.
 *
 *   DIR/color/<stem>.png|.jpg|.jpeg   colour (any bit depth; read as RGB8)
 *   DIR/depth/<stem>.png              16-bit depth registered to the colour
 *                                     image (same size, same pixels)
 *
 * Frames are the colour images in byte order of their stems (strcmp); each
 * needs the depth image of the same stem. When every stem is a decimal time
 * in seconds with a fractional part ("1436509052.249713"), those are the
 * frame times; otherwise frame i is at t0 + i / fps. Pose and candump times
 * must be on the same clock. Poses come from a pose CSV or an NMEA log
 * (GPS/INS: fixes interpolated to each frame's time, then ENU around the
 * first frame's position, re-centred as nmea.h says).
 */
#define _POSIX_C_SOURCE 200809L /* opendir, stat */

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "travlearn/vehicle.h"
#include "travlearn/import.h"
#include "travlearn/image.h"

#define TL_PATH_MAX 4096
#define TL_FIT_FRAMES 5u          /* depth images pooled for the ground fit */
#define TL_POSE_GAP_WARN_NS 1000000000ull
#define TL_CAN_WARN_SHOWN 5u

typedef struct {
    char **name;
    size_t n, cap;
} tl_names_t;

static void tl_names_free(tl_names_t *l)
{
    size_t i;
    for (i = 0; i < l->n; i++) {
        free(l->name[i]);
    }
    free(l->name);
    memset(l, 0, sizeof *l);
}

static int tl_cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Regular, non-hidden files of dir, sorted by name. */
static int tl_list_dir(const char *dir, tl_names_t *l, char *msg, size_t msg_len)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    memset(l, 0, sizeof *l);
    if (d == NULL) {
        tl_msgf(msg, msg_len, "%s: cannot open folder: %s", dir, strerror(errno));
        return TL_ERR_IO;
    }
    while ((e = readdir(d)) != NULL) {
        char path[TL_PATH_MAX];
        struct stat st;
        if (e->d_name[0] == '.') {
            continue;
        }
        if (snprintf(path, sizeof path, "%s/%s", dir, e->d_name) >= (int)sizeof path) {
            continue;
        }
        if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) {
            continue;
        }
        if (l->n == l->cap) {
            size_t ncap = l->cap == 0 ? 64 : l->cap * 2;
            char **nn = (char **)realloc(l->name, ncap * sizeof *nn);
            if (nn == NULL) {
                closedir(d);
                tl_names_free(l);
                tl_msgf(msg, msg_len, "out of memory listing %s", dir);
                return TL_ERR_NOMEM;
            }
            l->name = nn;
            l->cap = ncap;
        }
        l->name[l->n] = (char *)malloc(strlen(e->d_name) + 1);
        if (l->name[l->n] == NULL) {
            closedir(d);
            tl_names_free(l);
            tl_msgf(msg, msg_len, "out of memory listing %s", dir);
            return TL_ERR_NOMEM;
        }
        memcpy(l->name[l->n], e->d_name, strlen(e->d_name) + 1);
        l->n++;
    }
    closedir(d);
    if (l->n > 1) {
        qsort(l->name, l->n, sizeof *l->name, tl_cmp_names);
    }
    return TL_OK;
}

static int tl_lower_eq(const char *a, const char *b)
{
    for (; *a != '\0' && *b != '\0'; a++, b++) {
        char c = *a;
        if (c >= 'A' && c <= 'Z') {
            c = (char)(c - 'A' + 'a');
        }
        if (c != *b) {
            return 0;
        }
    }
    return *a == *b;
}

/* The extension (after the last '.'), or "" ; the stem length. */
static const char *tl_ext(const char *name, size_t *stem_len)
{
    const char *dot = strrchr(name, '.');
    if (dot == NULL || dot == name) {
        *stem_len = strlen(name);
        return "";
    }
    *stem_len = (size_t)(dot - name);
    return dot + 1;
}

typedef struct {
    const char *color;          /* file name in color/ */
    char stem[256];
    uint64_t t_ns;
    size_t can_lo, can_hi;      /* its CAN frames in the candump log */
} tl_folder_frame_t;

static int tl_stem_is_time(const char *stem)
{
    const char *dot = strchr(stem, '.');
    size_t i, n = strlen(stem);
    if (dot == NULL || dot == stem || dot[1] == '\0') {
        return 0;
    }
    for (i = 0; i < n; i++) {
        if (stem + i != dot && !(stem[i] >= '0' && stem[i] <= '9')) {
            return 0;
        }
    }
    return 1;
}

static int tl_find_name(const tl_names_t *l, const char *name)
{
    size_t lo = 0, hi = l->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int c = strcmp(l->name[mid], name);
        if (c == 0) {
            return 1;
        }
        if (c < 0) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    return 0;
}

static void tl_capacity_hint(int rc, char *msg, size_t msg_len)
{
    if (rc == TL_ERR_IMAGE_CAPACITY && msg != NULL) {
        size_t l = strlen(msg);
        if (l < msg_len) {
            snprintf(msg + l, msg_len - l, " (TL_MAX_IMAGE_W x TL_MAX_IMAGE_H of this build; "
                     "rebuild with larger values to import it)");
        }
    }
}

/* Read the NMEA log, say what became of its lines, and put the origin at
 * the fix of the first frame's time. Frames before the first heading hold
 * the first one there is (east if none). */
static int tl_folder_nmea_open(const char *path, uint64_t t0_ns, tl_nmea_track_t *trk,
                               tl_nmea_origin_t *origin, FILE *info, tl_import_result_t *res,
                               char *msg, size_t msg_len)
{
    char counts[1024];
    tl_nmea_fix_t fix;
    size_t i;
    int rc = tl_nmea_track_read(path, trk, &res->nmea, msg, msg_len);
    if (rc != TL_OK) {
        return rc;
    }
    res->has_nmea = 1;
    res->nmea_fixes = (uint32_t)trk->n;
    if (info != NULL) {
        fprintf(info, "import: NMEA %s: %s\n", path,
                tl_nmea_counts_format(&res->nmea, counts, sizeof counts));
        fprintf(info, "import: NMEA %s: %u epochs, %lu dated fixes with a position (%u "
                "without a date yet left out)\n", path, (unsigned)trk->epochs,
                (unsigned long)trk->n, (unsigned)trk->undated);
    }
    if (trk->n == 0) {
        tl_msgf(msg, msg_len, "%s: no NMEA fix with a position, a time and a date (%s)", path,
                tl_nmea_counts_format(&res->nmea, counts, sizeof counts));
        return TL_ERR_INPUT;
    }
    for (i = 0; i < trk->n && !(trk->fix[i].valid & (TL_NMEA_HEADING | TL_NMEA_COURSE)); i++) {
    }
    origin->has_heading = 1;
    if (i < trk->n) {
        origin->last_heading_deg = (trk->fix[i].valid & TL_NMEA_HEADING)
                                       ? trk->fix[i].heading_deg : trk->fix[i].course_deg;
    } else {
        origin->last_heading_deg = 90.0;
        tl_import_warn(info, res, "%s: no fix has a heading (HDT) or a course: the vehicle is "
                       "taken as facing east", path);
    }
    (void)tl_nmea_track_at(trk, t0_ns, &fix, NULL);
    return tl_nmea_origin_set(origin, fix.lat_deg, fix.lon_deg, fix.alt_m,
                              (fix.valid & TL_NMEA_ALT) != 0, msg, msg_len);
}

/* The pose of a frame from the NMEA track; its re-centre goes to the sink. */
static int tl_folder_nmea_pose(const tl_nmea_track_t *trk, tl_nmea_origin_t *origin,
                               uint64_t t_ns, tl_pose_t *pose, tl_import_sink_t *sink,
                               tl_import_result_t *res, const char *frame, char *msg,
                               size_t msg_len)
{
    tl_nmea_fix_t fix;
    tl_nmea_pose_info_t pi;
    uint64_t gap = 0;
    char why[256];
    int rc;
    (void)tl_nmea_track_at(trk, t_ns, &fix, &gap);
    if (gap > TL_POSE_GAP_WARN_NS) {
        if (res->nmea_far == 0) {
            tl_import_warn(sink->info, res, "%s: the nearest NMEA fix is %.3f s away (fixes cover "
                           "%.3f..%.3f s UTC: are the clocks the same?)", frame,
                           (double)gap / 1e9, (double)trk->t_ns[0] / 1e9,
                           (double)trk->t_ns[trk->n - 1] / 1e9);
        } else {
            res->warnings++;
        }
        res->nmea_far++;
    }
    rc = tl_nmea_to_pose(origin, &fix, TL_NMEA_HEADING_BEST, pose, &pi, why, sizeof why);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: %s", frame, why);
        return rc;
    }
    res->nmea_held += pi.heading_from == TL_NMEA_FROM_HELD;
    if (pi.recentre_x != 0 || pi.recentre_y != 0) {
        res->nmea_recentres++;
        sink->recentre_x = pi.recentre_x;
        sink->recentre_y = pi.recentre_y;
        if (sink->info != NULL) {
            fprintf(sink->info, "import: %s is %.0f m from the ENU origin: re-centred by (%d, %d) "
                    "map extents\n", frame, pi.dist_m, (int)pi.recentre_x, (int)pi.recentre_y);
        }
    }
    return TL_OK;
}

/* The output is none of the inputs: the named files and every image. */
static int check_out(const tl_import_folder_opts_t *o, const tl_folder_frame_t *fr, size_t n,
                     const char *cdir, const char *ddir, char *msg, size_t msg_len)
{
    const char *named[4], *roles[4] = {"--camera-info", "--poses", "--nmea", "--candump"};
    char path[TL_PATH_MAX + 320];
    size_t i;
    int rc;
    named[0] = o->camera_info;
    named[1] = o->poses_csv;
    named[2] = o->nmea;
    named[3] = o->candump;
    rc = tl_import_check_out(&o->c, named, roles, 4, msg, msg_len);
    for (i = 0; i < n && rc == TL_OK; i++) {
        const char *one[1];
        one[0] = path;
        snprintf(path, sizeof path, "%s/%s", cdir, fr[i].color);
        rc = tl_import_check_out(&o->c, one, NULL, 1, msg, msg_len);
        if (rc == TL_OK) {
            snprintf(path, sizeof path, "%s/%s.png", ddir, fr[i].stem);
            rc = tl_import_check_out(&o->c, one, NULL, 1, msg, msg_len);
        }
    }
    return rc;
}

int tl_import_folder(const tl_import_folder_opts_t *o, tl_import_result_t *res, char *msg,
                     size_t msg_len)
{
    tl_import_result_t local_res;
    tl_camera_info_t ci;
    tl_config_t cfg;
    tl_names_t colors, depths;
    tl_folder_frame_t *fr = NULL;
    tl_pose_track_t track;
    tl_can_log_t can;
    tl_bumper_layout_t layout;
    tl_bumper_state_t bstate;
    tl_import_sink_t sink;
    int sink_open = 0;
    char cdir[TL_PATH_MAX], ddir[TL_PATH_MAX];
    char path[TL_PATH_MAX + 320], dpath[TL_PATH_MAX + 320]; /* dir + "/" + a file name */
    char note[1024];
    size_t n = 0, i, j;
    int rc = TL_OK, names_are_times = 1;
    FILE *info;
    tl_mount_t mount;
    tl_bump_t *bumps = NULL;
    size_t bumps_cap = 0;
    uint32_t can_ignored = 0, pose_far = 0;
    tl_nmea_track_t ntrk;
    tl_nmea_origin_t norigin;

    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (o == NULL || o->dir == NULL) {
        tl_msgf(msg, msg_len, "import: no folder given");
        return TL_ERR_NULL;
    }
    if (res == NULL) {
        res = &local_res;
    }
    memset(res, 0, sizeof *res);
    info = o->c.info;
    memset(&colors, 0, sizeof colors);
    memset(&depths, 0, sizeof depths);
    memset(&track, 0, sizeof track);
    memset(&ntrk, 0, sizeof ntrk);
    tl_nmea_origin_clear(&norigin);
    memset(&can, 0, sizeof can);
    memset(&bstate, 0, sizeof bstate);

    if (o->camera_info == NULL) {
        tl_msgf(msg, msg_len, "--camera-info FILE.yaml is required in folder mode");
        return TL_ERR_INPUT;
    }
    if (o->depth_scale == 0.0) {
        tl_msgf(msg, msg_len, "--depth-scale is required: depth units per metre (256 as in "
                      "KITTI, 1000 for millimetres)");
        return TL_ERR_INPUT;
    }
    if (!(o->depth_scale > 0.0 && o->depth_scale <= TL_DEPTH_SCALE_MAX)) {
        tl_msgf(msg, msg_len, "--depth-scale %g is out of range: depth units per metre, more "
                "than 0 and at most %.0f (256 as in KITTI, 1000 for millimetres)",
                o->depth_scale, TL_DEPTH_SCALE_MAX);
        return TL_ERR_INPUT;
    }

    /* Camera. */
    rc = tl_camera_info_read(o->camera_info, &ci, note, sizeof note);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s", note);
        return rc;
    }
    if (note[0] != '\0') {
        tl_import_warn(info, res, "%s", note);
    }
    /* Frames larger than the capacity, or than asked for, are resized
     * before anything else sees them (resize.c). */
    rc = tl_resize_plan(ci.width, ci.height, o->resize_w, o->resize_h, &res->resize, note,
                        sizeof note);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: %s", o->camera_info, note);
        return rc;
    }
    if (tl_resize_active(&res->resize) && info != NULL) {
        tl_camera_info_t nat = ci;
        tl_resize_camera_info(&res->resize, &ci);
        fprintf(info, "import: frames are %ux%u%s: resized to %ux%u (colour area-averaged, depth "
                "the nearest return per pixel), intrinsics fx %.3f fy %.3f cx %.3f cy %.3f -> "
                "%.6f %.6f %.6f %.6f; ground truth labelled on the native images maps to "
                "(floor((x + 0.5) * %u / %u), floor((y + 0.5) * %u / %u))\n",
                (unsigned)nat.width, (unsigned)nat.height,
                o->resize_w ? "" : ", larger than this build's capacity",
                (unsigned)ci.width, (unsigned)ci.height, nat.fx, nat.fy, nat.cx, nat.cy, ci.fx, ci.fy,
                ci.cx, ci.cy, (unsigned)ci.width, (unsigned)nat.width, (unsigned)ci.height,
                (unsigned)nat.height);
    } else {
        tl_resize_camera_info(&res->resize, &ci);
    }
    tl_config_default(&cfg);
    rc = tl_camera_info_to_config(&ci, &cfg, note, sizeof note);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: %s", o->camera_info, note);
        return rc;
    }

    /* The two folders and their pairing. */
    if (snprintf(cdir, sizeof cdir, "%s/color", o->dir) >= (int)sizeof cdir ||
        snprintf(ddir, sizeof ddir, "%s/depth", o->dir) >= (int)sizeof ddir) {
        tl_msgf(msg, msg_len, "folder path too long");
        return TL_ERR_INPUT;
    }
    rc = tl_list_dir(cdir, &colors, msg, msg_len);
    if (rc != TL_OK) {
        goto done;
    }
    rc = tl_list_dir(ddir, &depths, msg, msg_len);
    if (rc != TL_OK) {
        goto done;
    }
    fr = (tl_folder_frame_t *)calloc(colors.n ? colors.n : 1, sizeof *fr);
    if (fr == NULL) {
        tl_msgf(msg, msg_len, "out of memory");
        rc = TL_ERR_NOMEM;
        goto done;
    }
    for (i = 0; i < colors.n; i++) {
        size_t sl;
        const char *ext = tl_ext(colors.name[i], &sl);
        if (!(tl_lower_eq(ext, "png") || tl_lower_eq(ext, "jpg") || tl_lower_eq(ext, "jpeg"))) {
            tl_import_warn(info, res, "%s/%s ignored: not .png, .jpg or .jpeg", cdir,
                           colors.name[i]);
            continue;
        }
        if (sl >= sizeof fr[n].stem) {
            tl_msgf(msg, msg_len, "%s/%s: file name too long", cdir, colors.name[i]);
            rc = TL_ERR_INPUT;
            goto done;
        }
        fr[n].color = colors.name[i];
        memcpy(fr[n].stem, colors.name[i], sl);
        fr[n].stem[sl] = '\0';
        n++;
    }
    if (n == 0) {
        tl_msgf(msg, msg_len, "%s: no colour images (.png, .jpg or .jpeg)", cdir);
        rc = TL_ERR_INPUT;
        goto done;
    }
    /* Order by stem (names sort differently than stems when extensions
     * differ: "a.png" vs "a0.jpg"). */
    for (i = 1; i < n; i++) {
        tl_folder_frame_t t = fr[i];
        j = i;
        while (j > 0 && strcmp(fr[j - 1].stem, t.stem) > 0) {
            fr[j] = fr[j - 1];
            j--;
        }
        fr[j] = t;
    }
    for (i = 0; i < n; i++) {
        char dname[300];
        if (i > 0 && strcmp(fr[i - 1].stem, fr[i].stem) == 0) {
            tl_msgf(msg, msg_len, "%s: both %s and %s: one colour image per name", cdir,
                          fr[i - 1].color, fr[i].color);
            rc = TL_ERR_INPUT;
            goto done;
        }
        snprintf(dname, sizeof dname, "%s.png", fr[i].stem);
        if (!tl_find_name(&depths, dname)) {
            tl_msgf(msg, msg_len, "missing depth for %s/%s: expected %s/%s", cdir,
                          fr[i].color, ddir, dname);
            rc = TL_ERR_INPUT;
            goto done;
        }
        if (!tl_stem_is_time(fr[i].stem)) {
            names_are_times = 0;
        }
    }
    rc = check_out(o, fr, n, cdir, ddir, msg, msg_len);
    if (rc != TL_OK) {
        goto done;
    }
    {
        uint32_t orphans = 0;
        for (i = 0; i < depths.n; i++) {
            size_t sl, lo = 0, hi = n;
            const char *ext = tl_ext(depths.name[i], &sl);
            char stem[256];
            int found = 0;
            if (strcmp(ext, "png") == 0 && sl < sizeof stem) {
                memcpy(stem, depths.name[i], sl);
                stem[sl] = '\0';
                while (lo < hi && !found) { /* fr is sorted by stem */
                    size_t mid = lo + (hi - lo) / 2;
                    int c = strcmp(fr[mid].stem, stem);
                    found = c == 0;
                    if (c < 0) {
                        lo = mid + 1;
                    } else {
                        hi = mid;
                    }
                }
            }
            if (!found) {
                if (orphans < 3) {
                    tl_import_warn(info, res, "%s/%s has no colour image: ignored", ddir,
                                   depths.name[i]);
                } else {
                    res->warnings++;
                }
                orphans++;
            }
        }
        if (orphans > 3 && info != NULL) {
            fprintf(info, "warning: ... %u depth files without a colour image in all\n",
                    (unsigned)orphans);
        }
    }

    /* Frame times. */
    if (names_are_times) {
        for (i = 0; i < n; i++) {
            if (tl_parse_seconds_ns(fr[i].stem, strlen(fr[i].stem), &fr[i].t_ns) != TL_OK) {
                names_are_times = 0;
                break;
            }
            if (i > 0 && fr[i].t_ns <= fr[i - 1].t_ns) {
                tl_msgf(msg, msg_len, "%s/%s: its time does not increase over %s/%s", cdir,
                              fr[i].color, cdir, fr[i - 1].color);
                rc = TL_ERR_INPUT;
                goto done;
            }
        }
    }
    if (!names_are_times) {
        double fps = o->fps > 0.0 ? o->fps : 10.0;
        int64_t period = tl_round_i64(1e9 / fps);
        int64_t t0 = tl_round_i64((o->t0 > 0.0 ? o->t0 : 0.0) * 1e9);
        if (period < 1 || fps > 1e6) {
            tl_msgf(msg, msg_len, "--fps %g is not a frame rate", fps);
            rc = TL_ERR_INPUT;
            goto done;
        }
        if (o->t0 < 0.0 || o->t0 > 1e10) {
            tl_msgf(msg, msg_len, "--t0 %g is not a time in seconds (0 .. 1e10)", o->t0);
            rc = TL_ERR_INPUT;
            goto done;
        }
        for (i = 0; i < n; i++) {
            fr[i].t_ns = (uint64_t)t0 + (uint64_t)i * (uint64_t)period;
        }
        if (info != NULL) {
            fprintf(info, "import: file names are not times: frame i is at %.9g + i / %g s\n",
                    (double)t0 / 1e9, fps);
        }
    } else if (info != NULL) {
        fprintf(info, "import: frame times from the file names (seconds)\n");
    }

    /* Poses. */
    if (o->poses_csv != NULL && o->nmea != NULL) {
        tl_msgf(msg, msg_len, "poses come from a CSV or an NMEA log, not both");
        rc = TL_ERR_INPUT;
        goto done;
    }
    if (o->poses_csv != NULL) {
        rc = tl_pose_csv_read(o->poses_csv, &track, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
    } else if (o->nmea != NULL) {
        rc = tl_folder_nmea_open(o->nmea, fr[0].t_ns, &ntrk, &norigin, info, res, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
    } else {
        tl_import_warn(info, res, "no --poses: the vehicle is taken as stationary at the origin, "
                       "facing east; driving experience will not be learned");
    }

    /* Bumper CAN frames, assigned to the first frame at or after them. */
    tl_bumper_layout_default(&layout);
    if (o->c.bumper_layout != NULL) {
        rc = tl_bumper_layout_parse(o->c.bumper_layout, &layout, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
    }
    if (o->candump != NULL) {
        size_t k = 0, dropped = 0;
        rc = tl_candump_read(o->candump, &can, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
        for (i = 0; i < n; i++) {
            fr[i].can_lo = k;
            while (k < can.n && can.f[k].t_ns <= fr[i].t_ns) {
                k++;
            }
            fr[i].can_hi = k;
        }
        dropped = can.n - k;
        if (dropped > 0) {
            tl_import_warn(info, res, "%s: %lu CAN frame(s) after the last image are dropped",
                           o->candump, (unsigned long)dropped);
        }
        if (can.n > 1 && can.f[can.n - 1].t_ns < fr[0].t_ns) {
            tl_import_warn(info, res, "%s: every CAN frame is before the first image: are the "
                           "clocks the same?", o->candump);
        }
        bumps_cap = 0;
        for (i = 0; i < n; i++) {
            size_t need = (fr[i].can_hi - fr[i].can_lo) * TL_BUMPS_PER_FRAME_MAX;
            bumps_cap = need > bumps_cap ? need : bumps_cap;
        }
        bumps = (tl_bump_t *)malloc((bumps_cap ? bumps_cap : 1) * sizeof *bumps);
        if (bumps == NULL) {
            tl_msgf(msg, msg_len, "out of memory");
            rc = TL_ERR_NOMEM;
            goto done;
        }
    }

    /* Mounting: given, or fitted to the first depth images. */
    if (o->c.mount != NULL) {
        mount = *o->c.mount;
    } else {
        tl_img_t imgs[TL_FIT_FRAMES];
        tl_depth_view_t views[TL_FIT_FRAMES];
        uint32_t nv = n < TL_FIT_FRAMES ? (uint32_t)n : TL_FIT_FRAMES, k;
        memset(imgs, 0, sizeof imgs);
        for (k = 0; k < nv && rc == TL_OK; k++) {
            snprintf(dpath, sizeof dpath, "%s/%s.png", ddir, fr[k].stem);
            rc = tl_import_read_depth(dpath, o->depth_scale, &res->resize, &imgs[k], &views[k],
                                      msg, msg_len);
        }
        tl_capacity_hint(rc, msg, msg_len);
        if (rc == TL_OK) {
            rc = tl_ground_fit(views, nv, &cfg, &o->c.fit, &res->fit, msg, msg_len);
            if (rc == TL_OK) {
                res->fitted = 1;
                mount = res->fit.mount;
                if (info != NULL) {
                    fprintf(info, "import: no --mount: fitting the ground plane to the lower half "
                            "of the first %u depth image(s)\n", (unsigned)nv);
                }
                tl_import_print_fit(info, &res->fit, &o->c.fit);
            }
        }
        for (k = 0; k < TL_FIT_FRAMES; k++) {
            tl_img_free(&imgs[k]);
        }
        if (rc != TL_OK) {
            goto done;
        }
    }
    tl_mount_to_config(&mount, &cfg);

    /* The log. */
    {
        char source[2 * TL_PATH_MAX + 96];
        if (o->nmea != NULL) {
            snprintf(source, sizeof source, "import folder %s, poses from NMEA %s around %.9f "
                     "%.9f", o->dir, o->nmea, norigin.lat0_deg, norigin.lon0_deg);
        } else {
            snprintf(source, sizeof source, "import folder %s", o->dir);
        }
        rc = tl_import_sink_open(&sink, &o->c, &cfg, source, res, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
        sink_open = 1;
    }
    if (info != NULL) {
        char step_text[96];
        if (sink.depth.step == 0) {
            snprintf(step_text, sizeof step_text, "by its density (at most %u points a frame)",
                     (unsigned)TL_DEPTH_AUTO_BUDGET);
        } else {
            snprintf(step_text, sizeof step_text, "every %u px", (unsigned)sink.depth.step);
        }
        fprintf(info, "import: %lu frame(s) of %ux%u from %s, fx %.3f fy %.3f cx %.3f cy %.3f px "
                "(ROS convention), depth sampled %s (--step)\n",
                (unsigned long)n, (unsigned)cfg.image_width, (unsigned)cfg.image_height, o->dir,
                ci.fx, ci.fy, ci.cx, ci.cy, step_text);
    }
    for (i = 0; i < n; i++) {
        tl_img_t color, depth;
        tl_depth_view_t view;
        tl_image_t im;
        tl_pose_t pose;
        uint32_t nb = 0;
        size_t k;
        memset(&color, 0, sizeof color);
        memset(&depth, 0, sizeof depth);
        snprintf(path, sizeof path, "%s/%s", cdir, fr[i].color);
        snprintf(dpath, sizeof dpath, "%s/%s.png", ddir, fr[i].stem);
        rc = tl_import_read_color(path, &res->resize, &color, msg, msg_len);
        if (rc == TL_OK) {
            rc = tl_import_read_depth(dpath, o->depth_scale, &res->resize, &depth, &view, note,
                                      sizeof note);
            if (rc == TL_ERR_IMAGE_SIZE) {
                /* name the colour image beside it */
                tl_msgf(msg, msg_len, "size mismatch: %s is %ux%u but %s", path,
                        (unsigned)res->resize.src_w, (unsigned)res->resize.src_h,
                        strncmp(note, "size mismatch: ", 15) == 0 ? note + 15 : note);
            } else if (rc != TL_OK) {
                tl_msgf(msg, msg_len, "%s", note);
            }
        }
        tl_capacity_hint(rc, msg, msg_len);
        if (rc == TL_OK) {
            memset(&pose, 0, sizeof pose);
            if (track.n > 0) {
                uint64_t gap = 0;
                tl_pose_track_at(&track, fr[i].t_ns, o->c.pose_interp, &pose, &gap);
                if (gap > TL_POSE_GAP_WARN_NS) {
                    if (pose_far == 0) {
                        tl_import_warn(info, res, "%s: the nearest pose is %.3f s away (poses "
                                       "cover %.3f..%.3f s)", path, (double)gap / 1e9,
                                       (double)track.s[0].t_ns / 1e9,
                                       (double)track.s[track.n - 1].t_ns / 1e9);
                    } else {
                        res->warnings++;
                    }
                    pose_far++;
                }
            } else if (o->nmea != NULL) {
                rc = tl_folder_nmea_pose(&ntrk, &norigin, fr[i].t_ns, &pose, &sink, res, path,
                                         msg, msg_len);
            }
            /* can.line is allocated with can.f, so it is set whenever a frame has
             * CAN frames (can_lo < can_hi). */
            for (k = fr[i].can_lo; can.line != NULL && k < fr[i].can_hi && rc == TL_OK; k++) {
                char why[256];
                uint32_t got = 0;
                int mr = tl_bumper_can_map(&layout, &bstate, &can.f[k], bumps + nb, &got, why,
                                           sizeof why);
                if (mr < 0) {
                    tl_msgf(msg, msg_len, "%s:%u: %s", o->candump, (unsigned)can.line[k],
                                  why);
                    rc = mr;
                } else if (mr > 0) {
                    if (can_ignored < TL_CAN_WARN_SHOWN) {
                        tl_import_warn(info, res, "%s:%u: %s", o->candump, (unsigned)can.line[k],
                                       why);
                    } else {
                        res->warnings++;
                    }
                    can_ignored++;
                }
                nb += got;
            }
        }
        if (rc == TL_OK) {
            memset(&im, 0, sizeof im);
            im.width = (uint16_t)color.width;
            im.height = (uint16_t)color.height;
            im.stride = color.stride;
            im.data = color.data;
            rc = tl_import_sink_frame(&sink, fr[i].t_ns, &im, &view, &pose, bumps, nb,
                                      o->candump != NULL ? can.f + fr[i].can_lo : NULL,
                                      (uint32_t)(fr[i].can_hi - fr[i].can_lo), note, sizeof note);
            if (rc != TL_OK) {
                tl_msgf(msg, msg_len, "%s: %s", path, note);
            }
        }
        tl_img_free(&color);
        tl_img_free(&depth);
        if (rc != TL_OK) {
            goto done;
        }
    }
    if (can_ignored > TL_CAN_WARN_SHOWN && info != NULL) {
        fprintf(info, "warning: ... %u CAN frames ignored in all\n", (unsigned)can_ignored);
    }
    if (res->nmea_far > 1 && info != NULL) {
        fprintf(info, "warning: ... %u frames more than 1 s from the nearest NMEA fix\n",
                (unsigned)res->nmea_far);
    }
    if (pose_far > 1 && info != NULL) {
        fprintf(info, "warning: ... %u frames more than 1 s from the nearest pose\n",
                (unsigned)pose_far);
    }

done:
    if (sink_open) {
        int crc = tl_import_sink_close(&sink, rc == TL_OK, rc == TL_OK ? msg : NULL,
                                       rc == TL_OK ? msg_len : 0);
        if (rc == TL_OK) {
            rc = crc;
        }
    }
    free(bumps);
    free(fr);
    tl_names_free(&colors);
    tl_names_free(&depths);
    tl_pose_track_free(&track);
    tl_nmea_track_free(&ntrk);
    tl_can_log_free(&can);
    return rc;
}
