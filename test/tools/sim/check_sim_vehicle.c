/*
 * The simulated vehicle: bumper events and the bumper CAN frame, the GPS/INS
 * error of the recorded pose, and the core taking the frames as they are.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sim_fixtures.h"

/* ---- vehicle -------------------------------------------------------------- */

/* The frames of the README's runs (scripts/measure_figures.sh): both fences
 * of `fences` and the barrier of `barrier` are bumped within them. */
#define README_FRAMES 300u

/* The route meets the obstacles it should: the fences scenario bumps both
 * fences head-on (all three thirds of the bumper, IR first), the others
 * their barrier, bush or post (fences and barrier within the README's
 * runs). Bump events
 * are exactly the rising edges of the contact levels the bumper CAN frame
 * carries. */
START_TEST(test_bumps)
{
    const uint32_t want_phys[N_SCENARIOS] = {2, 1, 1, 1};
    size_t s;
    for (s = 0; s < N_SCENARIOS; s++) {
        tl_sim_world_t *w = make_world(scenarios[s], 11, 64, 48);
        tl_sim_frame_t f;
        uint32_t n = tl_sim_world_route_frames(w), k, phys = 0, ir = 0, first_ir = 0, first_phys = 0;
        uint32_t last_phys = 0;
        uint8_t prev = 0;
        make_frame(w, &f);
        for (k = 0; k < n; k++) {
            tl_can_frame_t can;
            uint8_t rising;
            uint32_t i, bits = 0;
            ck_assert_int_eq(tl_sim_render(w, k, &f), TL_OK);
            tl_sim_bumper_can(&f, &can);
            ck_assert_uint_eq(can.id, TL_SIM_BUMPER_CAN_ID);
            ck_assert_uint_eq(can.dlc, 1u);
            ck_assert_uint_eq(can.data[0], f.bumper_levels);
            ck_assert(can.t_ns == f.t_ns);
            ck_assert_uint_eq(f.bumper_levels & 0xC0u, 0u);
            rising = (uint8_t)(f.bumper_levels & ~prev);
            for (i = 0; i < f.n_bumps; i++) {
                ck_assert_uint_le(f.bumps[i].kind, TL_BUMP_IR);
                ck_assert_uint_le(f.bumps[i].side, TL_SIDE_RIGHT);
                bits |= 1u << (f.bumps[i].kind * 3u + f.bumps[i].side);
                if (f.bumps[i].kind == TL_BUMP_PHYSICAL && f.bumps[i].side == TL_SIDE_CENTER) {
                    phys++;
                    first_phys = first_phys ? first_phys : k;
                    last_phys = k;
                }
                if (f.bumps[i].kind == TL_BUMP_IR && f.bumps[i].side == TL_SIDE_CENTER) {
                    ir++;
                    first_ir = first_ir ? first_ir : k;
                }
            }
            ck_assert_uint_eq(bits, rising);
            prev = f.bumper_levels;
        }
        ck_assert_msg(phys == want_phys[s], "%s: %u physical centre bumps", scenarios[s], phys);
        ck_assert_uint_eq(ir, want_phys[s]);
        ck_assert_uint_lt(first_ir, first_phys);
        if (strcmp(scenarios[s], "fences") == 0 || strcmp(scenarios[s], "barrier") == 0) {
            ck_assert_msg(last_phys < README_FRAMES,
                          "%s: a bump at frame %u, after the README's runs", scenarios[s], last_phys);
        }
        tl_sim_frame_free(&f);
        tl_sim_world_free(w);
    }
}
END_TEST

/* The recorded pose is the true pose plus a small GPS/INS error. */
START_TEST(test_pose_noise)
{
    tl_sim_world_t *w = make_world("barrier", 4, 64, 48);
    tl_sim_frame_t f;
    uint32_t n = tl_sim_world_route_frames(w), k, differ = 0;
    make_frame(w, &f);
    for (k = 0; k < n; k += 7u) {
        double dx, dy;
        int32_t dh;
        ck_assert_int_eq(tl_sim_render(w, k, &f), TL_OK);
        dx = (double)(f.pose.x_mm - f.true_pose.x_mm);
        dy = (double)(f.pose.y_mm - f.true_pose.y_mm);
        dh = (int16_t)(uint16_t)(f.pose.heading - f.true_pose.heading);
        ck_assert(dx * dx + dy * dy < 300.0 * 300.0);
        ck_assert_int_lt(dh < 0 ? -dh : dh, (int32_t)TL_DEG(1));
        differ += dx != 0.0 || dy != 0.0;
        ck_assert_uint_eq(f.true_pose.reserved, 0u);
    }
    ck_assert_uint_gt(differ, 0u);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
}
END_TEST

/* The core takes simulated frames as they are. */
START_TEST(test_core_accepts_frames)
{
    tl_sim_world_t *w = make_world("barrier", 2, 320, 240);
    tl_state_t *st = tl_check_state(tl_sim_world_config(w));
    tl_output_t *out = (tl_output_t *)malloc(sizeof(*out));
    tl_sim_frame_t f;
    uint32_t k;
    ck_assert_ptr_nonnull(out);
    make_frame(w, &f);
    for (k = 0; k < 30u; k++) {
        tl_frame_t in;
        ck_assert_int_eq(tl_sim_render(w, k, &f), TL_OK);
        tl_sim_frame_input(&f, &in);
        ck_assert_int_eq(tl_step(st, &in, out), TL_OK);
        ck_assert_uint_eq(out->points_off_image, 0u);
        ck_assert_uint_eq(out->points_unlabelled, 0u);
        ck_assert_uint_eq(out->points_used + out->points_off_map, f.n_points);
    }
    ck_assert_uint_gt(tl_model_count(st), 0u);
    tl_sim_frame_free(&f);
    free(out);
    free(st);
    tl_sim_world_free(w);
}
END_TEST

TL_SUITE("sim_vehicle", test_bumps, test_pose_noise, test_core_accepts_frames)
