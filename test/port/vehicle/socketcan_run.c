/*
 * The vehicle loop with live SocketCAN bumpers, inside the qemu guest that
 * socketcan_qemu.sh boots (a real kernel's vcan0): tl_run on a paced pattern
 * camera with pattern points, the bumpers on vcan0 while a child process
 * sends the bumper controller's status frames (a hit of each kind), and a
 * log; then the log is read back (the bumps are in the frames the core
 * consumed, the raw frames beside them) and verified by tl_log_replay.
 * Linked statically with the port layer built without OpenCV. Prints one
 * line per check and exits 0 when all pass.
 */
#define _DEFAULT_SOURCE 1

#include <linux/can.h>
#include <net/if.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "travlearn/run.h"

static int failures = 0;

static void check(int ok, const char *what)
{
    printf("%s: %s\n", ok ? "ok" : "FAIL", what);
    if (!ok)
        failures++;
}

/* The bumper controller: status frames every 50 ms on vcan0, contact levels
 * 0, then physical centre for a while, 0, then IR right. */
static void controller(void)
{
    struct sockaddr_can addr;
    struct can_frame cf;
    int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW), i;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)if_nametoindex("vcan0");
    if (fd < 0 || bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0)
        _exit(2);
    for (i = 0;; i++) {
        memset(&cf, 0, sizeof cf);
        cf.can_id = 0x0B0;
        cf.can_dlc = 1;
        cf.data[0] = (uint8_t)(i % 40 >= 10 && i % 40 < 14 ? 0x02 : i % 40 >= 25 && i % 40 < 28 ? 0x20 : 0);
        if (write(fd, &cf, sizeof cf) != (ssize_t)sizeof cf)
            _exit(3);
        usleep(50000);
    }
}

static tl_state_t state, replayed;
static tl_output_t out, out2;

int main(void)
{
    tl_run_config_t cfg;
    tl_run_hooks_t hooks;
    tl_run_stats_t st;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t fr;
    tl_log_replay_opts_t ro;
    tl_log_replay_result_t res;
    char msg[512];
    unsigned phys = 0, ir = 0, can = 0, frames = 0, i;
    pid_t pid;
    int rc;

    tl_run_config_default(&cfg);
    cfg.camera.kind = TL_CAMERA_PATTERN;
    cfg.camera.width = cfg.core.image_width;
    cfg.camera.height = cfg.core.image_height;
    cfg.camera.fps = 10;
    cfg.camera.realtime = 1;
    cfg.camera.frames = 40;
    cfg.range = TL_RANGE_POINTS;
    snprintf(cfg.points_addr, sizeof cfg.points_addr, "pattern:4");
    cfg.have_bumpers = 1;
    cfg.bumpers.kind = TL_BUMPERS_SOCKETCAN;
    snprintf(cfg.bumpers.source, sizeof cfg.bumpers.source, "vcan0");
    snprintf(cfg.log_path, sizeof cfg.log_path, "/tmp/run.mcap");
    cfg.sync = TL_SYNC_FRAME;
    memset(&hooks, 0, sizeof hooks);

    pid = fork();
    if (pid == 0) {
        controller();
        _exit(0);
    }
    rc = tl_run(&cfg, &hooks, &state, &out, &st, msg, sizeof msg);
    kill(pid, SIGKILL);
    waitpid(pid, NULL, 0);
    check(rc == TL_OK, "tl_run with SocketCAN bumpers on vcan0");
    if (rc != TL_OK)
        printf("  (%s)\n", msg);
    printf("  (%u frames, %u CAN frames, %u bumps; %llu error frames, %llu drops)\n",
           (unsigned)st.frames, (unsigned)st.can_frames, (unsigned)st.bumps,
           (unsigned long long)st.bumpers.can.error_frames,
           (unsigned long long)st.bumpers.can.drops);
    /* An emulated machine is slow: the paced camera drops what the loop is
     * late for, as a real one would. */
    check(st.frames >= 3 && st.frames + st.dropped == 40 && st.log_frames == st.frames,
          "every camera frame stepped and logged, or counted as dropped");
    check(st.can_frames >= 20, "the status frames reached the loop");

    rc = tl_log_reader_open(&r, cfg.log_path, NULL);
    check(rc == TL_OK, "open the log");
    while (rc == TL_OK && tl_log_read_frame(r, &fr) == 1) {
        frames++;
        can += fr.n_can;
        for (i = 0; i < fr.frame.n_bumps; i++) {
            phys += fr.frame.bumps[i].kind == TL_BUMP_PHYSICAL &&
                    fr.frame.bumps[i].side == TL_SIDE_CENTER;
            ir += fr.frame.bumps[i].kind == TL_BUMP_IR && fr.frame.bumps[i].side == TL_SIDE_RIGHT;
        }
    }
    tl_log_reader_close(r);
    printf("  (log: %u frames, %u CAN frames, %u physical centre and %u IR right hits)\n", frames,
           can, phys, ir);
    check(frames == st.frames && can == st.can_frames, "every frame and CAN frame is in the log");
    check(phys >= 1 && ir >= 1, "both kinds of hit reached the core");

    r = NULL;
    memset(&ro, 0, sizeof ro);
    ro.verify = 1;
    rc = tl_log_reader_open(&r, cfg.log_path, NULL);
    if (rc == TL_OK)
        rc = tl_log_replay(r, &replayed, &out2, &ro, &res, msg, sizeof msg);
    tl_log_reader_close(r);
    check(rc == TL_OK && res.frames_verified == frames, "the log verifies bit-exactly");
    printf("%s\n", failures == 0 ? "RUN PASS" : "RUN FAIL");
    return failures == 0 ? 0 : 1;
}
