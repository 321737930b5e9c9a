/*
 * Fuzz target for the NMEA parser and pose conversion (port/vehicle/nmea*.c).
 *
 * Arbitrary bytes are cut into lines and streamed through a
 * tl_nmea_stream_t; every fix it holds is converted to a pose. Whatever the
 * input:
 *  - every line gets one outcome, counted once (the counts add up);
 *  - a valid field holds a value in its range (latitude, longitude, time of
 *    day, date, course, heading), and a message is always terminated;
 *  - tl_nmea_to_pose returns TL_OK or a defined error and then leaves the
 *    origin alone; poses stay within the re-centring distance plus one map
 *    extent once an origin exists.
 * The sanitizers report any read past a line or a buffer. Seeds in
 * test/fuzz/corpus_nmea/ (lines of gpsd's captures and the defect tests).
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/nmea.h"

static void tl_fz_fail(void)
{
    abort();
}

static void tl_fz_check_fix(const tl_nmea_fix_t *f)
{
    if ((f->valid & TL_NMEA_POS) &&
        !(f->lat_deg >= -90.0 && f->lat_deg <= 90.0 && f->lon_deg >= -180.0 &&
          f->lon_deg <= 180.0)) {
        tl_fz_fail();
    }
    if ((f->valid & TL_NMEA_TIME) && f->time_ms >= 86401000u) {
        tl_fz_fail();
    }
    if ((f->valid & TL_NMEA_DATE) && (f->month < 1 || f->month > 12 || f->day < 1 ||
                                      f->day > 31 || f->year < 1980)) {
        tl_fz_fail();
    }
    if ((f->valid & TL_NMEA_COURSE) && !(f->course_deg >= 0.0 && f->course_deg <= 360.0)) {
        tl_fz_fail();
    }
    if ((f->valid & TL_NMEA_HEADING) && !(f->heading_deg >= 0.0 && f->heading_deg <= 360.0)) {
        tl_fz_fail();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static tl_nmea_stream_t s;
    tl_nmea_origin_t o, before;
    tl_nmea_fix_t done;
    tl_pose_t p;
    char line[1024], msg[200];
    size_t at = 0, lines = 0, sum;
    int i;
    tl_nmea_stream_init(&s);
    tl_nmea_origin_clear(&o);
    while (at < size) {
        size_t n = 0;
        while (at < size && data[at] != '\n' && n < sizeof line - 1) {
            line[n++] = (char)data[at++];
        }
        if (at < size && data[at] == '\n') {
            line[n++] = '\n';
            at++;
        }
        line[n] = '\0';
        lines++;
        memset(msg, 'x', sizeof msg);
        (void)tl_nmea_stream_line(&s, line, &done, msg, sizeof msg);
        if (memchr(msg, '\0', sizeof msg) == NULL) {
            tl_fz_fail();
        }
        tl_fz_check_fix(&s.fix);
        before = o;
        if (tl_nmea_to_pose(&o, &s.fix, TL_NMEA_HEADING_BEST, &p, NULL, msg, sizeof msg) ==
            TL_OK) {
            double lim = (o.recentre_m + TL_MAP_EXTENT_MM / 1000.0) * 1000.0 + 1.0;
            if (o.recentre_m > 0.0 && (p.x_mm > lim || -p.x_mm > lim || p.y_mm > lim ||
                                       -p.y_mm > lim)) {
                tl_fz_fail();
            }
        } else if (memcmp(&o, &before, sizeof o) != 0) {
            tl_fz_fail();
        }
    }
    for (i = 0, sum = 0; i < TL_NMEA_OUTCOMES; i++) {
        sum += s.counts.outcome[i];
    }
    if (sum != lines || s.counts.lines != lines) {
        tl_fz_fail();
    }
    return 0;
}
