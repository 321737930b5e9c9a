/*
 * The report's provenance block: what produced it. The travlearn version,
 * the command line, the date (UTC; SOURCE_DATE_EPOCH when set, so a report
 * can be rebuilt byte for byte), every input file with its size and the
 * SHA-256 of its bytes (what `sha256sum FILE` prints, so anyone can check
 * a file against the report), and the config each log was evaluated with:
 * every field, and the SHA-256 of their "name = value" lines.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "report.h"
#include "travlearn/config_file.h"

/* ------------------------------------------------------------------------ */
/* SHA-256 (FIPS 180-4)                                                     */
/* ------------------------------------------------------------------------ */

static const uint32_t K256[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
    0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
    0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
    0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
    0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
    0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
    0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
    0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
    0xc67178f2};

#define ROR(x, n) (((x) >> (n)) | ((x) << (32 - (n))))

static void sha256_block(uint32_t h[8], const uint8_t *p)
{
    uint32_t w[64], a, b, c, d, e, f, g, k, t1, t2;
    unsigned i;
    for (i = 0; i < 16; i++)
        w[i] = (uint32_t)p[4 * i] << 24 | (uint32_t)p[4 * i + 1] << 16 |
               (uint32_t)p[4 * i + 2] << 8 | p[4 * i + 3];
    for (i = 16; i < 64; i++) {
        uint32_t s0 = ROR(w[i - 15], 7) ^ ROR(w[i - 15], 18) ^ (w[i - 15] >> 3);
        uint32_t s1 = ROR(w[i - 2], 17) ^ ROR(w[i - 2], 19) ^ (w[i - 2] >> 10);
        w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7];
    for (i = 0; i < 64; i++) {
        t1 = k + (ROR(e, 6) ^ ROR(e, 11) ^ ROR(e, 25)) + ((e & f) ^ (~e & g)) + K256[i] + w[i];
        t2 = (ROR(a, 2) ^ ROR(a, 13) ^ ROR(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
        k = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
    }
    h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e, h[5] += f, h[6] += g, h[7] += k;
}

void tl_sha256_init(tl_sha256_t *s)
{
    static const uint32_t h0[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                   0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
    memcpy(s->h, h0, sizeof h0);
    s->len = 0;
    s->fill = 0;
}

void tl_sha256_update(tl_sha256_t *s, const void *data, size_t n)
{
    const uint8_t *p = data;
    s->len += n;
    while (n > 0) {
        size_t take = 64u - s->fill < n ? 64u - s->fill : n;
        memcpy(s->buf + s->fill, p, take);
        s->fill += take;
        p += take;
        n -= take;
        if (s->fill == 64u) {
            sha256_block(s->h, s->buf);
            s->fill = 0;
        }
    }
}

void tl_sha256_hex(tl_sha256_t *s, char hex[65])
{
    uint64_t bits = s->len * 8u;
    uint8_t pad = 0x80, zero = 0, be[8];
    unsigned i;
    tl_sha256_update(s, &pad, 1);
    while (s->fill != 56u)
        tl_sha256_update(s, &zero, 1);
    for (i = 0; i < 8; i++)
        be[i] = (uint8_t)(bits >> (56 - 8 * i));
    tl_sha256_update(s, be, 8);
    for (i = 0; i < 8; i++)
        snprintf(hex + 8 * i, 9, "%08x", (unsigned)s->h[i]);
}

int tl_sha256_file(const char *path, char hex[65], uint64_t *size, char *msg, size_t msg_len)
{
    tl_sha256_t s;
    uint8_t buf[65536];
    size_t n;
    int bad;
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        snprintf(msg, msg_len, "%s", strerror(errno));
        return -1;
    }
    tl_sha256_init(&s);
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0)
        tl_sha256_update(&s, buf, n);
    bad = ferror(fp);
    fclose(fp);
    if (bad) {
        snprintf(msg, msg_len, "read failed");
        return -1;
    }
    *size = s.len;
    tl_sha256_hex(&s, hex);
    return 0;
}

/* ------------------------------------------------------------------------ */
/* The block                                                                */
/* ------------------------------------------------------------------------ */

static void put_input(FILE *fp, const char *role, const char *path, int read_here)
{
    char hex[65], why[128];
    uint64_t size = 0;
    fprintf(fp, "<tr><td class=\"l\">%s</td><td class=\"l\"><code>", role);
    tl_report_put_html(fp, path);
    fprintf(fp, "</code></td>");
    if (!read_here)
        fprintf(fp, "<td></td><td class=\"l\">(not read by this run: named in a results "
                    "file)</td></tr>\n");
    else if (tl_sha256_file(path, hex, &size, why, sizeof why) != 0)
        fprintf(fp, "<td></td><td class=\"l\">(cannot read it now: %s)</td></tr>\n", why);
    else
        fprintf(fp, "<td>%llu</td><td class=\"l\"><code>%s</code></td></tr>\n",
                (unsigned long long)size, hex);
}

/* The config's fields as "name = value" lines, and their SHA-256. */
static void config_digest(const tl_config_t *cfg, char hex[65])
{
    tl_sha256_t s;
    char line[96];
    size_t i;
    tl_sha256_init(&s);
    for (i = 0; i < tl_config_field_count; i++) {
        int n = snprintf(line, sizeof line, "%s = %lld\n", tl_config_fields[i].name,
                         (long long)tl_config_field_get(cfg, &tl_config_fields[i]));
        if (n > 0)
            tl_sha256_update(&s, line, (size_t)n < sizeof line ? (size_t)n : sizeof line - 1);
    }
    tl_sha256_hex(&s, hex);
}

static void put_date(FILE *fp)
{
    const char *sde = getenv("SOURCE_DATE_EPOCH");
    char buf[64], *end = NULL;
    struct tm tm;
    time_t t = time(NULL);
    int fixed = 0;
    if (sde && *sde) {
        long long v;
        errno = 0;
        v = strtoll(sde, &end, 10);
        if (!errno && end && *end == '\0' && v >= 0) {
            t = (time_t)v;
            fixed = 1;
        }
    }
    if (gmtime_r(&t, &tm) && strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm) > 0)
        fprintf(fp, "<tr><th class=\"l\">date</th><td class=\"l\">%s%s</td></tr>\n", buf,
                fixed ? " (SOURCE_DATE_EPOCH)" : "");
}

void tl_report_provenance(FILE *fp, const tl_eval_run_t *run)
{
    uint32_t i, j, any_config = 0;
    size_t k;
    char hex[65];
    fprintf(fp, "<h2 id=\"provenance\">What produced this report</h2>\n<table class=\"prov\">\n"
                "<tr><th class=\"l\">travlearn</th><td class=\"l\">%s</td></tr>\n",
            TL_VERSION_STRING);
    if (run->command_line) {
        fprintf(fp, "<tr><th class=\"l\">command</th><td class=\"l\"><code>");
        tl_report_put_html(fp, run->command_line);
        fprintf(fp, "</code></td></tr>\n");
    }
    put_date(fp);
    fprintf(fp, "</table>\n<h3>Inputs</h3>\n<table class=\"prov\"><tr><th class=\"l\">what</th>"
                "<th class=\"l\">file</th><th>bytes</th><th class=\"l\">SHA-256 of the file "
                "(as <code>sha256sum</code> prints it)</th></tr>\n");
    for (k = 0; run->merged_from && k < run->n_merged_from; k++)
        put_input(fp, "results file", run->merged_from[k], 1);
    for (i = 0; i < run->n_logs; i++) {
        put_input(fp, "log", run->logs[i].log_path, !run->merged);
        if (run->logs[i].gt_path[0])
            put_input(fp, "ground truth", run->logs[i].gt_path, !run->merged);
    }
    if (run->config_path)
        put_input(fp, "--config", run->config_path, 1);
    fprintf(fp, "</table>\n<h3>Config</h3>\n");
    for (i = 0; i < run->n_logs; i++)
        any_config += (uint32_t)run->logs[i].have_config;
    if (!any_config) {
        fprintf(fp, "<p class=\"note\">Results merged from files do not record the config they "
                    "were evaluated with: see the reports of the runs that made them.</p>\n");
        return;
    }
    fprintf(fp, "<p class=\"note\">Each log is evaluated with the config recorded in it%s. The "
                "config digest is the SHA-256 of its fields' <code>name = value</code> lines in "
                "the order below (the integers the core uses).</p>\n<table class=\"prov\">"
                "<tr><th class=\"l\">log</th><th class=\"l\">config digest</th></tr>\n",
            run->config_path ? ", with --config applied on top" : "");
    for (i = 0; i < run->n_logs; i++) {
        fprintf(fp, "<tr><td class=\"l\">");
        tl_report_put_html(fp, tl_report_base_name(run->logs[i].log_path));
        if (run->logs[i].have_config) {
            config_digest(&run->logs[i].config, hex);
            fprintf(fp, "</td><td class=\"l\"><code>%s</code></td></tr>\n", hex);
        } else {
            fprintf(fp, "</td><td class=\"l\">(not recorded)</td></tr>\n");
        }
    }
    fprintf(fp, "</table>\n<details><summary>every field</summary><table class=\"prov\"><tr>"
                "<th class=\"l\">field</th>");
    for (i = 0; i < run->n_logs; i++) {
        fprintf(fp, "<th>");
        tl_report_put_html(fp, tl_report_base_name(run->logs[i].log_path));
        fprintf(fp, "</th>");
    }
    fprintf(fp, "</tr>\n");
    for (k = 0; k < tl_config_field_count; k++) {
        fprintf(fp, "<tr><td class=\"l\"><code>%s</code></td>", tl_config_fields[k].name);
        for (j = 0; j < run->n_logs; j++) {
            if (run->logs[j].have_config)
                fprintf(fp, "<td>%lld</td>",
                        (long long)tl_config_field_get(&run->logs[j].config, &tl_config_fields[k]));
            else
                fprintf(fp, "<td></td>");
        }
        fprintf(fp, "</tr>\n");
    }
    fprintf(fp, "</table></details>\n");
}
