/* Same input bits, same output bits: the scenario against golden digests,
 * and two runs against each other. */
#include "tl_check.h"
#include "tl_golden.h"
#include "tl_scenario.h"

static tl_output_t out;
static tl_scn_buffers_t buf;

START_TEST(test_golden_digests)
{
    tl_state_t *st = malloc(sizeof(*st));
    uint64_t s = 0, o = 0;
    ck_assert_int_eq(tl_scn_run(st, &out, &buf, TL_SCN_FRAMES, &s, &o), TL_OK);
    ck_assert_msg(s == TL_GOLDEN_STATE_DIGEST, "state digest %016llx", (unsigned long long)s);
    ck_assert_msg(o == TL_GOLDEN_OUTPUTS_DIGEST, "outputs digest %016llx", (unsigned long long)o);
    free(st);
}
END_TEST

START_TEST(test_two_runs_equal)
{
    tl_state_t *a = malloc(sizeof(*a)), *b = malloc(sizeof(*b));
    uint64_t sa, oa, sb, ob;
    ck_assert_int_eq(tl_scn_run(a, &out, &buf, 10, &sa, &oa), TL_OK);
    ck_assert_int_eq(tl_scn_run(b, &out, &buf, 10, &sb, &ob), TL_OK);
    ck_assert(sa == sb && oa == ob);
    /* and the digest sees a one-count change */
    b->models[0].n_ground++;
    ck_assert(tl_state_digest(a) != tl_state_digest(b));
    free(a);
    free(b);
}
END_TEST

TL_SUITE("determinism", test_golden_digests, test_two_runs_equal)
