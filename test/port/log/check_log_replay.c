/*
 * Replay and its outputs: a replayed log's digests verified (and a
 * corrupt one caught), the cost to occupancy mapping, the classified
 * image, deterministic output logs; and the artefacts made from them.
 *
 * The same program also writes test artefacts on request (not under
 * ctest):
 *   check_log_replay --write-golden DIR   the golden log and its digests
 *                                         (test/golden/README.md)
 *   check_log_replay --write-interop DIR  input.mcap, output.mcap and
 *                                         expect.json for test/interop
 *                                         (test/interop/interop.sh)
 */
#define _POSIX_C_SOURCE 200809L

#include "log_check.h"
#include "tl_scenario.h"

/* ------------------------------------------------------------------------ */
/* Replay                                                                   */
/* ------------------------------------------------------------------------ */

/* A "live run": step the scenario and log each frame with its digests. */
static void write_scenario_log(const char *path, uint32_t frames, int corrupt_digest_at,
                               int standard)
{
    tl_scn_buffers_t *b = (tl_scn_buffers_t *)malloc(sizeof *b);
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    tl_log_writer_t *w = NULL;
    tl_log_writer_opts_t opts;
    tl_log_meta_t meta;
    tl_config_t cfg;
    uint32_t k, i;
    ck_assert_ptr_nonnull(b);
    ck_assert_ptr_nonnull(st);
    ck_assert_ptr_nonnull(out);
    tl_scn_config(&cfg);
    ck_assert_int_eq(tl_init(st, &cfg), TL_OK);
    memset(&opts, 0, sizeof opts);
    opts.standard_copies = standard;
    memset(&meta, 0, sizeof meta);
    meta.source = "check_log scenario (test/tl_scenario.c)";
    ck_assert_int_eq(tl_log_writer_open(&w, path, &cfg, &meta, &opts), TL_OK);
    for (k = 0; k < frames; k++) {
        tl_frame_t f;
        tl_step_digest_t d;
        tl_can_frame_t can[4];
        tl_scn_frame(k, b, &f);
        ck_assert_int_eq(tl_step(st, &f, out), TL_OK);
        d.output_digest = tl_output_digest(out);
        d.state_digest = tl_state_digest(st);
        d.n_models = tl_model_count(st);
        if ((int)k == corrupt_digest_at)
            d.state_digest ^= 1u;
        /* The raw CAN frames the bumps came from (a made-up bumper ECU). */
        memset(can, 0, sizeof can);
        for (i = 0; i < f.n_bumps && i < 4; i++) {
            can[i].t_ns = f.t_ns - 5000000u;
            can[i].id = 0x300u + f.bumps[i].kind;
            can[i].dlc = 1;
            can[i].data[0] = (uint8_t)(1u << f.bumps[i].side);
        }
        ck_assert_int_eq(tl_log_write_frame(w, &f, can, f.n_bumps, &d), TL_OK);
    }
    ck_assert_int_eq(tl_log_writer_close(w), TL_OK);
    free(b);
    free(st);
    free(out);
}

typedef struct {
    uint32_t calls;
    uint64_t out_digest[32];
} replay_seen_t;

static int count_steps(void *ctx, const tl_log_replay_step_t *s)
{
    replay_seen_t *seen = (replay_seen_t *)ctx;
    ck_assert_uint_eq(s->in->index, seen->calls);
    ck_assert_uint_eq(s->out->frame, seen->calls);
    if (seen->calls < 32)
        seen->out_digest[seen->calls] = s->digest.output_digest;
    seen->calls++;
    return 0;
}

START_TEST(test_replay_verify)
{
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    tl_log_reader_t *r = NULL;
    tl_log_replay_opts_t opts;
    tl_log_replay_result_t res;
    replay_seen_t seen;
    tl_config_t other;
    char msg[1024];
    make_tmp_dir();
    write_scenario_log(tmp_path("scn.mcap"), 10, -1, 1);
    memset(&opts, 0, sizeof opts);
    memset(&seen, 0, sizeof seen);
    opts.verify = 1;
    opts.on_step = count_steps;
    opts.ctx = &seen;
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("scn.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_replay(r, st, out, &opts, &res, msg, sizeof msg), TL_OK);
    ck_assert_uint_eq(res.frames, 10);
    ck_assert_uint_eq(res.frames_verified, 10);
    ck_assert_int_eq(res.mismatch, 0);
    ck_assert_uint_eq(seen.calls, 10);
    ck_assert_uint_gt(res.last.n_models, 0); /* the scenario learns */
    tl_log_reader_close(r);

    /* no_digests: the same steps, no digests computed (verify off)... */
    {
        tl_log_replay_result_t plain;
        opts.verify = 0;
        opts.no_digests = 1;
        seen.calls = 0;
        ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("scn.mcap"), NULL), TL_OK);
        ck_assert_int_eq(tl_log_replay(r, st, out, &opts, &plain, msg, sizeof msg), TL_OK);
        ck_assert_uint_eq(plain.frames, 10);
        ck_assert_uint_eq(seen.calls, 10);
        ck_assert(plain.last.output_digest == 0 && plain.last.state_digest == 0);
        ck_assert_uint_eq(plain.last.n_models, res.last.n_models);
        tl_log_reader_close(r);
        /* ...but verify still computes and compares them */
        opts.verify = 1;
        seen.calls = 0;
        ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("scn.mcap"), NULL), TL_OK);
        ck_assert_int_eq(tl_log_replay(r, st, out, &opts, &plain, msg, sizeof msg), TL_OK);
        ck_assert_uint_eq(plain.frames_verified, 10);
        ck_assert(plain.last.state_digest == res.last.state_digest);
        tl_log_reader_close(r);
        opts.no_digests = 0;
    }

    /* A log whose frame 4 digest is wrong: stop there, naming it. */
    write_scenario_log(tmp_path("bad.mcap"), 10, 4, 0);
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("bad.mcap"), NULL), TL_OK);
    seen.calls = 0;
    ck_assert_int_eq(tl_log_replay(r, st, out, &opts, &res, msg, sizeof msg), TL_ERR_MISMATCH);
    ck_assert_int_eq(res.mismatch, 1);
    ck_assert_uint_eq(res.mismatch_frame, 4);
    ck_assert_uint_eq(res.frames, 5);
    ck_assert_uint_eq(res.frames_verified, 4);
    ck_assert_ptr_nonnull(strstr(msg, "frame 4:"));
    tl_log_reader_close(r);

    /* Another config: the replay runs, and the digests differ. */
    tl_scn_config(&other);
    other.window = 8;
    opts.config = &other;
    seen.calls = 0;
    ck_assert_int_eq(tl_log_reader_open(&r, tmp_path("scn.mcap"), NULL), TL_OK);
    ck_assert_int_eq(tl_log_replay(r, st, out, &opts, &res, msg, sizeof msg), TL_ERR_MISMATCH);
    ck_assert_uint_eq(res.mismatch_frame, 0);
    tl_log_reader_close(r);
    free(st);
    free(out);
    remove_tmp_dir();
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Outputs                                                                  */
/* ------------------------------------------------------------------------ */

START_TEST(test_cost_to_occupancy)
{
    unsigned c;
    ck_assert_int_eq(tl_cost_to_occupancy(0), 0);
    ck_assert_int_eq(tl_cost_to_occupancy(1), 1);
    ck_assert_int_eq(tl_cost_to_occupancy(252), 98);
    ck_assert_int_eq(tl_cost_to_occupancy(253), 99);
    ck_assert_int_eq(tl_cost_to_occupancy(254), 100);
    ck_assert_int_eq(tl_cost_to_occupancy(255), -1);
    for (c = 1; c < 252; c++) {
        ck_assert_int_le(tl_cost_to_occupancy((uint8_t)c), tl_cost_to_occupancy((uint8_t)(c + 1)));
        ck_assert_int_ge(tl_cost_to_occupancy((uint8_t)c), 1);
    }
}
END_TEST

START_TEST(test_classified_image)
{
    tl_output_t *out = (tl_output_t *)calloc(1, sizeof *out);
    uint8_t src[40 * 20 * 3], dst[40 * 20 * 3];
    tl_image_t img;
    size_t i;
    ck_assert_ptr_nonnull(out);
    for (i = 0; i < sizeof src; i++)
        src[i] = (uint8_t)(i * 13u);
    img.width = 40;
    img.height = 20;
    img.stride = 120;
    img.data = src;
    out->window = 8;
    out->win_cols = 5;
    out->win_rows = 2;
    out->win_top = 4;
    out->image_width = 40;
    out->image_height = 20;
    out->windows[0].cls = TL_CLASS_GROUND;   /* x 0..7, y 4..11 */
    out->windows[6].cls = TL_CLASS_OBSTACLE; /* x 8..15, y 12..19 */
    tl_classified_image(&img, out, dst);
    /* above the grid: untouched */
    ck_assert(memcmp(dst, src, 4 * 120) == 0);
    /* ground: half yellow */
    i = (size_t)(5 * 40 + 3) * 3;
    ck_assert_uint_eq(dst[i], (src[i] + 255u + 1u) / 2u);
    ck_assert_uint_eq(dst[i + 1], (src[i + 1] + 255u + 1u) / 2u);
    ck_assert_uint_eq(dst[i + 2], (src[i + 2] + 0u + 1u) / 2u);
    /* obstacle: half magenta */
    i = (size_t)(19 * 40 + 15) * 3;
    ck_assert_uint_eq(dst[i], (src[i] + 255u + 1u) / 2u);
    ck_assert_uint_eq(dst[i + 1], (src[i + 1] + 1u) / 2u);
    ck_assert_uint_eq(dst[i + 2], (src[i + 2] + 255u + 1u) / 2u);
    /* unknown window: untouched */
    i = (size_t)(5 * 40 + 20) * 3;
    ck_assert(memcmp(dst + i, src + i, 3) == 0);
    free(out);
}
END_TEST

/* Replay path -> output log, via the same calls the replay command makes. */
typedef struct {
    tl_log_outputs_t *o;
} outputs_ctx_t;

static int write_outputs(void *ctx, const tl_log_replay_step_t *s)
{
    outputs_ctx_t *c = (outputs_ctx_t *)ctx;
    return tl_log_outputs_write(c->o, s->in, s->out, &s->digest);
}

static void replay_to_outputs(const char *log, const char *outpath)
{
    tl_state_t *st = (tl_state_t *)malloc(sizeof *st);
    tl_output_t *out = (tl_output_t *)malloc(sizeof *out);
    tl_log_reader_t *r = NULL;
    tl_log_replay_opts_t opts;
    tl_log_meta_t meta;
    outputs_ctx_t c;
    char msg[1024];
    ck_assert_int_eq(tl_log_reader_open(&r, log, NULL), TL_OK);
    memset(&meta, 0, sizeof meta);
    meta.source = "check_log";
    ck_assert_int_eq(
        tl_log_outputs_open(&c.o, outpath, tl_log_config(r), &meta, NULL, msg, sizeof msg), TL_OK);
    memset(&opts, 0, sizeof opts);
    opts.on_step = write_outputs;
    opts.ctx = &c;
    {
        int rc = tl_log_replay(r, st, out, &opts, NULL, msg, sizeof msg);
        ck_assert_msg(rc == TL_OK, "replay %s: %d %s", log, rc, msg);
    }
    ck_assert_int_eq(tl_log_outputs_close(c.o, msg, sizeof msg), TL_OK);
    tl_log_reader_close(r);
    free(st);
    free(out);
}

START_TEST(test_outputs_deterministic)
{
    uint8_t *a, *b;
    size_t la, lb;
    make_tmp_dir();
    write_scenario_log(tmp_path("scn.mcap"), 6, -1, 0);
    replay_to_outputs(tmp_path("scn.mcap"), tmp_path("a.mcap"));
    replay_to_outputs(tmp_path("scn.mcap"), tmp_path("b.mcap"));
    a = read_file(tmp_path("a.mcap"), &la);
    b = read_file(tmp_path("b.mcap"), &lb);
    ck_assert_uint_eq(la, lb);
    ck_assert(memcmp(a, b, la) == 0);
    /* An output log is an MCAP file our reader reads (no frames in it). */
    {
        tl_log_reader_t *r = NULL;
        tl_log_frame_t lf;
        tl_log_status_t s;
        ck_assert_int_eq(tl_log_reader_open_mem(&r, a, la, NULL), TL_OK);
        ck_assert_str_eq(tl_log_meta_get(r, "log_kind"), "replay_output");
        ck_assert_int_eq(tl_log_read_frame(r, &lf), 0);
        tl_log_reader_status(r, &s);
        ck_assert(s.complete);
        ck_assert_uint_eq(tl_log_channel_count(r), 12); /* outputs only (with the confidence grids) */
        tl_log_reader_close(r);
    }
    free(a);
    free(b);
    remove_tmp_dir();
}
END_TEST

/* ------------------------------------------------------------------------ */
/* Artefacts: golden log, interop files                                     */
/* ------------------------------------------------------------------------ */

#define GOLDEN_FRAMES 8

/* test/golden/: the scenario's first frames as a live run would log them
 * (FrameInput, digests, CAN; no standard copies, to keep the file small),
 * and the digests replay prints for it. */
static int write_golden(const char *dir)
{
    char path[512];
    snprintf(path, sizeof path, "%s/scenario8.mcap", dir);
    write_scenario_log(path, GOLDEN_FRAMES, -1, 0);
    printf("wrote %s\n", path);
    return 0;
}

static void json_bytes(FILE *fp, const uint8_t *p, size_t n)
{
    size_t i;
    fputc('[', fp);
    for (i = 0; i < n; i++)
        fprintf(fp, "%s%u", i ? "," : "", (unsigned)p[i]);
    fputc(']', fp);
}

/* test/interop: a log with every channel, an output log from hand-made
 * outputs (every cost value, every window class), and what they hold. */
static int write_interop(const char *dir)
{
    char path[512];
    seq_t q;
    tl_config_t cfg;
    tl_output_t *out = (tl_output_t *)calloc(1, sizeof *out);
    tl_log_outputs_t *o = NULL;
    tl_log_outputs_opts_t oopts = {1};
    FILE *fp;
    uint32_t k, i;
    char msg[512];
    const uint16_t w = 48, h = 32;

    small_config(&cfg, w, h);
    /* A mount off every axis, so /tf_static's values are checked. */
    cfg.cam_forward_mm = 300;
    cfg.cam_left_mm = -100;
    cfg.cam_height_mm = 1150;
    cfg.cam_pitch = TL_DEG(12);
    cfg.cam_roll = TL_DEG(-3);
    cfg.fx_milli = 52500;
    cfg.fy_milli = 51000;
    seq_make(&q, 3, w, h, 12);
    /* input.mcap stores the FrameInput raw (codec 0) so the reader there
     * can compare its bytes, and the standard copies; coded.mcap the same
     * frames coded (codec 1 where smaller), as a recording writes them. */
    {
        tl_log_writer_opts_t wo;
        memset(&wo, 0, sizeof wo);
        wo.standard_copies = 1;
        wo.raw_frames = 1;
        snprintf(path, sizeof path, "%s/input.mcap", dir);
        write_seq_opts(path, &q, &cfg, &wo);
        snprintf(path, sizeof path, "%s/coded.mcap", dir);
        write_seq(path, &q, &cfg, 0);
    }
    snprintf(path, sizeof path, "%s/output.mcap", dir);
    /* With the inputs, so that one file holds the run (replay --with-inputs). */
    ck_assert_int_eq(tl_log_outputs_open(&o, path, &cfg, NULL, &oopts, msg, sizeof msg), TL_OK);
    snprintf(path, sizeof path, "%s/expect.json", dir);
    fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    fprintf(fp,
            "{\"map_size\":%u,\"cell_mm\":%u,\"config\":{\"fx_milli\":%ld,\"fy_milli\":%ld,"
            "\"cx_milli\":%ld,\"cy_milli\":%ld,\"cam_forward_mm\":%ld,\"cam_left_mm\":%ld,"
            "\"cam_height_mm\":%ld,\"cam_pitch\":%u,\"cam_roll\":%u},\"frames\":[",
            (unsigned)TL_MAP_SIZE, (unsigned)TL_CELL_MM, (long)cfg.fx_milli, (long)cfg.fy_milli,
            (long)cfg.cx_milli, (long)cfg.cy_milli, (long)cfg.cam_forward_mm,
            (long)cfg.cam_left_mm, (long)cfg.cam_height_mm, (unsigned)cfg.cam_pitch,
            (unsigned)cfg.cam_roll);
    for (k = 0; k < q.n; k++) {
        const synth_t *s = &q.s[k];
        uint8_t *packed = (uint8_t *)malloc((size_t)w * h * 3u);
        tl_step_digest_t d = {0x1122334455667788ull + k, 0x99aabbccddeeff00ull - k, (uint16_t)(k + 1)};
        uint32_t y;
        for (y = 0; y < h; y++)
            memcpy(packed + (size_t)y * w * 3u, s->f.image.data + (size_t)y * s->f.image.stride,
                   (size_t)w * 3u);
        fprintf(fp, "%s{\"t_ns\":\"%" PRIu64 "\",\"width\":%u,\"height\":%u,\"rgb\":", k ? "," : "",
                s->f.t_ns, (unsigned)w, (unsigned)h);
        json_bytes(fp, packed, (size_t)w * h * 3u);
        fprintf(fp, ",\"pose\":[%ld,%ld,%ld,%u,%u]", (long)s->f.pose.x_mm, (long)s->f.pose.y_mm,
                (long)s->f.pose.z_mm, (unsigned)s->f.pose.heading, (unsigned)s->f.pose.reserved);
        fprintf(fp, ",\"points\":[");
        for (i = 0; i < s->f.n_points; i++) {
            const tl_point_t *p = &s->f.points[i];
            fprintf(fp, "%s[%ld,%ld,%ld,%u,%u,%u]", i ? "," : "", (long)p->x_mm, (long)p->y_mm,
                    (long)p->z_mm, (unsigned)p->u, (unsigned)p->v, (unsigned)p->label);
        }
        fprintf(fp, "],\"bumps\":[");
        for (i = 0; i < s->f.n_bumps; i++)
            fprintf(fp, "%s[%u,%u]", i ? "," : "", (unsigned)s->f.bumps[i].kind,
                    (unsigned)s->f.bumps[i].side);
        fprintf(fp, "],\"can\":[");
        for (i = 0; i < s->n_can; i++) {
            fprintf(fp, "%s{\"t_ns\":\"%" PRIu64 "\",\"id\":%lu,\"dlc\":%u,\"ext\":%u,\"data\":",
                    i ? "," : "", s->can[i].t_ns, (unsigned long)s->can[i].id,
                    (unsigned)s->can[i].dlc, (unsigned)s->can[i].is_extended);
            json_bytes(fp, s->can[i].data, 8);
            fputc('}', fp);
        }
        fprintf(fp, "]");
        if (s->has_digest)
            fprintf(fp, ",\"digest\":[\"%016" PRIx64 "\",\"%016" PRIx64 "\",%u]",
                    s->digest.output_digest, s->digest.state_digest,
                    (unsigned)s->digest.n_models);

        /* Outputs: every cost value, windows of every class. */
        memset(out, 0, sizeof *out);
        out->frame = k;
        out->t_ns = s->f.t_ns;
        out->origin_x_mm = -20000 + (int32_t)k * 200;
        out->origin_y_mm = -20000 - (int32_t)k * 400;
        for (i = 0; i < TL_MAP_CELLS; i++)
            out->cost[i] = (uint8_t)((i * 7u + k) % 256u);
        out->window = 8;
        out->win_cols = (uint16_t)(w / 8);
        out->win_rows = 3;
        out->win_top = 8; /* the three rows end at the bottom, as the core lays them */
        out->image_width = w;
        out->image_height = h;
        for (i = 0; i < (uint32_t)out->win_cols * out->win_rows; i++)
            out->windows[i].cls = (uint8_t)((i + k) % 3u);
        out->n_models = (uint16_t)(10 + k);
        out->models_created = (uint16_t)k;
        out->points_used = 100 + k;
        {
            tl_log_frame_t lf;
            memset(&lf, 0, sizeof lf);
            lf.index = k;
            lf.frame = s->f;
            lf.can = s->can;
            lf.n_can = s->n_can;
            ck_assert_int_eq(tl_log_outputs_write(o, &lf, out, &d), TL_OK);
        }
        fprintf(fp, ",\"out\":{\"origin\":[%ld,%ld],\"window\":%u,\"win_cols\":%u,\"win_rows\":%u,"
                    "\"win_top\":%u,\"n_models\":%u,\"points_used\":%lu,\"digest\":[\"%016" PRIx64
                    "\",\"%016" PRIx64 "\",%u],\"classes\":",
                (long)out->origin_x_mm, (long)out->origin_y_mm, (unsigned)out->window,
                (unsigned)out->win_cols, (unsigned)out->win_rows, (unsigned)out->win_top,
                (unsigned)out->n_models, (unsigned long)out->points_used, d.output_digest,
                d.state_digest, (unsigned)d.n_models);
        {
            uint8_t cls[TL_MAX_WINDOWS];
            for (i = 0; i < (uint32_t)out->win_cols * out->win_rows; i++)
                cls[i] = out->windows[i].cls;
            json_bytes(fp, cls, (size_t)out->win_cols * out->win_rows);
        }
        fprintf(fp, ",\"cost\":");
        json_bytes(fp, out->cost, TL_MAP_CELLS);
        fprintf(fp, "}}");
        free(packed);
    }
    fprintf(fp, "]}\n");
    ck_assert_int_eq(fclose(fp), 0);
    ck_assert_int_eq(tl_log_outputs_close(o, msg, sizeof msg), TL_OK);
    seq_free(&q);
    free(out);
    printf("wrote %s/{input.mcap,coded.mcap,output.mcap,expect.json}\n", dir);
    return 0;
}

START_TEST(test_interop_files)
{
    /* The artefact writers run in every test run too, so they never rot. */
    make_tmp_dir();
    ck_assert_int_eq(write_interop(tmp_dir), 0);
    remove_tmp_dir();
}
END_TEST

/* The artefact writers use ck_assert, so they run as a test of their own. */
static const char *artefact_dir;

START_TEST(test_write_golden) { ck_assert_int_eq(write_golden(artefact_dir), 0); }
END_TEST

START_TEST(test_write_interop) { ck_assert_int_eq(write_interop(artefact_dir), 0); }
END_TEST

static int run_one(const TTest *test)
{
    Suite *s = suite_create("log artefacts");
    TCase *tc = tcase_create("artefacts");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 300);
    _tcase_add_test(tc, test, 0, 0, 0, 1);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_SILENT);
    failed = srunner_ntests_failed(sr);
    if (failed) {
        TestResult **tr = srunner_failures(sr);
        fprintf(stderr, "check_log_replay: %s:%d: %s\n", tr_lfile(tr[0]), tr_lno(tr[0]),
                tr_msg(tr[0]));
        free(tr);
    }
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

int main(int argc, char **argv)
{
    const TTest *tests[] = {test_replay_verify, test_cost_to_occupancy, test_classified_image,
                            test_outputs_deterministic, test_interop_files};

    if (argc == 3 && (strcmp(argv[1], "--write-golden") == 0 ||
                      strcmp(argv[1], "--write-interop") == 0)) {
        artefact_dir = argv[2];
        return run_one(strcmp(argv[1], "--write-golden") == 0 ? test_write_golden
                                                               : test_write_interop);
    }
    if (argc != 1) {
        fprintf(stderr, "usage: check_log_replay [--write-golden DIR | --write-interop DIR]\n");
        return 2;
    }
    return log_check_run("log replay", tests, sizeof tests / sizeof tests[0]);
}
