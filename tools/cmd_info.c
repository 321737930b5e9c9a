/* travlearn info: describe a log (reads it all, so damage is found too). */
#define _POSIX_C_SOURCE 200809L /* gmtime_r */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "commands.h"
#include "common/cli_tables.h"
#include "common/progress.h"
#include "travlearn/config_file.h"
#include "travlearn/core.h"
#include "travlearn/log.h"

typedef struct {
    tl_progress_t progress;
    uint32_t shown;
    int all_damage;             /* --verbose: every report */
} info_ctx_t;

#define MAX_DAMAGE_LINES 20

static void on_damage(void *vctx, const tl_log_damage_t *d)
{
    info_ctx_t *c = (info_ctx_t *)vctx;
    tl_progress_clear(&c->progress);
    if (c->shown < MAX_DAMAGE_LINES || c->all_damage)
        printf("damage:      %s\n", d->message);
    else if (c->shown == MAX_DAMAGE_LINES)
        printf("damage:      (further reports not shown)\n");
    c->shown++;
}

static void print_time(uint64_t t_ns)
{
    printf("%" PRIu64 ".%09" PRIu64, t_ns / 1000000000u, t_ns % 1000000000u);
}

/* Times from 2000 on are dates (ROS stamps are UTC seconds since 1970);
 * earlier ones count from some start (e.g. an importer's --t0 0). */
#define DATE_FROM_S 946684800u

/* "2015-07-09 19:37:32.249" in UTC, or 0 when t is not a date. */
static int utc_date(uint64_t t_ns, char *buf, size_t len)
{
    time_t t = (time_t)(t_ns / 1000000000u);
    struct tm tm;
    if (t_ns / 1000000000u < DATE_FROM_S || gmtime_r(&t, &tm) == NULL)
        return 0;
    snprintf(buf, len, "%04d-%02d-%02d %02d:%02d:%02d.%03u", tm.tm_year + 1900, tm.tm_mon + 1,
             tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec,
             (unsigned)(t_ns % 1000000000u / 1000000u));
    return 1;
}

int tl_cmd_info(int argc, char **argv)
{
    const char *path = NULL;
    tl_log_reader_opts_t ropts;
    tl_log_reader_t *r = NULL;
    tl_log_frame_t f;
    tl_log_status_t st;
    info_ctx_t ctx;
    uint32_t i, n, first_index = 0, last_index = 0, with_digest = 0, coded = 0;
    uint64_t chunk_sum = 0, chunk_max = 0, image_sum = 0, points_sum = 0, n_points = 0;
    uint64_t size;
    const char *v;
    char msg[1024];
    int rc, exit_code;
    tl_cli_args_t args;

    rc = tl_cli_start(&tl_cli_info, argc, argv, &args, NULL);
    if (rc != TL_CLI_GO)
        return TL_CLI_EXIT(rc);
    path = args.operands[0];

    memset(&ctx, 0, sizeof ctx);
    ctx.all_damage = args.verbosity > 0;
    memset(&ropts, 0, sizeof ropts);
    ropts.on_corrupt = TL_LOG_ON_CORRUPT_SKIP; /* show everything that is readable */
    ropts.on_damage = on_damage;
    ropts.on_damage_ctx = &ctx;
    rc = tl_log_reader_open(&r, path, &ropts);
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn info: %s\n", tl_log_reader_error(r));
        tl_log_reader_close(r);
        return TL_EXIT_FAIL;
    }
    tl_log_reader_progress(r, NULL, &size);
    printf("file:        %s (%" PRIu64 " bytes)\n", path, size);
    tl_progress_begin(&ctx.progress, "reading", size, args.verbosity >= 0);
    tl_progress_unit(&ctx.progress, "bytes");
    n = 0;
    while ((rc = tl_log_read_frame(r, &f)) == 1) {
        uint64_t pos;
        if (n == 0)
            first_index = f.index;
        last_index = f.index;
        with_digest += f.has_digest ? 1u : 0u;
        chunk_sum += f.size.chunk_bytes;
        chunk_max = f.size.chunk_bytes > chunk_max ? f.size.chunk_bytes : chunk_max;
        image_sum += f.size.image_bytes;
        points_sum += f.size.points_bytes;
        n_points += f.frame.n_points;
        coded += (f.size.image_codec || f.size.points_codec) ? 1u : 0u;
        n++;
        tl_log_reader_progress(r, &pos, NULL);
        tl_progress_update(&ctx.progress, pos);
    }
    tl_progress_end(&ctx.progress);
    tl_log_reader_status(r, &st);
    if (rc < 0)
        printf("error:       %s\n", tl_log_reader_error(r));

    if (st.complete)
        printf("state:       complete (summary and footer present, every CRC verified)\n");
    else if (st.truncated)
        printf("state:       recovered: truncated, reading stopped at byte %" PRIu64
               " (%" PRIu32 " complete frames before it)\n",
               st.stop_offset, st.frames_read);
    else if (st.damage_reports)
        printf("state:       recovered: damaged (%" PRIu32 " reports, %" PRIu32
               " frames lost)\n",
               st.damage_reports, st.frames_corrupt);
    else
        printf("state:       recovered: no valid summary or footer\n");

    v = tl_log_meta_get(r, "library_version");
    printf("library:     travlearn %s (this build %s)\n", v ? v : "?", TL_VERSION_STRING);
    v = tl_log_meta_get(r, "log_format_version");
    printf("format:      %s\n", v ? v : "?");
    v = tl_log_meta_get(r, "source");
    printf("source:      %s\n", v && *v ? v : "(not given)");
    {
        const uint8_t *set;
        size_t set_len;
        const char *count = tl_log_meta_get(r, "start_models.count");
        const char *from = tl_log_meta_get(r, "start_models.source");
        if (tl_log_start_models(r, &set, &set_len, msg, sizeof msg) != TL_OK)
            printf("models:      MISSING: %s\n", msg);
        else if (!set)
            printf("models:      started from none (an empty model table)\n");
        else
            printf("models:      started from %s models (%lu bytes, CRC %s%s%s)\n",
                   count ? count : "?", (unsigned long)set_len,
                   tl_log_meta_get(r, "start_models.crc"), from && *from ? ", from " : "",
                   from && *from ? from : "");
    }
    if (n)
        printf("frames:      %" PRIu32 " (indices %" PRIu32 "..%" PRIu32 "), %" PRIu32
               " with digests\n",
               n, first_index, last_index, with_digest);
    else
        printf("frames:      0\n");
    if (n) {
        /* What a frame costs: its chunk (every message of the frame), and
         * in it the FrameInput's image and points as stored. */
        printf("per frame:   %" PRIu64 " bytes mean (%.2f MB), largest %" PRIu64
               "; FrameInput image %" PRIu64 " bytes, points %" PRIu64 " bytes (%" PRIu64
               " points, %.1f bits each); %s\n",
               chunk_sum / n, (double)chunk_sum / n / 1e6, chunk_max, image_sum / n,
               points_sum / n, n_points / n,
               n_points ? 8.0 * (double)points_sum / (double)n_points : 0.0,
               coded == n ? "coded" : (coded ? "partly coded" : "raw"));
    }
    if (n) {
        uint64_t span = st.last_t_ns >= st.first_t_ns ? st.last_t_ns - st.first_t_ns : 0;
        printf("time span:   ");
        print_time(st.first_t_ns);
        printf(" .. ");
        print_time(st.last_t_ns);
        printf(" s (");
        print_time(span);
        printf(" s)\n");
        {
            char a[40], b[40];
            if (utc_date(st.first_t_ns, a, sizeof a) && utc_date(st.last_t_ns, b, sizeof b))
                printf("dates:       %s .. %s UTC\n", a, b);
            else
                printf("dates:       (frame times are seconds from a start, not dates)\n");
        }
    }

    printf("channels:\n");
    for (i = 0; i < tl_log_channel_count(r); i++) {
        tl_log_channel_info_t c;
        if (tl_log_channel_get(r, i, &c) != TL_OK)
            continue;
        printf("  %-24s %-32s %8" PRIu64 " messages", c.topic, c.schema, c.messages);
        /* the rate between its first and last message */
        if (c.messages >= 2 && c.last_t_ns > c.first_t_ns)
            printf("  %8.2f Hz",
                   (double)(c.messages - 1) * 1e9 / (double)(c.last_t_ns - c.first_t_ns));
        printf("\n");
    }

    rc = tl_log_check_capacities(r, msg, sizeof msg);
    printf("capacities:  %s\n", rc == TL_OK ? "equal to this build's"
                                            : "DIFFER from this build's (replay refuses it)");
    for (i = 0; i < tl_log_meta_count(r); i++) {
        const char *k, *val;
        if (tl_log_meta_at(r, i, &k, &val) == TL_OK && strncmp(k, "TL_", 3) == 0)
            printf("  %-18s %s\n", k, val);
    }
    if (rc != TL_OK)
        printf("  %s\n", msg);

    rc = tl_log_config_check(r, msg, sizeof msg);
    printf("config:%s\n", rc == TL_OK ? "" : "      INVALID");
    if (rc != TL_OK)
        printf("  %s\n", msg);
    if (rc == TL_OK) {
        /* In units, as a config file takes them, with the integer the log
         * records after the '#' (docs/config.md). */
        tl_config_print(stdout, tl_log_config(r), "  ", 1);
    } else {
        /* The recorded integers as they are: they may not even parse. */
        for (i = 0; i < tl_log_meta_count(r); i++) {
            const char *k, *val;
            if (tl_log_meta_at(r, i, &k, &val) == TL_OK && strncmp(k, "config.", 7) == 0)
                printf("  %s = %s\n", k + 7, val);
        }
    }

    exit_code = st.complete ? TL_EXIT_OK : TL_EXIT_DAMAGED;
    tl_log_reader_close(r);
    return exit_code;
}
