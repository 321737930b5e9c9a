/*
 * The vehicle: a differential-drive robot (like LAGR's) that follows a
 * scripted route of straight moves, turns in place, arcs and waits; the
 * GPS/INS that reports its pose with drift and jitter; the body wobble of
 * rough ground that no pose reports; and its bumpers.
 *
 * Everything is a function of the frame number, never of the previous
 * frame, so any frame can be rendered on its own. A bumper event is an edge:
 * the bumper touches at frame k but did not at frame k - 1.
 *
 * May call: sim_noise.c, sim_model.c (obstacle footprints).
 */
#include "sim_internal.h"

#define TL_SIM_TWO_PI 6.283185307179586
#define TL_SIM_TURN_RATE 0.125      /* turns per second in place (45 deg/s) */
#define TL_SIM_CONTACT_M 0.03       /* the bumper gives this much before it trips */

static void tl_sim_leg_eval(const tl_sim_leg_t *l, double frac, double *x, double *y, double *h)
{
    double c = tl_sim_cos(l->h0), s = tl_sim_sin(l->h0);
    *x = l->x0;
    *y = l->y0;
    *h = l->h0;
    switch (l->kind) {
    case TL_SIM_LEG_MOVE:
        *x = l->x0 + l->value * frac * c;
        *y = l->y0 + l->value * frac * s;
        break;
    case TL_SIM_LEG_TURN:
        *h = l->h0 + l->value * frac;
        break;
    case TL_SIM_LEG_ARC: {
        /* Centre on the side the arc turns to; sg = +1 left, -1 right. */
        double sg = l->value >= 0.0 ? 1.0 : -1.0, a = l->value * frac;
        double cx = l->x0 - sg * l->radius * s, cy = l->y0 + sg * l->radius * c;
        *x = cx + sg * l->radius * tl_sim_sin(l->h0 + a);
        *y = cy - sg * l->radius * tl_sim_cos(l->h0 + a);
        *h = l->h0 + a;
        break;
    }
    default:
        break;
    }
}

void tl_sim_route_start(tl_sim_route_t *r, double x, double y, double h)
{
    r->n = 0;
    r->x = x;
    r->y = y;
    r->h = h;
    r->t = 0.0;
    r->overflow = 0;
}

static void tl_sim_route_add(tl_sim_route_t *r, uint8_t kind, double value, double radius,
                             double speed, double dur)
{
    tl_sim_leg_t *l;
    if (r->n >= TL_SIM_MAX_LEGS) {
        r->overflow = 1;
        return;
    }
    if (dur <= 0.0) {
        return;
    }
    l = &r->legs[r->n++];
    l->kind = kind;
    l->value = value;
    l->radius = radius;
    l->speed = speed;
    l->t0 = r->t;
    l->dur = dur;
    l->x0 = r->x;
    l->y0 = r->y;
    l->h0 = r->h;
    tl_sim_leg_eval(l, 1.0, &r->x, &r->y, &r->h);
    r->t += dur;
}

void tl_sim_route_move(tl_sim_route_t *r, double dist, double speed)
{
    double d = dist < 0.0 ? -dist : dist;
    tl_sim_route_add(r, TL_SIM_LEG_MOVE, dist, 0.0, speed, d / speed);
}

void tl_sim_route_turn(tl_sim_route_t *r, double turns, double rate)
{
    double a = turns < 0.0 ? -turns : turns;
    tl_sim_route_add(r, TL_SIM_LEG_TURN, turns, 0.0, rate, a / rate);
}

void tl_sim_route_arc(tl_sim_route_t *r, double turns, double radius, double speed)
{
    double a = turns < 0.0 ? -turns : turns;
    tl_sim_route_add(r, TL_SIM_LEG_ARC, turns, radius, speed, a * TL_SIM_TWO_PI * radius / speed);
}

void tl_sim_route_wait(tl_sim_route_t *r, double seconds)
{
    tl_sim_route_add(r, TL_SIM_LEG_WAIT, seconds, 0.0, 0.0, seconds);
}

void tl_sim_route_face(tl_sim_route_t *r, double heading)
{
    double dh = tl_sim_wrap_half(heading - r->h);
    if (dh > 1e-4 || dh < -1e-4) {
        tl_sim_route_turn(r, dh, TL_SIM_TURN_RATE);
    }
}

void tl_sim_route_goto(tl_sim_route_t *r, double x, double y, double speed)
{
    double dx = x - r->x, dy = y - r->y;
    double d = sqrt(dx * dx + dy * dy);
    if (d < 1e-6) {
        return;
    }
    tl_sim_route_face(r, tl_sim_atan2_turns(dy, dx));
    tl_sim_route_move(r, d, speed);
}

double tl_sim_route_duration(const tl_sim_route_t *r)
{
    return r->t;
}

void tl_sim_route_pose(const tl_sim_route_t *r, double t, tl_sim_vpose_t *out)
{
    uint32_t i;
    out->x = r->x;
    out->y = r->y;
    out->h = r->h;
    out->moving = 0;
    for (i = 0; i < r->n; i++) {
        const tl_sim_leg_t *l = &r->legs[i];
        if (t < l->t0 + l->dur) {
            double frac = t <= l->t0 ? 0.0 : (t - l->t0) / l->dur;
            tl_sim_leg_eval(l, frac, &out->x, &out->y, &out->h);
            out->moving = l->kind != TL_SIM_LEG_WAIT;
            return;
        }
    }
}

static double tl_sim_frame_time(uint32_t k)
{
    return (double)k * ((double)TL_SIM_FRAME_PERIOD_NS * 1e-9);
}

void tl_sim_true_pose(const tl_sim_world_t *w, uint32_t k, tl_sim_vpose_t *out)
{
    tl_sim_route_pose(&w->route, tl_sim_frame_time(k), out);
}

static double tl_sim_drift(const double amp[3], const double period[3], const double phase[3],
                           double t)
{
    double s = 0.0;
    int i;
    for (i = 0; i < 3; i++) {
        s += amp[i] * tl_sim_sin(t / period[i] + phase[i]);
    }
    return s;
}

static int32_t tl_sim_mm(double m)
{
    return (int32_t)tl_sim_floor(m * 1000.0 + 0.5);
}

tl_pose_t tl_sim_pose_to_core(const tl_sim_vpose_t *p)
{
    tl_pose_t o;
    o.x_mm = tl_sim_mm(p->x);
    o.y_mm = tl_sim_mm(p->y);
    o.z_mm = 0;
    o.heading = tl_sim_bangle(p->h);
    o.reserved = 0;
    return o;
}

void tl_sim_recorded_pose(const tl_sim_world_t *w, uint32_t k, const tl_sim_vpose_t *truth,
                          tl_pose_t *out)
{
    double t = tl_sim_frame_time(k);
    uint64_t hs = tl_sim_hash(w->wseed, (int64_t)k, 0x905E, 0);
    tl_sim_vpose_t p = *truth;
    p.x += tl_sim_drift(w->gps_amp[0], w->gps_period[0], w->gps_phase[0], t) +
           w->gps_white * tl_sim_hash_gauss(hs);
    p.y += tl_sim_drift(w->gps_amp[1], w->gps_period[1], w->gps_phase[1], t) +
           w->gps_white * tl_sim_hash_gauss(tl_sim_mix64(hs + 1u));
    p.h += tl_sim_drift(w->gps_amp[2], w->gps_period[2], w->gps_phase[2], t) +
           w->heading_white * tl_sim_hash_gauss(tl_sim_mix64(hs + 2u));
    *out = tl_sim_pose_to_core(&p);
    /* The wheel plane's height as the INS reports it: a slow few-cm drift.
     * Points are placed through the same pose, so it only moves both. */
    out->z_mm = tl_sim_mm(0.03 * tl_sim_sin(t / 47.0 + w->gps_phase[0][0]));
}

void tl_sim_wobble(const tl_sim_world_t *w, uint32_t k, double *pitch_turns, double *roll_turns)
{
    tl_sim_vpose_t p;
    double t = tl_sim_frame_time(k), a;
    uint64_t h = tl_sim_hash(w->wseed, (int64_t)k, 0x30BB, 0);
    tl_sim_true_pose(w, k, &p);
    a = p.moving ? w->wobble_amp : 0.0;
    *pitch_turns = a * (0.7 * tl_sim_sin(t / w->wobble_period[0] + w->wobble_phase[0]) +
                        0.3 * tl_sim_signed(h));
    *roll_turns = a * (0.7 * tl_sim_sin(t / w->wobble_period[1] + w->wobble_phase[1]) +
                       0.3 * tl_sim_signed(tl_sim_mix64(h)));
}

/* Vehicle frame (forward f, left l) to world. */
static void tl_sim_to_world(const tl_sim_vpose_t *p, double c, double s, double f, double l,
                            double *x, double *y)
{
    *x = p->x + f * c - l * s;
    *y = p->y + f * s + l * c;
}

/* Does a bumpable obstacle reach within `reach` of the vehicle-frame
 * segment (f0, l0)-(f1, l1)? With `area`, the segment is the front edge of
 * the rectangle [f0, f_far] x [l1, l0] and anything inside it counts. */
static int tl_sim_zone_hit(const tl_sim_world_t *w, const tl_sim_vpose_t *p, double f0, double l0,
                           double l1, double f_far, double reach, int area)
{
    double c = tl_sim_cos(p->h), s = tl_sim_sin(p->h), x[4], y[4];
    uint32_t i;
    int e;
    tl_sim_to_world(p, c, s, f0, l0, &x[0], &y[0]);
    tl_sim_to_world(p, c, s, f0, l1, &x[1], &y[1]);
    tl_sim_to_world(p, c, s, f_far, l1, &x[2], &y[2]);
    tl_sim_to_world(p, c, s, f_far, l0, &x[3], &y[3]);
    for (i = 0; i < w->n_obs; i++) {
        const tl_sim_obstacle_t *ob = &w->obs[i];
        double dx = ob->bx - p->x, dy = ob->by - p->y, r = ob->br + f_far + 2.0;
        if (!ob->bumpable || dx * dx + dy * dy > r * r) {
            continue;
        }
        if (!area) {
            if (tl_sim_footprint_distance(ob, x[0], y[0], x[1], y[1]) <= reach) {
                return 1;
            }
            continue;
        }
        for (e = 0; e < 4; e++) {
            if (tl_sim_footprint_distance(ob, x[e], y[e], x[(e + 1) % 4], y[(e + 1) % 4]) <= 0.0) {
                return 1;
            }
        }
        if (ob->kind != TL_SIM_OB_FENCE) {
            /* Wholly inside: its centre is. */
            double fx = dx * c + dy * s, lx = -dx * s + dy * c;
            if (fx >= f0 && fx <= f_far && lx >= l1 && lx <= l0) {
                return 1;
            }
        }
    }
    return 0;
}

/* Contact levels at frame k: bit kind * 3 + side is set while that third
 * (left, centre, right) of the physical bumper touches an obstacle, or an
 * obstacle is in that third of the IR zone (bumper line to ir_forward_mm). */
uint8_t tl_sim_bumper_levels(const tl_sim_world_t *w, uint32_t k)
{
    const tl_config_t *cfg = &w->cfg;
    double half = (double)cfg->footprint_width_mm * 0.0005;
    double bf = (double)cfg->bumper_forward_mm * 0.001, irf = (double)cfg->ir_forward_mm * 0.001;
    double third = 2.0 * half / 3.0;
    uint8_t levels = 0;
    int s;
    tl_sim_vpose_t p;
    tl_sim_true_pose(w, k, &p);
    for (s = 0; s < 3; s++) {
        double l0 = half - third * s, l1 = half - third * (s + 1);
        int side = s == 0 ? TL_SIDE_LEFT : (s == 1 ? TL_SIDE_CENTER : TL_SIDE_RIGHT);
        if (tl_sim_zone_hit(w, &p, bf, l0, l1, bf, TL_SIM_CONTACT_M, 0)) {
            levels = (uint8_t)(levels | (1u << (TL_BUMP_PHYSICAL * 3 + side)));
        }
        if (irf > bf && tl_sim_zone_hit(w, &p, bf, l0, l1, irf, 0.0, 1)) {
            levels = (uint8_t)(levels | (1u << (TL_BUMP_IR * 3 + side)));
        }
    }
    return levels;
}

uint32_t tl_sim_bumps(const tl_sim_world_t *w, uint32_t k, tl_bump_t *out, uint32_t max)
{
    uint8_t now = tl_sim_bumper_levels(w, k);
    uint8_t before = k > 0u ? tl_sim_bumper_levels(w, k - 1u) : 0u;
    uint8_t rising = (uint8_t)(now & ~before);
    uint32_t n = 0;
    int bit;
    for (bit = 0; bit < 6; bit++) {
        if ((rising & (1u << bit)) && n < max) {
            out[n].kind = (uint8_t)(bit / 3);
            out[n].side = (uint8_t)(bit % 3);
            out[n].reserved[0] = 0;
            out[n].reserved[1] = 0;
            n++;
        }
    }
    return n;
}
