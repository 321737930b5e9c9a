/*
 * Internal helpers of the live sources and the vehicle loop
 * (port/vehicle/live/). Not installed.
 *
 * live_util.c     datagram addresses and sockets, sleeping
 * cam_source.c    tl_camera_*      gps_source.c   tl_gps_*
 * range_source.c  tl_range_rx_*, tl_vpoint_*
 * can_source.c    tl_bumpers_*     run_sink.c     tl_sink_*, tl_costgrid_*
 * run_config.c    tl_run_config_*  run_loop.c     tl_run
 * Calls go one way: run_loop.c -> the sources and run_sink.c -> live_util.c.
 */
#ifndef TRAVLEARN_PORT_VEHICLE_LIVE_INTERNAL_H
#define TRAVLEARN_PORT_VEHICLE_LIVE_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "travlearn/run.h"

/* A datagram address: "unix:/path" or "udp:[HOST:]PORT" (HOST a dotted
 * IPv4 address or "localhost"; none: 127.0.0.1 to send, any to bind). */
typedef struct {
    int is_unix;
    char path[108];
    uint32_t ip;                /* host order */
    uint16_t port;
} tl_dgram_addr_t;

int tl_dgram_parse(const char *text, int for_bind, tl_dgram_addr_t *a, char *msg, size_t msg_len);
/* A non-blocking SOCK_DGRAM socket bound to a (a unix path is replaced),
 * with a large receive buffer; -1 with msg on failure. */
int tl_dgram_bind(const tl_dgram_addr_t *a, char *msg, size_t msg_len);
/* A SOCK_DGRAM socket connected to a; -1 with msg. */
int tl_dgram_connect(const tl_dgram_addr_t *a, char *msg, size_t msg_len);
void tl_sleep_ns(uint64_t ns);

/* Little-endian field access for the wire formats. */
void tl_put_le(uint8_t *p, uint64_t v, unsigned bytes);
uint64_t tl_get_le(const uint8_t *p, unsigned bytes);

#endif /* TRAVLEARN_PORT_VEHICLE_LIVE_INTERNAL_H */
