/*
 * port/socketcan.c against a real kernel: run inside the qemu guest that
 * test/socketcan_qemu.sh boots (a Debian kernel with vcan0 up). Not a
 * Check suite (it must be linked statically for the guest's initramfs).
 * Prints one line per check and exits 0 when all pass.
 */
#define _DEFAULT_SOURCE 1

#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "travlearn/run.h"
#include "travlearn/vehicle.h"

static int failures = 0;

static void check(int ok, const char *what)
{
    printf("%s: %s\n", ok ? "ok" : "FAIL", what);
    if (!ok) {
        failures++;
    }
}

static int send_frame(int fd, uint32_t id, const uint8_t *data, uint8_t dlc)
{
    struct can_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.can_id = id;
    cf.can_dlc = dlc;
    memcpy(cf.data, data, dlc);
    return write(fd, &cf, sizeof cf) == (ssize_t)sizeof cf ? 0 : -1;
}

int main(void)
{
    tl_socketcan_t *s = NULL;
    tl_can_frame_t f;
    char msg[512];
    struct sockaddr_can addr;
    struct timespec now;
    uint64_t now_ns;
    static const uint8_t payload[4] = {0xDE, 0xAD, 0xBE, 0xEF};
    int tx, rc;

    rc = tl_socketcan_open(&s, "vcan0", msg, sizeof msg);
    check(rc == 0 && s != NULL, "open vcan0");
    if (rc != 0) {
        printf("  %s\n", msg);
        return 1;
    }
    rc = tl_socketcan_read(s, &f, 100, msg, sizeof msg);
    check(rc == 0, "a read with nothing sent times out (returns 0)");

    tx = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)if_nametoindex("vcan0");
    check(tx >= 0 && bind(tx, (struct sockaddr *)&addr, sizeof addr) == 0, "sender socket");

    check(send_frame(tx, 0x0B0, payload, 1) == 0, "send standard frame 0B0#DE");
    rc = tl_socketcan_read(s, &f, 2000, msg, sizeof msg);
    clock_gettime(CLOCK_REALTIME, &now);
    now_ns = (uint64_t)now.tv_sec * 1000000000u + (uint64_t)now.tv_nsec;
    check(rc == 1 && f.id == 0x0B0 && f.dlc == 1 && f.data[0] == 0xDE && !f.is_extended &&
              !f.is_rtr && !f.is_error, "read it back");
    check(f.t_ns > 0 && f.t_ns <= now_ns && now_ns - f.t_ns < 5000000000ull,
          "kernel receive timestamp is recent");

    check(send_frame(tx, 0x12345678u | CAN_EFF_FLAG, payload, 4) == 0, "send extended frame");
    rc = tl_socketcan_read(s, &f, 2000, msg, sizeof msg);
    check(rc == 1 && f.id == 0x12345678u && f.is_extended && f.dlc == 4 && f.data[3] == 0xEF,
          "read the extended frame back");

    check(send_frame(tx, 0x7FFu | CAN_RTR_FLAG, payload, 0) == 0, "send remote request");
    rc = tl_socketcan_read(s, &f, 2000, msg, sizeof msg);
    check(rc == 1 && f.id == 0x7FF && f.is_rtr, "read the remote request back");

    tl_socketcan_close(s);
    s = NULL;

    /* ID filters, error frames and overflow drops (tl_socketcan_open_ex). */
    {
        tl_can_filter_t flt;
        tl_socketcan_opts_t so;
        tl_socketcan_stats_t st;
        int i, got = 0;
        memset(&so, 0, sizeof so);
        flt.id = 0x0B0;
        flt.mask = 0x7FF;
        flt.is_extended = 0;
        so.filters = &flt;
        so.n_filters = 1;
        so.error_frames = 1;
        so.rcvbuf_bytes = 1; /* the kernel's minimum: a few frames */
        rc = tl_socketcan_open_ex(&s, "vcan0", &so, msg, sizeof msg);
        check(rc == 0, "open vcan0 with a filter, error frames and a tiny buffer");
        check(send_frame(tx, 0x123, payload, 2) == 0 && send_frame(tx, 0x0B0, payload, 1) == 0,
              "send 123# (filtered out) and 0B0#");
        rc = tl_socketcan_read(s, &f, 2000, msg, sizeof msg);
        check(rc == 1 && f.id == 0x0B0, "only the filtered id arrives");
        check(send_frame(tx, CAN_ERR_FLAG | CAN_ERR_BUSOFF, payload, 8) == 0,
              "send an error frame (bus off)");
        rc = tl_socketcan_read(s, &f, 2000, msg, sizeof msg);
        check(rc == 1 && f.is_error && (f.id & CAN_ERR_BUSOFF), "the error frame arrives");
        for (i = 0; i < 400; i++)
            (void)send_frame(tx, 0x0B0, payload, 1);
        while (tl_socketcan_read(s, &f, 200, msg, sizeof msg) == 1)
            got++;
        /* The kernel stamps its drop count on the frames it queues: the
         * first one after the drops carries it. */
        check(send_frame(tx, 0x0B0, payload, 1) == 0 &&
                  tl_socketcan_read(s, &f, 2000, msg, sizeof msg) == 1,
              "a frame after the overflow");
        got++;
        tl_socketcan_stats(s, &st);
        printf("  (%d of 401 frames read, %llu dropped, %llu error frames)\n", got,
               (unsigned long long)st.drops, (unsigned long long)st.error_frames);
        check(st.error_frames == 1, "the error frame is counted");
        check(got < 401 && st.drops > 0 && (uint64_t)got + st.drops == 401,
              "frames the full queue dropped are counted (SO_RXQ_OVFL)");
        tl_socketcan_close(s);
        s = NULL;
    }

    /* The vehicle loop's bumper source on the live interface. */
    {
        tl_bumpers_opts_t bo;
        tl_bumpers_t *b = NULL;
        tl_bumpers_stats_t st;
        tl_can_frame_t can[8];
        tl_bump_t bumps[8];
        uint32_t nc = 0, nb = 0;
        static const uint8_t zero[1] = {0}, left_ir[1] = {0x09};
        memset(&bo, 0, sizeof bo);
        bo.kind = TL_BUMPERS_SOCKETCAN;
        snprintf(bo.source, sizeof bo.source, "vcan0");
        tl_bumper_layout_default(&bo.layout);
        rc = tl_bumpers_open(&b, &bo, msg, sizeof msg);
        check(rc == 0, "bumpers on vcan0");
        check(send_frame(tx, 0x0B0, zero, 1) == 0 && send_frame(tx, 0x7E0, payload, 4) == 0 &&
                  send_frame(tx, 0x0B0, left_ir, 1) == 0,
              "send levels, an unrelated frame, a hit (physical and IR left)");
        usleep(200000);
        clock_gettime(CLOCK_REALTIME, &now);
        now_ns = (uint64_t)now.tv_sec * 1000000000u + (uint64_t)now.tv_nsec;
        check(tl_bumpers_poll(b, now_ns, msg, sizeof msg) == 0, "poll the bumpers");
        tl_bumpers_take(b, now_ns, can, 8, &nc, bumps, 8, &nb);
        tl_bumpers_stats(b, &st);
        printf("  (%u frames taken, %u bumps)\n", (unsigned)nc, (unsigned)nb);
        check(nc == 2 && st.frames == 2, "the kernel filter passed only the bumper id");
        check(nb == 2 && bumps[0].kind == TL_BUMP_PHYSICAL && bumps[1].kind == TL_BUMP_IR &&
                  bumps[0].side == TL_SIDE_LEFT && bumps[1].side == TL_SIDE_LEFT,
              "physical and IR left hits, with kernel times");
        check(can[1].t_ns > 0 && can[1].t_ns <= now_ns, "the frames carry kernel timestamps");
        tl_bumpers_close(b);
    }

    rc = tl_socketcan_open(&s, "nocan9", msg, sizeof msg);
    check(rc < 0 && s == NULL && strstr(msg, "nocan9") != NULL, "a missing interface is named");
    printf("  (%s)\n", msg);
    close(tx);
    printf("%s\n", failures == 0 ? "SOCKETCAN PASS" : "SOCKETCAN FAIL");
    return failures == 0 ? 0 : 1;
}
