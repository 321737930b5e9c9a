/*
 * `travlearn import --bag BAG.mcap`: a ROS 2 bag recorded in MCAP
 * (`ros2 bag record -s mcap`), read with the generic MCAP reader (mcap.h)
 * and the CDR decoder (cdr.h).
 *
 * Topics, by type unless named:
 *   colour  sensor_msgs/msg/Image, encoding rgb8 or bgr8
 *   depth   sensor_msgs/msg/Image, 16UC1 or mono16 (millimetres) or 32FC1
 *           (metres), registered to the colour image
 *   camera  sensor_msgs/msg/CameraInfo (the first message; binning and ROI
 *           are not supported)
 *   pose    nav_msgs/msg/Odometry or geometry_msgs/msg/PoseStamped
 *           (optional: without it the vehicle is stationary)
 *   bumper  can_msgs/msg/Frame (optional), mapped like a candump log
 * Times are the messages' header stamps (the log time when a stamp is 0).
 * Each colour image is paired with the depth image of the nearest stamp
 * (within max_dt); a colour image without one is skipped with a warning.
 *
 * Passes over the file: the first reads every message's header (and the
 * poses, camera info and CAN frames in full) to choose topics and pair
 * images; without a mounting a short second pass reads the first depth
 * images for the ground fit; the last decodes images and writes frames.
 * The last pass holds a colour image until its depth image has been read
 * and a depth image until its last colour image has, so memory stays
 * small for bags in time order (the normal case) and is capped otherwise.
 */
#include <stdlib.h>
#include <string.h>

#include "travlearn/vehicle.h"
#include "travlearn/cdr.h"
#include "travlearn/import.h"
#include "travlearn/mcap.h"
#include "travlearn/image.h"

#define TL_BAG_FIT_FRAMES 5u
#define TL_BAG_MAX_HELD_BYTES (2048ull * 1024u * 1024u)
#define TL_BAG_WARN_SHOWN 3u

enum { K_OTHER = 0, K_IMAGE, K_INFO, K_ODOM, K_POSE_STAMPED, K_CAN };
enum { IMG_UNKNOWN = 0, IMG_COLOR, IMG_DEPTH, IMG_OTHER };

typedef struct {
    uint16_t id;
    char name[128];
} tl_bag_schema_t;

typedef struct {
    uint16_t id;
    char topic[256];
    char type[128];
    int kind;
    int cdr;
    uint64_t n_msgs;
    /* Image */
    int img_class;
    char encoding[32];
    uint64_t *stamps;           /* per message, file order */
    size_t n_stamps, cap_stamps;
    /* CameraInfo */
    int have_info, info_differs;
    tl_camera_info_t ci;
    /* poses and CAN */
    tl_pose_track_t track;
    tl_can_log_t can;
} tl_bag_chan_t;

typedef struct {
    const tl_import_bag_opts_t *o;
    tl_import_result_t *res;
    FILE *info;
    tl_bag_schema_t *schemas;
    size_t n_schemas, cap_schemas;
    tl_bag_chan_t *chans;
    size_t n_chans, cap_chans;
    char *msg;
    size_t msg_len;
} tl_bag_t;

/* ---- small helpers ----------------------------------------------------- */

static void tl_str_copy(char *dst, size_t cap, tl_mcap_str_t s)
{
    size_t n = s.len < cap - 1 ? s.len : cap - 1;
    if (n > 0) {
        memcpy(dst, s.data, n);
    }
    dst[n] = '\0';
}

static tl_bag_chan_t *tl_bag_chan(tl_bag_t *b, uint16_t id)
{
    size_t i;
    for (i = 0; i < b->n_chans; i++) {
        if (b->chans[i].id == id) {
            return &b->chans[i];
        }
    }
    return NULL;
}

static const char *tl_bag_schema_name(tl_bag_t *b, uint16_t id)
{
    size_t i;
    for (i = 0; i < b->n_schemas; i++) {
        if (b->schemas[i].id == id) {
            return b->schemas[i].name;
        }
    }
    return "";
}

static int tl_kind_of(const char *type)
{
    if (strcmp(type, "sensor_msgs/msg/Image") == 0) {
        return K_IMAGE;
    }
    if (strcmp(type, "sensor_msgs/msg/CameraInfo") == 0) {
        return K_INFO;
    }
    if (strcmp(type, "nav_msgs/msg/Odometry") == 0) {
        return K_ODOM;
    }
    if (strcmp(type, "geometry_msgs/msg/PoseStamped") == 0) {
        return K_POSE_STAMPED;
    }
    if (strcmp(type, "can_msgs/msg/Frame") == 0) {
        return K_CAN;
    }
    return K_OTHER;
}

static int tl_img_class_of(const char *enc)
{
    if (strcmp(enc, "rgb8") == 0 || strcmp(enc, "bgr8") == 0) {
        return IMG_COLOR;
    }
    if (strcmp(enc, "16UC1") == 0 || strcmp(enc, "mono16") == 0 || strcmp(enc, "32FC1") == 0) {
        return IMG_DEPTH;
    }
    return IMG_OTHER;
}

static void tl_bag_free(tl_bag_t *b)
{
    size_t i;
    for (i = 0; i < b->n_chans; i++) {
        free(b->chans[i].stamps);
        tl_pose_track_free(&b->chans[i].track);
        tl_can_log_free(&b->chans[i].can);
    }
    free(b->chans);
    free(b->schemas);
    b->chans = NULL;
    b->schemas = NULL;
    b->n_chans = b->n_schemas = 0;
}

static int tl_push_u64(uint64_t **a, size_t *n, size_t *cap, uint64_t v)
{
    if (*n == *cap) {
        size_t nc = *cap == 0 ? 256 : *cap * 2;
        uint64_t *na = (uint64_t *)realloc(*a, nc * sizeof *na);
        if (na == NULL) {
            return TL_ERR_NOMEM;
        }
        *a = na;
        *cap = nc;
    }
    (*a)[(*n)++] = v;
    return TL_OK;
}

/* ---- message decoding -------------------------------------------------- */

/* std_msgs/Header: the stamp in ns (0 when unset or negative). */
static uint64_t tl_get_header(tl_cdr_reader_t *r)
{
    int32_t sec = tl_cdr_get_i32(r);
    uint32_t nsec = tl_cdr_get_u32(r);
    uint32_t flen;
    (void)tl_cdr_get_string(r, &flen);
    if (sec < 0 || nsec >= 1000000000u) {
        return 0;
    }
    return (uint64_t)sec * 1000000000u + nsec;
}

typedef struct {
    uint64_t stamp;
    uint32_t width, height, step;
    char encoding[32];
    uint8_t big_endian;
    const uint8_t *data;
    uint32_t data_len;
} tl_bag_image_t;

static int tl_decode_image(const uint8_t *data, size_t len, tl_bag_image_t *im, char *why,
                           size_t why_len)
{
    tl_cdr_reader_t r;
    const char *enc;
    uint32_t elen;
    int rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(im, 0, sizeof *im);
    im->stamp = tl_get_header(&r);
    im->height = tl_cdr_get_u32(&r);
    im->width = tl_cdr_get_u32(&r);
    enc = tl_cdr_get_string(&r, &elen);
    im->big_endian = tl_cdr_get_u8(&r);
    im->step = tl_cdr_get_u32(&r);
    im->data = tl_cdr_get_bytes(&r, &im->data_len);
    if (tl_cdr_reader_status(&r) != TL_OK || enc == NULL || im->data == NULL) {
        tl_msgf(why, why_len, "malformed sensor_msgs/msg/Image (CDR error at byte %lu)",
                      (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    snprintf(im->encoding, sizeof im->encoding, "%.*s", (int)(elen < 31 ? elen : 31), enc);
    return TL_OK;
}

/* Check an image's layout for bpp bytes per pixel. */
static int tl_image_layout_ok(const tl_bag_image_t *im, uint32_t bpp, char *why, size_t why_len)
{
    uint64_t row = (uint64_t)im->width * bpp;
    if (im->width == 0 || im->height == 0) {
        tl_msgf(why, why_len, "empty image (%ux%u)", (unsigned)im->width,
                      (unsigned)im->height);
        return TL_ERR_INPUT;
    }
    if (im->step < row) {
        tl_msgf(why, why_len, "step %u is less than width %u x %u bytes", (unsigned)im->step,
                      (unsigned)im->width, (unsigned)bpp);
        return TL_ERR_INPUT;
    }
    if ((uint64_t)im->data_len < (uint64_t)im->step * (im->height - 1u) + row) {
        tl_msgf(why, why_len, "%u data bytes, %ux%u with step %u needs %llu",
                      (unsigned)im->data_len, (unsigned)im->width, (unsigned)im->height,
                      (unsigned)im->step,
                      (unsigned long long)((uint64_t)im->step * im->height));
        return TL_ERR_INPUT;
    }
    return TL_OK;
}

static int tl_decode_info(const uint8_t *data, size_t len, tl_camera_info_t *ci, char *why,
                          size_t why_len)
{
    tl_cdr_reader_t r;
    double k[9], d;
    uint32_t nd, i, bx, by, rx, ry, rh, rw;
    const char *model;
    uint32_t mlen;
    int rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(ci, 0, sizeof *ci);
    (void)tl_get_header(&r);
    ci->height = tl_cdr_get_u32(&r);
    ci->width = tl_cdr_get_u32(&r);
    model = tl_cdr_get_string(&r, &mlen);
    nd = tl_cdr_get_seq_len(&r, 8);
    for (i = 0; i < nd; i++) {
        d = tl_cdr_get_f64(&r);
        if (d != 0.0) {
            ci->distortion_nonzero = 1;
        }
    }
    ci->n_distortion = nd;
    for (i = 0; i < 9; i++) {
        k[i] = tl_cdr_get_f64(&r);
    }
    for (i = 0; i < 9 + 12; i++) { /* r, p */
        (void)tl_cdr_get_f64(&r);
    }
    bx = tl_cdr_get_u32(&r);
    by = tl_cdr_get_u32(&r);
    rx = tl_cdr_get_u32(&r);
    ry = tl_cdr_get_u32(&r);
    rh = tl_cdr_get_u32(&r);
    rw = tl_cdr_get_u32(&r);
    (void)tl_cdr_get_bool(&r);
    if (tl_cdr_reader_status(&r) != TL_OK || model == NULL) {
        tl_msgf(why, why_len, "malformed sensor_msgs/msg/CameraInfo (CDR error at byte %lu)",
                      (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    snprintf(ci->distortion_model, sizeof ci->distortion_model, "%.*s",
             (int)(mlen < 31 ? mlen : 31), model);
    if (bx > 1 || by > 1 || rx != 0 || ry != 0 || (rw != 0 && rw != ci->width) ||
        (rh != 0 && rh != ci->height)) {
        tl_msgf(why, why_len, "binning (%u, %u) or a region of interest is not supported",
                      (unsigned)bx, (unsigned)by);
        return TL_ERR_UNSUPPORTED;
    }
    if (!(k[0] > 0.0 && k[4] > 0.0) || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
        tl_msgf(why, why_len, "k is not a camera matrix [fx, s, cx, 0, fy, cy, 0, 0, 1]");
        return TL_ERR_INPUT;
    }
    ci->fx = k[0];
    ci->skew = k[1];
    ci->cx = k[2];
    ci->fy = k[4];
    ci->cy = k[5];
    return TL_OK;
}

/* geometry_msgs/Pose after the header (and child_frame_id for Odometry). */
static int tl_decode_pose(const uint8_t *data, size_t len, int kind, uint64_t log_time,
                          tl_pose_sample_t *s, char *why, size_t why_len)
{
    tl_cdr_reader_t r;
    double p[3], q[4];
    uint16_t yaw = 0;
    int i, rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(s, 0, sizeof *s);
    s->t_ns = tl_get_header(&r);
    if (kind == K_ODOM) {
        uint32_t cl;
        (void)tl_cdr_get_string(&r, &cl);
    }
    for (i = 0; i < 3; i++) {
        p[i] = tl_cdr_get_f64(&r);
    }
    for (i = 0; i < 4; i++) {
        q[i] = tl_cdr_get_f64(&r);
    }
    if (tl_cdr_reader_status(&r) != TL_OK) {
        tl_msgf(why, why_len, "malformed pose message (CDR error at byte %lu)",
                      (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    if (s->t_ns == 0) {
        s->t_ns = log_time;
    }
    for (i = 0; i < 3; i++) {
        if (!(p[i] <= 2000000.0 && p[i] >= -2000000.0)) {
            tl_msgf(why, why_len, "position %g m is not within 2000 km of the origin", p[i]);
            return TL_ERR_INPUT;
        }
    }
    if (tl_quat_to_rpy(q[0], q[1], q[2], q[3], NULL, NULL, &yaw) != TL_OK) {
        tl_msgf(why, why_len, "orientation quaternion is zero or not finite");
        return TL_ERR_INPUT;
    }
    s->x_mm = tl_round_i32(p[0] * 1000.0);
    s->y_mm = tl_round_i32(p[1] * 1000.0);
    s->z_mm = tl_round_i32(p[2] * 1000.0);
    s->heading = yaw;
    return TL_OK;
}

static int tl_decode_can(const uint8_t *data, size_t len, uint64_t log_time, tl_can_frame_t *f,
                         char *why, size_t why_len)
{
    tl_cdr_reader_t r;
    const uint8_t *d;
    int rc = tl_cdr_reader_init(&r, data, len);
    if (rc != TL_OK) {
        tl_msgf(why, why_len, "not CDR little endian");
        return rc;
    }
    memset(f, 0, sizeof *f);
    f->t_ns = tl_get_header(&r);
    f->id = tl_cdr_get_u32(&r);
    f->is_rtr = tl_cdr_get_bool(&r);
    f->is_extended = tl_cdr_get_bool(&r);
    f->is_error = tl_cdr_get_bool(&r);
    f->dlc = tl_cdr_get_u8(&r);
    d = tl_cdr_get_raw(&r, 8);
    if (tl_cdr_reader_status(&r) != TL_OK || d == NULL) {
        tl_msgf(why, why_len, "malformed can_msgs/msg/Frame (CDR error at byte %lu)",
                      (unsigned long)r.err_pos);
        return TL_ERR_CORRUPT;
    }
    memcpy(f->data, d, 8);
    if (f->dlc > 8) {
        tl_msgf(why, why_len, "CAN dlc %u is above 8", (unsigned)f->dlc);
        return TL_ERR_INPUT;
    }
    if (f->t_ns == 0) {
        f->t_ns = log_time;
    }
    return TL_OK;
}

/* ---- reading the file -------------------------------------------------- */

typedef int (*tl_bag_msg_cb_t)(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m,
                               void *ctx);

/* Read the bag once, keeping schemas and channels, calling cb for every
 * message on a cdr channel. cb returns 0 to go on, 1 to stop early, < 0 on
 * error (with b->msg filled). */
static int tl_bag_read(tl_bag_t *b, tl_bag_msg_cb_t cb, void *ctx, int first_pass)
{
    tl_mcap_reader_t *r = NULL;
    tl_mcap_reader_options_t ro;
    tl_mcap_record_t rec;
    char err[512];
    int rc;
    tl_mcap_reader_options_default(&ro);
    ro.on_damage = TL_MCAP_ON_DAMAGE_STOP;
    err[0] = '\0';
    rc = tl_mcap_reader_open(&r, b->o->bag, &ro, err, sizeof err);
    if (rc != TL_MCAP_OK) {
        if (err[0] != '\0' && strstr(err, b->o->bag) != NULL) {
            tl_msgf(b->msg, b->msg_len, "%s", err);
        } else {
            tl_msgf(b->msg, b->msg_len, "%s: %s", b->o->bag,
                          err[0] ? err : tl_mcap_strerror(rc));
        }
        return rc;
    }
    for (;;) {
        rc = tl_mcap_reader_next(r, &rec);
        if (rc == TL_MCAP_END) {
            rc = TL_OK;
            break;
        }
        if (rc == TL_MCAP_TRUNCATED) {
            if (first_pass) {
                tl_import_warn(b->info, b->res, "%s is truncated at byte %llu: importing what "
                               "comes before", b->o->bag,
                               (unsigned long long)tl_mcap_reader_error_offset(r));
            }
            rc = TL_OK;
            break;
        }
        if (rc < 0) {
            if (rc == TL_MCAP_ERR_FORMAT) {
                tl_msgf(b->msg, b->msg_len, "%s: not an MCAP file (ROS 2 bags must be "
                              "recorded with -s mcap; a .db3 bag can be converted with "
                              "`ros2 bag convert`)", b->o->bag);
            } else if (rc == TL_MCAP_ERR_UNSUPPORTED) {
                /* rosbag2's MCAP writer compresses chunks with zstd unless
                 * told otherwise. */
                tl_msgf(b->msg, b->msg_len, "%s: %s; record the bag uncompressed (ros2 bag "
                              "record -s mcap --storage-config-file with 'compression: None')",
                              b->o->bag, tl_mcap_reader_errmsg(r));
            } else {
                tl_msgf(b->msg, b->msg_len, "%s: %s", b->o->bag, tl_mcap_reader_errmsg(r));
            }
            break;
        }
        if (rc != TL_MCAP_OK) {
            continue;
        }
        if (rec.opcode == TL_MCAP_OP_SCHEMA && first_pass) {
            size_t i;
            for (i = 0; i < b->n_schemas && b->schemas[i].id != rec.u.schema.id; i++) {
            }
            if (i == b->n_schemas) {
                if (b->n_schemas == b->cap_schemas) {
                    size_t nc = b->cap_schemas ? b->cap_schemas * 2 : 16;
                    tl_bag_schema_t *ns = (tl_bag_schema_t *)realloc(b->schemas, nc * sizeof *ns);
                    if (ns == NULL) {
                        rc = TL_ERR_NOMEM;
                        tl_msgf(b->msg, b->msg_len, "out of memory");
                        break;
                    }
                    b->schemas = ns;
                    b->cap_schemas = nc;
                }
                b->schemas[b->n_schemas].id = rec.u.schema.id;
                tl_str_copy(b->schemas[b->n_schemas].name, sizeof b->schemas[0].name,
                            rec.u.schema.name);
                b->n_schemas++;
            }
        } else if (rec.opcode == TL_MCAP_OP_CHANNEL && first_pass) {
            tl_bag_chan_t *ch = tl_bag_chan(b, rec.u.channel.id);
            if (ch == NULL) {
                if (b->n_chans == b->cap_chans) {
                    size_t nc = b->cap_chans ? b->cap_chans * 2 : 16;
                    tl_bag_chan_t *nch = (tl_bag_chan_t *)realloc(b->chans, nc * sizeof *nch);
                    if (nch == NULL) {
                        rc = TL_ERR_NOMEM;
                        tl_msgf(b->msg, b->msg_len, "out of memory");
                        break;
                    }
                    b->chans = nch;
                    b->cap_chans = nc;
                }
                ch = &b->chans[b->n_chans++];
                memset(ch, 0, sizeof *ch);
                ch->id = rec.u.channel.id;
                tl_str_copy(ch->topic, sizeof ch->topic, rec.u.channel.topic);
                snprintf(ch->type, sizeof ch->type, "%s",
                         tl_bag_schema_name(b, rec.u.channel.schema_id));
                ch->kind = tl_kind_of(ch->type);
                ch->cdr = tl_mcap_str_eq(rec.u.channel.message_encoding, "cdr");
            }
        } else if (rec.opcode == TL_MCAP_OP_MESSAGE) {
            tl_bag_chan_t *ch = tl_bag_chan(b, rec.u.message.channel_id);
            if (ch == NULL || !ch->cdr || ch->kind == K_OTHER) {
                continue;
            }
            rc = cb(b, ch, &rec.u.message, ctx);
            if (rc != 0) {
                if (rc > 0) {
                    rc = TL_OK;
                }
                break;
            }
        }
    }
    tl_mcap_reader_close(r);
    return rc;
}

/* Pass 1: stamps of every image, camera info, poses, CAN frames. */
static int tl_pass1_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx)
{
    char why[256];
    int rc;
    (void)ctx;
    ch->n_msgs++;
    if (ch->kind == K_IMAGE) {
        tl_bag_image_t im;
        rc = tl_decode_image(m->data.data, (size_t)m->data.len, &im, why, sizeof why);
        if (rc != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "%s: %s message %llu: %s", b->o->bag, ch->topic,
                          (unsigned long long)ch->n_msgs, why);
            return rc;
        }
        if (ch->n_msgs == 1) {
            snprintf(ch->encoding, sizeof ch->encoding, "%s", im.encoding);
            ch->img_class = tl_img_class_of(im.encoding);
        }
        if (tl_push_u64(&ch->stamps, &ch->n_stamps, &ch->cap_stamps,
                        im.stamp != 0 ? im.stamp : m->log_time) != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "out of memory");
            return TL_ERR_NOMEM;
        }
    } else if (ch->kind == K_INFO) {
        tl_camera_info_t ci;
        rc = tl_decode_info(m->data.data, (size_t)m->data.len, &ci, why, sizeof why);
        if (rc != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "%s: %s message %llu: %s", b->o->bag, ch->topic,
                          (unsigned long long)ch->n_msgs, why);
            return rc;
        }
        if (!ch->have_info) {
            ch->ci = ci;
            ch->have_info = 1;
        } else if (ci.width != ch->ci.width || ci.height != ch->ci.height || ci.fx != ch->ci.fx ||
                   ci.fy != ch->ci.fy || ci.cx != ch->ci.cx || ci.cy != ch->ci.cy) {
            ch->info_differs = 1;
        }
    } else if (ch->kind == K_ODOM || ch->kind == K_POSE_STAMPED) {
        tl_pose_sample_t s;
        rc = tl_decode_pose(m->data.data, (size_t)m->data.len, ch->kind, m->log_time, &s, why,
                            sizeof why);
        if (rc != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "%s: %s message %llu: %s", b->o->bag, ch->topic,
                          (unsigned long long)ch->n_msgs, why);
            return rc;
        }
        if (tl_pose_track_add(&ch->track, &s) != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "out of memory");
            return TL_ERR_NOMEM;
        }
    } else if (ch->kind == K_CAN) {
        tl_can_frame_t f;
        tl_can_log_t *cl = &ch->can;
        rc = tl_decode_can(m->data.data, (size_t)m->data.len, m->log_time, &f, why, sizeof why);
        if (rc != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "%s: %s message %llu: %s", b->o->bag, ch->topic,
                          (unsigned long long)ch->n_msgs, why);
            return rc;
        }
        if (cl->n == cl->cap) {
            size_t nc = cl->cap ? cl->cap * 2 : 256;
            tl_can_frame_t *nf = (tl_can_frame_t *)realloc(cl->f, nc * sizeof *nf);
            uint32_t *nl;
            if (nf != NULL) {
                cl->f = nf;
            }
            nl = (uint32_t *)realloc(cl->line, nc * sizeof *nl);
            if (nl != NULL) {
                cl->line = nl;
            }
            if (nf == NULL || nl == NULL) {
                tl_msgf(b->msg, b->msg_len, "out of memory");
                return TL_ERR_NOMEM;
            }
            cl->cap = nc;
        }
        cl->line[cl->n] = (uint32_t)ch->n_msgs;
        cl->f[cl->n++] = f;
    }
    return 0;
}

/* ---- choosing topics --------------------------------------------------- */

static void tl_list_topics(tl_bag_t *b, char *out, size_t cap)
{
    size_t i, n = 0;
    out[0] = '\0';
    for (i = 0; i < b->n_chans && n < cap; i++) {
        n += (size_t)snprintf(out + n, cap - n, "%s%s (%s)", i ? ", " : "", b->chans[i].topic,
                              b->chans[i].type[0] ? b->chans[i].type : "no schema");
    }
    if (b->n_chans == 0) {
        snprintf(out, cap, "none");
    }
}

/* The channel for one role. kinds: which kinds fit; cls: image class or
 * -1. Returns the channel or NULL with b->msg set (optional roles:
 * *missing = 1 and no message). */
static tl_bag_chan_t *tl_choose(tl_bag_t *b, const char *named, const int *kinds, int n_kinds,
                                int cls, const char *role, const char *option, int optional,
                                int *missing)
{
    size_t i;
    int k;
    tl_bag_chan_t *found = NULL;
    char list[1024];
    *missing = 0;
    if (named != NULL) {
        for (i = 0; i < b->n_chans; i++) {
            if (strcmp(b->chans[i].topic, named) == 0) {
                found = &b->chans[i];
                break;
            }
        }
        if (found == NULL) {
            tl_list_topics(b, list, sizeof list);
            tl_msgf(b->msg, b->msg_len, "%s: no topic %s (topics: %s)", b->o->bag, named,
                          list);
            return NULL;
        }
        for (k = 0; k < n_kinds && found->kind != kinds[k]; k++) {
        }
        if (k == n_kinds || !found->cdr) {
            tl_msgf(b->msg, b->msg_len, "%s: topic %s is %s%s, not a %s topic", b->o->bag,
                          named, found->type[0] ? found->type : "without a schema",
                          found->cdr ? "" : " (not cdr)", role);
            return NULL;
        }
        if (found->n_msgs == 0) {
            tl_msgf(b->msg, b->msg_len, "%s: topic %s has no messages", b->o->bag, named);
            return NULL;
        }
        if (cls >= 0 && found->img_class != cls) {
            tl_msgf(b->msg, b->msg_len, "%s: topic %s has images of encoding %s, not %s",
                          b->o->bag, named, found->encoding,
                          cls == IMG_COLOR ? "rgb8 or bgr8" : "16UC1, mono16 or 32FC1");
            return NULL;
        }
        return found;
    }
    {
        size_t n_found = 0, n = 0;
        list[0] = '\0';
        for (i = 0; i < b->n_chans; i++) {
            tl_bag_chan_t *c = &b->chans[i];
            for (k = 0; k < n_kinds && c->kind != kinds[k]; k++) {
            }
            if (k == n_kinds || !c->cdr || c->n_msgs == 0 || (cls >= 0 && c->img_class != cls)) {
                continue;
            }
            if (found == NULL) {
                found = c;
            }
            n_found++;
            if (n < sizeof list) {
                n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", c->topic);
            }
        }
        if (n_found == 1) {
            return found;
        }
        if (n_found > 1) {
            tl_msgf(b->msg, b->msg_len, "%s: several %s topics (%s): choose one with %s",
                          b->o->bag, role, list, option);
            return NULL;
        }
        *missing = 1;
        if (!optional) {
            tl_list_topics(b, list, sizeof list);
            tl_msgf(b->msg, b->msg_len, "%s: no %s topic (topics: %s)", b->o->bag, role,
                          list);
        }
        return NULL;
    }
}

/* Camera info: with several, the one whose namespace is the colour
 * topic's (/camera/color/camera_info for /camera/color/image_raw). */
static tl_bag_chan_t *tl_choose_info(tl_bag_t *b, const tl_bag_chan_t *color)
{
    static const int kinds[1] = {K_INFO};
    const char *slash = strrchr(color->topic, '/');
    size_t ns = slash != NULL ? (size_t)(slash - color->topic) + 1 : 0, i, hits = 0;
    tl_bag_chan_t *hit = NULL;
    int missing;
    if (b->o->info_topic == NULL && ns > 0) {
        for (i = 0; i < b->n_chans; i++) {
            tl_bag_chan_t *c = &b->chans[i];
            if (c->kind == K_INFO && c->cdr && c->have_info && strlen(c->topic) > ns &&
                memcmp(c->topic, color->topic, ns) == 0 && strchr(c->topic + ns, '/') == NULL) {
                hit = c;
                hits++;
            }
        }
        if (hits == 1) {
            return hit;
        }
    }
    return tl_choose(b, b->o->info_topic, kinds, 1, -1, "sensor_msgs/msg/CameraInfo",
                     "--info-topic", 0, &missing);
}

/* ---- the last pass ----------------------------------------------------- */

typedef struct {
    uint64_t t_ns;
    int64_t depth;              /* index of its depth message, -1: skipped */
    size_t can_lo, can_hi;
} tl_bag_frame_t;

typedef struct {
    tl_img_t img;               /* colour (RGB8) or depth copy */
    tl_depth_view_t view;       /* depth */
    int held;
} tl_held_t;

typedef struct {
    tl_bag_chan_t *color, *depth, *pose, *can;
    tl_bag_frame_t *fr;         /* per colour message */
    size_t n_color;
    uint32_t *need;             /* per depth message: colour frames still to use it */
    tl_held_t *cimg, *dimg;
    size_t ci_seen, di_seen;    /* messages seen so far in this pass */
    size_t next;                /* next colour index to emit */
    uint64_t held_bytes;
    tl_import_sink_t *sink;
    const tl_config_t *cfg;
    tl_bumper_layout_t layout;
    tl_bumper_state_t bstate;
    tl_bump_t *bumps;
    uint32_t can_ignored, pose_far;
    /* fit pass */
    tl_held_t fit[TL_BAG_FIT_FRAMES];
    uint32_t n_fit;
    size_t fit_want[TL_BAG_FIT_FRAMES]; /* depth messages of the first frames */
    uint32_t n_fit_want;
} tl_bag_run_t;

static int tl_copy_color(tl_bag_t *b, const tl_bag_chan_t *ch, const tl_bag_image_t *im,
                         tl_held_t *h, size_t index)
{
    char why[256];
    uint32_t y, x, row;
    int bgr;
    if (tl_img_class_of(im->encoding) != IMG_COLOR) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: encoding %s is not rgb8 or bgr8",
                      b->o->bag, ch->topic, (unsigned long)index + 1, im->encoding);
        return TL_ERR_UNSUPPORTED;
    }
    if (tl_image_layout_ok(im, 3, why, sizeof why) != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                      (unsigned long)index + 1, why);
        return TL_ERR_INPUT;
    }
    if (im->width > TL_MAX_IMAGE_W || im->height > TL_MAX_IMAGE_H) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: image is %ux%u, larger than "
                      "TL_MAX_IMAGE_W x TL_MAX_IMAGE_H = %ux%u of this build", b->o->bag,
                      ch->topic, (unsigned long)index + 1, (unsigned)im->width,
                      (unsigned)im->height, (unsigned)TL_MAX_IMAGE_W, (unsigned)TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    row = im->width * 3u;
    memset(&h->img, 0, sizeof h->img);
    h->img.data = (uint8_t *)malloc((size_t)row * im->height);
    if (h->img.data == NULL) {
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    h->img.width = im->width;
    h->img.height = im->height;
    h->img.channels = 3;
    h->img.depth_bytes = 1;
    h->img.stride = row;
    bgr = strcmp(im->encoding, "bgr8") == 0;
    for (y = 0; y < im->height; y++) {
        const uint8_t *src = im->data + (size_t)y * im->step;
        uint8_t *dst = h->img.data + (size_t)y * row;
        if (!bgr) {
            memcpy(dst, src, row);
        } else {
            for (x = 0; x < im->width; x++) {
                dst[3 * x + 0] = src[3 * x + 2];
                dst[3 * x + 1] = src[3 * x + 1];
                dst[3 * x + 2] = src[3 * x + 0];
            }
        }
    }
    h->held = 1;
    return TL_OK;
}

static int tl_copy_depth(tl_bag_t *b, const tl_bag_chan_t *ch, const tl_bag_image_t *im,
                         tl_held_t *h, size_t index)
{
    char why[256];
    uint32_t y, bpp, row;
    int is_f32 = strcmp(im->encoding, "32FC1") == 0;
    if (tl_img_class_of(im->encoding) != IMG_DEPTH) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: encoding %s is not 16UC1, mono16 "
                      "or 32FC1", b->o->bag, ch->topic, (unsigned long)index + 1, im->encoding);
        return TL_ERR_UNSUPPORTED;
    }
    bpp = is_f32 ? 4u : 2u;
    if (tl_image_layout_ok(im, bpp, why, sizeof why) != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                      (unsigned long)index + 1, why);
        return TL_ERR_INPUT;
    }
    if (im->width > TL_MAX_IMAGE_W || im->height > TL_MAX_IMAGE_H) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: depth image is %ux%u, larger than "
                      "TL_MAX_IMAGE_W x TL_MAX_IMAGE_H = %ux%u", b->o->bag, ch->topic,
                      (unsigned long)index + 1, (unsigned)im->width, (unsigned)im->height,
                      (unsigned)TL_MAX_IMAGE_W, (unsigned)TL_MAX_IMAGE_H);
        return TL_ERR_IMAGE_CAPACITY;
    }
    row = im->width * bpp;
    memset(&h->img, 0, sizeof h->img);
    h->img.data = (uint8_t *)malloc((size_t)row * im->height);
    if (h->img.data == NULL) {
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    for (y = 0; y < im->height; y++) {
        memcpy(h->img.data + (size_t)y * row, im->data + (size_t)y * im->step, row);
    }
    h->img.width = im->width;
    h->img.height = im->height;
    h->img.channels = 1;
    h->img.depth_bytes = (uint32_t)(is_f32 ? 4u : 2u);
    h->img.stride = row;
    memset(&h->view, 0, sizeof h->view);
    h->view.width = im->width;
    h->view.height = im->height;
    h->view.stride = row;
    h->view.kind = (uint8_t)(is_f32 ? TL_DEPTH_F32 : TL_DEPTH_U16);
    h->view.big_endian = im->big_endian ? 1u : 0u;
    h->view.data = h->img.data;
    h->view.units_per_metre = 1000.0; /* 16UC1 / mono16: millimetres (REP-118) */
    h->held = 1;
    return TL_OK;
}

static void tl_held_free(tl_held_t *h)
{
    free(h->img.data);
    memset(h, 0, sizeof *h);
}

/* The fit pass: the depth images of the first paired colour frames. */
static int tl_fit_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx)
{
    tl_bag_run_t *run = (tl_bag_run_t *)ctx;
    size_t j, k;
    int wanted = 0, rc;
    tl_bag_image_t im;
    char why[256];
    if (ch != run->depth) {
        return 0;
    }
    j = run->di_seen++;
    for (k = 0; k < run->n_fit_want; k++) {
        if (run->fit_want[k] == j) {
            wanted = 1;
        }
    }
    if (!wanted) {
        return 0;
    }
    rc = tl_decode_image(m->data.data, (size_t)m->data.len, &im, why, sizeof why);
    if (rc != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                      (unsigned long)j + 1, why);
        return rc;
    }
    rc = tl_copy_depth(b, ch, &im, &run->fit[run->n_fit], j);
    if (rc != TL_OK) {
        return rc;
    }
    if (im.width != run->cfg->image_width || im.height != run->cfg->image_height) {
        tl_msgf(b->msg, b->msg_len, "size mismatch: %s message %lu is %ux%u, the camera "
                      "info gives %ux%u", ch->topic, (unsigned long)j + 1, (unsigned)im.width,
                      (unsigned)im.height, (unsigned)run->cfg->image_width,
                      (unsigned)run->cfg->image_height);
        return TL_ERR_IMAGE_SIZE;
    }
    run->n_fit++;
    return run->n_fit == run->n_fit_want ? 1 : 0;
}

static int tl_emit_ready(tl_bag_t *b, tl_bag_run_t *run)
{
    while (run->next < run->n_color) {
        tl_bag_frame_t *f = &run->fr[run->next];
        tl_held_t *c, *d;
        tl_image_t img;
        tl_pose_t pose;
        uint32_t nb = 0;
        size_t k;
        int rc = TL_OK;
        char why[512];
        if (f->depth < 0) {
            run->next++;
            continue;
        }
        c = &run->cimg[run->next];
        d = &run->dimg[f->depth];
        if (!c->held || !d->held) {
            return TL_OK;
        }
        if (d->view.width != c->img.width || d->view.height != c->img.height) {
            tl_msgf(b->msg, b->msg_len, "size mismatch: %s message %lu is %ux%u but its "
                          "depth image (%s message %lld) is %ux%u", run->color->topic,
                          (unsigned long)run->next + 1, (unsigned)c->img.width,
                          (unsigned)c->img.height, run->depth->topic, (long long)f->depth + 1,
                          (unsigned)d->view.width, (unsigned)d->view.height);
            return TL_ERR_IMAGE_SIZE;
        }
        if (c->img.width != run->cfg->image_width || c->img.height != run->cfg->image_height) {
            tl_msgf(b->msg, b->msg_len, "size mismatch: %s message %lu is %ux%u, the camera "
                          "info gives %ux%u", run->color->topic, (unsigned long)run->next + 1,
                          (unsigned)c->img.width, (unsigned)c->img.height,
                          (unsigned)run->cfg->image_width, (unsigned)run->cfg->image_height);
            return TL_ERR_IMAGE_SIZE;
        }
        memset(&pose, 0, sizeof pose);
        if (run->pose != NULL) {
            uint64_t gap = 0;
            tl_pose_track_at(&run->pose->track, f->t_ns, b->o->c.pose_interp, &pose, &gap);
            if (gap > 1000000000ull) {
                if (run->pose_far == 0) {
                    tl_import_warn(b->info, b->res, "%s message %lu: the nearest pose on %s is "
                                   "%.3f s away", run->color->topic, (unsigned long)run->next + 1,
                                   run->pose->topic, (double)gap / 1e9);
                } else {
                    b->res->warnings++;
                }
                run->pose_far++;
            }
        }
        for (k = f->can_lo; k < f->can_hi && rc == TL_OK; k++) {
            uint32_t got = 0;
            int mr = tl_bumper_can_map(&run->layout, &run->bstate, &run->can->can.f[k],
                                       run->bumps + nb, &got, why, sizeof why);
            if (mr < 0) {
                tl_msgf(b->msg, b->msg_len, "%s message %u: %s", run->can->topic,
                              (unsigned)run->can->can.line[k], why);
                return mr;
            }
            if (mr > 0) {
                if (run->can_ignored < TL_BAG_WARN_SHOWN) {
                    tl_import_warn(b->info, b->res, "%s message %u: %s", run->can->topic,
                                   (unsigned)run->can->can.line[k], why);
                } else {
                    b->res->warnings++;
                }
                run->can_ignored++;
            }
            nb += got;
        }
        memset(&img, 0, sizeof img);
        img.width = (uint16_t)c->img.width;
        img.height = (uint16_t)c->img.height;
        img.stride = c->img.stride;
        img.data = c->img.data;
        rc = tl_import_sink_frame(run->sink, f->t_ns, &img, &d->view, &pose, run->bumps, nb,
                                  run->can != NULL ? run->can->can.f + f->can_lo : NULL,
                                  (uint32_t)(f->can_hi - f->can_lo), why, sizeof why);
        if (rc != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "%s message %lu: %s", run->color->topic,
                          (unsigned long)run->next + 1, why);
            return rc;
        }
        run->held_bytes -= (uint64_t)c->img.stride * c->img.height;
        tl_held_free(c);
        if (--run->need[f->depth] == 0) {
            run->held_bytes -= (uint64_t)d->img.stride * d->img.height;
            tl_held_free(d);
        }
        run->next++;
    }
    return TL_OK;
}

static int tl_pass3_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx)
{
    tl_bag_run_t *run = (tl_bag_run_t *)ctx;
    tl_bag_image_t im;
    char why[256];
    int rc;
    size_t idx;
    if (ch != run->color && ch != run->depth) {
        return 0;
    }
    if (ch == run->color) {
        idx = run->ci_seen++;
        if (idx >= run->n_color || run->fr[idx].depth < 0) {
            return 0;
        }
    } else {
        idx = run->di_seen++;
        if (idx >= run->depth->n_stamps || run->need[idx] == 0) {
            return 0;
        }
    }
    rc = tl_decode_image(m->data.data, (size_t)m->data.len, &im, why, sizeof why);
    if (rc != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                      (unsigned long)idx + 1, why);
        return rc;
    }
    if (ch == run->color) {
        rc = tl_copy_color(b, ch, &im, &run->cimg[idx], idx);
        if (rc == TL_OK) {
            run->held_bytes += (uint64_t)run->cimg[idx].img.stride * run->cimg[idx].img.height;
        }
    } else {
        rc = tl_copy_depth(b, ch, &im, &run->dimg[idx], idx);
        if (rc == TL_OK) {
            run->held_bytes += (uint64_t)run->dimg[idx].img.stride * run->dimg[idx].img.height;
        }
    }
    if (rc != TL_OK) {
        return rc;
    }
    rc = tl_emit_ready(b, run);
    if (rc != TL_OK) {
        return rc;
    }
    if (run->held_bytes > TL_BAG_MAX_HELD_BYTES) {
        tl_msgf(b->msg, b->msg_len, "%s: more than %llu MiB of images wait for their "
                      "colour/depth partner: the bag is too far out of time order", b->o->bag,
                      (unsigned long long)(TL_BAG_MAX_HELD_BYTES >> 20));
        return TL_ERR_NOMEM;
    }
    return 0;
}

/* ---- the importer ------------------------------------------------------ */

/* Pair each colour image with the nearest depth stamp; skip those without
 * one within max_dt and those whose time does not increase. */
static int tl_pair(tl_bag_t *b, tl_bag_run_t *run, uint64_t max_dt_ns)
{
    size_t n_d = run->depth->n_stamps, k, i;
    size_t *order = NULL;
    uint32_t far = 0, back = 0;
    uint64_t last = 0;
    int have_last = 0;
    run->n_color = run->color->n_stamps;
    run->fr = (tl_bag_frame_t *)calloc(run->n_color ? run->n_color : 1, sizeof *run->fr);
    run->need = (uint32_t *)calloc(n_d ? n_d : 1, sizeof *run->need);
    order = (size_t *)malloc((n_d ? n_d : 1) * sizeof *order);
    if (run->fr == NULL || run->need == NULL || order == NULL) {
        free(order);
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    /* Depth indices by stamp (insertion sort: stable, linear for bags in
     * order). */
    for (i = 0; i < n_d; i++) {
        size_t j = i;
        while (j > 0 && run->depth->stamps[order[j - 1]] > run->depth->stamps[i]) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = i;
    }
    for (k = 0; k < run->n_color; k++) {
        uint64_t t = run->color->stamps[k], best_dt = UINT64_MAX;
        size_t lo = 0, hi = n_d, best = 0;
        run->fr[k].t_ns = t;
        run->fr[k].depth = -1;
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;
            if (run->depth->stamps[order[mid]] < t) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        /* Candidates: order[lo - 1] (before t) and order[lo] (at or after);
         * ties go to the earlier. */
        if (lo > 0) {
            best = order[lo - 1];
            best_dt = t - run->depth->stamps[best];
        }
        if (lo < n_d && run->depth->stamps[order[lo]] - t < best_dt) {
            best = order[lo];
            best_dt = run->depth->stamps[best] - t;
        }
        if (n_d == 0 || best_dt > max_dt_ns) {
            if (far < TL_BAG_WARN_SHOWN) {
                tl_import_warn(b->info, b->res, "%s message %lu skipped: no depth image within "
                               "%.3f s", run->color->topic, (unsigned long)k + 1,
                               (double)max_dt_ns / 1e9);
            } else {
                b->res->warnings++;
            }
            far++;
            continue;
        }
        if (have_last && t <= last) {
            if (back < TL_BAG_WARN_SHOWN) {
                tl_import_warn(b->info, b->res, "%s message %lu skipped: its stamp does not "
                               "increase", run->color->topic, (unsigned long)k + 1);
            } else {
                b->res->warnings++;
            }
            back++;
            continue;
        }
        run->fr[k].depth = (int64_t)best;
        run->need[best]++;
        last = t;
        have_last = 1;
    }
    free(order);
    if (far > TL_BAG_WARN_SHOWN && b->info != NULL) {
        fprintf(b->info, "warning: ... %u colour images without a depth image in all\n",
                (unsigned)far);
    }
    if (back > TL_BAG_WARN_SHOWN && b->info != NULL) {
        fprintf(b->info, "warning: ... %u colour images out of time order in all\n",
                (unsigned)back);
    }
    return TL_OK;
}

int tl_import_bag(const tl_import_bag_opts_t *o, tl_import_result_t *res, char *msg,
                  size_t msg_len)
{
    static const int k_image[1] = {K_IMAGE};
    static const int k_pose[2] = {K_ODOM, K_POSE_STAMPED};
    static const int k_can[1] = {K_CAN};
    tl_import_result_t local_res;
    tl_bag_t b;
    tl_bag_run_t run;
    tl_bag_chan_t *info_ch;
    tl_import_sink_t sink;
    tl_config_t cfg;
    tl_mount_t mount;
    int rc, missing, sink_open = 0;
    size_t i, n_frames = 0;
    char note[1024];
    uint64_t max_dt_ns;

    if (msg != NULL && msg_len > 0) {
        msg[0] = '\0';
    }
    if (o == NULL || o->bag == NULL) {
        tl_msgf(msg, msg_len, "import: no bag given");
        return TL_ERR_NULL;
    }
    if (res == NULL) {
        res = &local_res;
    }
    memset(res, 0, sizeof *res);
    memset(&b, 0, sizeof b);
    memset(&run, 0, sizeof run);
    b.o = o;
    b.res = res;
    b.info = o->c.info;
    b.msg = msg;
    b.msg_len = msg_len;
    max_dt_ns = (uint64_t)tl_round_i64((o->max_dt > 0.0 ? o->max_dt : 0.05) * 1e9);

    rc = tl_bag_read(&b, tl_pass1_cb, NULL, 1);
    if (rc != TL_OK) {
        goto done;
    }
    {
        int any_image = 0;
        for (i = 0; i < b.n_chans; i++) {
            any_image |= b.chans[i].kind == K_IMAGE && b.chans[i].n_msgs > 0;
        }
        if (!any_image) {
            char list[1024];
            tl_list_topics(&b, list, sizeof list);
            tl_msgf(msg, msg_len, "%s: the bag has no images (no sensor_msgs/msg/Image "
                          "messages; topics: %s)", o->bag, list);
            rc = TL_ERR_INPUT;
            goto done;
        }
    }
    run.color = tl_choose(&b, o->color_topic, k_image, 1, IMG_COLOR, "colour image (rgb8/bgr8)",
                          "--color-topic", 0, &missing);
    if (run.color == NULL) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    run.depth = tl_choose(&b, o->depth_topic, k_image, 1, IMG_DEPTH,
                          "depth image (16UC1/mono16/32FC1)", "--depth-topic", 0, &missing);
    if (run.depth == NULL) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    info_ch = tl_choose_info(&b, run.color);
    if (info_ch == NULL) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    run.pose = tl_choose(&b, o->pose_topic, k_pose, 2, -1,
                         "pose (nav_msgs/msg/Odometry or geometry_msgs/msg/PoseStamped)",
                         "--pose-topic", 1, &missing);
    if (run.pose == NULL && !missing) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    run.can = tl_choose(&b, o->can_topic, k_can, 1, -1, "CAN (can_msgs/msg/Frame)",
                        "--can-topic", 1, &missing);
    if (run.can == NULL && !missing) {
        rc = TL_ERR_INPUT;
        goto done;
    }
    if (b.info != NULL) {
        fprintf(b.info, "import: colour %s (%s, %llu), depth %s (%s, %llu), camera %s%s%s\n",
                run.color->topic, run.color->encoding, (unsigned long long)run.color->n_msgs,
                run.depth->topic, run.depth->encoding, (unsigned long long)run.depth->n_msgs,
                info_ch->topic, run.pose ? ", pose " : "", run.pose ? run.pose->topic : "");
    }
    if (run.pose == NULL) {
        tl_import_warn(b.info, res, "%s has no pose topic: the vehicle is taken as stationary at "
                       "the origin, facing east; driving experience will not be learned", o->bag);
    } else {
        size_t dropped = tl_pose_track_sort(&run.pose->track);
        if (dropped > 0) {
            tl_import_warn(b.info, res, "%s: %lu pose(s) with a repeated stamp ignored",
                           run.pose->topic, (unsigned long)dropped);
        }
    }
    if (info_ch->info_differs) {
        tl_import_warn(b.info, res, "%s: the camera info changes during the bag; using the first",
                       info_ch->topic);
    }

    /* Camera and config. */
    if (info_ch->ci.distortion_nonzero) {
        tl_import_warn(b.info, res, "%s: distortion coefficients (%s) ignored: the images must "
                       "already be rectified", info_ch->topic, info_ch->ci.distortion_model);
    }
    if (info_ch->ci.skew != 0.0) {
        tl_import_warn(b.info, res, "%s: camera matrix skew %g ignored", info_ch->topic,
                       info_ch->ci.skew);
    }
    tl_config_default(&cfg);
    rc = tl_camera_info_to_config(&info_ch->ci, &cfg, note, sizeof note);
    if (rc != TL_OK) {
        tl_msgf(msg, msg_len, "%s: %s", info_ch->topic, note);
        goto done;
    }
    run.cfg = &cfg;

    rc = tl_pair(&b, &run, max_dt_ns);
    if (rc != TL_OK) {
        goto done;
    }
    for (i = 0; i < run.n_color; i++) {
        n_frames += run.fr[i].depth >= 0;
    }
    if (n_frames == 0) {
        tl_msgf(msg, msg_len, "%s: no colour image on %s has a depth image on %s within "
                      "%.3f s", o->bag, run.color->topic, run.depth->topic,
                      (double)max_dt_ns / 1e9);
        rc = TL_ERR_INPUT;
        goto done;
    }

    /* Bumper CAN frames, assigned to the first frame at or after them. */
    tl_bumper_layout_default(&run.layout);
    if (o->c.bumper_layout != NULL) {
        rc = tl_bumper_layout_parse(o->c.bumper_layout, &run.layout, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
    }
    if (run.can != NULL) {
        size_t k = 0, most = 0;
        tl_can_log_t *cl = &run.can->can;
        /* Stable sort by time (bags are nearly in order). */
        for (i = 1; i < cl->n; i++) {
            tl_can_frame_t f = cl->f[i];
            uint32_t ln = cl->line[i];
            size_t j = i;
            while (j > 0 && cl->f[j - 1].t_ns > f.t_ns) {
                cl->f[j] = cl->f[j - 1];
                cl->line[j] = cl->line[j - 1];
                j--;
            }
            cl->f[j] = f;
            cl->line[j] = ln;
        }
        for (i = 0; i < run.n_color; i++) {
            if (run.fr[i].depth < 0) {
                continue;
            }
            run.fr[i].can_lo = k;
            while (k < cl->n && cl->f[k].t_ns <= run.fr[i].t_ns) {
                k++;
            }
            run.fr[i].can_hi = k;
            most = run.fr[i].can_hi - run.fr[i].can_lo > most ? run.fr[i].can_hi - run.fr[i].can_lo
                                                               : most;
        }
        if (cl->n > k) {
            tl_import_warn(b.info, res, "%s: %lu CAN frame(s) after the last image are dropped",
                           run.can->topic, (unsigned long)(cl->n - k));
        }
        run.bumps = (tl_bump_t *)malloc((most ? most : 1) * TL_BUMPS_PER_FRAME_MAX *
                                        sizeof *run.bumps);
        if (run.bumps == NULL) {
            tl_msgf(msg, msg_len, "out of memory");
            rc = TL_ERR_NOMEM;
            goto done;
        }
    }

    /* Mounting: given, or fitted to the first paired depth images. */
    if (o->c.mount != NULL) {
        mount = *o->c.mount;
    } else {
        tl_depth_view_t views[TL_BAG_FIT_FRAMES];
        for (i = 0; i < run.n_color && run.n_fit_want < TL_BAG_FIT_FRAMES; i++) {
            uint32_t k;
            int dup = 0;
            if (run.fr[i].depth < 0) {
                continue;
            }
            for (k = 0; k < run.n_fit_want; k++) {
                dup |= run.fit_want[k] == (size_t)run.fr[i].depth;
            }
            if (!dup) {
                run.fit_want[run.n_fit_want++] = (size_t)run.fr[i].depth;
            }
        }
        run.di_seen = 0;
        rc = tl_bag_read(&b, tl_fit_cb, &run, 0);
        for (i = 0; i < run.n_fit; i++) {
            views[i] = run.fit[i].view;
        }
        if (rc == TL_OK && run.n_fit == 0) {
            tl_msgf(msg, msg_len, "%s: no depth image for the ground fit", o->bag);
            rc = TL_ERR_INPUT;
        }
        if (rc == TL_OK) {
            rc = tl_ground_fit(views, run.n_fit, &cfg, &o->c.fit, &res->fit, msg, msg_len);
        }
        for (i = 0; i < TL_BAG_FIT_FRAMES; i++) {
            tl_held_free(&run.fit[i]);
        }
        if (rc != TL_OK) {
            goto done;
        }
        res->fitted = 1;
        mount = res->fit.mount;
        if (b.info != NULL) {
            fprintf(b.info, "import: no --mount: fitting the ground plane to the lower half of "
                    "the first %u depth image(s)\n", (unsigned)run.n_fit);
        }
        tl_import_print_fit(b.info, &res->fit, &o->c.fit);
    }
    tl_mount_to_config(&mount, &cfg);

    /* The log. */
    run.cimg = (tl_held_t *)calloc(run.n_color ? run.n_color : 1, sizeof *run.cimg);
    run.dimg = (tl_held_t *)calloc(run.depth->n_stamps ? run.depth->n_stamps : 1,
                                   sizeof *run.dimg);
    if (run.cimg == NULL || run.dimg == NULL) {
        tl_msgf(msg, msg_len, "out of memory");
        rc = TL_ERR_NOMEM;
        goto done;
    }
    {
        char source[1200];
        snprintf(source, sizeof source, "import bag %s", o->bag);
        rc = tl_import_sink_open(&sink, &o->c, &cfg, source, res, msg, msg_len);
        if (rc != TL_OK) {
            goto done;
        }
        sink_open = 1;
    }
    run.sink = &sink;
    run.ci_seen = 0;
    run.di_seen = 0;
    run.next = 0;
    rc = tl_bag_read(&b, tl_pass3_cb, &run, 0);
    if (rc == TL_OK) {
        rc = tl_emit_ready(&b, &run);
    }
    if (rc == TL_OK && run.next < run.n_color) {
        tl_msgf(msg, msg_len, "%s: %s message %lu: its depth image was not found on the "
                      "second reading (the file changed?)", o->bag, run.color->topic,
                      (unsigned long)run.next + 1);
        rc = TL_ERR_CORRUPT;
    }
    if (rc == TL_OK && run.can_ignored > TL_BAG_WARN_SHOWN && b.info != NULL) {
        fprintf(b.info, "warning: ... %u CAN frames ignored in all\n", (unsigned)run.can_ignored);
    }

done:
    if (sink_open) {
        int crc = tl_import_sink_close(&sink, rc == TL_OK, rc == TL_OK ? msg : NULL,
                                       rc == TL_OK ? msg_len : 0);
        if (rc == TL_OK) {
            rc = crc;
        }
    }
    if (run.cimg != NULL) {
        for (i = 0; i < run.n_color; i++) {
            tl_held_free(&run.cimg[i]);
        }
    }
    if (run.dimg != NULL && run.depth != NULL) {
        for (i = 0; i < run.depth->n_stamps; i++) {
            tl_held_free(&run.dimg[i]);
        }
    }
    free(run.cimg);
    free(run.dimg);
    free(run.fr);
    free(run.need);
    free(run.bumps);
    tl_bag_free(&b);
    return rc;
}
