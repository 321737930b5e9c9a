/*
 * The log reader's metadata: the "travlearn" record as read (its pairs, CRC,
 * kind, format version and the config it carries), the start model set it
 * announces (and the Attachment holding it), and what the reader answers
 * from them (tl_log_meta_*, tl_log_config*, tl_log_check_capacities,
 * tl_log_start_models).
 * log_read.c hands it the record; it uses log_read_state.c.
 */
#include "log_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/config_file.h"

static int parse_i64(const char *s, int64_t *v)
{
    int neg = 0;
    int64_t x = 0;
    if (*s == '-')
        neg = 1, s++;
    if (*s < '0' || *s > '9')
        return -1;
    for (; *s >= '0' && *s <= '9'; s++) {
        if (x > (INT64_MAX - 9) / 10)
            return -1;
        x = x * 10 + (*s - '0');
    }
    if (*s)
        return -1;
    *v = neg ? -x : x;
    return 0;
}

int tl_reader_take_meta(tl_log_reader_t *r, const tl_mcap_metadata_t *m, uint64_t offset)
{
    tl_mcap_str_t k, v;
    uint32_t cur = 0, n = 0, i;
    size_t plen = strlen(TL_META_CONFIG_PREFIX);
    const char *ver;
    int64_t x;

    while (tl_mcap_strmap_next(&m->metadata, &cur, &k, &v))
        n++;
    r->meta_key = (char **)calloc(n ? n : 1, sizeof(char *));
    r->meta_value = (char **)calloc(n ? n : 1, sizeof(char *));
    if (!r->meta_key || !r->meta_value)
        return tl_reader_set_msg(r, TL_ERR_NOMEM, "out of memory for the log metadata");
    cur = 0;
    while (r->n_meta < n && tl_mcap_strmap_next(&m->metadata, &cur, &k, &v)) {
        r->meta_key[r->n_meta] = tl_reader_dup_str(k);
        r->meta_value[r->n_meta] = tl_reader_dup_str(v);
        if (!r->meta_key[r->n_meta] || !r->meta_value[r->n_meta]) {
            free(r->meta_key[r->n_meta]);
            free(r->meta_value[r->n_meta]);
            return tl_reader_set_msg(r, TL_ERR_NOMEM, "out of memory for the log metadata");
        }
        r->n_meta++;
    }
    r->have_meta = 1;

    {
        const char *stored = tl_log_meta_get(r, TL_META_KEY_CRC);
        char want[12];
        snprintf(want, sizeof want, "%08lx",
                 (unsigned long)tl_log_meta_crc((const char *const *)r->meta_key,
                                                (const char *const *)r->meta_value, r->n_meta));
        if (!stored || strcmp(stored, want) != 0) {
            char what[200];
            int skip = r->opts.on_corrupt == TL_LOG_ON_CORRUPT_SKIP;
            r->meta_damaged = 1;
            snprintf(what, sizeof what, "the '%s' metadata is damaged (%s %.12s, computed %s)",
                     TL_LOG_META_NAME, TL_META_KEY_CRC, stored ? stored : "missing", want);
            tl_reader_report_damage(r, TL_ERR_CORRUPT, offset, 0, skip, what);
            if (!skip)
                return tl_reader_set_msg(r, TL_ERR_CORRUPT, "%s", r->damage_msg);
        }
    }
    {
        const char *kind = tl_log_meta_get(r, TL_META_KEY_KIND);
        r->kind_input = !kind || strcmp(kind, TL_META_KIND_INPUT) == 0;
    }

    /* A start model set: its announcement. The attachment follows. */
    {
        const char *b = tl_log_meta_get(r, TL_META_KEY_START_BYTES);
        const char *c = tl_log_meta_get(r, TL_META_KEY_START_COUNT);
        const char *crc = tl_log_meta_get(r, TL_META_KEY_START_CRC);
        if (b || c || crc) {
            int64_t nb = -1, nc = -1;
            char *end = NULL;
            unsigned long crc_v = crc ? strtoul(crc, &end, 16) : 0;
            r->start_expected = 1;
            if (!b || !c || !crc || parse_i64(b, &nb) != 0 || parse_i64(c, &nc) != 0 || nb < 0 ||
                nc < 0 || nc > 65535 || !end || *end || strlen(crc) != 8) {
                snprintf(r->start_msg, sizeof r->start_msg,
                         "the log's metadata announces a start model set but its "
                         "start_models.bytes/count/crc are missing or malformed");
            } else {
                r->start_pending = 1;
                r->start_bytes = (uint64_t)nb;
                r->start_count = (uint32_t)nc;
                r->start_crc = (uint32_t)crc_v;
                snprintf(r->start_msg, sizeof r->start_msg,
                         "the start model set the metadata announces (%s models, %s bytes, CRC "
                         "%.8s) is missing from the log",
                         c, b, crc);
            }
        }
    }

    ver = tl_log_meta_get(r, TL_META_KEY_FORMAT_VERSION);
    if (!ver || parse_i64(ver, &x) != 0)
        return tl_reader_set_msg(r, TL_ERR_FORMAT, "the log metadata has no valid '%s'",
                                 TL_META_KEY_FORMAT_VERSION);
    if (x < 1 || x > TL_LOG_FORMAT_VERSION)
        return tl_reader_set_msg(r, TL_ERR_UNSUPPORTED,
                                 "log format version %s, this build reads versions 1 to %d", ver,
                                 TL_LOG_FORMAT_VERSION);
    r->store.format_version = x < TL_LOG_FORMAT_VERSION ? (int)x : 0;

    /* The config: every field must be there, nothing else may be. */
    memset(&r->cfg, 0, sizeof r->cfg);
    r->cfg_rc = TL_OK;
    for (i = 0; i < tl_config_field_count && r->cfg_rc == TL_OK; i++) {
        char key[96];
        const char *val;
        int64_t absent;
        snprintf(key, sizeof key, "%s%s", TL_META_CONFIG_PREFIX, tl_config_fields[i].name);
        val = tl_log_meta_get(r, key);
        if (!val && tl_config_field_absent(&tl_config_fields[i], &absent)) {
            (void)tl_config_field_set(&r->cfg, &tl_config_fields[i], absent);
        } else if (!val) {
            r->cfg_rc = TL_ERR_FORMAT;
            snprintf(r->cfg_msg, sizeof r->cfg_msg, "the log's config lacks field '%s'",
                     tl_config_fields[i].name);
        } else if (tl_config_field_parse(&r->cfg, &tl_config_fields[i], val) != TL_OK) {
            r->cfg_rc = TL_ERR_FORMAT;
            snprintf(r->cfg_msg, sizeof r->cfg_msg,
                     "the log's config field '%s' has a bad value '%.40s'",
                     tl_config_fields[i].name, val);
        }
    }
    for (i = 0; i < r->n_meta && r->cfg_rc == TL_OK; i++) {
        if (strncmp(r->meta_key[i], TL_META_CONFIG_PREFIX, plen) == 0 &&
            !tl_config_field_find(r->meta_key[i] + plen)) {
            r->cfg_rc = TL_ERR_FORMAT;
            snprintf(r->cfg_msg, sizeof r->cfg_msg,
                     "the log's config has field '%.60s', unknown to this build",
                     r->meta_key[i] + plen);
        }
    }
    if (r->meta_damaged) {
        r->cfg_rc = TL_ERR_CORRUPT;
        snprintf(r->cfg_msg, sizeof r->cfg_msg,
                 "the log's metadata is damaged (CRC mismatch): its config cannot be trusted");
    }
    if (r->cfg_rc == TL_OK) {
        const char *field = NULL;
        if (tl_config_check(&r->cfg, &field) != TL_OK) {
            r->cfg_rc = TL_ERR_CONFIG;
            snprintf(r->cfg_msg, sizeof r->cfg_msg, "the log's config is invalid in field '%s'",
                     field ? field : "?");
        }
    }
    return TL_OK;
}

int tl_reader_take_attachment(tl_log_reader_t *r, const tl_mcap_attachment_t *a, uint64_t offset)
{
    tl_models_info_t info;
    char why[200];
    int rc;
    if (!tl_mcap_str_eq(a->name, TL_LOG_START_MODELS_NAME))
        return TL_OK; /* someone else's attachment */
    if (!r->start_pending) {
        if (!r->start_expected || r->start_models)
            tl_reader_report_damage(r, TL_ERR_CORRUPT, offset, 0, 1,
                                    "a start model set the metadata does not announce (ignored)");
        return TL_OK;
    }
    r->start_pending = 0;
    rc = tl_models_check(NULL, a->data.data, (size_t)a->data.len, &info);
    if (rc != TL_OK) {
        tl_models_explain(rc, &info, "the log's start model set", why, sizeof why);
    } else if (a->data.len != r->start_bytes || info.n_models != r->start_count ||
               info.crc_stored != r->start_crc) {
        snprintf(why, sizeof why,
                 "the log's start model set (%lu models, %llu bytes, CRC %08lx) is not the one "
                 "its metadata announces (%lu models, %llu bytes, CRC %08lx)",
                 (unsigned long)info.n_models, (unsigned long long)a->data.len,
                 (unsigned long)info.crc_stored, (unsigned long)r->start_count,
                 (unsigned long long)r->start_bytes, (unsigned long)r->start_crc);
        rc = TL_ERR_CORRUPT;
    }
    if (rc != TL_OK) {
        snprintf(r->start_msg, sizeof r->start_msg, "%s", why);
        tl_reader_report_damage(r, TL_ERR_CORRUPT, offset, 0, 1, why);
        return TL_OK;
    }
    r->start_models = (uint8_t *)malloc((size_t)a->data.len);
    if (!r->start_models)
        return tl_reader_set_msg(r, TL_ERR_NOMEM, "out of memory for the start model set");
    memcpy(r->start_models, a->data.data, (size_t)a->data.len);
    r->start_len = (size_t)a->data.len;
    r->start_msg[0] = '\0';
    return TL_OK;
}

void tl_reader_start_models_lost(tl_log_reader_t *r, uint64_t offset)
{
    r->start_pending = 0;
    tl_reader_report_damage(r, TL_ERR_CORRUPT, offset, 0, 1, r->start_msg);
}

int tl_log_start_models(const tl_log_reader_t *r, const uint8_t **data, size_t *len, char *msg,
                        size_t msg_len)
{
    if (data)
        *data = NULL;
    if (len)
        *len = 0;
    if (!r)
        return TL_ERR_NULL;
    if (r->start_models) {
        if (data)
            *data = r->start_models;
        if (len)
            *len = r->start_len;
    } else if (r->start_expected) {
        tl_msgf(msg, msg_len, "%s", r->start_msg);
        return TL_ERR_CORRUPT;
    }
    tl_msgf(msg, msg_len, "%s", "");
    return TL_OK;
}

const char *tl_log_meta_get(const tl_log_reader_t *r, const char *key)
{
    uint32_t i;
    if (!r || !key)
        return NULL;
    for (i = 0; i < r->n_meta; i++)
        if (strcmp(r->meta_key[i], key) == 0)
            return r->meta_value[i];
    return NULL;
}

uint32_t tl_log_meta_count(const tl_log_reader_t *r) { return r ? r->n_meta : 0; }

int tl_log_meta_at(const tl_log_reader_t *r, uint32_t i, const char **key, const char **value)
{
    if (!r || i >= r->n_meta)
        return TL_ERR_INPUT;
    if (key)
        *key = r->meta_key[i];
    if (value)
        *value = r->meta_value[i];
    return TL_OK;
}

const tl_config_t *tl_log_config(const tl_log_reader_t *r) { return r ? &r->cfg : NULL; }

int tl_log_config_check(const tl_log_reader_t *r, char *msg, size_t msg_len)
{
    if (!r)
        return TL_ERR_NULL;
    if (r->cfg_rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s", r->cfg_msg);
        return TL_ERR_CONFIG;
    }
    tl_msgf(msg, msg_len, "%s", "");
    return TL_OK;
}

int tl_log_check_capacities(const tl_log_reader_t *r, char *msg, size_t msg_len)
{
    char buf[1024];
    size_t at = 0, i;
    int differ = 0;
    if (!r)
        return TL_ERR_NULL;
    if (r->meta_damaged) {
        tl_msgf(msg, msg_len,
                    "the log's metadata is damaged (CRC mismatch): its capacities are unknown");
        return TL_ERR_CAPACITY;
    }
    buf[0] = '\0';
    for (i = 0; i < tl_log_capacity_count; i++) {
        const tl_log_capacity_t *c = &tl_log_capacities[i];
        const char *v = tl_log_meta_get(r, c->name);
        int64_t x;
        int n;
        if (v && parse_i64(v, &x) == 0 && x == c->value)
            continue;
        if (v)
            n = snprintf(buf + at, sizeof buf - at, "%s%s is %.24s in the log, %lld in this build",
                         differ ? "; " : "", c->name, v, (long long)c->value);
        else
            n = snprintf(buf + at, sizeof buf - at, "%s%s is missing from the log (%lld in this build)",
                         differ ? "; " : "", c->name, (long long)c->value);
        differ++;
        if (n > 0)
            at += (size_t)n < sizeof buf - at ? (size_t)n : sizeof buf - at - 1;
    }
    if (differ) {
        tl_msgf(msg, msg_len, "log capacities differ from this build: %s", buf);
        return TL_ERR_CAPACITY;
    }
    tl_msgf(msg, msg_len, "%s", "");
    return TL_OK;
}
