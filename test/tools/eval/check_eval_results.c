/*
 * What the evaluation writes (tools/eval/eval_json_*.c, eval_points.c,
 * eval_tables.c, tools/report/): the results file round trip and merge,
 * the per-point file, the tables and the HTML report.
 */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>

#include "eval_fixtures.h"
#include "report/report.h"

/* ------------------------------------------------------------------------ */
/* Results files, points, tables, report                                   */
/* ------------------------------------------------------------------------ */

static void fill_extras(tl_eval_log_t *lg)
{
    unsigned i;
    tl_eval_log_add_pair(lg, "alice", TL_CLASS_GROUND, "bob \"b\"", TL_CLASS_OBSTACLE);
    lg->n_variants = 2;
    snprintf(lg->variants[0].name, TL_EVAL_NAME_LEN, "as configured");
    lg->variants[0].counts = lg->counts;
    snprintf(lg->variants[1].name, TL_EVAL_NAME_LEN, "colour off (w_color=0)");
    lg->variants[1].counts.m[1][1] = 2;
    lg->variants[1].counts.m[2][1] = 7;
    lg->variants[1].counts.outside = 1;
    for (i = 0; i < 3; i++)
        lg->stereo[1][i] += i + 1;
}

START_TEST(test_json_merge)
{
    tl_eval_run_t a, b, m;
    tl_eval_total_t ta, tb, tm;
    char pa[256], pb[256], bad[256], msg[512];
    FILE *fp;
    uint32_t i;
    tmp_path(pa, sizeof pa, "a.json");
    tmp_path(pb, sizeof pb, "b.json");
    tmp_path(bad, sizeof bad, "bad.json");

    tl_eval_run_init(&a);
    fill_extras(crafted_log(&a, "dir/one.mcap"));
    tl_eval_run_init(&b);
    crafted_log(&b, "two.mcap");
    fill_extras(crafted_log(&b, "three.mcap"));
    ck_assert_int_eq(tl_eval_write_json(pa, &a, msg, sizeof msg), 0);
    ck_assert_int_eq(tl_eval_write_json(pb, &b, msg, sizeof msg), 0);

    tl_eval_run_init(&m);
    ck_assert_msg(tl_eval_read_json(pa, &m, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_msg(tl_eval_read_json(pb, &m, msg, sizeof msg) == 0, "%s", msg);
    ck_assert_uint_eq(m.n_logs, 3);
    ck_assert(m.merged);
    ck_assert(m.ablation);
    ck_assert_str_eq(m.logs[0].log_path, "dir/one.mcap");
    ck_assert_str_eq(m.logs[2].gt_path, "three.mcap.csv");
    ck_assert_str_eq(m.logs[0].pairs[0].b, "bob \"b\"");
    for (i = 0; i < 3; i++)
        ck_assert_uint_eq(m.logs[1].series_models[i], i == 0 ? 0 : i + 2);
    ck_assert_uint_eq(m.logs[1].series_usable[1], 10);

    /* the merge equals the sum of the parts, field by field */
    tl_eval_total(&a, &ta);
    tl_eval_total(&b, &tb);
    tl_eval_total(&m, &tm);
    ck_assert_uint_eq(tm.logs, 3);
    ck_assert_uint_eq(tm.frames, ta.frames + tb.frames);
    ck_assert_uint_eq(tm.gt_rows, ta.gt_rows + tb.gt_rows);
    tl_eval_counts_sum(&ta.counts, &tb.counts);
    ck_assert_mem_eq(&tm.counts, &ta.counts, sizeof tm.counts);
    tl_eval_boundary_sum(&ta.boundary, &tb.boundary);
    ck_assert_mem_eq(&tm.boundary, &ta.boundary, sizeof tm.boundary);
    ck_assert_uint_eq(tm.stereo[1][2], ta.stereo[1][2] + tb.stereo[1][2]);
    ck_assert_uint_eq(tm.n_variants, 2);
    ck_assert_uint_eq(tm.variants[1].counts.m[2][1], 14);
    ck_assert_uint_eq(tm.n_pairs, 1);
    ck_assert_uint_eq(tm.pairs[0].m[1][2], 2);
    /* the baseline of the merge is that of one run over all the logs */
    ck_assert_uint_eq(tm.baseline_correct, ta.baseline_correct + tb.baseline_correct);
    ck_assert_uint_eq(tm.baseline_correct, 15);
    {
        /* the derived figures are in the file, beside the counts */
        char *text = slurp(pa);
        ck_assert_msg(strstr(text, "\"chance\": {\"majority\": \"G\", \"baseline_correct\": 5, "
                                   "\"pct_baseline\": 50.0000, \"truth_G\": 5, \"truth_O\": 5, "
                                   "\"said_G\": 4, \"said_O\": 3, \"recall_G\": 60.0000, "
                                   "\"precision_G\": 75.0000, \"recall_O\": 40.0000, "
                                   "\"precision_O\": 66.6667}") != NULL,
                      "%s", text);
        free(text);
    }

    /* bad files are named with the line */
    fp = fopen(bad, "w");
    ck_assert_ptr_nonnull(fp);
    fputs("{\n  \"travlearn_eval\": 1,\n  \"logs\": [\n    {\"frames\": 2,,\n", fp);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "line 4") != NULL, "%s", msg);
    ck_assert_uint_eq(m.n_logs, 3);  /* unchanged */
    fp = fopen(bad, "w");
    fputs("{\"travlearn_eval\": 1, \"logs\": [{\"frames\": 1, \"log\": \"x\", \"gt\": \"y\",\n"
          "\"gt_frames\": -1}]}", fp);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "gt_frames") != NULL && strstr(msg, ":2:") != NULL, "%s", msg);
    fp = fopen(bad, "w");
    fputs("{\"travlearn_eval\": 7, \"logs\": []}", fp);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "format 7") != NULL, "%s", msg);
    fp = fopen(bad, "w");
    fputs("[1, 2]", fp);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "not a travlearn eval results file") != NULL, "%s", msg);
    /* a raw NUL is never JSON: the file is refused as a whole, by name */
    fp = fopen(bad, "wb");
    ck_assert_ptr_nonnull(fp);
    ck_assert_uint_eq(fwrite("{\"travlearn_eval\": 1,\0 \"logs\": []}", 1, 34, fp), 34);
    fclose(fp);
    ck_assert_int_ne(tl_eval_read_json(bad, &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "contains NUL bytes, not the eval results file expected") != NULL &&
                      strstr(msg, bad) == msg,
                  "%s", msg);
    ck_assert_int_ne(tl_eval_read_json("/nonexistent/x.json", &m, msg, sizeof msg), 0);
    ck_assert_msg(strstr(msg, "/nonexistent/x.json: cannot open") != NULL, "%s", msg);
    ck_assert_uint_eq(m.n_logs, 3);

    unlink(pa);
    unlink(pb);
    unlink(bad);
    tl_eval_run_free(&a);
    tl_eval_run_free(&b);
    tl_eval_run_free(&m);
}
END_TEST

START_TEST(test_points_csv)
{
    tl_eval_run_t run;
    char path[256], msg[256], *text;
    tl_eval_run_init(&run);
    crafted_log(&run, "a,b.mcap");
    tmp_path(path, sizeof path, "points.csv");
    ck_assert_int_eq(tl_eval_write_points_csv(path, &run, msg, sizeof msg), 0);
    text = slurp(path);
    ck_assert_msg(strncmp(text, "frame,x,y,label,labeler,system,model,distance,outcome,"
                                "boundary_px,range_label,log\n", 77) == 0, "%s", text);
    /* (40, 12): person G, window (2, 0) O, model 2, distance 2 / 2^20 */
    ck_assert_msg(strstr(text, "\n1,40,12,G,alice,O,2,0.000002,obstacle_for_ground,8.5,-,"
                               "\"a,b.mcap\"\n") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "\n1,10,3,G,alice,U,,,not_classified,outside,-,") != NULL, "%s",
                  text);
    ck_assert_msg(strstr(text, "\n1,60,30,U,alice,G,13,0.000957,unusable,12.5,-,") != NULL, "%s",
                  text);
    free(text);
    unlink(path);
    tl_eval_run_free(&run);
}
END_TEST

START_TEST(test_tables)
{
    tl_eval_run_t run;
    char path[256], *text;
    FILE *fp;
    tl_eval_run_init(&run);
    fill_extras(crafted_log(&run, "crafted.mcap"));
    tmp_path(path, sizeof path, "tables.txt");
    fp = fopen(path, "w");
    ck_assert_ptr_nonnull(fp);
    tl_eval_print_tables(fp, &run);
    fclose(fp);
    text = slurp(path);
    ck_assert_msg(strstr(text, "U labels are not usable") != NULL, "%s", text);
    /* 11 points, 10 usable, 5 correct, 5 incorrect, 50.0 %, Wilson [23.7, 76.3] */
    ck_assert_msg(strstr(text, "crafted.mcap                    11      10        5         5"
                               "      50.0  [ 23.7,  76.3]") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "all (1 log)") != NULL, "%s", text);
    /* Against chance, by hand: person G 5 (3 as G, 1 as O, 1 not
     * classified), person O 5 (1 as G, 2 as O, 2 not classified); a tie, so
     * the baseline answers G: 5 of 10. Recall G 3/5, precision G 3/4,
     * recall O 2/5, precision O 2/3. */
    ck_assert_msg(strstr(text, "crafted.mcap                  10      50.0        G       50.0"
                               "      +0.0     60.0     75.0     40.0     66.7      2 of 5") !=
                      NULL,
                  "%s", text);
    ck_assert_msg(strstr(text, "crafted.mcap                    3        1        1          1"
                               "        2        2") != NULL,
                  "%s", text);
    /* Table VI: a row per log, a column per variant; [2] is colour off, 2
     * correct of 9 usable */
    ck_assert_msg(strstr(text, "Ablation per log") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "  [2] colour off (w_color=0)\n") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "crafted.mcap                  10     50.0     50.0     22.2\n") !=
                      NULL,
                  "%s", text);
    ck_assert_msg(strstr(text, "Ablation") != NULL, "%s", text);
    ck_assert_msg(strstr(text, "alice / bob") != NULL, "%s", text);
    free(text);
    unlink(path);
    tl_eval_run_free(&run);
}
END_TEST

START_TEST(test_report_html)
{
    tl_eval_run_t run;
    tl_output_t *o = new_output();
    uint8_t *rgb = malloc(64 * 40 * 3);
    tl_image_t img;
    char path[256], msg[256], *text;
    uint32_t i;
    size_t len;
    ck_assert_ptr_nonnull(rgb);
    for (i = 0; i < 64 * 40 * 3; i++)
        rgb[i] = (uint8_t)(i * 7u);
    img.width = 64;
    img.height = 40;
    img.stride = 64 * 3;
    img.data = rgb;
    set_grid(o, 16, 8, crafted_rows, 2);
    tl_eval_run_init(&run);
    fill_extras(crafted_log(&run, "crafted<1>.mcap"));
    run.max_snapshots = 4;
    ck_assert_int_eq(tl_eval_run_offer_snapshot(&run, 0, 1, 0, &img, o, 3, 1), 0);
    tmp_path(path, sizeof path, "report.html");
    ck_assert_msg(tl_report_html_write(path, &run, msg, sizeof msg) == 0, "%s", msg);
    text = slurp(path);
    len = strlen(text);
    ck_assert(strncmp(text, "<!DOCTYPE html>", 15) == 0);
    ck_assert(strstr(text, "</html>") != NULL);
    ck_assert(strstr(text, "<svg") != NULL);
    ck_assert(strstr(text, "data:image/") != NULL);
    /* the paper's colours and the escaped log name */
    ck_assert(strstr(text, "#ffff00") != NULL);
    ck_assert(strstr(text, "#ff00ff") != NULL);
    ck_assert(strstr(text, "crafted&lt;1&gt;.mcap") != NULL);
    ck_assert(strstr(text, "crafted<1>") == NULL);
    /* self-contained: nothing to fetch, no scripts */
    ck_assert(strstr(text, "<script") == NULL);
    ck_assert(strstr(text, "src=") == NULL);
    ck_assert(strstr(text, "href=\"http") == NULL);
    {
        const char *u = text; /* only local references */
        while ((u = strstr(u, "url(")) != NULL) {
            ck_assert(strncmp(u, "url(#", 5) == 0);
            u += 4;
        }
    }
    ck_assert_uint_lt(len, 100000);
    free(text);
    unlink(path);
    tl_eval_run_free(&run);
    free(rgb);
    free(o);
}
END_TEST

TL_SUITE("eval_results", test_json_merge, test_points_csv, test_tables, test_report_html)
