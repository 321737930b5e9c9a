/*
 * port/socketcan.c against a real kernel: run inside the qemu guest that
 * test/socketcan_qemu.sh boots (a Debian kernel with vcan0 up). Not a
 * Check suite (it must be linked statically for the guest's initramfs).
 * Prints one line per check and exits 0 when all pass.
 */
#define _DEFAULT_SOURCE 1

#include <linux/can.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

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
    rc = tl_socketcan_open(&s, "nocan9", msg, sizeof msg);
    check(rc < 0 && s == NULL && strstr(msg, "nocan9") != NULL, "a missing interface is named");
    printf("  (%s)\n", msg);
    close(tx);
    printf("%s\n", failures == 0 ? "SOCKETCAN PASS" : "SOCKETCAN FAIL");
    return failures == 0 ? 0 : 1;
}
