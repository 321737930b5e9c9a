/*
 * MCAP reader (port/mcap/mcap_read*.c) on cut and damaged copies of the
 * sample: truncation at every byte, damaged bytes and bursts (STOP and
 * SKIP), a damaged summary and trailing magic.
 */
#define _POSIX_C_SOURCE 200809L

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/mcap.h"

#include "mcap_fixture.h"

START_TEST(test_truncate_every_offset)
{
    sample_t s;
    make_sample(&s, 1, "cut.mcap");
    check_truncations(&s, 17);
    sample_free(&s);
}
END_TEST

START_TEST(test_truncate_unfinished_every_offset)
{
    sample_t s;
    make_sample(&s, 0, "cut0.mcap");
    check_truncations(&s, 0);
    sample_free(&s);
}
END_TEST

START_TEST(test_flip_bytes_complete)
{
    sample_t s;
    make_sample(&s, 1, "flip.mcap");
    check_damage(&s, 0x9E3779B97F4A7C15ull, 3000, 1);
    sample_free(&s);
}
END_TEST

START_TEST(test_flip_bytes_unfinished)
{
    sample_t s;
    make_sample(&s, 0, "flip0.mcap");
    check_damage(&s, 0xD1B54A32D192ED03ull, 3000, 1);
    sample_free(&s);
}
END_TEST

START_TEST(test_damage_bursts)
{
    sample_t s;
    make_sample(&s, 1, "burst.mcap");
    check_damage(&s, 0x243F6A8885A308D3ull, 1000, 64);
    sample_free(&s);
    make_sample(&s, 0, "burst0.mcap");
    check_damage(&s, 0x13198A2E03707344ull, 1000, 64);
    sample_free(&s);
}
END_TEST

/* STOP: the first damaged chunk is a fatal error naming it. */
START_TEST(test_stop_on_damage)
{
    sample_t s;
    readout_t o;
    int keep[MAX_CHUNKS] = {1, 1, 0, 0, 0, 0};
    char expect[64];
    make_sample(&s, 1, "stop.mcap");
    s.buf[s.chunk_end[2] - 3] ^= 0x01;    /* a payload byte of chunk 2 */
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_ERR_CORRUPT);
    ck_assert_uint_eq(o.final_off, s.chunk_off[2]);
    snprintf(expect, sizeof expect, "chunk at byte %llu: CRC mismatch",
             (unsigned long long)s.chunk_off[2]);
    ck_assert_msg(strstr(o.final_msg, expect) != NULL, "%s", o.final_msg);
    expect_chunks(&s, &o, keep, "stop");
    ck_assert_uint_eq(o.stats.damaged_chunks, 1);

    /* SKIP: reported, then the rest */
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_SKIP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_END);
    ck_assert_uint_ge(o.n_events, 1);
    ck_assert_int_eq(o.ev_code[0], TL_MCAP_ERR_CORRUPT);
    ck_assert_uint_eq(o.ev_off[0], s.chunk_off[2]);
    ck_assert(strstr(o.ev_msg[0], expect) != NULL);
    keep[3] = keep[4] = keep[5] = 1;
    expect_chunks(&s, &o, keep, "skip");
    sample_free(&s);
}
END_TEST

/* STOP also stops at a damaged summary and at a damaged trailing magic. */
START_TEST(test_stop_at_tail)
{
    sample_t s;
    readout_t o;
    int keep[MAX_CHUNKS] = {1, 1, 1, 1, 1, 1};
    make_sample(&s, 1, "tail.mcap");
    s.buf[s.size - 8 - 29 - 5] ^= 0x40;    /* a summary offset's group_length */
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_ERR_CORRUPT);
    ck_assert_uint_eq(o.final_off, s.size - 8 - 29);
    ck_assert_msg(strstr(o.final_msg, "summary CRC mismatch") != NULL, "%s", o.final_msg);
    expect_chunks(&s, &o, keep, "summary damaged");
    s.buf[s.size - 8 - 29 - 5] ^= 0x40;
    s.buf[s.size - 1] ^= 0x01;              /* the trailing magic */
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_STOP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_ERR_CORRUPT);
    ck_assert_msg(strstr(o.final_msg, "bad trailing magic") != NULL, "%s", o.final_msg);
    read_all_mem(s.buf, s.size, TL_MCAP_ON_DAMAGE_SKIP, &o);
    ck_assert_int_eq(o.final_rc, TL_MCAP_END);
    ck_assert_uint_eq(o.n_events, 1);
    expect_chunks(&s, &o, keep, "magic damaged");
    sample_free(&s);
}
END_TEST


int main(void)
{
    Suite *s = suite_create("mcap_damage");
    TCase *tc;
    tc = mcap_tcase(s, "basic");
    tcase_add_test(tc, test_stop_at_tail);
    tc = mcap_tcase(s, "truncate");
    tcase_add_test(tc, test_truncate_every_offset);
    tcase_add_test(tc, test_truncate_unfinished_every_offset);
    tc = mcap_tcase(s, "damage");
    tcase_add_test(tc, test_stop_on_damage);
    tcase_add_test(tc, test_flip_bytes_complete);
    tcase_add_test(tc, test_flip_bytes_unfinished);
    tcase_add_test(tc, test_damage_bursts);
    return mcap_run(s);
}
