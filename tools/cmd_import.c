/* travlearn import: turn a folder of colour + depth images, or a ROS 2 bag,
 * into a travlearn log (the work is in port/import_*.c). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "common/cli_tables.h"
#include "common/gt_csv.h"
#include "travlearn/import.h"

/* Ground truth labelled on the native images, in the log's pixels: each
 * point goes to the resized pixel holding its centre (tl_resize_pixel). */
static int map_gt(const char *in, const char *out, const tl_import_result_t *res, char *msg,
                  size_t msg_len)
{
    tl_gt_set_t gt;
    tl_gt_limits_t lim;
    size_t i;
    int rc;
    memset(&gt, 0, sizeof gt);
    memset(&lim, 0, sizeof lim);
    lim.n_frames = res->frames;
    lim.width = res->resize.src_w;
    lim.height = res->resize.src_h;
    rc = tl_gt_read_file(in, &lim, &gt, msg, msg_len);
    if (rc == TL_OK) {
        for (i = 0; i < gt.n; i++) {
            tl_resize_pixel(&res->resize, gt.points[i].x, gt.points[i].y, &gt.points[i].x,
                            &gt.points[i].y);
        }
        rc = tl_gt_write_file(out, gt.points, gt.n, msg, msg_len);
    }
    if (rc == TL_OK) {
        printf("import: ground truth %s -> %s: %lu points, %ux%u -> %ux%u pixels\n", in, out,
               (unsigned long)gt.n, (unsigned)res->resize.src_w, (unsigned)res->resize.src_h,
               (unsigned)res->cfg.image_width, (unsigned)res->cfg.image_height);
    }
    tl_gt_set_free(&gt);
    return rc;
}

int tl_cmd_import(int argc, char **argv)
{
    tl_import_folder_opts_t fo;
    tl_import_bag_opts_t bo;
    tl_import_common_t c;
    tl_import_result_t res;
    tl_mount_t mount;
    const char *folder = NULL, *bag = NULL, *camera_info = NULL, *poses = NULL, *candump = NULL;
    const char *nmea = NULL;
    const char *mount_spec = NULL, *transform_spec = NULL;
    const char *color_topic = NULL, *depth_topic = NULL, *info_topic = NULL, *pose_topic = NULL;
    const char *can_topic = NULL, *gt_in = NULL, *gt_out = NULL;
    const char *cloud_topic = NULL, *cloud_transform = NULL;
    tl_rigid_t cloud_xf;
    uint32_t resize_w = 0, resize_h = 0;
    double depth_scale = 0.0, fps = 0.0, t0 = 0.0, max_dt = 0.0;
    int quiet = 0, rc;
    tl_cli_args_t a;
    char msg[2048];

    tl_import_common_default(&c);
    rc = tl_cli_start(&tl_cli_import, argc, argv, &a, NULL);
    if (rc != TL_CLI_GO)
        return TL_CLI_EXIT(rc);
    if (tl_cli_check_files(&a) != 0) /* --out is none of the named inputs */
        return TL_EXIT_FAIL;
    quiet = a.verbosity < 0;
    folder = tl_cli_text(&a, TL_IMPORT_FOLDER);
    bag = tl_cli_text(&a, TL_IMPORT_BAG);
    c.out_path = tl_cli_text(&a, TL_IMPORT_OUT);
    camera_info = tl_cli_text(&a, TL_IMPORT_CAMERA_INFO);
    depth_scale = a.v[TL_IMPORT_DEPTH_SCALE].d;
    mount_spec = tl_cli_text(&a, TL_IMPORT_MOUNT);
    transform_spec = tl_cli_text(&a, TL_IMPORT_TRANSFORM);
    poses = tl_cli_text(&a, TL_IMPORT_POSES);
    c.pose_interp = a.v[TL_IMPORT_POSE_INTERP].choice == TL_POSE_INTERP_NEAREST ? TL_POSE_NEAREST
                                                                                 : TL_POSE_LINEAR;
    nmea = tl_cli_text(&a, TL_IMPORT_NMEA);
    candump = tl_cli_text(&a, TL_IMPORT_CANDUMP);
    if (tl_cli_given(&a, TL_IMPORT_BUMPER_LAYOUT))
        c.bumper_layout = tl_cli_text(&a, TL_IMPORT_BUMPER_LAYOUT);
    fps = a.v[TL_IMPORT_FPS].d;
    t0 = a.v[TL_IMPORT_T0].d;
    if (tl_cli_given(&a, TL_IMPORT_STEP))
        c.depth.step = (uint32_t)a.v[TL_IMPORT_STEP].u;
    if (tl_cli_given(&a, TL_IMPORT_MIN_DEPTH))
        c.depth.min_depth_m = a.v[TL_IMPORT_MIN_DEPTH].d;
    if (tl_cli_given(&a, TL_IMPORT_MAX_DEPTH))
        c.depth.max_depth_m = a.v[TL_IMPORT_MAX_DEPTH].d;
    color_topic = tl_cli_text(&a, TL_IMPORT_COLOR_TOPIC);
    depth_topic = tl_cli_text(&a, TL_IMPORT_DEPTH_TOPIC);
    cloud_topic = tl_cli_text(&a, TL_IMPORT_CLOUD_TOPIC);
    cloud_transform = tl_cli_text(&a, TL_IMPORT_CLOUD_TRANSFORM);
    info_topic = tl_cli_text(&a, TL_IMPORT_INFO_TOPIC);
    pose_topic = tl_cli_text(&a, TL_IMPORT_POSE_TOPIC);
    can_topic = tl_cli_text(&a, TL_IMPORT_CAN_TOPIC);
    max_dt = a.v[TL_IMPORT_MAX_DT].d;
    gt_in = tl_cli_text(&a, TL_IMPORT_GT);
    gt_out = tl_cli_text(&a, TL_IMPORT_GT_OUT);
    if (tl_cli_given(&a, TL_IMPORT_RESIZE) &&
        tl_resize_parse(tl_cli_text(&a, TL_IMPORT_RESIZE), &resize_w, &resize_h, msg,
                        sizeof msg) != TL_OK) {
        tl_cli_usage_error(&tl_cli_import, "%s", msg);
        return TL_EXIT_USAGE;
    }
    if ((gt_in == NULL) != (gt_out == NULL)) {
        tl_cli_usage_error(&tl_cli_import, "--gt and --gt-out go together");
        return TL_EXIT_USAGE;
    }

    if ((folder == NULL) == (bag == NULL)) {
        tl_cli_usage_error(&tl_cli_import, "give one of --folder DIR or --bag BAG.mcap");
        return TL_EXIT_USAGE;
    }
    if (c.out_path == NULL) {
        tl_cli_usage_error(&tl_cli_import, "--out LOG.mcap is required");
        return TL_EXIT_USAGE;
    }
    if (poses != NULL && nmea != NULL) {
        tl_cli_usage_error(&tl_cli_import, "give --poses or --nmea, not both");
        return TL_EXIT_USAGE;
    }
    if (mount_spec != NULL && transform_spec != NULL) {
        tl_cli_usage_error(&tl_cli_import, "give --mount or --transform, not both");
        return TL_EXIT_USAGE;
    }
    if (mount_spec != NULL || transform_spec != NULL) {
        msg[0] = '\0';
        rc = mount_spec != NULL ? tl_mount_parse(mount_spec, &mount, msg, sizeof msg)
                                : tl_transform_parse(transform_spec, &mount, msg, sizeof msg);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn import: %s\n", msg);
            return TL_EXIT_USAGE;
        }
        if (msg[0] != '\0' && !quiet) {
            fprintf(stderr, "warning: %s\n", msg);
        }
        c.mount = &mount;
    }
    c.info = quiet ? NULL : stderr;
    c.verbose = a.verbosity > 0;

    if (folder != NULL) {
        if (color_topic || depth_topic || info_topic || pose_topic || can_topic || cloud_topic ||
            cloud_transform || tl_cli_given(&a, TL_IMPORT_MAX_DT)) {
            tl_cli_usage_error(&tl_cli_import,
                               "topic options, --cloud-transform and --max-dt are for --bag");
            return TL_EXIT_USAGE;
        }
        memset(&fo, 0, sizeof fo);
        fo.c = c;
        fo.dir = folder;
        fo.camera_info = camera_info;
        fo.depth_scale = depth_scale;
        fo.poses_csv = poses;
        fo.nmea = nmea;
        fo.candump = candump;
        fo.fps = fps;
        fo.t0 = t0;
        fo.resize_w = resize_w;
        fo.resize_h = resize_h;
        rc = tl_import_folder(&fo, &res, msg, sizeof msg);
    } else {
        if (depth_topic != NULL && cloud_topic != NULL) {
            tl_cli_usage_error(&tl_cli_import, "give --depth-topic or --cloud-topic, not both");
            return TL_EXIT_USAGE;
        }
        if (cloud_transform != NULL &&
            tl_rigid_parse(cloud_transform, "--cloud-transform", &cloud_xf, msg, sizeof msg) !=
                TL_OK) {
            fprintf(stderr, "travlearn import: %s\n", msg);
            return TL_EXIT_USAGE;
        }
        if (camera_info || poses || nmea || candump || tl_cli_given(&a, TL_IMPORT_DEPTH_SCALE) ||
            tl_cli_given(&a, TL_IMPORT_FPS) || tl_cli_given(&a, TL_IMPORT_T0) ||
            resize_w != 0 || gt_in != NULL) {
            tl_cli_usage_error(&tl_cli_import, "--camera-info, --depth-scale, --poses, --nmea, "
                                               "--candump, --fps, --t0, --resize and --gt are "
                                               "for --folder (a bag carries them as topics)");
            return TL_EXIT_USAGE;
        }
        memset(&bo, 0, sizeof bo);
        bo.c = c;
        bo.bag = bag;
        bo.color_topic = color_topic;
        bo.depth_topic = depth_topic;
        bo.cloud_topic = cloud_topic;
        bo.cloud_transform = cloud_transform != NULL ? &cloud_xf : NULL;
        bo.info_topic = info_topic;
        bo.pose_topic = pose_topic;
        bo.can_topic = can_topic;
        bo.max_dt = max_dt;
        rc = tl_import_bag(&bo, &res, msg, sizeof msg);
    }
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn import: %s\n", msg[0] ? msg : tl_log_strerror(rc));
        return TL_EXIT_FAIL;
    }
    if (msg[0] != '\0' && !quiet) {
        fprintf(stderr, "warning: %s\n", msg);
    }
    printf("import: wrote %s: %u frames of %ux%u, %llu points (%llu ground, %llu obstacle), "
           "%u CAN frames, %u bumps, %u warnings\n",
           c.out_path, (unsigned)res.frames, (unsigned)res.cfg.image_width,
           (unsigned)res.cfg.image_height, (unsigned long long)res.points,
           (unsigned long long)res.points_ground, (unsigned long long)res.points_obstacle,
           (unsigned)res.can_frames, (unsigned)res.bumps, (unsigned)res.warnings);
    if (gt_in != NULL && map_gt(gt_in, gt_out, &res, msg, sizeof msg) != TL_OK) {
        fprintf(stderr, "travlearn import: %s\n", msg);
        return TL_EXIT_FAIL;
    }
    if (res.has_nmea) {
        char counts[1024];
        printf("import: NMEA %s: %s; %u fixes, %u frames held their heading, %u re-centres\n",
               nmea, tl_nmea_counts_format(&res.nmea, counts, sizeof counts),
               (unsigned)res.nmea_fixes, (unsigned)res.nmea_held, (unsigned)res.nmea_recentres);
    }
    return TL_EXIT_OK;
}
