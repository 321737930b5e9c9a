/* Datagram sockets, the clock and little-endian fields for the live
 * sources, the sink and the loop. */
#define _DEFAULT_SOURCE 1

#include "live_internal.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include "travlearn/port.h"

uint64_t tl_clock_ns(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_REALTIME, &ts) != 0)
        return 0;
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

void tl_sleep_ns(uint64_t ns)
{
    struct timespec ts;
    ts.tv_sec = (time_t)(ns / 1000000000u);
    ts.tv_nsec = (long)(ns % 1000000000u);
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}

void tl_put_le(uint8_t *p, uint64_t v, unsigned bytes)
{
    unsigned i;
    for (i = 0; i < bytes; i++)
        p[i] = (uint8_t)(v >> (8u * i));
}

uint64_t tl_get_le(const uint8_t *p, unsigned bytes)
{
    uint64_t v = 0;
    unsigned i;
    for (i = 0; i < bytes; i++)
        v |= (uint64_t)p[i] << (8u * i);
    return v;
}

int tl_dgram_parse(const char *text, int for_bind, tl_dgram_addr_t *a, char *msg, size_t msg_len)
{
    memset(a, 0, sizeof *a);
    if (strncmp(text, "unix:", 5) == 0) {
        if (strlen(text + 5) == 0 || strlen(text + 5) >= sizeof a->path) {
            tl_msgf(msg, msg_len, "'%s': the socket path is empty or longer than %u bytes", text,
                    (unsigned)sizeof a->path - 1);
            return TL_ERR_INPUT;
        }
        a->is_unix = 1;
        memcpy(a->path, text + 5, strlen(text + 5) + 1);
        return TL_OK;
    }
    if (strncmp(text, "udp:", 4) == 0) {
        const char *hp = text + 4, *colon = strrchr(hp, ':');
        const char *port = colon ? colon + 1 : hp;
        char host[64], *end = NULL;
        long p = strtol(port, &end, 10);
        if (end == port || *end != '\0' || p < 1 || p > 65535) {
            tl_msgf(msg, msg_len, "'%s': no port 1..65535 (udp:[HOST:]PORT)", text);
            return TL_ERR_INPUT;
        }
        a->port = (uint16_t)p;
        a->ip = for_bind ? INADDR_ANY : INADDR_LOOPBACK;
        if (colon) {
            size_t n = (size_t)(colon - hp);
            struct in_addr in;
            if (n >= sizeof host) {
                tl_msgf(msg, msg_len, "'%s': the host is too long", text);
                return TL_ERR_INPUT;
            }
            memcpy(host, hp, n);
            host[n] = '\0';
            if (strcmp(host, "localhost") == 0) {
                a->ip = INADDR_LOOPBACK;
            } else if (inet_pton(AF_INET, host, &in) == 1) {
                a->ip = ntohl(in.s_addr);
            } else {
                tl_msgf(msg, msg_len, "'%s': '%s' is not an IPv4 address", text, host);
                return TL_ERR_INPUT;
            }
        }
        return TL_OK;
    }
    tl_msgf(msg, msg_len, "'%s': a datagram address is unix:/path or udp:[HOST:]PORT", text);
    return TL_ERR_INPUT;
}

static socklen_t to_sockaddr(const tl_dgram_addr_t *a, struct sockaddr_storage *ss)
{
    memset(ss, 0, sizeof *ss);
    if (a->is_unix) {
        struct sockaddr_un *un = (struct sockaddr_un *)ss;
        un->sun_family = AF_UNIX;
        memcpy(un->sun_path, a->path, strlen(a->path) + 1);
        return (socklen_t)sizeof *un;
    } else {
        struct sockaddr_in *in = (struct sockaddr_in *)ss;
        in->sin_family = AF_INET;
        in->sin_port = htons(a->port);
        in->sin_addr.s_addr = htonl(a->ip);
        return (socklen_t)sizeof *in;
    }
}

/* A SOCK_DGRAM socket for a with a large buffer (SO_RCVBUF or SO_SNDBUF:
 * the kernel caps it at net.core.rmem_max / wmem_max); -1 with msg. */
static int dgram_socket(const tl_dgram_addr_t *a, int buf_opt, int bytes, char *msg,
                        size_t msg_len)
{
    int fd = socket(a->is_unix ? AF_UNIX : AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) {
        tl_msgf(msg, msg_len, "cannot create a datagram socket: %s", strerror(errno));
        return -1;
    }
    (void)setsockopt(fd, SOL_SOCKET, buf_opt, &bytes, (socklen_t)sizeof bytes);
    return fd;
}

/* "unix:/path" or "udp port N", for messages. */
static const char *addr_name(const tl_dgram_addr_t *a, char *buf, size_t n)
{
    if (a->is_unix)
        snprintf(buf, n, "unix:%s", a->path);
    else
        snprintf(buf, n, "udp port %u", (unsigned)a->port);
    return buf;
}

int tl_dgram_bind(const tl_dgram_addr_t *a, char *msg, size_t msg_len)
{
    struct sockaddr_storage ss;
    socklen_t len = to_sockaddr(a, &ss);
    char name[130];
    /* Room for several point sets between two frames. */
    int fd = dgram_socket(a, SO_RCVBUF, 8 << 20, msg, msg_len);
    if (fd < 0)
        return -1;
    if (a->is_unix)
        (void)unlink(a->path); /* a socket left by an earlier run */
    if (bind(fd, (struct sockaddr *)&ss, len) != 0) {
        tl_msgf(msg, msg_len, "cannot bind %s: %s", addr_name(a, name, sizeof name),
                strerror(errno));
        close(fd);
        return -1;
    }
    if (fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK) != 0) {
        tl_msgf(msg, msg_len, "cannot make a socket non-blocking: %s", strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

int tl_dgram_connect(const tl_dgram_addr_t *a, char *msg, size_t msg_len)
{
    struct sockaddr_storage ss;
    socklen_t len = to_sockaddr(a, &ss);
    char name[130];
    int fd = dgram_socket(a, SO_SNDBUF, 4 << 20, msg, msg_len);
    if (fd < 0)
        return -1;
    if (connect(fd, (struct sockaddr *)&ss, len) != 0) {
        tl_msgf(msg, msg_len, "cannot reach %s: %s", addr_name(a, name, sizeof name),
                strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}
