/*
 * `travlearn run` on real parts (issue 10): the camera from a video file
 * written here (MJPG in AVI, OpenCV's writer), the GPS/INS from a
 * pseudo-terminal pair streaming NMEA at 10 Hz with a bad checksum and an
 * unplug in the middle, the stereo points from a process sending datagrams,
 * the bumpers from a candump log; the cost grids read from the sink; the
 * log verified by `travlearn replay --verify`. Then SIGINT (the log closes
 * with its summary) and kill -9 (at most the frame in flight is lost).
 * SocketCAN on a real kernel is socketcan_qemu.sh's. Skips without the
 * tool or without OpenCV's video support.
 */
#define _DEFAULT_SOURCE 1

#include "live_check.h"
#include "tl_check.h"

static char dir[256];

static void setup(void) { tl_tmpdir_make(dir, sizeof dir, "tl_run_live"); }
static void teardown(void) { tl_tmpdir_remove(dir); }

/* The tool and OpenCV's video writer, or a reason to skip. */
static const char *missing(void)
{
    static char why[300];
    char path[300], msg[256];
    tl_video_writer_t *v = NULL;
    int ok;
    if (!live_tool())
        return "the travlearn tool is not built (TL_TOOL unset)";
    snprintf(path, sizeof path, "%s/tl_run_live_probe_%d.avi",
             getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", (int)getpid());
    ok = tl_video_writer_open(&v, path, "MJPG", 10.0, 16, 16, msg, sizeof msg) == TL_OK;
    tl_video_writer_close(v);
    unlink(path);
    if (ok)
        return NULL;
    snprintf(why, sizeof why, "no video writer in this build: %s", msg);
    return why;
}

/* Read every cost-grid datagram waiting on fd: frames complete, status
 * datagrams saying the camera stopped, frames flagged without a pose. */
static void drain_sink(int fd, int *grids, int *no_camera, int *stale)
{
    static uint8_t buf[TL_COSTGRID_HEADER_BYTES + TL_COSTGRID_PART_BYTES];
    tl_costgrid_part_t p;
    char msg[200];
    ssize_t n;
    while ((n = recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0) {
        ck_assert_msg(tl_costgrid_decode(buf, (size_t)n, &p, msg, sizeof msg) == TL_OK, "%s", msg);
        if (p.flags & TL_RUN_NO_CAMERA) {
            ck_assert_uint_eq(p.n, 0);
            (*no_camera)++;
            continue;
        }
        ck_assert_uint_eq(p.size, TL_MAP_SIZE);
        ck_assert_uint_eq(p.cell_mm, TL_CELL_MM);
        if (p.part + 1u == p.parts)
            (*grids)++;
        if (p.flags & TL_RUN_POSE_STALE)
            (*stale)++;
    }
}

START_TEST(run_on_every_live_source)
{
    char video[400], gps[400], points[400], sink[400], can[400], cfg[400], log[400];
    char out[400], err[400], text[4096], vout[400], verr[400];
    char *args[8], *o, *e;
    struct sockaddr_un sa;
    pid_t streamer, sender, run;
    int fd, rc, grids = 0, no_camera = 0, stale = 0;
    snprintf(video, sizeof video, "%s/camera.avi", dir);
    snprintf(gps, sizeof gps, "%s/gps", dir);
    snprintf(points, sizeof points, "%s/points.sock", dir);
    snprintf(sink, sizeof sink, "%s/costmap.sock", dir);
    snprintf(can, sizeof can, "%s/bumpers.log", dir);
    snprintf(cfg, sizeof cfg, "%s/vehicle.cfg", dir);
    snprintf(log, sizeof log, "%s/run.mcap", dir);
    snprintf(out, sizeof out, "%s/run.out", dir);
    snprintf(err, sizeof err, "%s/run.err", dir);
    live_write_video(video, 50);
    /* An unrelated frame, the bumper's first status (levels only), a bump
     * 1.5 s in (physical left), an error frame, a release and an IR hit:
     * the layout's default id 0x0B0, contact levels. */
    live_write_file(can, "(1700000000.000000) can0 123#0102\n"
                         "(1700000001.000000) can0 0B0#00\n"
                         "(1700000001.500000) can0 0B0#01\n"
                         "(1700000001.600000) can0 20000080#0000000000000000\n"
                         "(1700000002.000000) can0 0B0#00\n"
                         "(1700000003.000000) can0 0B0#08\n");
    snprintf(text, sizeof text,
             "# the end-to-end test's vehicle\n"
             "[camera]\nsource = file:camera.avi\nfps = 10\nrealtime = yes\n"
             "[range]\npoints = unix:points.sock\nmax_age_ms = 300\n"
             "[gps]\nsource = serial:gps\nbaud = 115200\nmin_quality = 1\ntimeout_ms = 500\n"
             "reopen_ms = 100\nwait_ms = 150\n"
             "[bumpers]\nsource = candump:bumpers.log\n"
             "[sink]\ncostmap = unix:costmap.sock\n"
             "[log]\npath = run.mcap\nsync = 500 ms\n"
             "[core]\nmatch_distance = 1.0\n");
    live_write_file(cfg, text);

    /* The controller's end of the sink. */
    fd = socket(AF_UNIX, SOCK_DGRAM, 0);
    ck_assert_int_ge(fd, 0);
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    ck_assert_uint_lt(strlen(sink), sizeof sa.sun_path);
    memcpy(sa.sun_path, sink, strlen(sink) + 1);
    ck_assert_int_eq(bind(fd, (struct sockaddr *)&sa, sizeof sa), 0);
    {
        int big = 8 << 20;
        setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
    }

    streamer = fork();
    ck_assert_int_ge(streamer, 0);
    if (streamer == 0) {
        live_gps_streamer(gps, 10, 20, 1500); /* bad checksum at 1 s, unplugged 2 s .. 3.5 s */
        _exit(0);
    }
    while (access(gps, F_OK) != 0)
        usleep(10000);
    args[0] = (char *)"travlearn";
    args[1] = (char *)"run";
    args[2] = (char *)"--config";
    args[3] = cfg;
    args[4] = (char *)"--stats";
    args[5] = NULL;
    run = live_tool_start(out, err, args);
    /* The log is opened last: every source is open, the streamer's epochs
     * (bad checksum at 1 s, unplug at 2 s) count from here. */
    while (access(log, F_OK) != 0 && waitpid(run, NULL, WNOHANG) == 0)
        usleep(10000);
    kill(streamer, SIGUSR1);
    {
        char addr[420];
        snprintf(addr, sizeof addr, "unix:%s", points);
        while (access(points, F_OK) != 0 && waitpid(run, NULL, WNOHANG) == 0)
            usleep(10000);
        sender = live_spawn(live_points_sender, addr);
    }
    rc = -3;
    {
        int waited = 0, st;
        while (waited < 60000) {
            pid_t r = waitpid(run, &st, WNOHANG);
            drain_sink(fd, &grids, &no_camera, &stale);
            if (r == run) {
                rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
                break;
            }
            usleep(10000);
            waited += 10;
        }
        if (rc == -3)
            live_stop(run);
    }
    drain_sink(fd, &grids, &no_camera, &stale);
    live_stop(sender);
    live_stop(streamer);
    close(fd);
    o = live_slurp(out);
    e = live_slurp(err);
    fprintf(stderr, "---- travlearn run:\n%s%s----\n", o, e);
    ck_assert_msg(rc == 0, "travlearn run exited %d", rc);
    /* Every source was live and is accounted for. */
    ck_assert_msg(strstr(o, "bad checksum 1") != NULL, "the bad checksum is not counted");
    ck_assert_msg(strstr(o, "1 unplugs, 1 reconnects") != NULL, "the unplug is not seen");
    ck_assert_msg(strstr(e, "unplugged") && strstr(e, "is back"), "the unplug is not reported");
    ck_assert_msg(strstr(e, "no pose") && strstr(e, "pose back"), "no pose is not reported");
    ck_assert_msg(strstr(e, "no camera, not publishing") != NULL, "the camera's end is silent");
    ck_assert_msg(strstr(o, "bumps; ") != NULL && strstr(o, " 0 bumps;") == NULL,
                  "no bump reached the core");
    ck_assert_msg(strstr(o, "1 error frames") != NULL, "the error frame is not counted");
    ck_assert_msg(strstr(o, " 0 used,") == NULL, "no point set reached the core");
    ck_assert_msg(strstr(o, "loop: 320x240 at 10.0 Hz: latency median_ms=") != NULL,
                  "no loop figures");
    {
        /* Every grid published reached the controller (a loaded or
         * instrumented machine drops camera frames, not grids). */
        unsigned stepped = 0, published = 0;
        const char *r = strstr(o, "run: ");
        ck_assert_ptr_nonnull(r);
        ck_assert_int_eq(sscanf(r, "run: %u frames stepped, %u published", &stepped, &published),
                         2);
        ck_assert_uint_ge(published, 15);
        ck_assert_msg(grids == (int)published, "%d cost grids reached the controller, %u were "
                      "published", grids, published);
    }
    ck_assert_msg(stale > 0, "no grid was flagged as placed without a pose");
    ck_assert_int_eq(no_camera, 1);
    free(o);
    free(e);

    /* The log verifies bit-exactly. */
    snprintf(vout, sizeof vout, "%s/verify.out", dir);
    snprintf(verr, sizeof verr, "%s/verify.err", dir);
    args[1] = (char *)"replay";
    args[2] = log;
    args[3] = (char *)"--verify";
    args[4] = NULL;
    rc = live_wait(live_tool_start(vout, verr, args), 120);
    o = live_slurp(vout);
    e = live_slurp(verr);
    ck_assert_msg(rc == 0, "replay --verify exited %d:\n%s%s", rc, o, e);
    ck_assert_msg(strstr(o, "digests equal the log") != NULL, "%s", o);
    free(o);
    free(e);
    /* Roll and pitch from $PASHR went into the log with the frames that had
     * a pose (1.5 degrees right side down, 2 degrees nose up). */
    {
        tl_log_reader_t *r = NULL;
        tl_log_frame_t fr;
        unsigned with = 0, frames = 0;
        ck_assert_int_eq(tl_log_reader_open(&r, log, NULL), TL_OK);
        while (tl_log_read_frame(r, &fr) == 1) {
            frames++;
            if (!fr.has_attitude)
                continue;
            with++;
            ck_assert_uint_eq(fr.attitude.roll, tl_deg_to_angle(1.5));
            ck_assert_uint_eq(fr.attitude.pitch, tl_deg_to_angle(2.0));
            ck_assert_uint_eq(fr.attitude.t_ns, fr.frame.t_ns);
        }
        tl_log_reader_close(r);
        ck_assert_msg(with >= frames / 2 && with < frames, "%u of %u frames with an attitude",
                      with, frames);
    }
    /* For the aarch64 replay (run_replay_aarch64): the build keeps a copy. */
    if (getenv("TL_BUILD_DIR")) {
        char cmd[1200];
        snprintf(cmd, sizeof cmd, "cp '%s' '%s/run_live.mcap'", log, getenv("TL_BUILD_DIR"));
        ck_assert_int_eq(system(cmd), 0);
    }
}
END_TEST

/* Wait (up to 60 s: a loaded machine starts the tool slowly) until the
 * tool's --verbose output at `out` has `n` frame lines. */
static void wait_for_frames(const char *out, unsigned n)
{
    int waited;
    for (waited = 0; waited < 60000; waited += 20) {
        char *o = live_slurp(out), *p = o;
        unsigned lines = 0;
        while ((p = strstr(p, "frame ")) != NULL) {
            lines++;
            p++;
        }
        free(o);
        if (lines >= n)
            return;
        usleep(20000);
    }
    ck_abort_msg("the tool printed fewer than %u frames in 60 s", n);
}

/* A pattern camera (no end), a log; `extra` are more config lines. */
static void endless_config(const char *cfg, const char *extra)
{
    char text[1024];
    snprintf(text, sizeof text,
             "[camera]\nsource = pattern\nfps = 20\nrealtime = yes\n"
             "[log]\npath = run.mcap\nsync = frame\n%s", extra);
    live_write_file(cfg, text);
}

/* `travlearn run --verbose` on an endless pattern camera with a log in dir,
 * started and running (10 frames printed): its pid. */
static pid_t start_endless(char *log, char *out, size_t n)
{
    char cfg[400], err[400], *args[6];
    pid_t p;
    snprintf(cfg, sizeof cfg, "%s/vehicle.cfg", dir);
    snprintf(log, n, "%s/run.mcap", dir);
    snprintf(out, n, "%s/run.out", dir);
    snprintf(err, sizeof err, "%s/run.err", dir);
    endless_config(cfg, "");
    args[0] = (char *)"travlearn";
    args[1] = (char *)"run";
    args[2] = (char *)"--config";
    args[3] = cfg;
    args[4] = (char *)"--verbose";
    args[5] = NULL;
    p = live_tool_start(out, err, args);
    wait_for_frames(out, 10);
    return p;
}

START_TEST(sigint_closes_the_log_with_its_summary)
{
    char log[400], out[400];
    tl_log_reader_t *r = NULL;
    tl_log_frame_t fr;
    tl_log_status_t st;
    pid_t p = start_endless(log, out, sizeof log);
    int rc, n = 0;
    kill(p, SIGINT);
    rc = live_wait(p, 30);
    ck_assert_msg(rc == 0, "run exited %d after SIGINT", rc);
    ck_assert_int_eq(tl_log_reader_open(&r, log, NULL), TL_OK);
    while (tl_log_read_frame(r, &fr) == 1)
        n++;
    tl_log_reader_status(r, &st);
    tl_log_reader_close(r);
    ck_assert_msg(st.complete && !st.truncated, "the log was not closed with its summary");
    ck_assert_int_gt(n, 5);
}
END_TEST

START_TEST(kill9_loses_at_most_the_frame_in_flight)
{
    char log[400], out[400], *o, *last;
    tl_log_reader_t *r = NULL;
    tl_log_status_t st;
    tl_log_replay_result_t res;
    tl_log_replay_opts_t ro;
    tl_state_t *state = (tl_state_t *)malloc(sizeof *state);
    tl_output_t *outp = (tl_output_t *)malloc(sizeof *outp);
    char msg[512];
    unsigned printed = 0;
    pid_t p = start_endless(log, out, sizeof log);
    usleep(230000); /* somewhere inside a frame */
    kill(p, SIGKILL);
    ck_assert_int_eq(live_wait(p, 30), -1);
    /* The last "frame N" line was printed before frame N was written. */
    o = live_slurp(out);
    for (last = o; (last = strstr(last, "frame ")) != NULL; last++)
        printed = (unsigned)strtoul(last + 6, NULL, 10);
    free(o);
    ck_assert_int_gt(printed, 5);
    ck_assert_int_eq(tl_log_reader_open(&r, log, NULL), TL_OK);
    memset(&ro, 0, sizeof ro);
    ro.verify = 1;
    ck_assert_msg(tl_log_replay(r, state, outp, &ro, &res, msg, sizeof msg) == TL_OK, "%s", msg);
    tl_log_reader_status(r, &st);
    tl_log_reader_close(r);
    ck_assert(st.truncated);
    /* Frames 0 .. printed - 1 were written and flushed before frame
     * `printed` was handed over; that one may be lost, none before it. */
    ck_assert_msg(res.frames >= printed, "%u frames recovered, %u were printed", res.frames,
                  printed + 1);
    ck_assert_uint_eq(res.frames_verified, res.frames);
    free(state);
    free(outp);
}
END_TEST

/* Range from a second capture: a sequence of 16-bit depth PNGs registered
 * to the video, back-projected and labelled by port/import's functions. */
START_TEST(run_with_depth_from_a_second_capture)
{
    static uint16_t depth[LIVE_W * LIVE_H];
    char video[400], cfg[400], out[400], err[400], path[400], msg[256], *args[6], *o;
    tl_img_t d;
    unsigned i, u, v;
    int rc;
    snprintf(video, sizeof video, "%s/camera.avi", dir);
    live_write_video(video, 12);
    for (v = 0; v < LIVE_H; v++)
        for (u = 0; u < LIVE_W; u++)
            depth[v * LIVE_W + u] = (uint16_t)(v > 125 ? 1000000u / (v - 100u) : 0u);
    memset(&d, 0, sizeof d);
    d.width = LIVE_W;
    d.height = LIVE_H;
    d.channels = 1;
    d.depth_bytes = 2;
    d.stride = LIVE_W * 2;
    d.data = (uint8_t *)depth;
    for (i = 0; i < 12; i++) {
        snprintf(path, sizeof path, "%s/depth_%04u.png", dir, i);
        ck_assert_msg(tl_img_write_png(path, &d, msg, sizeof msg) == TL_OK, "%s", msg);
    }
    snprintf(cfg, sizeof cfg, "%s/vehicle.cfg", dir);
    live_write_file(cfg, "[camera]\nsource = file:camera.avi\nrealtime = no\n"
                         "[range]\ndepth = sequence:depth_%04d.png\ndepth_scale = 1000\n"
                         "[log]\npath = run.mcap\n");
    snprintf(out, sizeof out, "%s/run.out", dir);
    snprintf(err, sizeof err, "%s/run.err", dir);
    args[0] = (char *)"travlearn";
    args[1] = (char *)"run";
    args[2] = (char *)"--config";
    args[3] = cfg;
    args[4] = NULL;
    rc = live_wait(live_tool_start(out, err, args), 120);
    o = live_slurp(out);
    ck_assert_msg(rc == 0, "run exited %d: %s", rc, o);
    ck_assert_msg(strstr(o, "run: 12 frames stepped") != NULL, "%s", o);
    ck_assert_msg(strstr(o, "range: 12 depth frames") != NULL, "%s", o);
    free(o);
    {
        tl_log_reader_t *r = NULL;
        tl_log_frame_t fr;
        unsigned frames = 0;
        snprintf(path, sizeof path, "%s/run.mcap", dir);
        ck_assert_int_eq(tl_log_reader_open(&r, path, NULL), TL_OK);
        while (tl_log_read_frame(r, &fr) == 1) {
            frames++;
            ck_assert_uint_gt(fr.frame.n_points, 1000); /* every frame had its depth */
        }
        tl_log_reader_close(r);
        ck_assert_uint_eq(frames, 12);
    }
}
END_TEST

/* The camera as a GStreamer pipeline string (videotestsrc: 15 frames at
 * 640 x 480, converted to the core's 320 x 240). Passes with a message
 * where OpenCV has no GStreamer or the base plugins are not installed. */
START_TEST(run_on_a_gstreamer_pipeline)
{
    static const char pipeline[] = "videotestsrc num-buffers=15 pattern=ball ! "
                                   "video/x-raw,width=640,height=480,framerate=10/1 ! "
                                   "videoconvert ! appsink";
    char cfg[400], out[400], err[400], text[600], msg[256], *args[5], *o;
    tl_capture_opts_t co;
    tl_capture_t *cap = NULL;
    int rc;
    memset(&co, 0, sizeof co);
    co.kind = TL_CAPTURE_GSTREAMER;
    co.source = pipeline;
    co.channels = 3;
    co.depth_bytes = 1;
    if (tl_capture_open(&cap, &co, msg, sizeof msg) != TL_OK) {
        printf("run_on_a_gstreamer_pipeline: not run: %s (needs OpenCV's GStreamer backend "
               "and gstreamer1.0-plugins-base)\n", msg);
        return;
    }
    tl_capture_close(cap);
    snprintf(cfg, sizeof cfg, "%s/vehicle.cfg", dir);
    snprintf(text, sizeof text, "[camera]\nsource = gstreamer:%s\nfps = 10\n[log]\npath = run.mcap\n",
             pipeline);
    live_write_file(cfg, text);
    snprintf(out, sizeof out, "%s/run.out", dir);
    snprintf(err, sizeof err, "%s/run.err", dir);
    args[0] = (char *)"travlearn";
    args[1] = (char *)"run";
    args[2] = (char *)"--config";
    args[3] = cfg;
    args[4] = NULL;
    rc = live_wait(live_tool_start(out, err, args), 120);
    o = live_slurp(out);
    /* A pipeline that ends is a camera that stopped: the run ends there. */
    ck_assert_msg(rc == 1 || rc == 0, "run exited %d: %s", rc, o);
    ck_assert_msg(strstr(o, "run: 15 frames stepped") != NULL, "%s", o);
    ck_assert_msg(strstr(o, "log: ") != NULL && strstr(o, ": 15 frames") != NULL, "%s", o);
    free(o);
}
END_TEST

int main(void)
{
    const char *why = missing();
    Suite *s;
    if (why) {
        printf("SKIP: %s\n", why);
        return 77;
    }
    s = suite_create("run_live");
    TCase *tc = tcase_create("live");
    tcase_set_timeout(tc, 300);
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, run_on_every_live_source);
    tcase_add_test(tc, sigint_closes_the_log_with_its_summary);
    tcase_add_test(tc, kill9_loses_at_most_the_frame_in_flight);
    tcase_add_test(tc, run_with_depth_from_a_second_capture);
    tcase_add_test(tc, run_on_a_gstreamer_pipeline);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
