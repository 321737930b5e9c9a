/* Fixtures of the live suites (check_run_*.c): the real parts a vehicle
 * has, made by the test: a video file (OpenCV's MJPG writer), a GPS/INS on
 * a pseudo-terminal streaming NMEA at 10 Hz, a stereo detector sending point
 * sets on a datagram socket, a candump log, and `travlearn run` itself.
 * The includer defines _DEFAULT_SOURCE before any system header. */
#ifndef TL_LIVE_CHECK_H
#define TL_LIVE_CHECK_H

#include <check.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pty.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "travlearn/image.h"
#include "travlearn/log.h"
#include "travlearn/run.h"
#include "nmea_sentence.h"
#include "tl_check_tmp.h"

#define LIVE_W 320
#define LIVE_H 240

/* The tool, or skip the whole suite. */
static const char *live_tool(void)
{
    const char *t = getenv("TL_TOOL");
    return t != NULL && access(t, X_OK) == 0 ? t : NULL;
}

/* A frame of the test scene: sky, textured green ground, an orange block
 * (u 200..259, v 130..179) that the point sets label an obstacle. */
static void live_scene(uint8_t *rgb, unsigned frame)
{
    unsigned u, v;
    for (v = 0; v < LIVE_H; v++) {
        for (u = 0; u < LIVE_W; u++) {
            uint8_t *p = rgb + 3u * (v * LIVE_W + u);
            unsigned n = ((u * 7u + v * 13u + frame) * 2654435761u) >> 27; /* 0..31 */
            if (v < 100) {
                p[0] = 110, p[1] = 150, p[2] = 220;
            } else if (u >= 200 && u < 260 && v >= 130 && v < 180) {
                p[0] = (uint8_t)(220 + n / 4), p[1] = (uint8_t)(110 + n), p[2] = 30;
            } else {
                p[0] = (uint8_t)(60 + n), p[1] = (uint8_t)(120 + 2 * n), p[2] = (uint8_t)(40 + n);
            }
        }
    }
}

static void live_write_video(const char *path, unsigned frames)
{
    static uint8_t rgb[LIVE_W * LIVE_H * 3];
    tl_video_writer_t *v = NULL;
    tl_img_t img;
    char msg[256];
    unsigned i;
    ck_assert_msg(tl_video_writer_open(&v, path, "MJPG", 10.0, LIVE_W, LIVE_H, msg, sizeof msg) ==
                      TL_OK, "%s", msg);
    memset(&img, 0, sizeof img);
    img.width = LIVE_W;
    img.height = LIVE_H;
    img.channels = 3;
    img.depth_bytes = 1;
    img.stride = LIVE_W * 3;
    img.data = rgb;
    for (i = 0; i < frames; i++) {
        live_scene(rgb, i);
        ck_assert_msg(tl_video_writer_write(v, &img, msg, sizeof msg) == TL_OK, "%s", msg);
    }
    tl_video_writer_close(v);
}

/* ---- the GPS/INS on a pseudo-terminal ---------------------------------- */

/* "ddmm.mmmmm" / "dddmm.mmmmm" of a positive angle. */
static void live_nmea_angle(char *out, size_t n, double deg, int lon)
{
    int d = (int)deg;
    snprintf(out, n, lon ? "%03d%08.5f" : "%02d%08.5f", d, (deg - d) * 60.0);
}

/* Stream epochs at 10 Hz to the pty that `link` points at: GGA, RMC, HDT
 * and $PASHR, moving east at 1 m/s. Epoch `bad` has a bad checksum; at
 * `unplug` the pty is closed and after `gap_ms` a new one is linked in its
 * place (a receiver unplugged and plugged back). Runs until killed. */
static volatile sig_atomic_t live_go = 0;
static void live_on_go(int sig)
{
    (void)sig;
    live_go = 1;
}

/* Epochs count from SIGUSR1 (the reader is up); before it the streamer
 * streams epoch 0's kind of sentences without counting. */
static void live_gps_streamer(const char *link, int bad, int unplug, int gap_ms)
{
    int epoch = 0, master = -1, slave = -1;
    signal(SIGUSR1, live_on_go);
    for (;; epoch += live_go ? 1 : 0) {
        char name[128], tmp[600], body[300], lat[32], lon[32], hms[32];
        struct timespec ts;
        struct tm tm;
        time_t sec;
        double lat_deg = 48.1173, lon_deg = 11.5166 + epoch * 0.1 / (111320.0 * 0.6671);
        if (master < 0 || (live_go && epoch == unplug)) {
            struct termios tio;
            if (master >= 0) {
                close(master);
                close(slave);
                usleep((useconds_t)gap_ms * 1000u);
            }
            if (openpty(&master, &slave, name, NULL, NULL) != 0)
                _exit(3);
            tcgetattr(slave, &tio);
            cfmakeraw(&tio);
            tcsetattr(slave, TCSANOW, &tio);
            snprintf(tmp, sizeof tmp, "%s.new", link);
            unlink(tmp);
            if (symlink(name, tmp) != 0 || rename(tmp, link) != 0)
                _exit(4);
        }
        clock_gettime(CLOCK_REALTIME, &ts);
        sec = ts.tv_sec;
        gmtime_r(&sec, &tm);
        snprintf(hms, sizeof hms, "%02d%02d%02d.%02d", tm.tm_hour % 24, tm.tm_min % 60,
                 tm.tm_sec % 61, (int)(ts.tv_nsec / 10000000L) % 100);
        live_nmea_angle(lat, sizeof lat, lat_deg, 0);
        live_nmea_angle(lon, sizeof lon, lon_deg, 1);
        snprintf(body, sizeof body, "GPGGA,%s,%s,N,%s,E,4,12,0.8,520.0,M,47.0,M,1.0,0000", hms,
                 lat, lon);
        snprintf(tmp, sizeof tmp, "%s", sentence(body, "\r\n"));
        if (live_go && epoch == bad)
            tmp[strlen(tmp) - 3] = tmp[strlen(tmp) - 3] == '0' ? '1' : '0';
        if (write(master, tmp, strlen(tmp)) < 0)
            _exit(5);
        snprintf(body, sizeof body, "GPRMC,%s,A,%s,N,%s,E,1.94,90.0,%02d%02d%02d,,,D", hms, lat, lon,
                 tm.tm_mday, tm.tm_mon + 1, tm.tm_year % 100);
        snprintf(tmp, sizeof tmp, "%s", sentence(body, "\r\n"));
        snprintf(body, sizeof body, "GPHDT,90.0,T");
        snprintf(tmp + strlen(tmp), sizeof tmp - strlen(tmp), "%s", sentence(body, "\r\n"));
        snprintf(body, sizeof body, "PASHR,%s,90.00,T,1.50,-2.00,0.00,0.10,0.10,0.20,1,1", hms);
        snprintf(tmp + strlen(tmp), sizeof tmp - strlen(tmp), "%s", sentence(body, "\r\n"));
        if (write(master, tmp, strlen(tmp)) < 0)
            _exit(5);
        usleep(100000);
    }
}

/* ---- the stereo detector ----------------------------------------------- */

/* Points of the scene in the vehicle frame for the default camera (320 x
 * 240, fx = fy = 160, 1 m high, 10 degrees down): flat ground under every
 * second pixel of the lower image, the block's pixels an obstacle. */
static uint32_t live_points(tl_vpoint_t *pts, uint32_t cap)
{
    const double fx = 160.0, cx = 160.0, cy = 120.0, h = 1000.0;
    const double th = 10.0 * 3.14159265358979 / 180.0;
    uint32_t n = 0, u, v;
    for (v = 110; v < LIVE_H; v += 2) {
        for (u = 0; u < LIVE_W && n < cap; u += 2) {
            double xr = ((double)u - cx) / fx, yd = ((double)v - cy) / fx;
            double down = sin(th) + yd * cos(th), t;
            int obstacle = u >= 200 && u < 260 && v >= 130 && v < 180;
            if (down <= 0.05)
                continue;
            t = h / down;
            pts[n].x_mm = (int32_t)(t * (cos(th) - yd * sin(th)));
            pts[n].y_mm = (int32_t)(-t * xr);
            pts[n].z_mm = obstacle ? 400 : 0;
            pts[n].u = (uint16_t)u;
            pts[n].v = (uint16_t)v;
            pts[n].label = obstacle ? TL_LABEL_OBSTACLE : TL_LABEL_GROUND;
            n++;
        }
    }
    return n;
}

/* Send a set every 100 ms, stamped with the clock, until killed. */
static void live_points_sender(const char *addr)
{
    static tl_vpoint_t pts[20000];
    uint32_t n = live_points(pts, 20000), set;
    char msg[256];
    for (set = 0;; set++) {
        (void)tl_vpoint_send(addr, tl_clock_ns(), set, pts, n, msg, sizeof msg);
        usleep(100000);
    }
}

/* ---- processes ----------------------------------------------------------- */

static pid_t live_spawn(void (*fn)(const char *), const char *arg)
{
    pid_t p = fork();
    ck_assert_int_ge(p, 0);
    if (p == 0) {
        fn(arg);
        _exit(0);
    }
    return p;
}

static void live_stop(pid_t p)
{
    int st;
    if (p > 0) {
        kill(p, SIGKILL);
        waitpid(p, &st, 0);
    }
}

/* `travlearn ARGS...` with stdout and stderr to files; returns its pid. */
static pid_t live_tool_start(const char *out, const char *err, char *const *args)
{
    pid_t p = fork();
    ck_assert_int_ge(p, 0);
    if (p == 0) {
        int o = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (o < 0 || e < 0)
            _exit(126);
        dup2(o, 1);
        dup2(e, 2);
        execv(live_tool(), args);
        _exit(127);
    }
    return p;
}

/* Wait for p up to timeout_s; its exit code (-1 killed by a signal, -2
 * timed out: then killed). */
static int live_wait(pid_t p, double timeout_s)
{
    double waited = 0;
    int st;
    while (waited < timeout_s) {
        pid_t r = waitpid(p, &st, WNOHANG);
        if (r == p)
            return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
        usleep(20000);
        waited += 0.02;
    }
    kill(p, SIGKILL);
    waitpid(p, &st, 0);
    return -2;
}

/* A whole file as a string (malloc'd). */
static char *live_slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f)
        return strdup("");
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = (char *)calloc(1, (size_t)n + 1);
    if (fread(buf, 1, (size_t)n, f) != (size_t)n)
        buf[0] = '\0';
    fclose(f);
    return buf;
}

static void live_write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
}

#endif
