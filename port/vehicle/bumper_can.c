/*
 * Bumper CAN frames to the core's bump events.
 *
 * A bumper controller normally reports contact levels (pressed or not) in a
 * periodic status frame; the core wants edges (a hit happened in this
 * frame). In edge mode a hit is a 0 -> 1 change of a contact bit since the
 * last bumper frame; the first frame seen only sets the levels, so a bumper
 * already pressed when the log starts is not a new hit. In event mode
 * (edge=0) the controller sends a frame per hit and every set bit counts.
 *
 * Default layout: see can.h (id 0x0B0, dlc 1, byte 0 bits 0..5, bits 6..7
 * must be 0 so that a frame of another format is not misread as hits).
 */
#include <stdlib.h>
#include <string.h>

#include "travlearn/vehicle.h"
#include "travlearn/port.h"

static const char *const tl_input_names[2][3] = {
    {"phys_left", "phys_center", "phys_right"},
    {"ir_left", "ir_center", "ir_right"},
};

void tl_bumper_layout_default(tl_bumper_layout_t *l)
{
    int k, s;
    memset(l, 0, sizeof *l);
    l->id = 0x0B0;
    l->is_extended = 0;
    l->dlc = 1;
    l->edge = 1;
    l->strict = 1;
    for (k = 0; k < 2; k++) {
        for (s = 0; s < 3; s++) {
            l->bit[k][s].used = 1;
            l->bit[k][s].byte = 0;
            l->bit[k][s].bit = (uint8_t)(k * 3 + s);
        }
    }
}

static int tl_parse_uint(const char *p, size_t n, uint32_t max, uint32_t *out)
{
    uint64_t v = 0;
    size_t i = 0;
    int base = 10;
    if (n > 2 && p[0] == '0' && (p[1] == 'x' || p[1] == 'X')) {
        base = 16;
        i = 2;
    }
    if (i >= n) {
        return TL_ERR_INPUT;
    }
    for (; i < n; i++) {
        int d;
        char c = p[i];
        if (c >= '0' && c <= '9') {
            d = c - '0';
        } else if (base == 16 && c >= 'a' && c <= 'f') {
            d = c - 'a' + 10;
        } else if (base == 16 && c >= 'A' && c <= 'F') {
            d = c - 'A' + 10;
        } else {
            return TL_ERR_INPUT;
        }
        v = v * (uint64_t)base + (uint64_t)d;
        if (v > max) {
            return TL_ERR_INPUT;
        }
    }
    *out = (uint32_t)v;
    return TL_OK;
}

int tl_bumper_layout_parse(const char *spec, tl_bumper_layout_t *l, char *msg, size_t msg_len)
{
    const char *p = spec;
    int k, s, j;
    if (spec == NULL || l == NULL) {
        return TL_ERR_NULL;
    }
    while (*p != '\0') {
        const char *end, *eq;
        size_t klen, vlen;
        const char *val;
        uint32_t v;
        int done = 0;
        while (*p == ',' || *p == ' ') {
            p++;
        }
        if (*p == '\0') {
            break;
        }
        end = p;
        while (*end != '\0' && *end != ',') {
            end++;
        }
        eq = memchr(p, '=', (size_t)(end - p));
        if (eq == NULL) {
            tl_msgf(msg, msg_len, "bumper layout: '%.*s' is not key=value", (int)(end - p),
                          p);
            return TL_ERR_INPUT;
        }
        klen = (size_t)(eq - p);
        val = eq + 1;
        vlen = (size_t)(end - val);
        if (klen == 2 && memcmp(p, "id", 2) == 0) {
            if (tl_parse_uint(val, vlen, 0x1FFFFFFFu, &v) != TL_OK) {
                tl_msgf(msg, msg_len, "bumper layout: id '%.*s' is not a CAN id", (int)vlen,
                              val);
                return TL_ERR_INPUT;
            }
            l->id = v;
            done = 1;
        } else if (klen == 3 && (memcmp(p, "ext", 3) == 0 || memcmp(p, "dlc", 3) == 0)) {
            int is_ext = memcmp(p, "ext", 3) == 0;
            if (tl_parse_uint(val, vlen, is_ext ? 1u : 8u, &v) != TL_OK) {
                tl_msgf(msg, msg_len, "bumper layout: %s must be %s", is_ext ? "ext" : "dlc",
                              is_ext ? "0 or 1" : "0..8");
                return TL_ERR_INPUT;
            }
            if (is_ext) {
                l->is_extended = (uint8_t)v;
            } else {
                l->dlc = (uint8_t)v;
            }
            done = 1;
        } else if ((klen == 4 && memcmp(p, "edge", 4) == 0) ||
                   (klen == 6 && memcmp(p, "strict", 6) == 0)) {
            int is_edge = klen == 4;
            if (tl_parse_uint(val, vlen, 1u, &v) != TL_OK) {
                tl_msgf(msg, msg_len, "bumper layout: %s must be 0 or 1",
                              is_edge ? "edge" : "strict");
                return TL_ERR_INPUT;
            }
            if (is_edge) {
                l->edge = (uint8_t)v;
            } else {
                l->strict = (uint8_t)v;
            }
            done = 1;
        }
        for (k = 0; k < 2 && !done; k++) {
            for (s = 0; s < 3 && !done; s++) {
                const char *nm = tl_input_names[k][s];
                if (strlen(nm) != klen || memcmp(nm, p, klen) != 0) {
                    continue;
                }
                done = 1;
                if (vlen == 4 && memcmp(val, "none", 4) == 0) {
                    l->bit[k][s].used = 0;
                } else if (vlen == 3 && val[0] >= '0' && val[0] <= '7' && val[1] == '.' &&
                           val[2] >= '0' && val[2] <= '7') {
                    l->bit[k][s].used = 1;
                    l->bit[k][s].byte = (uint8_t)(val[0] - '0');
                    l->bit[k][s].bit = (uint8_t)(val[2] - '0');
                } else {
                    tl_msgf(msg, msg_len, "bumper layout: %s '%.*s' must be BYTE.BIT (0..7 "
                                  "each) or none", nm, (int)vlen, val);
                    return TL_ERR_INPUT;
                }
            }
        }
        if (!done) {
            tl_msgf(msg, msg_len, "bumper layout: unknown key '%.*s' (id, ext, dlc, edge, "
                          "strict, phys_left, phys_center, phys_right, ir_left, ir_center, "
                          "ir_right)",
                          (int)klen, p);
            return TL_ERR_INPUT;
        }
        p = end;
    }
    if (!l->is_extended && l->id > 0x7FFu) {
        tl_msgf(msg, msg_len,
                      "bumper layout: id 0x%X needs ext=1 (standard ids end at 0x7FF)",
                      (unsigned)l->id);
        return TL_ERR_INPUT;
    }
    /* Every input within dlc, no two on the same bit. */
    for (k = 0; k < 6; k++) {
        const tl_can_bit_t *a = &l->bit[k / 3][k % 3];
        if (!a->used) {
            continue;
        }
        if (a->byte >= l->dlc) {
            tl_msgf(msg, msg_len, "bumper layout: %s is in byte %u but dlc is %u",
                          tl_input_names[k / 3][k % 3], (unsigned)a->byte, (unsigned)l->dlc);
            return TL_ERR_INPUT;
        }
        for (j = 0; j < k; j++) {
            const tl_can_bit_t *b = &l->bit[j / 3][j % 3];
            if (b->used && b->byte == a->byte && b->bit == a->bit) {
                tl_msgf(msg, msg_len, "bumper layout: %s and %s share bit %u.%u",
                              tl_input_names[j / 3][j % 3], tl_input_names[k / 3][k % 3],
                              (unsigned)a->byte, (unsigned)a->bit);
                return TL_ERR_INPUT;
            }
        }
    }
    return TL_OK;
}

int tl_bumper_can_map(const tl_bumper_layout_t *l, tl_bumper_state_t *st,
                      const tl_can_frame_t *f, tl_bump_t *bumps, uint32_t *n_bumps, char *msg,
                      size_t msg_len)
{
    int k, s;
    uint8_t used_mask[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    if (l == NULL || st == NULL || f == NULL || bumps == NULL || n_bumps == NULL) {
        return TL_ERR_NULL;
    }
    *n_bumps = 0;
    if (f->is_error) {
        tl_msgf(msg, msg_len, "CAN error frame (class 0x%X) ignored", (unsigned)f->id);
        return 1;
    }
    if (f->id != l->id || (f->is_extended != 0) != (l->is_extended != 0)) {
        tl_msgf(msg, msg_len, "CAN frame with unknown id 0x%X%s ignored (the bumper frame is "
                      "0x%X%s)", (unsigned)f->id, f->is_extended ? " (extended)" : "",
                      (unsigned)l->id, l->is_extended ? " (extended)" : "");
        return 1;
    }
    if (f->is_rtr) {
        tl_msgf(msg, msg_len, "remote request for the bumper frame 0x%X ignored",
                      (unsigned)f->id);
        return 1;
    }
    if (f->dlc != l->dlc) {
        tl_msgf(msg, msg_len,
                      "bumper CAN frame 0x%X has %u data bytes, the layout expects %u",
                      (unsigned)f->id, (unsigned)f->dlc, (unsigned)l->dlc);
        return TL_ERR_INPUT;
    }
    for (k = 0; k < 2; k++) {
        for (s = 0; s < 3; s++) {
            const tl_can_bit_t *b = &l->bit[k][s];
            if (b->used) {
                used_mask[b->byte] = (uint8_t)(used_mask[b->byte] | (1u << b->bit));
            }
        }
    }
    if (l->strict) {
        int i;
        for (i = 0; i < l->dlc && i < 8; i++) {
            if ((f->data[i] & (uint8_t)~used_mask[i]) != 0) {
                tl_msgf(msg, msg_len, "bumper CAN frame 0x%X sets bits that are no input "
                              "(byte %d = 0x%02X): not the layout configured (strict=0 "
                              "allows other bits)", (unsigned)f->id, i,
                              (unsigned)f->data[i]);
                return TL_ERR_INPUT;
            }
        }
    }
    for (k = 0; k < 2; k++) {
        for (s = 0; s < 3; s++) {
            const tl_can_bit_t *b = &l->bit[k][s];
            uint8_t on, was;
            if (!b->used) {
                continue;
            }
            on = (uint8_t)((f->data[b->byte] >> b->bit) & 1u);
            was = (uint8_t)(st->level[k][s] & 1u);
            if (on && (!l->edge || (st->seen && !was))) {
                tl_bump_t *e = &bumps[(*n_bumps)++];
                memset(e, 0, sizeof *e);
                e->kind = (uint8_t)k;
                e->side = (uint8_t)s;
            }
            st->level[k][s] = on;
        }
    }
    st->seen = 1;
    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    return TL_OK;
}
