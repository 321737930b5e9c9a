/*
 * What the simulator's suites (check_sim_*.c) share: a world and a frame
 * that must build, and the scenarios in their listed order.
 */
#ifndef TL_SIM_FIXTURES_H
#define TL_SIM_FIXTURES_H

#include <stdint.h>

#include "tl_check.h"

#include "sim/sim_world.h"

static inline tl_sim_world_t *make_world(const char *scenario, uint64_t seed, uint32_t w,
                                         uint32_t h)
{
    tl_sim_world_t *wd = NULL;
    char msg[256];
    int rc = tl_sim_world_create(&wd, scenario, seed, w, h, msg, sizeof(msg));
    ck_assert_msg(rc == TL_OK, "create %s: %s", scenario, msg);
    return wd;
}

static inline void make_frame(const tl_sim_world_t *w, tl_sim_frame_t *f)
{
    char msg[256];
    int rc = tl_sim_frame_alloc(w, f, msg, sizeof(msg));
    ck_assert_msg(rc == TL_OK, "alloc: %s", msg);
}

static const char *const scenarios[] = {"fences", "barrier", "desert", "posts"};
#define N_SCENARIOS 4u

#endif
