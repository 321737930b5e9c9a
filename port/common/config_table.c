/* The config field table: names, types, units, raw integer access (logs). */
#include "travlearn/config_file.h"

#include <string.h>

#include "travlearn/port.h"

#define F(name, type, key, unit, doc) {#name, offsetof(tl_config_t, name), type, key, unit, doc}

/* Declaration order of tl_config_t. check_log tests that the table covers
 * every byte of the struct that is not padding. The sentences are what
 * docs/config.md says of each field (core.h has the details). */
const tl_config_field_t tl_config_fields[] = {
    F(image_width, TL_CFG_U16, "image_width", TL_UNIT_PX,
      "Width of the camera images; every frame must have it."),
    F(image_height, TL_CFG_U16, "image_height", TL_UNIT_PX,
      "Height of the camera images; every frame must have it."),
    F(fx_milli, TL_CFG_I32, "fx", TL_UNIT_PX_MILLI, "Focal length along the image rows (pinhole)."),
    F(fy_milli, TL_CFG_I32, "fy", TL_UNIT_PX_MILLI,
      "Focal length along the image columns (pinhole)."),
    F(cx_milli, TL_CFG_I32, "cx", TL_UNIT_PX_MILLI,
      "Principal point column, with the centre of pixel u at u + 0.5 (a ROS camera_info cx "
      "plus 0.5)."),
    F(cy_milli, TL_CFG_I32, "cy", TL_UNIT_PX_MILLI,
      "Principal point row, with the centre of pixel v at v + 0.5 (a ROS camera_info cy plus "
      "0.5)."),
    F(cam_forward_mm, TL_CFG_I32, "cam_forward", TL_UNIT_LENGTH_MM,
      "Camera position ahead of the pose's reference point (base_link x)."),
    F(cam_left_mm, TL_CFG_I32, "cam_left", TL_UNIT_LENGTH_MM,
      "Camera position left of the reference point (base_link y)."),
    F(cam_height_mm, TL_CFG_I32, "cam_height", TL_UNIT_LENGTH_MM,
      "Camera height above the wheel plane (base_link z)."),
    F(cam_pitch, TL_CFG_ANGLE, "cam_pitch", TL_UNIT_ANGLE,
      "Camera pitch, positive looking down (about base_link y)."),
    F(cam_roll, TL_CFG_ANGLE, "cam_roll", TL_UNIT_ANGLE,
      "Camera roll, positive with the right side down (about the camera's x, before the "
      "pitch)."),
    F(min_points, TL_CFG_U32, "min_points", TL_UNIT_COUNT,
      "Labelled points a cell needs before it becomes (or merges into) a model; 73 is the "
      "sample size that estimates a share of 0.95 within 0.05 at 95% confidence."),
    F(purity_permille, TL_CFG_U16, "purity", TL_UNIT_PERMILLE,
      "Share of one label a cell needs to become a model."),
    F(merge_distance, TL_CFG_U32, "merge_distance", TL_UNIT_Q20,
      "A qualified cell merges into the nearest model at most this far away (feature "
      "distance; two histograms sharing no bin are 2 apart), else it becomes a new model."),
    F(match_distance, TL_CFG_U32, "match_distance", TL_UNIT_Q20,
      "A window takes the nearest model at most this far away (feature distance), else it is "
      "unknown."),
    F(obstacle_ratio_q16, TL_CFG_U32, "obstacle_ratio", TL_UNIT_Q16,
      "A model whose obstacle ratio N_obstacle / (N_ground + N_obstacle) is at least this "
      "classifies its windows as obstacle, else as ground."),
    F(window, TL_CFG_U16, "window", TL_UNIT_PX,
      "Edge of the square classification windows; 0 (the default): the edge that spans 0.1 "
      "radian, fx / 10 (16 px for a 320-wide 90 degree camera, 64 px at 1280), the same angle "
      "at every resolution."),
    F(horizon_margin_px, TL_CFG_I16, "horizon_margin", TL_UNIT_PX,
      "Image rows classified above the horizon (trees, fences); negative: fewer below it. The "
      "default, 720 (at least the image height), classifies the whole image at every "
      "resolution. A window at least half above the horizon is never ground: a ground match "
      "there is obstacle (TL_WIN_ABOVE_HORIZON)."),
    F(remove_singletons, TL_CFG_U8, "remove_singletons", TL_UNIT_FLAG,
      "1: a classified window whose every neighbour (at least 3, none unknown) has the other "
      "class takes their class and mean obstacle ratio (TL_WIN_SMOOTHED)."),
    F(reserved0, TL_CFG_U8, NULL, TL_UNIT_NONE, "Reserved, 0."),
    F(w_color, TL_CFG_U16, "w_color", TL_UNIT_W256,
      "Weight of the colour histograms (R/G and G/B) in the feature distance; 0 switches them "
      "off."),
    F(w_intensity, TL_CFG_U16, "w_intensity", TL_UNIT_W256,
      "Weight of the intensity histogram; 0 switches it off."),
    F(w_texture, TL_CFG_U16, "w_texture", TL_UNIT_W256,
      "Weight of the LBP texture histogram; 0 switches it off."),
    F(w_contrast, TL_CFG_U16, "w_contrast", TL_UNIT_W256,
      "Weight of the contrast value; 0 switches it off."),
    F(traverse_weight, TL_CFG_U32, "traverse_weight", TL_UNIT_COUNT,
      "Ground points added to a cell's model when the vehicle drives over the cell."),
    F(bump_weight, TL_CFG_U32, "bump_weight", TL_UNIT_COUNT,
      "Obstacle points added to a cell's model on a bumper hit (the cell also becomes "
      "lethal)."),
    F(footprint_length_mm, TL_CFG_I32, "footprint_length", TL_UNIT_LENGTH_MM,
      "Length of the vehicle's footprint, centred on the pose."),
    F(footprint_width_mm, TL_CFG_I32, "footprint_width", TL_UNIT_LENGTH_MM,
      "Width of the vehicle's footprint, centred on the pose."),
    F(bumper_forward_mm, TL_CFG_I32, "bumper_forward", TL_UNIT_LENGTH_MM,
      "Distance of the physical bumper ahead of the pose."),
    F(ir_forward_mm, TL_CFG_I32, "ir_forward", TL_UNIT_LENGTH_MM,
      "Where an IR bumper detects, ahead of the pose."),
    F(lethal_ratio_q16, TL_CFG_U32, "lethal_ratio", TL_UNIT_Q16,
      "A cell whose obstacle ratio is at least this is lethal (254) in the cost grid."),
    F(max_range_mm, TL_CFG_I32, "max_range", TL_UNIT_LENGTH_MM,
      "Classified windows are projected into the map no farther than this."),
    F(label_obstacle_height_mm, TL_CFG_I32, "label_obstacle_height", TL_UNIT_LENGTH_MM,
      "Geometric labeller: a point this high above the local ground is an obstacle (a step "
      "the wheels cannot climb)."),
    F(label_min_height_mm, TL_CFG_I32, "label_min_height", TL_UNIT_LENGTH_MM,
      "Geometric labeller: a point above this height in a tall cell is an obstacle; in a tall "
      "cell that is mostly obstacle standing there, one at most this high is unlabelled (its "
      "foot or the ground beside it)."),
    F(label_cell_spread_mm, TL_CFG_I32, "label_cell_spread", TL_UNIT_LENGTH_MM,
      "Geometric labeller: a cell whose points span this much height is a tall cell."),
    F(label_ground_radius_mm, TL_CFG_I32, "label_ground_radius", TL_UNIT_LENGTH_MM,
      "Geometric labeller: a cell that is not ground stands on the mean ground of the ground "
      "cells this near (else on the wheel plane); 0: the wheel plane everywhere (the labeller "
      "before this setting)."),
    F(label_ground_slope_permille, TL_CFG_I32, "label_ground_slope", TL_UNIT_PERMILLE,
      "Geometric labeller: the steepest ground, rise over run (0.3: 30 cm per m, 17 degrees); "
      "ground grows into a neighbouring cell that rises no more than this."),
};
const size_t tl_config_field_count = sizeof tl_config_fields / sizeof tl_config_fields[0];
/* Callers size per-field arrays with TL_CONFIG_FIELD_COUNT. */
typedef char tl_config_field_count_check[sizeof tl_config_fields / sizeof tl_config_fields[0] ==
                                                 TL_CONFIG_FIELD_COUNT
                                             ? 1
                                             : -1];

#undef F

const tl_config_field_t *tl_config_field_find(const char *name)
{
    size_t i;
    if (!name)
        return NULL;
    for (i = 0; i < tl_config_field_count; i++)
        if (strcmp(tl_config_fields[i].name, name) == 0)
            return &tl_config_fields[i];
    return NULL;
}

const tl_config_field_t *tl_config_field_find_key(const char *key)
{
    size_t i;
    if (!key)
        return NULL;
    for (i = 0; i < tl_config_field_count; i++)
        if (tl_config_fields[i].key && strcmp(tl_config_fields[i].key, key) == 0)
            return &tl_config_fields[i];
    return NULL;
}

/* Fields are read and written through memcpy so the table works on any
 * alignment and never type-puns through a cast pointer. */
int64_t tl_config_field_get(const tl_config_t *cfg, const tl_config_field_t *f)
{
    const unsigned char *p = (const unsigned char *)cfg + f->offset;
    switch (f->type) {
    case TL_CFG_U8: {
        uint8_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case TL_CFG_U16:
    case TL_CFG_ANGLE: {
        uint16_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case TL_CFG_I16: {
        int16_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case TL_CFG_U32: {
        uint32_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    case TL_CFG_I32: {
        int32_t v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    }
    return 0;
}

void tl_config_type_range(tl_config_type_t t, int64_t *lo, int64_t *hi)
{
    switch (t) {
    case TL_CFG_U8: *lo = 0; *hi = UINT8_MAX; return;
    case TL_CFG_U16: *lo = 0; *hi = UINT16_MAX; return;
    case TL_CFG_ANGLE: *lo = INT16_MIN; *hi = UINT16_MAX; return;
    case TL_CFG_I16: *lo = INT16_MIN; *hi = INT16_MAX; return;
    case TL_CFG_U32: *lo = 0; *hi = UINT32_MAX; return;
    case TL_CFG_I32: *lo = INT32_MIN; *hi = INT32_MAX; return;
    }
    *lo = 0;
    *hi = -1;
}

int tl_config_field_absent(const tl_config_field_t *f, int64_t *v)
{
    /* label_ground_radius 0: the local ground is the wheel plane, as the
     * labeller that wrote such a log measured heights (the slope is then
     * unused). */
    if (f == NULL || (strcmp(f->name, "label_ground_radius_mm") != 0 &&
                      strcmp(f->name, "label_ground_slope_permille") != 0))
        return 0;
    *v = 0;
    return 1;
}

int tl_config_field_set(tl_config_t *cfg, const tl_config_field_t *f, int64_t v)
{
    unsigned char *p = (unsigned char *)cfg + f->offset;
    int64_t lo, hi;
    tl_config_type_range(f->type, &lo, &hi);
    if (v < lo || v > hi)
        return TL_ERR_INPUT;
    switch (f->type) {
    case TL_CFG_U8: {
        uint8_t x = (uint8_t)v;
        memcpy(p, &x, sizeof x);
        break;
    }
    case TL_CFG_U16:
    case TL_CFG_ANGLE: {
        /* A negative angle wraps to its binary-angle value (-1 -> 65535). */
        uint16_t x = (uint16_t)(v < 0 ? v + 65536 : v);
        memcpy(p, &x, sizeof x);
        break;
    }
    case TL_CFG_I16: {
        int16_t x = (int16_t)v;
        memcpy(p, &x, sizeof x);
        break;
    }
    case TL_CFG_U32: {
        uint32_t x = (uint32_t)v;
        memcpy(p, &x, sizeof x);
        break;
    }
    case TL_CFG_I32: {
        int32_t x = (int32_t)v;
        memcpy(p, &x, sizeof x);
        break;
    }
    }
    return TL_OK;
}

int tl_config_field_parse(tl_config_t *cfg, const tl_config_field_t *f, const char *text)
{
    const char *s = text;
    int neg = 0;
    int64_t v = 0;
    if (!s || !*s)
        return TL_ERR_INPUT;
    if (*s == '+' || *s == '-')
        neg = *s++ == '-';
    if (*s < '0' || *s > '9')
        return TL_ERR_INPUT;
    for (; *s >= '0' && *s <= '9'; s++) {
        v = v * 10 + (*s - '0');
        if (v > (int64_t)UINT32_MAX + 1) /* beyond every field type: stop before overflow */
            return TL_ERR_INPUT;
    }
    if (*s)
        return TL_ERR_INPUT;
    return tl_config_field_set(cfg, f, neg ? -v : v);
}
