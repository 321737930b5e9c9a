/* The "travlearn" metadata record at the start of every log: versions,
 * the start model set's size, count and CRC (if the run started from one),
 * compiled-in capacities and every config field, as decimal strings. */
#include "log_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/config_file.h"

const tl_log_capacity_t tl_log_capacities[] = {
    {"TL_MAP_SIZE", TL_MAP_SIZE},
    {"TL_CELL_MM", TL_CELL_MM},
    {"TL_MAX_MODELS", TL_MAX_MODELS},
    {"TL_MAX_IMAGE_W", TL_MAX_IMAGE_W},
    {"TL_MAX_IMAGE_H", TL_MAX_IMAGE_H},
    {"TL_MIN_WINDOW", TL_MIN_WINDOW},
    {"TL_MAX_WINDOW", TL_MAX_WINDOW},
    {"TL_PROJ_SAMPLES", TL_PROJ_SAMPLES},
};
const size_t tl_log_capacity_count = sizeof tl_log_capacities / sizeof tl_log_capacities[0];

/* Any QoS is fine for a recording; this is what a default publisher offers. */
const char tl_log_qos_yaml[] =
    "- history: keep_last\n"
    "  depth: 10\n"
    "  reliability: reliable\n"
    "  durability: volatile\n"
    "  deadline:\n"
    "    sec: 0\n"
    "    nsec: 0\n"
    "  lifespan:\n"
    "    sec: 0\n"
    "    nsec: 0\n"
    "  liveliness: automatic\n"
    "  liveliness_lease_duration:\n"
    "    sec: 0\n"
    "    nsec: 0\n"
    "  avoid_ros_namespace_conventions: false";

#define KEY_MAX 48
#define VALUE_MAX 24

int tl_log_meta_build(tl_log_meta_kv_t *m, const tl_config_t *cfg, const tl_log_meta_t *meta,
                      const char *kind, char *msg, size_t msg_len)
{
    size_t n = 9 + tl_log_capacity_count + tl_config_field_count, i, at = 0;
    const char *source = meta ? meta->source : NULL;
    tl_models_info_t start;
    char *s;
    memset(m, 0, sizeof *m);
    if (meta && meta->start_models) {
        int rc = tl_models_check(NULL, meta->start_models, meta->start_models_len, &start);
        if (rc != TL_OK) {
            tl_models_explain(rc, &start, "the start model set", msg, msg_len);
            return TL_ERR_INPUT;
        }
    }
    m->kv = (tl_mcap_kv_t *)calloc(n, sizeof *m->kv);
    m->strings = (char *)malloc(n * (KEY_MAX + VALUE_MAX));
    if (!m->kv || !m->strings) {
        tl_log_meta_free(m);
        return TL_ERR_NOMEM;
    }
    s = m->strings;
    m->kv[at].key = TL_META_KEY_LIBRARY_VERSION;
    m->kv[at++].value = TL_VERSION_STRING;
    snprintf(s, VALUE_MAX, "%d", TL_LOG_FORMAT_VERSION);
    m->kv[at].key = TL_META_KEY_FORMAT_VERSION;
    m->kv[at++].value = s;
    s += VALUE_MAX;
    m->kv[at].key = TL_META_KEY_KIND;
    m->kv[at++].value = kind ? kind : TL_META_KIND_INPUT;
    m->kv[at].key = TL_META_KEY_SOURCE;
    m->kv[at++].value = source ? source : "";
    if (meta && meta->start_models) {
        snprintf(s, VALUE_MAX, "%lu", (unsigned long)meta->start_models_len);
        m->kv[at].key = TL_META_KEY_START_BYTES;
        m->kv[at++].value = s;
        s += VALUE_MAX;
        snprintf(s, VALUE_MAX, "%lu", (unsigned long)start.n_models);
        m->kv[at].key = TL_META_KEY_START_COUNT;
        m->kv[at++].value = s;
        s += VALUE_MAX;
        snprintf(s, VALUE_MAX, "%08lx", (unsigned long)start.crc_stored);
        m->kv[at].key = TL_META_KEY_START_CRC;
        m->kv[at++].value = s;
        s += VALUE_MAX;
        m->kv[at].key = TL_META_KEY_START_SOURCE;
        m->kv[at++].value = meta->start_models_source ? meta->start_models_source : "";
    }
    for (i = 0; i < tl_log_capacity_count; i++) {
        snprintf(s, VALUE_MAX, "%lld", (long long)tl_log_capacities[i].value);
        m->kv[at].key = tl_log_capacities[i].name;
        m->kv[at++].value = s;
        s += VALUE_MAX;
    }
    for (i = 0; i < tl_config_field_count; i++) {
        char *key = s, *value = s + KEY_MAX;
        snprintf(key, KEY_MAX, "%s%s", TL_META_CONFIG_PREFIX, tl_config_fields[i].name);
        snprintf(value, VALUE_MAX, "%lld",
                 (long long)tl_config_field_get(cfg, &tl_config_fields[i]));
        m->kv[at].key = key;
        m->kv[at++].value = value;
        s += KEY_MAX + VALUE_MAX;
    }
    m->n = at;
    tl_log_meta_seal(m);
    return TL_OK;
}

/* CRC-32 of "key=value\n" for every pair but the CRC itself, in order. */
uint32_t tl_log_meta_crc(const char *const *keys, const char *const *values, size_t n)
{
    uint32_t crc = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        if (strcmp(keys[i], TL_META_KEY_CRC) == 0)
            continue;
        crc = tl_crc32(crc, keys[i], strlen(keys[i]));
        crc = tl_crc32(crc, "=", 1);
        crc = tl_crc32(crc, values[i], strlen(values[i]));
        crc = tl_crc32(crc, "\n", 1);
    }
    return crc;
}

void tl_log_meta_seal(tl_log_meta_kv_t *m)
{
    const char *keys[128], *values[128];
    size_t i, n = 0;
    for (i = 0; i < m->n && n < 128; i++) {
        if (strcmp(m->kv[i].key, TL_META_KEY_CRC) == 0)
            continue;
        keys[n] = m->kv[i].key;
        values[n] = m->kv[i].value;
        n++;
    }
    snprintf(m->crc_text, sizeof m->crc_text, "%08lx",
             (unsigned long)tl_log_meta_crc(keys, values, n));
    for (i = 0; i < m->n; i++) {
        if (strcmp(m->kv[i].key, TL_META_KEY_CRC) == 0) {
            m->kv[i].value = m->crc_text;
            return;
        }
    }
    m->kv[m->n].key = TL_META_KEY_CRC;
    m->kv[m->n].value = m->crc_text;
    m->n++;
}

void tl_log_meta_free(tl_log_meta_kv_t *m)
{
    free(m->kv);
    free(m->strings);
    memset(m, 0, sizeof *m);
}
