/*
 * The parts of the vehicle loop one by one (port/vehicle/live/): the
 * vehicle config (the README's example parses; errors name the line and
 * key; relative paths), the point datagrams through their file twin, the
 * cost-grid datagrams through a Unix socket, $PASHR attitude, GPS poses
 * from a file (interpolated, gated, held, then none), bumpers from a
 * candump log taken up to a frame's time.
 */
#define _DEFAULT_SOURCE 1

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <unistd.h>

#include "travlearn/run.h"
#include "nmea_sentence.h"
#include "tl_check.h"
#include "tl_check_tmp.h"

static char dir[256];
static void setup(void) { tl_tmpdir_make(dir, sizeof dir, "tl_run_parts"); }
static void teardown(void) { tl_tmpdir_remove(dir); }

static void write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(data, 1, n, f), n);
    fclose(f);
}

START_TEST(readme_vehicle_config_parses)
{
    char path[512], *text, *a, *b, msg[512];
    const char *src = getenv("TL_SOURCE_DIR");
    tl_read_opts_t ro = {1u << 20, 0, "README"};
    tl_run_config_t c;
    size_t len;
    snprintf(path, sizeof path, "%s/README.md", src ? src : ".");
    ck_assert_int_eq(tl_read_file(path, &ro, &text, &len, msg, sizeof msg), TL_OK);
    a = strstr(text, "<!-- vehicle-config:begin -->");
    ck_assert_ptr_nonnull(a);
    a = strstr(a, "```ini\n");
    ck_assert_ptr_nonnull(a);
    a += 7;
    b = strstr(a, "```");
    ck_assert_ptr_nonnull(b);
    tl_run_config_default(&c);
    ck_assert_msg(tl_run_config_parse(a, (size_t)(b - a), "README.md", &c, msg, sizeof msg) ==
                      TL_OK, "%s", msg);
    ck_assert_int_eq(c.camera.capture_kind, TL_CAPTURE_DEVICE);
    ck_assert_str_eq(c.camera.source, "/dev/video0");
    ck_assert_int_eq(c.range, TL_RANGE_POINTS);
    ck_assert(c.have_gps && c.gps.kind == TL_GPS_SERIAL && c.gps.min_quality == 4);
    ck_assert(c.have_bumpers && c.bumpers.kind == TL_BUMPERS_SOCKETCAN);
    ck_assert_str_eq(c.bumpers.source, "can0");
    ck_assert_str_eq(c.sink_addr, "udp:127.0.0.1:5600");
    ck_assert_int_eq(c.sync, TL_SYNC_INTERVAL);
    ck_assert_uint_eq(c.sync_interval_ms, 1000);
    ck_assert_uint_eq(c.core.window, 16);
    free(text);
}
END_TEST

static void expect_error(const char *text, const char *want)
{
    tl_run_config_t c;
    char msg[512] = "";
    tl_run_config_default(&c);
    ck_assert_int_ne(tl_run_config_parse(text, strlen(text), "v.cfg", &c, msg, sizeof msg), TL_OK);
    ck_assert_msg(strstr(msg, want) != NULL, "'%s' gave '%s', not '%s'", text, msg, want);
}

START_TEST(config_errors_name_line_and_key)
{
    tl_run_config_t c;
    char msg[512];
    const char *ok = "[camera]\nsource = file:cam.avi # relative\n[bumpers]\n"
                     "source = candump:b.log\nfilters = 0x0B0, 0x18FF0000x\n"
                     "[log]\npath = out/run.mcap\nsync = frame\ncoding = raw\n";
    expect_error("[camera]\nfps = fast\n", "v.cfg:2: [camera] fps: not a number");
    expect_error("[radar]\n", "v.cfg:1: unknown section [radar]");
    expect_error("source = x\n", "v.cfg:1: a setting before any [section]");
    expect_error("[camera]\nsource = webcam\n", "[camera] source: device:DEV, file:VIDEO");
    expect_error("[log]\nsync = sometimes\n", "[log] sync: none, frame or N ms");
    expect_error("[log]\ncoding = jpeg\n", "[log] coding: lossless or raw");
    expect_error("[gps]\nclock = gps\n", "[gps] clock: receive or utc ('gps')");
    expect_error("[bumpers]\ncandump_time = late\n", "[bumpers] candump_time: shift or as_is");
    expect_error("[sink]\ncostmap = tcp:1\n", "[sink] costmap: unix:PATH or udp:HOST:PORT");
    expect_error("[camera]\nsource = pattern\n[core]\nwindow = 3\n", "v.cfg:4");
    expect_error("[bumpers]\nfilters = 0x900\n", "an id beyond its 11 or 29 bits");
    tl_run_config_default(&c);
    ck_assert_msg(tl_run_config_parse(ok, strlen(ok), "/veh/v.cfg", &c, msg, sizeof msg) == TL_OK,
                  "%s", msg);
    ck_assert_str_eq(c.camera.source, "/veh/cam.avi");
    ck_assert_str_eq(c.bumpers.source, "/veh/b.log");
    ck_assert_str_eq(c.log_path, "/veh/out/run.mcap");
    ck_assert_uint_eq(c.bumpers.n_filters, 2);
    ck_assert(c.bumpers.filters[1].is_extended && c.bumpers.filters[1].mask == 0x1FFFFFFFu);
    ck_assert_int_eq(c.sync, TL_SYNC_FRAME);
    ck_assert_int_eq(c.raw_frames, 1);
}
END_TEST

/* A baud that is no serial rate is refused when the GPS is opened. */
START_TEST(gps_refuses_a_nonstandard_baud)
{
    tl_gps_opts_t o;
    tl_gps_t *g = NULL;
    char msg[256] = "";
    tl_gps_opts_default(&o);
    snprintf(o.source, sizeof o.source, "/dev/null");
    o.baud = 1234;
    ck_assert_int_eq(tl_gps_open(&g, &o, msg, sizeof msg), TL_ERR_INPUT);
    ck_assert_ptr_nonnull(strstr(msg, "1234 is not a serial rate"));
}
END_TEST

START_TEST(point_datagrams_through_the_file_twin)
{
    static tl_vpoint_t pts[7000];
    static uint8_t buf[3 * (TL_VPOINT_HEADER_BYTES + TL_VPOINT_PER_DATAGRAM * TL_VPOINT_BYTES)];
    char path[400], addr[420], msg[256];
    tl_range_rx_t *r = NULL;
    tl_range_stats_t st;
    const tl_vpoint_t *got;
    uint32_t i, n;
    uint64_t t;
    size_t len = 0;
    for (i = 0; i < 7000; i++) {
        pts[i].x_mm = (int32_t)(1000 + i);
        pts[i].y_mm = -(int32_t)i;
        pts[i].z_mm = (int32_t)(i % 7);
        pts[i].u = (uint16_t)(i % 320);
        pts[i].v = (uint16_t)(i / 320);
        pts[i].label = (uint8_t)(1 + i % 2);
    }
    /* One set of 7000 points in three parts, at t = 1 s. */
    for (i = 0; i < 3; i++) {
        uint32_t first = i * TL_VPOINT_PER_DATAGRAM, k = i < 2 ? TL_VPOINT_PER_DATAGRAM : 1000;
        len += tl_vpoint_encode(buf + len, sizeof buf - len, 1000000000ull, 5, (uint16_t)i, 3,
                                7000, pts + first, k);
    }
    ck_assert_uint_eq(len, 3 * TL_VPOINT_HEADER_BYTES + 7000u * TL_VPOINT_BYTES);
    snprintf(path, sizeof path, "%s/points.bin", dir);
    write_file(path, buf, len);
    snprintf(addr, sizeof addr, "file:%s", path);
    ck_assert_int_eq(tl_range_rx_open(&r, addr, NULL, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_range_rx_poll(r, 5000000000ull, msg, sizeof msg), TL_OK);
    /* The file's first set is shifted to the first poll: t = 5 s. */
    ck_assert_int_eq(tl_range_rx_take(r, 4900000000ull, 0, 1000000000ull, &got, &n, &t), 0);
    ck_assert_int_eq(tl_range_rx_take(r, 5050000000ull, 0, 100000000ull, &got, &n, &t), 1);
    ck_assert_uint_eq(n, 7000);
    ck_assert_uint_eq(t, 5000000000ull);
    ck_assert(memcmp(got, pts, sizeof pts) == 0);
    ck_assert_int_eq(tl_range_rx_take(r, 5050000000ull, 0, 100000000ull, &got, &n, &t), 0);
    tl_range_rx_stats(r, &st);
    ck_assert_uint_eq(st.datagrams, 3);
    ck_assert_uint_eq(st.sets, 1);
    ck_assert_uint_eq(st.used, 1);
    ck_assert_uint_eq(st.bad, 0);
    tl_range_rx_close(r);
}
END_TEST

START_TEST(cost_grid_datagrams_through_a_socket)
{
    static tl_output_t out;
    static uint8_t grid[TL_MAP_CELLS], buf[TL_COSTGRID_HEADER_BYTES + TL_COSTGRID_PART_BYTES];
    struct sockaddr_un sa;
    tl_sink_t *s = NULL;
    tl_costgrid_part_t p;
    char addr[400], msg[256];
    uint32_t i, cells = 0;
    ssize_t n;
    int fd = socket(AF_UNIX, SOCK_DGRAM, 0), parts = 0, big = 4 << 20;
    memset(&sa, 0, sizeof sa);
    sa.sun_family = AF_UNIX;
    snprintf(sa.sun_path, sizeof sa.sun_path, "%.100s/c.sock", dir);
    ck_assert_int_eq(bind(fd, (struct sockaddr *)&sa, sizeof sa), 0);
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
    for (i = 0; i < TL_MAP_CELLS; i++)
        out.cost[i] = (uint8_t)(i * 7u);
    out.frame = 12;
    out.t_ns = 123456789ull;
    out.origin_x_mm = -20000;
    out.origin_y_mm = 40000;
    snprintf(addr, sizeof addr, "unix:%s", sa.sun_path);
    ck_assert_int_eq(tl_sink_open(&s, addr, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_sink_send(s, &out, TL_RUN_POSE_STALE, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_sink_send_status(s, 13, 5, TL_RUN_NO_CAMERA, msg, sizeof msg), TL_OK);
    while ((n = recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0) {
        ck_assert_int_eq(tl_costgrid_decode(buf, (size_t)n, &p, msg, sizeof msg), TL_OK);
        if (p.flags & TL_RUN_NO_CAMERA) {
            ck_assert_uint_eq(p.frame, 13);
            ck_assert_uint_eq(p.n, 0);
            continue;
        }
        ck_assert_uint_eq(p.flags, TL_RUN_POSE_STALE);
        ck_assert_uint_eq(p.frame, 12);
        ck_assert_uint_eq(p.t_ns, 123456789ull);
        ck_assert_int_eq(p.origin_x_mm, -20000);
        ck_assert_int_eq(p.origin_y_mm, 40000);
        ck_assert_uint_eq(p.size, TL_MAP_SIZE);
        memcpy(grid + p.offset, p.cost, p.n);
        cells += p.n;
        parts++;
    }
    ck_assert_uint_eq(cells, TL_MAP_CELLS);
    ck_assert_int_eq(parts, (int)p.parts);
    ck_assert(memcmp(grid, out.cost, sizeof grid) == 0);
    buf[5] = 9; /* a version we do not know */
    ck_assert_int_eq(tl_costgrid_decode(buf, TL_COSTGRID_HEADER_BYTES, &p, msg, sizeof msg),
                     TL_ERR_FORMAT);
    tl_sink_close(s);
    close(fd);
}
END_TEST

START_TEST(pashr_roll_and_pitch)
{
    uint16_t roll, pitch;
    ck_assert_int_eq(tl_nmea_pashr_attitude(
                         sentence("PASHR,123519.00,90.00,T,1.50,-2.00,0.01,0.1,0.1,0.2,1,1", ""),
                         &roll, &pitch),
                     0);
    ck_assert_uint_eq(roll, tl_deg_to_angle(1.5));   /* right side down */
    ck_assert_uint_eq(pitch, tl_deg_to_angle(2.0));  /* bow down: REP-103 positive */
    ck_assert_int_eq(tl_nmea_pashr_attitude("$PASHR,1,2*00", &roll, &pitch), TL_ERR_FORMAT);
}
END_TEST

/* Three DGPS fixes 1 s apart moving east, a plain GPS fix between them
 * that min_quality 2 leaves out. */
START_TEST(gps_file_poses_interpolated_gated_held)
{
    char path[400], text[2048], msg[256];
    tl_gps_opts_t o;
    tl_gps_t *g = NULL;
    tl_gps_pose_t p;
    const tl_gps_stats_t *st;
    uint64_t t0;
    text[0] = '\0';
    strcat(text, sentence("GPRMC,120000.00,A,4807.0000,N,01131.0000,E,2.0,90.0,010624,,,A", "\n"));
    strcat(text, sentence("GPGGA,120000.00,4807.0000,N,01131.0000,E,2,08,0.9,500.0,M,47.0,M,,",
                          "\n"));
    strcat(text, sentence("GPRMC,120001.00,A,4807.0000,N,01131.0010,E,2.0,90.0,010624,,,A", "\n"));
    strcat(text, sentence("GPGGA,120001.00,4807.0000,N,01131.0010,E,2,08,0.9,500.0,M,47.0,M,,",
                          "\n"));
    strcat(text, sentence("GPGGA,120001.50,4807.0000,N,01131.0100,E,1,08,0.9,500.0,M,47.0,M,,",
                          "\n"));
    strcat(text, sentence("GPRMC,120002.00,A,4807.0000,N,01131.0020,E,2.0,90.0,010624,,,A", "\n"));
    strcat(text, sentence("GPGGA,120002.00,4807.0000,N,01131.0020,E,2,08,0.9,500.0,M,47.0,M,,",
                          "\n"));
    snprintf(path, sizeof path, "%s/track.nmea", dir);
    write_file(path, text, strlen(text));
    tl_gps_opts_default(&o);
    o.kind = TL_GPS_FILE;
    o.utc_clock = 1;
    o.timeout_ms = 300;
    o.min_quality = 2;
    snprintf(o.source, sizeof o.source, "%.200s", path);
    ck_assert_msg(tl_gps_open(&g, &o, msg, sizeof msg) == TL_OK, "%s", msg);
    st = tl_gps_stats(g);
    ck_assert_uint_eq(st->fixes, 3);
    ck_assert_uint_eq(st->gated_quality, 1);
    t0 = 1717243200000000000ull; /* 2024-06-01 12:00:00 UTC */
    ck_assert_int_eq(tl_gps_pose_at(g, t0, &p, msg, sizeof msg), 1);
    ck_assert_int_eq(p.pose.x_mm, 0);
    ck_assert_int_eq(tl_gps_pose_at(g, t0 + 1500000000ull, &p, msg, sizeof msg), 1);
    ck_assert(p.interpolated);
    /* Halfway between 0.001' and 0.002' of longitude east at 48.1 N: about
     * 1.5 * 1.241 m; the gated fix at 0.010' is not there. */
    ck_assert_int_gt(p.pose.x_mm, 1800);
    ck_assert_int_lt(p.pose.x_mm, 1930);
    ck_assert_uint_eq(p.pose.heading, 0); /* east */
    ck_assert_int_eq(tl_gps_pose_at(g, t0 + 2200000000ull, &p, msg, sizeof msg), 1);
    ck_assert(!p.interpolated);
    ck_assert_int_eq(tl_gps_pose_at(g, t0 + 2400000000ull, &p, msg, sizeof msg), 0);
    ck_assert_ptr_nonnull(strstr(msg, "no good fix"));
    tl_gps_close(g);
}
END_TEST

START_TEST(bumpers_from_candump_up_to_a_frame)
{
    char path[400], msg[256];
    const char *log = "(100.000000) can0 0B0#00\n(100.500000) can0 0B0#05\n"
                      "(100.600000) can0 123#11\n(101.000000) can0 0B0#00\n"
                      "(101.200000) can0 0B0#20\n";
    tl_bumpers_opts_t o;
    tl_bumpers_t *b = NULL;
    tl_bumpers_stats_t st;
    tl_can_frame_t can[8];
    tl_bump_t bumps[8];
    uint32_t nc, nb;
    snprintf(path, sizeof path, "%s/b.log", dir);
    write_file(path, log, strlen(log));
    memset(&o, 0, sizeof o);
    o.kind = TL_BUMPERS_CANDUMP;
    o.candump_as_is = 1;
    snprintf(o.source, sizeof o.source, "%.200s", path);
    tl_bumper_layout_default(&o.layout);
    ck_assert_int_eq(tl_bumpers_open(&b, &o, msg, sizeof msg), TL_OK);
    ck_assert_int_eq(tl_bumpers_poll(b, 200000000000ull, msg, sizeof msg), TL_OK);
    tl_bumpers_take(b, 100550000000ull, can, 8, &nc, bumps, 8, &nb);
    ck_assert_uint_eq(nc, 2);
    ck_assert_uint_eq(nb, 2); /* physical left and right */
    ck_assert(bumps[0].kind == TL_BUMP_PHYSICAL && bumps[0].side == TL_SIDE_LEFT);
    ck_assert(bumps[1].kind == TL_BUMP_PHYSICAL && bumps[1].side == TL_SIDE_RIGHT);
    tl_bumpers_take(b, 102000000000ull, can, 8, &nc, bumps, 8, &nb);
    ck_assert_uint_eq(nc, 3);
    ck_assert_uint_eq(nb, 1); /* IR right */
    ck_assert(bumps[0].kind == TL_BUMP_IR && bumps[0].side == TL_SIDE_RIGHT);
    tl_bumpers_stats(b, &st);
    ck_assert_uint_eq(st.frames, 5);
    ck_assert_uint_eq(st.bumper_frames, 4);
    ck_assert_uint_eq(st.ignored, 1);
    ck_assert_uint_eq(st.bumps, 3);
    tl_bumpers_close(b);
}
END_TEST

/* NMEA over UDP: a datagram of sentences (the last without its CR LF) per
 * epoch, received when it arrives; the epoch in progress is a pose already. */
START_TEST(gps_over_udp)
{
    tl_gps_opts_t o;
    tl_gps_t *g = NULL;
    tl_gps_pose_t p;
    struct sockaddr_in sa;
    char msg[256], dgram[600];
    const tl_gps_stats_t *st;
    int fd, port, i;
    uint64_t t0;
    tl_gps_opts_default(&o);
    o.kind = TL_GPS_UDP;
    o.timeout_ms = 5000;
    for (port = 47600; port < 47700; port++) {
        snprintf(o.source, sizeof o.source, "127.0.0.1:%d", port);
        if (tl_gps_open(&g, &o, msg, sizeof msg) == TL_OK)
            break;
    }
    ck_assert_msg(g != NULL, "no free UDP port: %s", msg);
    fd = socket(AF_INET, SOCK_DGRAM, 0);
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    t0 = tl_clock_ns();
    for (i = 0; i < 3; i++) {
        char body[200];
        snprintf(body, sizeof body, "GPGGA,12000%d.00,4807.0000,N,01131.00%d0,E,1,08,0.9,500.0,M,47.0,M,,",
                 i, i);
        snprintf(dgram, sizeof dgram, "%s", sentence(body, "\r\n"));
        snprintf(body, sizeof body, "GPHDT,90.0,T");
        snprintf(dgram + strlen(dgram), sizeof dgram - strlen(dgram), "%s", sentence(body, ""));
        ck_assert_int_gt(sendto(fd, dgram, strlen(dgram), 0, (struct sockaddr *)&sa, sizeof sa), 0);
        usleep(20000);
        ck_assert_int_ge(tl_gps_poll(g, tl_clock_ns(), msg, sizeof msg), 0);
    }
    st = tl_gps_stats(g);
    ck_assert_uint_eq(st->counts.lines, 6);
    ck_assert_uint_eq(st->fixes, 2); /* two epochs closed, the third in progress */
    ck_assert(tl_gps_has_after(g, t0));
    ck_assert_int_eq(tl_gps_pose_at(g, tl_clock_ns(), &p, msg, sizeof msg), 1);
    ck_assert_int_gt(p.pose.x_mm, 2000); /* the third fix, 0.002' east */
    close(fd);
    tl_gps_close(g);
}
END_TEST

/* A V4L2 device that is not there is named (this machine has no camera:
 * the device path is the one part of the camera no test here can drive). */
START_TEST(a_missing_camera_is_named)
{
    tl_camera_opts_t o;
    tl_camera_t *c = NULL;
    char msg[400] = "";
    memset(&o, 0, sizeof o);
    o.kind = TL_CAMERA_CAPTURE;
    o.capture_kind = TL_CAPTURE_DEVICE;
    snprintf(o.source, sizeof o.source, "%.200s/video9", dir);
    o.width = 320;
    o.height = 240;
    ck_assert_int_lt(tl_camera_open(&c, &o, msg, sizeof msg), 0);
    ck_assert_ptr_null(c);
    ck_assert_msg(strstr(msg, "video9") != NULL, "%s", msg);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("run_parts");
    TCase *tc = tcase_create("parts");
    tcase_set_timeout(tc, 120);
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, readme_vehicle_config_parses);
    tcase_add_test(tc, config_errors_name_line_and_key);
    tcase_add_test(tc, gps_refuses_a_nonstandard_baud);
    tcase_add_test(tc, point_datagrams_through_the_file_twin);
    tcase_add_test(tc, cost_grid_datagrams_through_a_socket);
    tcase_add_test(tc, pashr_roll_and_pitch);
    tcase_add_test(tc, gps_file_poses_interpolated_gated_held);
    tcase_add_test(tc, bumpers_from_candump_up_to_a_frame);
    tcase_add_test(tc, gps_over_udp);
    tcase_add_test(tc, a_missing_camera_is_named);
    suite_add_tcase(s, tc);
    return tl_check_main(s);
}
