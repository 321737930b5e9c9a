/* travlearn import: turn a folder of colour + depth images, or a ROS 2 bag,
 * into a travlearn log (the work is in port/import_*.c). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "travlearn/import.h"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: travlearn import --folder DIR --camera-info FILE.yaml --depth-scale S\n"
            "                        [--mount height=H,pitch=P,roll=R[,forward=F,left=L]\n"
            "                         | --transform 'x y z qx qy qz qw']\n"
            "                        [--poses POSES.csv | --nmea GPS.nmea] [--candump BUMPER.log]\n"
            "                        [--bumper-layout SPEC] [--fps F] [--t0 S] --out LOG.mcap\n"
            "       travlearn import --bag BAG.mcap [--color-topic T] [--depth-topic T]\n"
            "                        [--info-topic T] [--pose-topic T] [--can-topic T]\n"
            "                        [--max-dt S] [--bumper-layout SPEC]\n"
            "                        [--mount ... | --transform ...] --out LOG.mcap\n"
            "\n"
            "Folder: DIR/color/NAME.png|.jpg and DIR/depth/NAME.png (16-bit depth registered\n"
            "to the colour image), paired by NAME and ordered by it. Intrinsics from a ROS\n"
            "camera_info YAML; --depth-scale is depth units per metre (256 KITTI, 1000 mm).\n"
            "Frame times: NAME when it is seconds like 1436509052.249713, else --t0 + i/--fps\n"
            "(default 0 and 10). Bag: a ROS 2 bag in MCAP (ros2 bag record -s mcap) with\n"
            "sensor_msgs/Image colour (rgb8/bgr8) and depth (16UC1 mm or 32FC1 m),\n"
            "sensor_msgs/CameraInfo, nav_msgs/Odometry or geometry_msgs/PoseStamped and\n"
            "can_msgs/Frame bumper frames; topics are found by type unless named; depth is\n"
            "matched to colour by stamp. Details: docs/import.md.\n"
            "\n"
            "  --mount SPEC       camera mounting: metres above the wheel plane, degrees of\n"
            "                     pitch (down positive) and roll (right side down positive)\n"
            "  --transform T      camera body frame (x forward, y left, z up) in the vehicle\n"
            "                     frame: 7 numbers x y z qx qy qz qw, or a 3x4 / 4x4 matrix\n"
            "                     Without either, the ground plane is fitted to the depth\n"
            "                     (RANSAC, fixed seed) and what was found is printed.\n"
            "  --poses FILE       CSV t,x,y,z,yaw (s, m ENU, rad REP-103); without it the\n"
            "                     vehicle is stationary (warning)\n"
            "  --pose-interp M    linear (default) or nearest\n"
            "  --nmea FILE        poses from an NMEA 0183 GPS/INS log instead (GGA, RMC, GLL,\n"
            "                     GNS, VTG, HDT, ZDA): fixes interpolated to each frame's time\n"
            "                     (UTC, the frames' clock), ENU around the first frame, heading\n"
            "                     from HDT else the course (held while stationary); what became\n"
            "                     of each line is counted and printed\n"
            "  --candump FILE     candump -l log of bumper CAN frames\n"
            "  --bumper-layout S  changes to the default bumper frame layout, e.g.\n"
            "                     id=0x350,dlc=2,phys_left=1.0 (see docs/import.md)\n"
            "  --step N           use every N-th pixel's depth in each direction (default:\n"
            "                     width / 320 rounded, at least 1: 1 at 320x240, 4 at 1280x720)\n"
            "  --min-depth M, --max-depth M   ignore depth outside [MIN, MAX] metres\n"
            "  --max-dt S         bag: largest colour/depth stamp difference (default 0.05)\n"
            "  --quiet            no progress or warnings on stderr\n"
            "\n"
            "exit: 0 done, 1 bad input or I/O error (the message names the file), 2 usage\n");
}

static int parse_num(const char *opt, const char *s, double *out)
{
    if (s == NULL || tl_parse_double(s, strlen(s), out) != TL_OK) {
        fprintf(stderr, "travlearn import: %s needs a number, got '%s'\n", opt, s ? s : "");
        return -1;
    }
    return 0;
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
    const char *can_topic = NULL;
    double depth_scale = 0.0, fps = 0.0, t0 = 0.0, max_dt = 0.0, v;
    int quiet = 0, i, rc;
    char msg[2048];

    tl_import_common_default(&c);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        int takes = 1;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return TL_EXIT_OK;
        } else if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
            takes = 0;
        } else if (val == NULL) {
            if (strncmp(a, "--", 2) == 0) {
                fprintf(stderr, "travlearn import: %s needs a value\n", a);
            } else {
                fprintf(stderr, "travlearn import: unexpected argument '%s'\n", a);
            }
            return TL_EXIT_USAGE;
        } else if (strcmp(a, "--folder") == 0) {
            folder = val;
        } else if (strcmp(a, "--bag") == 0) {
            bag = val;
        } else if (strcmp(a, "--camera-info") == 0) {
            camera_info = val;
        } else if (strcmp(a, "--depth-scale") == 0) {
            if (parse_num(a, val, &depth_scale) != 0) {
                return TL_EXIT_USAGE;
            }
        } else if (strcmp(a, "--mount") == 0) {
            mount_spec = val;
        } else if (strcmp(a, "--transform") == 0) {
            transform_spec = val;
        } else if (strcmp(a, "--poses") == 0) {
            poses = val;
        } else if (strcmp(a, "--nmea") == 0) {
            nmea = val;
        } else if (strcmp(a, "--candump") == 0) {
            candump = val;
        } else if (strcmp(a, "--bumper-layout") == 0) {
            c.bumper_layout = val;
        } else if (strcmp(a, "--out") == 0) {
            c.out_path = val;
        } else if (strcmp(a, "--fps") == 0) {
            if (parse_num(a, val, &fps) != 0) {
                return TL_EXIT_USAGE;
            }
        } else if (strcmp(a, "--t0") == 0) {
            if (parse_num(a, val, &t0) != 0) {
                return TL_EXIT_USAGE;
            }
        } else if (strcmp(a, "--step") == 0) {
            if (parse_num(a, val, &v) != 0 || v < 1.0 || v > 256.0 || v != (double)(int)v) {
                fprintf(stderr, "travlearn import: --step must be a whole number 1..256\n");
                return TL_EXIT_USAGE;
            }
            c.depth.step = (uint32_t)v;
        } else if (strcmp(a, "--min-depth") == 0) {
            if (parse_num(a, val, &c.depth.min_depth_m) != 0) {
                return TL_EXIT_USAGE;
            }
        } else if (strcmp(a, "--max-depth") == 0) {
            if (parse_num(a, val, &c.depth.max_depth_m) != 0) {
                return TL_EXIT_USAGE;
            }
        } else if (strcmp(a, "--pose-interp") == 0) {
            if (strcmp(val, "linear") == 0) {
                c.pose_interp = TL_POSE_LINEAR;
            } else if (strcmp(val, "nearest") == 0) {
                c.pose_interp = TL_POSE_NEAREST;
            } else {
                fprintf(stderr, "travlearn import: --pose-interp is linear or nearest\n");
                return TL_EXIT_USAGE;
            }
        } else if (strcmp(a, "--color-topic") == 0) {
            color_topic = val;
        } else if (strcmp(a, "--depth-topic") == 0) {
            depth_topic = val;
        } else if (strcmp(a, "--info-topic") == 0) {
            info_topic = val;
        } else if (strcmp(a, "--pose-topic") == 0) {
            pose_topic = val;
        } else if (strcmp(a, "--can-topic") == 0) {
            can_topic = val;
        } else if (strcmp(a, "--max-dt") == 0) {
            if (parse_num(a, val, &max_dt) != 0) {
                return TL_EXIT_USAGE;
            }
        } else {
            fprintf(stderr, "travlearn import: unknown option '%s' (see --help)\n", a);
            return TL_EXIT_USAGE;
        }
        i += takes;
    }
    if ((folder == NULL) == (bag == NULL)) {
        fprintf(stderr, "travlearn import: give one of --folder DIR or --bag BAG.mcap\n");
        return TL_EXIT_USAGE;
    }
    if (c.out_path == NULL) {
        fprintf(stderr, "travlearn import: --out LOG.mcap is required\n");
        return TL_EXIT_USAGE;
    }
    if (poses != NULL && nmea != NULL) {
        fprintf(stderr, "travlearn import: give --poses or --nmea, not both\n");
        return TL_EXIT_USAGE;
    }
    if (mount_spec != NULL && transform_spec != NULL) {
        fprintf(stderr, "travlearn import: give --mount or --transform, not both\n");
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

    if (folder != NULL) {
        if (color_topic || depth_topic || info_topic || pose_topic || can_topic ||
            max_dt != 0.0) {
            fprintf(stderr, "travlearn import: topic options and --max-dt are for --bag\n");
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
        rc = tl_import_folder(&fo, &res, msg, sizeof msg);
    } else {
        if (camera_info || poses || nmea || candump || depth_scale != 0.0 || fps != 0.0 ||
            t0 != 0.0) {
            fprintf(stderr, "travlearn import: --camera-info, --depth-scale, --poses, --nmea, "
                    "--candump, "
                    "--fps and --t0 are for --folder (a bag carries them as topics)\n");
            return TL_EXIT_USAGE;
        }
        memset(&bo, 0, sizeof bo);
        bo.c = c;
        bo.bag = bag;
        bo.color_topic = color_topic;
        bo.depth_topic = depth_topic;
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
    if (res.has_nmea) {
        char counts[1024];
        printf("import: NMEA %s: %s; %u fixes, %u frames held their heading, %u re-centres\n",
               nmea, tl_nmea_counts_format(&res.nmea, counts, sizeof counts),
               (unsigned)res.nmea_fixes, (unsigned)res.nmea_held, (unsigned)res.nmea_recentres);
    }
    return TL_EXIT_OK;
}
