/*
 * The bumper CAN layout as a DBC file (port/vehicle/bumper.dbc) against the
 * decoder (bumper_can.c): the message id and length, each signal's bit is
 * the default layout's, a frame with one signal set gives exactly that bump,
 * and the reserved bits are refused.
 */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/vehicle.h"
#include "tl_check.h"

typedef struct {
    const char *name;
    int kind, side;             /* -1: reserved */
} sig_t_;

static const sig_t_ sigs[] = {{"PhysLeft", TL_BUMP_PHYSICAL, TL_SIDE_LEFT},
                              {"PhysCenter", TL_BUMP_PHYSICAL, TL_SIDE_CENTER},
                              {"PhysRight", TL_BUMP_PHYSICAL, TL_SIDE_RIGHT},
                              {"IrLeft", TL_BUMP_IR, TL_SIDE_LEFT},
                              {"IrCenter", TL_BUMP_IR, TL_SIDE_CENTER},
                              {"IrRight", TL_BUMP_IR, TL_SIDE_RIGHT},
                              {"Reserved", -1, -1}};

START_TEST(dbc_matches_the_default_layout)
{
    char path[512], line[512];
    const char *src = getenv("TL_SOURCE_DIR");
    tl_bumper_layout_t l;
    FILE *f;
    unsigned id = 0, dlc = 0, found = 0, i;
    tl_bumper_layout_default(&l);
    snprintf(path, sizeof path, "%s/port/vehicle/bumper.dbc", src ? src : ".");
    f = fopen(path, "r");
    ck_assert_msg(f != NULL, "cannot open %s", path);
    while (fgets(line, sizeof line, f)) {
        char name[64], sign;
        unsigned start, len, order;
        if (sscanf(line, "BO_ %u %*[^:]: %u", &id, &dlc) == 2)
            continue;
        if (sscanf(line, " SG_ %63s : %u|%u@%u%c", name, &start, &len, &order, &sign) != 5)
            continue;
        ck_assert_uint_eq(order, 1); /* Intel (little-endian) bit numbering */
        ck_assert_int_eq(sign, '+');
        for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
            if (strcmp(name, sigs[i].name) != 0)
                continue;
            found |= 1u << i;
            if (sigs[i].kind < 0) {
                ck_assert_uint_eq(start, 6);
                ck_assert_uint_eq(len, 2);
                ck_assert(l.strict);
            } else {
                const tl_can_bit_t *b = &l.bit[sigs[i].kind][sigs[i].side];
                ck_assert_uint_eq(len, 1);
                ck_assert(b->used);
                ck_assert_uint_eq(start / 8u, b->byte);
                ck_assert_uint_eq(start % 8u, b->bit);
            }
        }
    }
    fclose(f);
    ck_assert_uint_eq(found, (1u << (sizeof sigs / sizeof sigs[0])) - 1u);
    ck_assert_uint_eq(id, l.id);
    ck_assert(!l.is_extended);
    ck_assert_uint_eq(dlc, l.dlc);
}
END_TEST

/* Each signal alone, after a frame of zeros, is exactly its bump. */
START_TEST(each_dbc_signal_decodes_to_its_bump)
{
    tl_bumper_layout_t l;
    tl_bumper_state_t st;
    tl_can_frame_t f;
    tl_bump_t b[TL_BUMPS_PER_FRAME_MAX];
    uint32_t n;
    char msg[200];
    unsigned i;
    tl_bumper_layout_default(&l);
    for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        memset(&st, 0, sizeof st);
        memset(&f, 0, sizeof f);
        f.id = 176;
        f.dlc = 1;
        ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_OK);
        ck_assert_uint_eq(n, 0);
        f.data[0] = (uint8_t)(sigs[i].kind < 0 ? 0xC0u : 1u << i);
        n = 99;
        if (sigs[i].kind < 0) {
            ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_ERR_INPUT);
            continue;
        }
        ck_assert_int_eq(tl_bumper_can_map(&l, &st, &f, b, &n, msg, sizeof msg), TL_OK);
        ck_assert_uint_eq(n, 1);
        ck_assert_int_eq(b[0].kind, sigs[i].kind);
        ck_assert_int_eq(b[0].side, sigs[i].side);
    }
}
END_TEST

TL_SUITE("bumper_dbc", dbc_matches_the_default_layout, each_dbc_signal_decodes_to_its_bump)
