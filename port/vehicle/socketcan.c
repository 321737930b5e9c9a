/*
 * Live CAN frames from Linux SocketCAN (CAN_RAW), with the kernel's receive
 * timestamp (SO_TIMESTAMPNS) so frame times do not depend on when the
 * process got around to reading them.
 *
 * Builds everywhere: without <linux/can.h> the open function says so.
 * Machines whose kernel has no CAN support (socket() fails with
 * EAFNOSUPPORT) get a message that says exactly that, and how to check.
 * The byte-level decoding of struct can_frame is separate and portable, so
 * it is unit-tested on any machine.
 */
#if defined(__linux__)
#define _DEFAULT_SOURCE 1 /* struct timespec, if_nametoindex, poll under -std=c99 */
#endif

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/vehicle.h"
#include "travlearn/port.h"

#if defined(__linux__) && defined(__has_include)
#if __has_include(<linux/can.h>)
#define TL_HAVE_SOCKETCAN 1
#endif
#elif defined(__linux__)
#define TL_HAVE_SOCKETCAN 1
#endif

#ifdef TL_HAVE_SOCKETCAN
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>
#endif

/* Flag bits of can_id (linux/can.h), repeated so decoding is portable. */
#define TL_CAN_EFF_FLAG 0x80000000u
#define TL_CAN_RTR_FLAG 0x40000000u
#define TL_CAN_ERR_FLAG 0x20000000u
#define TL_CAN_EFF_MASK 0x1FFFFFFFu
#define TL_CAN_SFF_MASK 0x000007FFu

int tl_socketcan_decode(const uint8_t *raw, size_t n, uint64_t t_ns, tl_can_frame_t *f)
{
    uint32_t id;
    if (raw == NULL || f == NULL) {
        return TL_ERR_NULL;
    }
    if (n < 16 || raw[4] > 8) {
        return TL_ERR_INPUT;
    }
    memcpy(&id, raw, 4); /* native byte order, as the kernel writes it */
    memset(f, 0, sizeof *f);
    f->t_ns = t_ns;
    f->is_extended = (uint8_t)((id & TL_CAN_EFF_FLAG) != 0);
    f->is_rtr = (uint8_t)((id & TL_CAN_RTR_FLAG) != 0);
    f->is_error = (uint8_t)((id & TL_CAN_ERR_FLAG) != 0);
    f->id = (f->is_extended || f->is_error) ? (id & TL_CAN_EFF_MASK) : (id & TL_CAN_SFF_MASK);
    f->dlc = raw[4];
    if (!f->is_rtr) {
        memcpy(f->data, raw + 8, f->dlc);
    }
    return TL_OK;
}

void tl_socketcan_encode(const tl_can_frame_t *f, uint8_t raw[16])
{
    uint32_t id = f->id & (f->is_extended || f->is_error ? TL_CAN_EFF_MASK : TL_CAN_SFF_MASK);
    uint8_t dlc = f->dlc > 8 ? 8 : f->dlc;
    memset(raw, 0, 16);
    if (f->is_extended) {
        id |= TL_CAN_EFF_FLAG;
    }
    if (f->is_rtr) {
        id |= TL_CAN_RTR_FLAG;
    }
    if (f->is_error) {
        id |= TL_CAN_ERR_FLAG;
    }
    memcpy(raw, &id, 4);
    raw[4] = dlc;
    if (!f->is_rtr) {
        memcpy(raw + 8, f->data, dlc);
    }
}

#ifdef TL_HAVE_SOCKETCAN

struct tl_socketcan {
    int fd;
    char ifname[IFNAMSIZ];
    tl_socketcan_stats_t st;
};

/* The compile-time layout check the decoder relies on. */
typedef char tl_can_frame_is_16_bytes[sizeof(struct can_frame) == 16 ? 1 : -1];

int tl_socketcan_open(tl_socketcan_t **out, const char *ifname, char *msg, size_t msg_len)
{
    return tl_socketcan_open_ex(out, ifname, NULL, msg, msg_len);
}

/* Filters, error frames, overflow counting and the buffer size, before bind
 * so that no unfiltered frame is queued. */
static int socketcan_options(int fd, const tl_socketcan_opts_t *o, const char *ifname, char *msg,
                             size_t msg_len)
{
    struct can_filter f[64];
    uint32_t i, n;
    int on = 1;
    (void)setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, (socklen_t)sizeof on);
    if (o == NULL) {
        return TL_OK;
    }
    n = o->n_filters;
    if (n > 64) {
        tl_msgf(msg, msg_len, "%s: %u CAN filters, at most 64", ifname, (unsigned)n);
        return TL_ERR_INPUT;
    }
    if (o->filters != NULL && n > 0) {
        for (i = 0; i < n; i++) {
            const tl_can_filter_t *t = &o->filters[i];
            f[i].can_id = t->is_extended ? ((t->id & CAN_EFF_MASK) | CAN_EFF_FLAG)
                                         : (t->id & CAN_SFF_MASK);
            /* The EFF flag is part of the match, so a standard id never
             * passes an extended filter; RTR frames are left to the mask. */
            f[i].can_mask = (t->is_extended ? (t->mask & CAN_EFF_MASK) : (t->mask & CAN_SFF_MASK)) |
                            CAN_EFF_FLAG;
        }
        if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, f, (socklen_t)(n * sizeof f[0])) != 0) {
            tl_msgf(msg, msg_len, "%s: cannot set the CAN filters: %s", ifname, strerror(errno));
            return TL_ERR_IO;
        }
    }
    if (o->error_frames) {
        can_err_mask_t m = CAN_ERR_MASK;
        if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &m, (socklen_t)sizeof m) != 0) {
            tl_msgf(msg, msg_len, "%s: cannot receive error frames: %s", ifname, strerror(errno));
            return TL_ERR_IO;
        }
    }
    if (o->rcvbuf_bytes > 0) {
        (void)setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &o->rcvbuf_bytes,
                         (socklen_t)sizeof o->rcvbuf_bytes);
    }
    return TL_OK;
}

int tl_socketcan_open_ex(tl_socketcan_t **out, const char *ifname, const tl_socketcan_opts_t *o,
                         char *msg, size_t msg_len)
{
    tl_socketcan_t *s;
    struct sockaddr_can addr;
    unsigned idx;
    int fd, on = 1;
    if (out == NULL || ifname == NULL) {
        return TL_ERR_NULL;
    }
    *out = NULL;
    if (strlen(ifname) == 0 || strlen(ifname) >= IFNAMSIZ) {
        tl_msgf(msg, msg_len, "CAN interface name '%s' is empty or too long", ifname);
        return TL_ERR_INPUT;
    }
    fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        int e = errno;
        if (e == EAFNOSUPPORT) {
            tl_msgf(msg, msg_len, "this kernel has no SocketCAN support (socket(AF_CAN) "
                          "failed: %s); on the vehicle computer load the can and can_raw modules "
                          "(modprobe can_raw)", strerror(e));
            return TL_ERR_UNSUPPORTED;
        }
        tl_msgf(msg, msg_len, "cannot create a CAN socket: %s", strerror(e));
        return TL_ERR_IO;
    }
    idx = if_nametoindex(ifname);
    if (idx == 0) {
        int e = errno;
        close(fd);
        tl_msgf(msg, msg_len, "no CAN interface '%s' (%s); see `ip link show`", ifname,
                      strerror(e));
        return TL_ERR_IO;
    }
    /* Kernel timestamps; failure is not fatal (we fall back to the clock). */
    (void)setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, (socklen_t)sizeof on);
    {
        int rc = socketcan_options(fd, o, ifname, msg, msg_len);
        if (rc != TL_OK) {
            close(fd);
            return rc;
        }
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(fd, (struct sockaddr *)&addr, (socklen_t)sizeof addr) != 0) {
        int e = errno;
        close(fd);
        tl_msgf(msg, msg_len, "cannot bind to CAN interface '%s': %s", ifname, strerror(e));
        return TL_ERR_IO;
    }
    s = (tl_socketcan_t *)calloc(1, sizeof *s);
    if (s == NULL) {
        close(fd);
        tl_msgf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    s->fd = fd;
    memcpy(s->ifname, ifname, strlen(ifname) + 1);
    *out = s;
    return TL_OK;
}

int tl_socketcan_read(tl_socketcan_t *s, tl_can_frame_t *f, int timeout_ms, char *msg,
                      size_t msg_len)
{
    struct pollfd pfd;
    uint8_t raw[sizeof(struct can_frame)];
    union {
        char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t))];
        struct cmsghdr align;
    } ctrl;
    struct iovec iov;
    struct msghdr mh;
    struct cmsghdr *c;
    ssize_t got;
    uint64_t t_ns = 0;
    int pr;
    if (s == NULL || f == NULL) {
        return TL_ERR_NULL;
    }
    pfd.fd = s->fd;
    pfd.events = POLLIN;
    pfd.revents = 0;
    do {
        pr = poll(&pfd, 1, timeout_ms < 0 ? -1 : timeout_ms);
    } while (pr < 0 && errno == EINTR);
    if (pr < 0) {
        tl_msgf(msg, msg_len, "%s: poll failed: %s", s->ifname, strerror(errno));
        return TL_ERR_IO;
    }
    if (pr == 0) {
        return 0;
    }
    iov.iov_base = raw;
    iov.iov_len = sizeof raw;
    memset(&mh, 0, sizeof mh);
    mh.msg_iov = &iov;
    mh.msg_iovlen = 1;
    mh.msg_control = ctrl.buf;
    mh.msg_controllen = sizeof ctrl.buf;
    do {
        got = recvmsg(s->fd, &mh, 0);
    } while (got < 0 && errno == EINTR);
    if (got < 0) {
        tl_msgf(msg, msg_len, "%s: read failed: %s", s->ifname, strerror(errno));
        return TL_ERR_IO;
    }
    if ((size_t)got != sizeof raw) {
        tl_msgf(msg, msg_len, "%s: short CAN frame (%ld bytes; CAN FD is not supported)",
                      s->ifname, (long)got);
        return TL_ERR_INPUT;
    }
    for (c = CMSG_FIRSTHDR(&mh); c != NULL; c = CMSG_NXTHDR(&mh, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS &&
            c->cmsg_len >= CMSG_LEN(sizeof(struct timespec))) {
            struct timespec ts;
            memcpy(&ts, CMSG_DATA(c), sizeof ts);
            t_ns = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
        } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL &&
                   c->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
            uint32_t dropped;
            memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
            s->st.drops = dropped; /* the kernel's running count */
        }
    }
    if (t_ns == 0) {
        struct timespec ts;
        if (clock_gettime(CLOCK_REALTIME, &ts) == 0) {
            t_ns = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
        }
    }
    if (tl_socketcan_decode(raw, sizeof raw, t_ns, f) != TL_OK) {
        tl_msgf(msg, msg_len, "%s: malformed CAN frame (dlc %u)", s->ifname,
                      (unsigned)raw[4]);
        return TL_ERR_INPUT;
    }
    s->st.frames++;
    if (f->is_error) {
        s->st.error_frames++;
    }
    return 1;
}

void tl_socketcan_stats(const tl_socketcan_t *s, tl_socketcan_stats_t *st)
{
    if (st != NULL) {
        memset(st, 0, sizeof *st);
        if (s != NULL) {
            *st = s->st;
        }
    }
}

int tl_socketcan_fd(const tl_socketcan_t *s) { return s != NULL ? s->fd : -1; }

void tl_socketcan_close(tl_socketcan_t *s)
{
    if (s == NULL) {
        return;
    }
    close(s->fd);
    free(s);
}

#else /* no SocketCAN headers: a clear error instead of a build failure */

struct tl_socketcan {
    int unused;
};

int tl_socketcan_open(tl_socketcan_t **out, const char *ifname, char *msg, size_t msg_len)
{
    return tl_socketcan_open_ex(out, ifname, NULL, msg, msg_len);
}

int tl_socketcan_open_ex(tl_socketcan_t **out, const char *ifname, const tl_socketcan_opts_t *o,
                         char *msg, size_t msg_len)
{
    (void)ifname;
    (void)o;
    if (out != NULL) {
        *out = NULL;
    }
    tl_msgf(msg, msg_len, "SocketCAN is Linux only: this build has no CAN support");
    return TL_ERR_UNSUPPORTED;
}

void tl_socketcan_stats(const tl_socketcan_t *s, tl_socketcan_stats_t *st)
{
    (void)s;
    if (st != NULL) {
        memset(st, 0, sizeof *st);
    }
}

int tl_socketcan_fd(const tl_socketcan_t *s)
{
    (void)s;
    return -1;
}

int tl_socketcan_read(tl_socketcan_t *s, tl_can_frame_t *f, int timeout_ms, char *msg,
                      size_t msg_len)
{
    (void)s;
    (void)f;
    (void)timeout_ms;
    tl_msgf(msg, msg_len, "SocketCAN is Linux only");
    return TL_ERR_UNSUPPORTED;
}

void tl_socketcan_close(tl_socketcan_t *s)
{
    (void)s;
}

#endif
