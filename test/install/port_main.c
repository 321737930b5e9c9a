/* An outside program using the installed port layer: it records a small
 * log with the log writer (poses from an NMEA sentence, a bump from a
 * bumper CAN frame), reads it back and verifies it with tl_log_replay, and
 * names an error code of each layer with tl_log_strerror. */
#include <stdio.h>
#include <string.h>

#include <travlearn/core.h>
#include <travlearn/log.h>
#include <travlearn/nmea.h>
#include <travlearn/port.h>
#include <travlearn/vehicle.h>

#define W 320
#define H 240

static tl_state_t state, replayed;   /* static: large */
static tl_output_t out, out2;
static uint8_t rgb[W * H * 3];

static int fail(const char *what, int rc)
{
    fprintf(stderr, "tl_port_consumer: %s: %s (%d)\n", what, tl_log_strerror(rc), rc);
    return 1;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "consumer.mcap";
    tl_config_t cfg;
    tl_log_writer_t *w = NULL;
    tl_log_reader_t *r = NULL;
    tl_log_meta_t meta;
    tl_log_replay_opts_t ropts;
    tl_log_replay_result_t res;
    tl_nmea_fix_t fix;
    tl_nmea_origin_t origin;
    tl_bumper_layout_t layout;
    tl_bumper_state_t bst;
    tl_can_frame_t can;
    tl_bump_t bumps[TL_BUMPS_PER_FRAME_MAX];
    uint32_t n_bumps = 0, i;
    char msg[256];
    int rc;

    memset(&meta, 0, sizeof meta); /* log.h: fields added later are then "not given" */
    meta.source = "tl_port_consumer";
    tl_config_default(&cfg);
    if ((rc = tl_init(&state, &cfg)) != TL_OK)
        return fail("tl_init", rc);
    tl_nmea_fix_clear(&fix);
    tl_nmea_origin_clear(&origin);
    rc = tl_nmea_parse("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47",
                       &fix, msg, sizeof msg);
    if (rc < 0)
        return fail(msg, rc);
    tl_bumper_layout_default(&layout);
    memset(&bst, 0, sizeof bst);
    memset(&can, 0, sizeof can);
    can.id = layout.id;
    can.dlc = 1;
    can.data[0] = 0x01; /* physical left */
    if (tl_bumper_can_map(&layout, &bst, &can, bumps, &n_bumps, msg, sizeof msg) != TL_OK)
        return fail(msg, TL_ERR_INPUT);

    rc = tl_log_writer_open(&w, path, &cfg, &meta, NULL);
    if (rc != TL_OK) {
        fprintf(stderr, "tl_port_consumer: %s\n", tl_log_writer_error(w));
        tl_log_writer_close(w);
        return 1;
    }
    for (i = 0; i < 3; i++) {
        tl_frame_t f;
        tl_step_digest_t d;
        memset(&f, 0, sizeof f);
        memset(rgb, (int)(40 + 60 * i), sizeof rgb);
        f.t_ns = 1000000000ull * (i + 1);
        f.image.width = W;
        f.image.height = H;
        f.image.stride = W * 3;
        f.image.data = rgb;
        fix.heading_deg = 90.0;
        fix.valid |= TL_NMEA_HEADING;
        rc = tl_nmea_to_pose(&origin, &fix, TL_NMEA_HEADING_HDT, &f.pose, NULL, msg, sizeof msg);
        if (rc != TL_OK)
            return fail(msg, rc);
        f.pose.x_mm += (int32_t)(500 * i);
        if (i == 2) {
            f.bumps = bumps;
            f.n_bumps = n_bumps;
        }
        if ((rc = tl_step(&state, &f, &out)) != TL_OK)
            return fail("tl_step", rc);
        d.output_digest = tl_output_digest(&out);
        d.state_digest = tl_state_digest(&state);
        d.n_models = tl_model_count(&state);
        if ((rc = tl_log_write_frame(w, &f, i == 2 ? &can : NULL, i == 2 ? 1u : 0u, &d)) != TL_OK)
            return fail(tl_log_writer_error(w), rc);
    }
    if ((rc = tl_log_writer_close(w)) != TL_OK)
        return fail("closing the log", rc);

    if ((rc = tl_log_reader_open(&r, path, NULL)) != TL_OK) {
        fprintf(stderr, "tl_port_consumer: %s\n", tl_log_reader_error(r));
        tl_log_reader_close(r);
        return 1;
    }
    memset(&ropts, 0, sizeof ropts);
    ropts.verify = 1;
    rc = tl_log_replay(r, &replayed, &out2, &ropts, &res, msg, sizeof msg);
    tl_log_reader_close(r);
    if (rc != TL_OK)
        return fail(msg, rc);
    printf("tl_port_consumer: %s: %u frames recorded, %u verified; %s / %s\n", path,
           (unsigned)res.frames, (unsigned)res.frames_verified, tl_log_strerror(TL_ERR_CONFIG),
           tl_log_strerror(TL_ERR_MISMATCH));
    return res.frames == 3 && res.frames_verified == 3 ? 0 : 1;
}
