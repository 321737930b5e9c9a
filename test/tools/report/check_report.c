/*
 * The HTML report (tools/report/) and the frames it shows, kept by
 * tools/eval/eval_frames.c (the worst up to the cap, whatever order they
 * come in); SHA-256 against the standard's vectors; and what the report
 * says: a marker per point with its outcome, the baseline and per-class
 * figures, the confusion matrix's cells, the ablation per log, the chart's
 * axis titles and time ticks, and the provenance block (version, command
 * line, date, every input's SHA-256, the config digest). report_markers.sh
 * checks in a browser that the markers can be seen.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>

#include "eval_fixtures.h"
#include "report/report.h"
#include "travlearn/config_file.h"

static void sha_hex(const char *text, size_t n, char hex[65])
{
    tl_sha256_t s;
    tl_sha256_init(&s);
    tl_sha256_update(&s, text, n);
    tl_sha256_hex(&s, hex);
}

START_TEST(test_sha256_vectors)
{
    char hex[65], path[256], msg[128];
    tl_sha256_t s;
    uint64_t size;
    unsigned i;
    FILE *fp;
    /* FIPS 180-4 examples (and the empty message) */
    sha_hex("", 0, hex);
    ck_assert_str_eq(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    sha_hex("abc", 3, hex);
    ck_assert_str_eq(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    sha_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq", 56, hex);
    ck_assert_str_eq(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    /* a million 'a', fed in pieces that straddle blocks */
    tl_sha256_init(&s);
    for (i = 0; i < 1000000 / 40; i++)
        tl_sha256_update(&s, "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa", 40);
    tl_sha256_hex(&s, hex);
    ck_assert_str_eq(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    /* a file, as sha256sum gives it */
    tmp_path(path, sizeof path, "abc.txt");
    fp = fopen(path, "wb");
    ck_assert_ptr_nonnull(fp);
    fputs("abc", fp);
    fclose(fp);
    ck_assert_int_eq(tl_sha256_file(path, hex, &size, msg, sizeof msg), 0);
    ck_assert_str_eq(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    ck_assert_uint_eq(size, 3);
    unlink(path);
    ck_assert_int_eq(tl_sha256_file(path, hex, &size, msg, sizeof msg), -1);
    ck_assert_ptr_nonnull(strstr(msg, "No such file"));
}
END_TEST

START_TEST(test_worst_frames_kept)
{
    /* (wrong, usable) per frame, offered in this order */
    static const uint32_t w[][2] = {{1, 8}, {3, 8}, {0, 8}, {3, 4}, {2, 2}, {3, 8}, {5, 9}, {0, 0}};
    static const uint32_t want[] = {6, 3, 1, 5}; /* 5 wrong; 3 of 4; 3 of 8 (frame 1, then 5) */
    tl_eval_run_t run;
    tl_output_t *o = new_output();
    uint8_t rgb[8 * 4 * 3];
    tl_image_t img;
    uint32_t i, j;
    memset(rgb, 7, sizeof rgb);
    img.width = 8;
    img.height = 4;
    img.stride = 24;
    img.data = rgb;
    set_grid(o, 4, 0, crafted_rows, 1);
    tl_eval_run_init(&run);
    run.max_snapshots = 4;
    for (i = 0; i < 8; i++)
        ck_assert_int_ge(tl_eval_run_offer_snapshot(&run, 0, i, 1000u * i, &img, o, w[i][1], w[i][0]),
                         0);
    ck_assert_uint_eq(run.frames_offered, 8);
    ck_assert_uint_eq(run.n_snapshots, 4);
    for (j = 0; j < 4; j++) {
        int found = 0;
        for (i = 0; i < 4; i++)
            found |= run.snapshots[i].frame == want[j];
        ck_assert_msg(found, "frame %u is not kept", want[j]);
    }
    /* the order the report shows them in */
    for (j = 0; j + 1 < 4; j++) {
        const tl_eval_snapshot_t *a = NULL, *b = NULL;
        for (i = 0; i < 4; i++) {
            if (run.snapshots[i].frame == want[j])
                a = &run.snapshots[i];
            if (run.snapshots[i].frame == want[j + 1])
                b = &run.snapshots[i];
        }
        ck_assert(tl_eval_snapshot_worse(a, b) && !tl_eval_snapshot_worse(b, a));
    }
    /* kept at most TL_EVAL_SNAPSHOT_MAX_W wide, with the native size */
    ck_assert_uint_eq(run.snapshots[0].width, 8);
    ck_assert_uint_eq(run.snapshots[0].img_w, 8);
    /* a log that failed takes its frames along */
    tl_eval_run_drop_snapshots(&run, 0);
    ck_assert_uint_eq(run.n_snapshots, 0);
    tl_eval_run_free(&run);
    /* no cap, no frames */
    tl_eval_run_init(&run);
    ck_assert_int_eq(tl_eval_run_offer_snapshot(&run, 0, 0, 0, &img, o, 1, 1), 1);
    ck_assert_uint_eq(run.n_snapshots, 0);
    ck_assert_uint_eq(run.frames_offered, 1);
    tl_eval_run_free(&run);
    free(o);
}
END_TEST

/* A big frame is kept shrunk by a whole factor. */
START_TEST(test_frame_kept_shrunk)
{
    tl_eval_run_t run;
    tl_output_t *o = new_output();
    tl_image_t img;
    uint8_t *rgb = calloc(1300u * 20u, 3);
    ck_assert_ptr_nonnull(rgb);
    img.width = 1300;
    img.height = 20;
    img.stride = 1300 * 3;
    img.data = rgb;
    set_grid(o, 16, 0, crafted_rows, 1);
    tl_eval_run_init(&run);
    run.max_snapshots = 1;
    ck_assert_int_eq(tl_eval_run_offer_snapshot(&run, 0, 0, 0, &img, o, 1, 0), 0);
    ck_assert_uint_eq(run.snapshots[0].img_w, 1300 / 3);
    ck_assert_uint_eq(run.snapshots[0].img_h, 20 / 3);
    ck_assert_uint_le(run.snapshots[0].img_w, TL_EVAL_SNAPSHOT_MAX_W);
    tl_eval_run_free(&run);
    free(rgb);
    free(o);
}
END_TEST

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    ck_assert_ptr_nonnull(fp);
    fputs(text, fp);
    ck_assert_int_eq(fclose(fp), 0);
}

START_TEST(test_report_content)
{
    tl_eval_run_t run;
    tl_eval_log_t *lg;
    tl_output_t *o = new_output();
    uint8_t rgb[64 * 40 * 3];
    tl_image_t img;
    char path[256], logp[256], gtp[256], cfgp[256], msg[256], hex[65], want[512], *text;
    char cfg_text[8192];
    size_t i, n = 0, marks = 0;
    const char *p;
    memset(rgb, 90, sizeof rgb);
    img.width = 64;
    img.height = 40;
    img.stride = 64 * 3;
    img.data = rgb;
    tmp_path(logp, sizeof logp, "r<1>.mcap");
    tmp_path(gtp, sizeof gtp, "r.csv");
    tmp_path(cfgp, sizeof cfgp, "r.cfg");
    tmp_path(path, sizeof path, "r.html");
    write_file(logp, "not really a log");
    write_file(gtp, "frame,x,y,label,labeler\n");
    write_file(cfgp, "window = 16\n");
    tl_eval_run_init(&run);
    lg = crafted_log(&run, logp);
    snprintf(lg->gt_path, sizeof lg->gt_path, "%s", gtp);
    lg->have_times = 1;
    for (i = 0; i < 3; i++)
        lg->series_t_ns[i] = 5000000000ull + 250000000ull * i; /* 0.25 s apart */
    tl_config_default(&lg->config);
    lg->have_config = 1;
    lg->n_variants = 2;
    snprintf(lg->variants[0].name, TL_EVAL_NAME_LEN, "as configured");
    lg->variants[0].counts = lg->counts;
    snprintf(lg->variants[1].name, TL_EVAL_NAME_LEN, "colour off (w_color=0)");
    lg->variants[1].counts.m[1][1] = 3;
    lg->variants[1].counts.m[1][2] = 1;
    set_grid(o, 16, 8, crafted_rows, 2);
    run.max_snapshots = 10;
    ck_assert_int_eq(tl_eval_run_offer_snapshot(&run, 0, 1, 5250000000ull, &img, o, 10, 4), 0);
    run.command_line = "travlearn eval 'r<1>.mcap' r.csv --report r.html";
    run.config_path = cfgp;
    setenv("SOURCE_DATE_EPOCH", "86400", 1);
    ck_assert_msg(tl_report_html_write(path, &run, msg, sizeof msg) == 0, "%s", msg);
    unsetenv("SOURCE_DATE_EPOCH");
    text = slurp(path);

    /* a marker per point, with its outcome, and a legend entry per outcome */
    for (i = 0; i < N_CRAFTED; i++) {
        snprintf(want, sizeof want, "data-frame=\"1\" data-x=\"%u\" data-y=\"%u\" data-outcome=\"%s\"",
                 crafted[i].x, crafted[i].y, tl_eval_outcome_name(crafted[i].want));
        ck_assert_msg(strstr(text, want) != NULL, "no marker %s", want);
        snprintf(want, sizeof want, "data-legend=\"%s\"", tl_eval_outcome_name(crafted[i].want));
        ck_assert_msg(strstr(text, want) != NULL, "no legend entry %s", want);
    }
    for (p = text; (p = strstr(p, "class=\"pt\"")) != NULL; p++)
        marks++;
    ck_assert_uint_eq(marks, N_CRAFTED);
    ck_assert(strstr(text, "data-legend=\"unknown\"") != NULL);
    ck_assert(strstr(text, "The 1 worst of the 1 frames with ground truth") != NULL);
    ck_assert(strstr(text, "frame 1 (0.25 s): <b>4 wrong of 10 usable</b>") != NULL);
    /* the confusion matrix: person G was said G 3 times, O once, nothing once */
    ck_assert(strstr(text, "<th class=\"l\">person G</th><td class=\"hit\">3 <small>(60%)</small>"
                           "</td><td>1 <small>(20%)</small></td><td>1 <small>(20%)</small></td>"
                           "<td>5</td></tr>") != NULL);
    /* against chance: 5 of 10 usable correct; G and O 5 each, the tie to G
     * (5 right); G recall 3/5, precision 3/4; O recall 2/5, precision 2/3 */
    ck_assert(strstr(text, "<td>10</td><td>50.0</td><td>G</td><td>50.0</td><td>+0.0</td>"
                           "<td>60.0</td><td>75.0</td><td>40.0</td><td>66.7</td></tr>") != NULL);
    /* the ablation per log: the log's row, then the total */
    ck_assert(strstr(text, "<th>colour off (w_color=0)</th>") != NULL);
    ck_assert(strstr(text, "<td>75.0 <small>(4)</small></td>") != NULL);
    /* the chart: axis titles and time ticks (0.5 s span: 0.1 s steps) */
    ck_assert(strstr(text, ">% correct</text>") != NULL);
    ck_assert(strstr(text, ">models</text>") != NULL);
    ck_assert(strstr(text, "time since the first frame (s)") != NULL);
    ck_assert(strstr(text, ">0.3</text>") != NULL);
    /* provenance: version, command line (escaped), date, digests */
    ck_assert(strstr(text, TL_VERSION_STRING) != NULL);
    ck_assert(strstr(text, "travlearn eval 'r&lt;1&gt;.mcap' r.csv --report r.html") != NULL);
    ck_assert(strstr(text, "1970-01-02T00:00:00Z (SOURCE_DATE_EPOCH)") != NULL);
    sha_hex("not really a log", 16, hex);
    ck_assert_msg(strstr(text, hex) != NULL, "no digest of the log");
    sha_hex("frame,x,y,label,labeler\n", 24, hex);
    ck_assert(strstr(text, hex) != NULL);
    sha_hex("window = 16\n", 12, hex);
    ck_assert(strstr(text, hex) != NULL);
    for (i = 0; i < tl_config_field_count; i++)
        n += (size_t)snprintf(cfg_text + n, sizeof cfg_text - n, "%s = %lld\n",
                              tl_config_fields[i].name,
                              (long long)tl_config_field_get(&lg->config, &tl_config_fields[i]));
    ck_assert_uint_lt(n, sizeof cfg_text);
    sha_hex(cfg_text, n, hex);
    ck_assert_msg(strstr(text, hex) != NULL, "no config digest");
    /* nothing fetched, no scripts */
    ck_assert(strstr(text, "<script") == NULL);
    ck_assert(strstr(text, "src=") == NULL);
    free(text);

    /* merged results: no frames, no times, no config, files not read */
    run.merged = 1;
    tl_eval_run_drop_snapshots(&run, 0); /* freed, not only forgotten */
    lg->have_times = 0;
    lg->have_config = 0;
    run.command_line = NULL;
    run.config_path = NULL;
    ck_assert_msg(tl_report_html_write(path, &run, msg, sizeof msg) == 0, "%s", msg);
    text = slurp(path);
    ck_assert(strstr(text, "hold no frames") != NULL);
    ck_assert(strstr(text, "carry no frame times") != NULL);
    ck_assert(strstr(text, "do not record the config") != NULL);
    ck_assert(strstr(text, "not read by this run") != NULL);
    free(text);
    unlink(path);
    unlink(logp);
    unlink(gtp);
    unlink(cfgp);
    tl_eval_run_free(&run);
    free(o);
}
END_TEST

TL_SUITE("report", test_sha256_vectors, test_worst_frames_kept, test_frame_kept_shrunk,
         test_report_content)
