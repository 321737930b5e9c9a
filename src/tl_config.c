/* Config defaults and validation. */
#include "tl_internal.h"

void tl_config_default(tl_config_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    memset(cfg, 0, sizeof(*cfg));
    /* 320 x 240, 90 degree horizontal field of view: fx = 160 px. */
    cfg->image_width = 320;
    cfg->image_height = 240;
    cfg->fx_milli = 160000;
    cfg->fy_milli = 160000;
    cfg->cx_milli = 160000;
    cfg->cy_milli = 120000;
    cfg->cam_forward_mm = 0;
    cfg->cam_left_mm = 0;
    cfg->cam_height_mm = 1000;
    cfg->cam_pitch = TL_DEG(10);
    cfg->cam_roll = 0;

    cfg->min_points = 73;           /* ceil(1.96^2 * 0.95 * 0.05 / 0.05^2) */
    cfg->purity_permille = 950;
    cfg->merge_distance = 157286;   /* 0.15 */
    /* 1.0: a window takes the nearest model unless it is clearly unlike
     * every model (two histograms that share no bin are 2.0 apart). On the
     * simulator's four scenarios, thresholds from 0.2 to 4 traded unknown
     * windows for ground/obstacle errors, and agreement rose up to about
     * 1.0, then flattened (see README, "Tuning"). */
    cfg->match_distance = 1048576;
    cfg->obstacle_ratio_q16 = 32768; /* 0.5 */
    cfg->window = 0; /* automatic: 0.1 radian, tl_config_window */
    /* The whole image: the one margin that means the same at every
     * resolution and field of view. The paper classifies every window (tree
     * crowns and fences above the horizon too); windows whose rays miss the
     * ground never reach the map, so the planner is unaffected. */
    cfg->horizon_margin_px = TL_MAX_IMAGE_H;
    cfg->remove_singletons = 0;

    cfg->w_color = 256;
    cfg->w_intensity = 256;
    cfg->w_texture = 256;
    cfg->w_contrast = 256;

    cfg->traverse_weight = 20;
    cfg->bump_weight = 200;
    cfg->footprint_length_mm = 1200;
    cfg->footprint_width_mm = 800;
    cfg->bumper_forward_mm = 650;
    cfg->ir_forward_mm = 1000;

    cfg->lethal_ratio_q16 = 49152;  /* 0.75 */
    cfg->max_range_mm = 19000;

    cfg->label_obstacle_height_mm = 300;
    cfg->label_min_height_mm = 100;
    cfg->label_cell_spread_mm = 250;
    /* 1 m, about the vehicle's length: ground that near is taken as the
     * ground under an obstacle. 0.3 (17 degrees): about the steepest slope
     * a small field robot drives up; steeper rises are not ground. Both
     * physical, the same for any sensor. */
    cfg->label_ground_radius_mm = 1000;
    cfg->label_ground_slope_permille = 300;
}

uint16_t tl_config_window(const tl_config_t *cfg)
{
    int64_t w;
    if (cfg == NULL) {
        return 0;
    }
    if (cfg->window != 0u) {
        return cfg->window;
    }
    /* 0.1 radian at the centre: fx / 10 pixels, rounded. */
    w = ((int64_t)cfg->fx_milli + 5000) / 10000;
    w = w > (int64_t)TL_MAX_WINDOW ? (int64_t)TL_MAX_WINDOW : w;
    w = w > (int64_t)cfg->image_width ? (int64_t)cfg->image_width : w;
    w = w > (int64_t)cfg->image_height ? (int64_t)cfg->image_height : w;
    w = w < (int64_t)TL_MIN_WINDOW ? (int64_t)TL_MIN_WINDOW : w;
    return (uint16_t)w;
}

static int tl_in(int64_t v, int64_t lo, int64_t hi)
{
    return v >= lo && v <= hi;
}

int tl_config_check(const tl_config_t *cfg, const char **field)
{
    const char *bad = NULL;
    if (field != NULL) {
        *field = NULL;
    }
    if (cfg == NULL) {
        if (field != NULL) {
            *field = "cfg";
        }
        return TL_ERR_NULL;
    }
#define TL_CHECK(cond, name) \
    do { if (bad == NULL && !(cond)) { bad = name; } } while (0)
    TL_CHECK(tl_in(cfg->image_width, 16, TL_MAX_IMAGE_W), "image_width");
    TL_CHECK(tl_in(cfg->image_height, 16, TL_MAX_IMAGE_H), "image_height");
    TL_CHECK(tl_in(cfg->fx_milli, 1000, 100000000), "fx_milli");
    TL_CHECK(tl_in(cfg->fy_milli, 1000, 100000000), "fy_milli");
    TL_CHECK(tl_in(cfg->cx_milli, -100000000, 100000000), "cx_milli");
    TL_CHECK(tl_in(cfg->cy_milli, -100000000, 100000000), "cy_milli");
    TL_CHECK(tl_in(cfg->cam_forward_mm, -10000, 10000), "cam_forward_mm");
    TL_CHECK(tl_in(cfg->cam_left_mm, -10000, 10000), "cam_left_mm");
    TL_CHECK(tl_in(cfg->cam_height_mm, 1, 10000), "cam_height_mm");
    /* Within +-80 degrees: the camera must see the ground somewhere. */
    TL_CHECK(tl_in((int16_t)cfg->cam_pitch, -14563, 14563), "cam_pitch");
    TL_CHECK(tl_in((int16_t)cfg->cam_roll, -8192, 8192), "cam_roll");
    TL_CHECK(tl_in(cfg->min_points, 1, 32767), "min_points");
    TL_CHECK(tl_in(cfg->purity_permille, 501, 1000), "purity_permille");
    TL_CHECK(cfg->obstacle_ratio_q16 >= 1u && cfg->obstacle_ratio_q16 <= TL_Q16_ONE,
             "obstacle_ratio_q16");
    TL_CHECK(cfg->window == 0u || tl_in(cfg->window, TL_MIN_WINDOW, TL_MAX_WINDOW), "window");
    TL_CHECK(cfg->window <= cfg->image_width && cfg->window <= cfg->image_height, "window");
    /* A margin beyond the image just means all of it. */
    TL_CHECK(tl_in(cfg->horizon_margin_px, -TL_MAX_IMAGE_H, TL_MAX_IMAGE_H), "horizon_margin_px");
    TL_CHECK(cfg->remove_singletons <= 1u, "remove_singletons");
    TL_CHECK(cfg->reserved0 == 0u, "reserved0");
    TL_CHECK(cfg->w_color <= 256u, "w_color");
    TL_CHECK(cfg->w_intensity <= 256u, "w_intensity");
    TL_CHECK(cfg->w_texture <= 256u, "w_texture");
    TL_CHECK(cfg->w_contrast <= 256u, "w_contrast");
    TL_CHECK((uint32_t)cfg->w_color + cfg->w_intensity + cfg->w_texture + cfg->w_contrast > 0u,
             "w_color");
    TL_CHECK(cfg->traverse_weight <= (1u << 20), "traverse_weight");
    TL_CHECK(cfg->bump_weight <= (1u << 20), "bump_weight");
    TL_CHECK(tl_in(cfg->footprint_length_mm, 1, 20000), "footprint_length_mm");
    TL_CHECK(tl_in(cfg->footprint_width_mm, 1, 20000), "footprint_width_mm");
    TL_CHECK(tl_in(cfg->bumper_forward_mm, 0, 20000), "bumper_forward_mm");
    TL_CHECK(tl_in(cfg->ir_forward_mm, 0, 20000), "ir_forward_mm");
    TL_CHECK(cfg->lethal_ratio_q16 >= 1u && cfg->lethal_ratio_q16 <= TL_Q16_ONE,
             "lethal_ratio_q16");
    TL_CHECK(tl_in(cfg->max_range_mm, 100, 300000), "max_range_mm");
    TL_CHECK(tl_in(cfg->label_obstacle_height_mm, 0, 10000), "label_obstacle_height_mm");
    TL_CHECK(tl_in(cfg->label_min_height_mm, 0, 10000), "label_min_height_mm");
    TL_CHECK(tl_in(cfg->label_cell_spread_mm, 0, 10000), "label_cell_spread_mm");
    TL_CHECK(tl_in(cfg->label_ground_radius_mm, 0, 5000), "label_ground_radius_mm");
    TL_CHECK(tl_in(cfg->label_ground_slope_permille, 0, 10000), "label_ground_slope_permille");
#undef TL_CHECK
    if (bad != NULL) {
        if (field != NULL) {
            *field = bad;
        }
        return TL_ERR_CONFIG;
    }
    return TL_OK;
}
