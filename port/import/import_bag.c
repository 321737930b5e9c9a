/*
 * `travlearn import --bag BAG.mcap`: a ROS 2 bag recorded in MCAP
 * (`ros2 bag record -s mcap`), read with the generic MCAP reader (mcap.h)
 * and the CDR decoder (cdr.h).
 *
 * Topics, by type unless named:
 *   colour  sensor_msgs/msg/Image, encoding rgb8 or bgr8
 *   depth   sensor_msgs/msg/Image, 16UC1 or mono16 (millimetres) or 32FC1
 *           (metres), registered to the colour image; or instead
 *   points  sensor_msgs/msg/PointCloud2 (lidar, stereo) with x, y, z, moved
 *           into the camera's frame by the bag's /tf_static or a given
 *           transform, each point projected to find its pixel
 *   camera  sensor_msgs/msg/CameraInfo (the first message; binning and ROI
 *           are not supported)
 *   pose    nav_msgs/msg/Odometry or geometry_msgs/msg/PoseStamped
 *           (optional: without it the vehicle is stationary)
 *   bumper  can_msgs/msg/Frame (optional), mapped like a candump log
 * Times are the messages' header stamps (the log time when a stamp is 0).
 * Each colour image is paired with the depth image of the nearest stamp
 * (within max_dt); a colour image without one is skipped with a warning.
 *
 * Passes over the file: the first reads every message's header (and the
 * poses, camera info and CAN frames in full) to choose topics and pair
 * images; without a mounting a short second pass reads the first depth
 * images for the ground fit; the last decodes images and writes frames.
 * The last pass holds a colour image until its depth image has been read
 * and a depth image until its last colour image has, so memory stays
 * small for bags in time order (the normal case) and is capped otherwise.
 *
 * This file runs the import; the parts are in bag_topics.c (reading the
 * bag, the first pass, choosing topics), bag_decode.c (the messages),
 * bag_pair.c (pairing) and bag_frames.c (the fit and last passes), their
 * shared types in import_internal.h.
 */
#include "import_internal.h"

#include <stdlib.h>
#include <string.h>

int tl_import_bag(const tl_import_bag_opts_t *o, tl_import_result_t *res, char *msg,
                  size_t msg_len)
{
    static const int k_image[1] = {TL_BAG_KIND_IMAGE};
    static const int k_pose[2] = {TL_BAG_KIND_ODOM, TL_BAG_KIND_POSE_STAMPED};
    static const int k_can[1] = {TL_BAG_KIND_CAN};
    static const int k_cloud[1] = {TL_BAG_KIND_CLOUD};
    tl_import_result_t local_res;
    tl_bag_t b;
    tl_bag_run_t run;
    tl_bag_chan_t *info_ch;
    tl_import_sink_t sink;
    tl_config_t cfg;
    tl_mount_t mount;
    int rc, missing, sink_open = 0;
    size_t i, n_frames = 0;
    char note[1024];
    uint64_t max_dt_ns;

    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (o == NULL || o->bag == NULL) {
        tl_msgf(msg, msg_len, "import: no bag given");
        return TL_ERR_NULL;
    }
    if (res == NULL) {
        res = &local_res;
    }
    memset(res, 0, sizeof *res);
    memset(&b, 0, sizeof b);
    memset(&run, 0, sizeof run);
    b.o = o;
    b.res = res;
    b.info = o->c.info;
    b.msg = msg;
    b.msg_len = msg_len;
    max_dt_ns = (uint64_t)tl_round_i64((o->max_dt > 0.0 ? o->max_dt : 0.05) * 1e9);
    {
        const char *inputs[1], *roles[1] = {"--bag"};
        inputs[0] = o->bag;
        rc = tl_import_check_out(&o->c, inputs, roles, 1, msg, msg_len);
        if (rc != TL_OK) {
            return rc;
        }
    }

    rc = tl_bag_read(&b, tl_bag_pass1_cb, NULL, 1);
    if (rc != TL_OK) {
        goto done;
    }
    {
        int any_image = 0;
        for (i = 0; i < b.n_chans; i++) {
            any_image |= b.chans[i].kind == TL_BAG_KIND_IMAGE && b.chans[i].n_msgs > 0;
        }
        if (!any_image) {
            char list[1024];
            tl_bag_list_topics(&b, list, sizeof list);
            tl_msgf(msg, msg_len, "%s: the bag has no images (no sensor_msgs/msg/Image "
                          "messages; topics: %s)", o->bag, list);
            rc = TL_ERR_INPUT;
            goto done;
        }
    }
    run.color = tl_bag_choose(&b, o->color_topic, k_image, 1, TL_BAG_IMG_COLOR,
                              "colour image (rgb8/bgr8)", "--color-topic", 0, &missing);
    if (run.color == NULL) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    /* Range: depth images, else (or when named) point clouds. */
    if (o->cloud_topic != NULL && o->depth_topic != NULL) {
        tl_msgf(msg, msg_len, "import: give --depth-topic or --cloud-topic, not both");
        rc = TL_ERR_INPUT;
        goto done;
    }
    if (o->cloud_topic == NULL) {
        run.depth = tl_bag_choose(&b, o->depth_topic, k_image, 1, TL_BAG_IMG_DEPTH,
                                  "depth image (16UC1/mono16/32FC1)", "--depth-topic",
                                  o->depth_topic == NULL, &missing);
        if (run.depth == NULL && !missing) {
            rc = TL_ERR_INPUT;
            goto done;
        }
    }
    if (run.depth == NULL) {
        run.depth = tl_bag_choose(&b, o->cloud_topic, k_cloud, 1, -1,
                                  "point cloud (sensor_msgs/msg/PointCloud2)", "--cloud-topic", 1,
                                  &missing);
        if (run.depth == NULL) {
            if (missing) {
                char list[1024];
                tl_bag_list_topics(&b, list, sizeof list);
                tl_msgf(msg, msg_len, "%s: no depth image (16UC1/mono16/32FC1) or point cloud "
                        "(sensor_msgs/msg/PointCloud2) topic (topics: %s)", o->bag, list);
            }
            rc = TL_ERR_INPUT;
            goto done;
        }
        run.cloud = 1;
    }
    info_ch = tl_bag_choose_info(&b, run.color);
    if (info_ch == NULL) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    if (run.cloud) {
        /* The cloud's points into the camera's frame: given, or along the
         * bag's /tf_static from the cloud's frame to the camera info's. */
        if (o->cloud_transform != NULL) {
            run.cloud_xf = *o->cloud_transform;
        } else if (run.depth->frame_id[0] == '\0' || info_ch->frame_id[0] == '\0') {
            tl_msgf(msg, msg_len, "%s: %s has no frame_id in its header: give the transform "
                    "from the cloud to the camera with --cloud-transform", o->bag,
                    run.depth->frame_id[0] == '\0' ? run.depth->topic : info_ch->topic);
            rc = TL_ERR_INPUT;
            goto done;
        } else {
            rc = tl_bag_tf_lookup(&b, info_ch->frame_id, run.depth->frame_id, &run.cloud_xf);
            if (rc != TL_OK) {
                goto done;
            }
        }
    }
    run.pose = tl_bag_choose(&b, o->pose_topic, k_pose, 2, -1,
                             "pose (nav_msgs/msg/Odometry or geometry_msgs/msg/PoseStamped)",
                             "--pose-topic", 1, &missing);
    if (run.pose == NULL && !missing) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    run.can = tl_bag_choose(&b, o->can_topic, k_can, 1, -1, "CAN (can_msgs/msg/Frame)",
                            "--can-topic", 1, &missing);
    if (run.can == NULL && !missing) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    if (b.info != NULL && !run.cloud) {
        fprintf(b.info, "import: colour %s (%s, %llu), depth %s (%s, %llu), camera %s%s%s\n",
                run.color->topic, run.color->encoding, (unsigned long long)run.color->n_msgs,
                run.depth->topic, run.depth->encoding, (unsigned long long)run.depth->n_msgs,
                info_ch->topic, run.pose ? ", pose " : "", run.pose ? run.pose->topic : "");
    } else if (b.info != NULL) {
        fprintf(b.info, "import: colour %s (%s, %llu), points %s (PointCloud2 in %s, %llu), "
                "camera %s (in %s)%s%s\n",
                run.color->topic, run.color->encoding, (unsigned long long)run.color->n_msgs,
                run.depth->topic, run.depth->frame_id[0] ? run.depth->frame_id : "no frame",
                (unsigned long long)run.depth->n_msgs, info_ch->topic,
                info_ch->frame_id[0] ? info_ch->frame_id : "no frame",
                run.pose ? ", pose " : "", run.pose ? run.pose->topic : "");
        fprintf(b.info, "import: cloud to camera: translation (%.4f, %.4f, %.4f) m (%s)\n",
                run.cloud_xf.t[0], run.cloud_xf.t[1], run.cloud_xf.t[2],
                o->cloud_transform != NULL ? "--cloud-transform" : "/tf_static");
    }
    if (run.pose == NULL) {
        tl_import_warn(b.info, res, "%s has no pose topic: the vehicle is taken as stationary at "
                       "the origin, facing east; driving experience will not be learned", o->bag);
    } else {
        size_t dropped = tl_pose_track_sort(&run.pose->track);
        if (dropped > 0) {
            tl_import_warn(b.info, res, "%s: %lu pose(s) with a repeated stamp ignored",
                           run.pose->topic, (unsigned long)dropped);
        }
    }
    if (info_ch->info_differs) {
        tl_import_warn(b.info, res, "%s: the camera info changes during the bag; using the first",
                       info_ch->topic);
    }

    /* Camera and config. */
    if (info_ch->ci.distortion_nonzero) {
        tl_import_warn(b.info, res, "%s: distortion coefficients (%s) ignored: the images must "
                       "already be rectified", info_ch->topic, info_ch->ci.distortion_model);
    }
    if (info_ch->ci.skew != 0.0) {
        tl_import_warn(b.info, res, "%s: camera matrix skew %g ignored", info_ch->topic,
                       info_ch->ci.skew);
    }
    tl_config_default(&cfg);
    rc = tl_camera_info_to_config(&info_ch->ci, &cfg, note, sizeof note);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: %s", info_ch->topic, note);
        goto done;
    }
    run.cfg = &cfg;

    rc = tl_bag_pair(&b, &run, max_dt_ns);
    if (rc != TL_OK) {
        goto done;
    }
    for (i = 0; i < run.n_color; i++) {
        n_frames += run.fr[i].depth >= 0;
    }
    if (n_frames == 0) {
        tl_msgf(msg, msg_len, "%s: no colour image on %s has a %s on %s within "
                      "%.3f s", o->bag, run.color->topic, run.cloud ? "cloud" : "depth image",
                      run.depth->topic, (double)max_dt_ns / 1e9);
        rc = TL_ERR_INPUT;
        goto done;
    }

    /* Bumper CAN frames, assigned to the first frame at or after them. */
    tl_bumper_layout_default(&run.layout);
    if (o->c.bumper_layout != NULL) {
        rc = tl_bumper_layout_parse(o->c.bumper_layout, &run.layout, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
    }
    if (run.can != NULL) {
        rc = tl_bag_pair_can(&b, &run);
        if (rc != TL_OK) {
            goto done;
        }
    }

    /* Mounting: given, or fitted to the first paired depth images. */
    if (o->c.mount != NULL) {
        mount = *o->c.mount;
    } else {
        tl_depth_view_t views[TL_BAG_FIT_FRAMES];
        for (i = 0; i < run.n_color && run.n_fit_want < TL_BAG_FIT_FRAMES; i++) {
            uint32_t k;
            int dup = 0;
            if (run.fr[i].depth < 0) {
                continue;
            }
            for (k = 0; k < run.n_fit_want; k++) {
                dup |= run.fit_want[k] == (size_t)run.fr[i].depth;
            }
            if (!dup) {
                run.fit_want[run.n_fit_want++] = (size_t)run.fr[i].depth;
            }
        }
        run.di_seen = 0;
        rc = tl_bag_read(&b, tl_bag_fit_cb, &run, 0);
        for (i = 0; i < run.n_fit; i++) {
            views[i] = run.fit[i].view;
        }
        if (rc == TL_OK && run.n_fit == 0) {
            tl_msgf(msg, msg_len, "%s: no %s for the ground fit", o->bag,
                    run.cloud ? "cloud" : "depth image");
            rc = TL_ERR_INPUT;
        }
        if (rc == TL_OK) {
            rc = tl_ground_fit(views, run.n_fit, &cfg, &o->c.fit, &res->fit, msg, msg_len);
        }
        for (i = 0; i < TL_BAG_FIT_FRAMES; i++) {
            tl_bag_held_free(&run.fit[i]);
        }
        if (rc != TL_OK) {
            goto done;
        }
        res->fitted = 1;
        mount = res->fit.mount;
        if (b.info != NULL) {
            fprintf(b.info, "import: no --mount: fitting the ground plane to the lower half of "
                    "the first %u %s\n", (unsigned)run.n_fit,
                    run.cloud ? "cloud(s), as depth images" : "depth image(s)");
        }
        tl_import_print_fit(b.info, &res->fit, &o->c.fit);
    }
    tl_mount_to_config(&mount, &cfg);

    /* The log. */
    run.cimg = (tl_bag_held_t *)calloc(run.n_color ? run.n_color : 1, sizeof *run.cimg);
    run.dimg = (tl_bag_held_t *)calloc(run.depth->n_stamps ? run.depth->n_stamps : 1,
                                   sizeof *run.dimg);
    if (run.cimg == NULL || run.dimg == NULL) {
        tl_msgf(msg, msg_len, "out of memory");
        rc = TL_ERR_NOMEM;
        goto done;
    }
    {
        char source[1200];
        snprintf(source, sizeof source, "import bag %s", o->bag);
        rc = tl_import_sink_open(&sink, &o->c, &cfg, source, res, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
        sink_open = 1;
    }
    run.sink = &sink;
    run.ci_seen = 0;
    run.di_seen = 0;
    run.next = 0;
    rc = tl_bag_read(&b, tl_bag_pass3_cb, &run, 0);
    if (rc == TL_OK) {
        rc = tl_bag_emit_ready(&b, &run);
    }
    if (rc == TL_OK && run.next < run.n_color) {
        tl_msgf(msg, msg_len, "%s: %s message %lu: its depth image was not found on the "
                      "second reading (the file changed?)", o->bag, run.color->topic,
                      (unsigned long)run.next + 1);
        rc = TL_ERR_CORRUPT;
    }
    if (rc == TL_OK && run.can_ignored > TL_BAG_WARN_SHOWN && b.info != NULL) {
        fprintf(b.info, "warning: ... %u CAN frames ignored in all\n", (unsigned)run.can_ignored);
    }

done:
    if (sink_open) {
        int crc = tl_import_sink_close(&sink, rc == TL_OK, rc == TL_OK ? msg : NULL,
                                       rc == TL_OK ? msg_len : 0);
        if (rc == TL_OK) {
            rc = crc;
        }
    }
    if (run.cimg != NULL) {
        for (i = 0; i < run.n_color; i++) {
            tl_bag_held_free(&run.cimg[i]);
        }
    }
    if (run.dimg != NULL && run.depth != NULL) {
        for (i = 0; i < run.depth->n_stamps; i++) {
            tl_bag_held_free(&run.dimg[i]);
        }
    }
    free(run.cimg);
    free(run.dimg);
    free(run.fr);
    free(run.need);
    free(run.bumps);
    tl_bag_free(&b);
    return rc;
}

