/*
 * Topic discovery and selection for the bag importer: the read loop over
 * the bag (used by every pass), the first pass, which keeps every
 * channel's schema, image and cloud stamps, camera info, poses, CAN frames
 * and the static transforms, and
 * the choice of a channel for each role (colour, depth, camera info, pose,
 * CAN), by name or by type.
 */
#include "import_internal.h"

#include <stdlib.h>
#include <string.h>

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

void tl_bag_free(tl_bag_t *b)
{
    size_t i;
    for (i = 0; i < b->n_chans; i++) {
        free(b->chans[i].stamps);
        tl_pose_track_free(&b->chans[i].track);
        tl_can_log_free(&b->chans[i].can);
    }
    free(b->chans);
    free(b->schemas);
    free(b->tf);
    b->chans = NULL;
    b->schemas = NULL;
    b->tf = NULL;
    b->n_chans = b->n_schemas = b->n_tf = 0;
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

/* ---- reading the file -------------------------------------------------- */

/* Read the bag once, keeping schemas and channels, calling cb for every
 * message on a cdr channel. cb returns 0 to go on, 1 to stop early, < 0 on
 * error (with b->msg filled). */
int tl_bag_read(tl_bag_t *b, tl_bag_msg_cb_t cb, void *ctx, int first_pass)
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
                ch->kind = tl_bag_kind_of(ch->type);
                ch->cdr = tl_mcap_str_eq(rec.u.channel.message_encoding, "cdr");
            }
        } else if (rec.opcode == TL_MCAP_OP_MESSAGE) {
            tl_bag_chan_t *ch = tl_bag_chan(b, rec.u.message.channel_id);
            if (ch == NULL || !ch->cdr || ch->kind == TL_BAG_KIND_OTHER) {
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

/* "bag: topic message N: why", returning rc. */
static int msg_fail(tl_bag_t *b, const tl_bag_chan_t *ch, const char *why, int rc)
{
    tl_msgf(b->msg, b->msg_len, "%s: %s message %llu: %s", b->o->bag, ch->topic,
            (unsigned long long)ch->n_msgs, why);
    return rc;
}

/* An image's or cloud's time: its header stamp, else the log time. */
static int take_stamp(tl_bag_t *b, tl_bag_chan_t *ch, uint64_t stamp, uint64_t log_time)
{
    if (tl_push_u64(&ch->stamps, &ch->n_stamps, &ch->cap_stamps,
                    stamp != 0 ? stamp : log_time) != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    return 0;
}

/* Pass 1: stamps of every image, camera info, poses, CAN frames. */
int tl_bag_pass1_cb(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m, void *ctx)
{
    char why[256];
    int rc;
    (void)ctx;
    ch->n_msgs++;
    if (ch->kind == TL_BAG_KIND_IMAGE) {
        tl_bag_image_t im;
        rc = tl_bag_decode_image(m->data.data, (size_t)m->data.len, &im, why, sizeof why);
        if (rc != TL_OK) {
            return msg_fail(b, ch, why, rc);
        }
        if (ch->n_msgs == 1) {
            snprintf(ch->encoding, sizeof ch->encoding, "%s", im.encoding);
            ch->img_class = tl_bag_img_class_of(im.encoding);
        }
        return take_stamp(b, ch, im.stamp, m->log_time);
    } else if (ch->kind == TL_BAG_KIND_CLOUD) {
        tl_bag_cloud_t c;
        rc = tl_bag_decode_cloud(m->data.data, (size_t)m->data.len, &c, why, sizeof why);
        if (rc != TL_OK) {
            return msg_fail(b, ch, why, rc);
        }
        if (ch->n_msgs == 1) {
            (void)tl_bag_header_frame(m->data.data, (size_t)m->data.len, ch->frame_id,
                                      sizeof ch->frame_id);
        }
        return take_stamp(b, ch, c.stamp, m->log_time);
    } else if (ch->kind == TL_BAG_KIND_TF) {
        return tl_bag_tf_take(b, ch, m);
    } else if (ch->kind == TL_BAG_KIND_INFO) {
        tl_camera_info_t ci;
        rc = tl_bag_decode_info(m->data.data, (size_t)m->data.len, &ci, why, sizeof why);
        if (rc != TL_OK) {
            return msg_fail(b, ch, why, rc);
        }
        if (!ch->have_info) {
            ch->ci = ci;
            ch->have_info = 1;
            (void)tl_bag_header_frame(m->data.data, (size_t)m->data.len, ch->frame_id,
                                      sizeof ch->frame_id);
        } else if (ci.width != ch->ci.width || ci.height != ch->ci.height || ci.fx != ch->ci.fx ||
                   ci.fy != ch->ci.fy || ci.cx != ch->ci.cx || ci.cy != ch->ci.cy) {
            ch->info_differs = 1;
        }
    } else if (ch->kind == TL_BAG_KIND_ODOM || ch->kind == TL_BAG_KIND_POSE_STAMPED) {
        tl_pose_sample_t s;
        rc = tl_bag_decode_pose(m->data.data, (size_t)m->data.len, ch->kind, m->log_time, &s, why,
                                sizeof why);
        if (rc != TL_OK) {
            return msg_fail(b, ch, why, rc);
        }
        if (tl_pose_track_add(&ch->track, &s) != TL_OK) {
            tl_msgf(b->msg, b->msg_len, "out of memory");
            return TL_ERR_NOMEM;
        }
    } else if (ch->kind == TL_BAG_KIND_CAN) {
        tl_can_frame_t f;
        tl_can_log_t *cl = &ch->can;
        rc = tl_bag_decode_can(m->data.data, (size_t)m->data.len, m->log_time, &f, why, sizeof why);
        if (rc != TL_OK) {
            return msg_fail(b, ch, why, rc);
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

void tl_bag_list_topics(tl_bag_t *b, char *out, size_t cap)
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
tl_bag_chan_t *tl_bag_choose(tl_bag_t *b, const char *named, const int *kinds, int n_kinds,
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
            tl_bag_list_topics(b, list, sizeof list);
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
                          cls == TL_BAG_IMG_COLOR ? "rgb8 or bgr8" : "16UC1, mono16 or 32FC1");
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
            tl_bag_list_topics(b, list, sizeof list);
            tl_msgf(b->msg, b->msg_len, "%s: no %s topic (topics: %s)", b->o->bag, role,
                          list);
        }
        return NULL;
    }
}

/* Camera info: with several, the one whose namespace is the colour
 * topic's (/camera/color/camera_info for /camera/color/image_raw). */
tl_bag_chan_t *tl_bag_choose_info(tl_bag_t *b, const tl_bag_chan_t *color)
{
    static const int kinds[1] = {TL_BAG_KIND_INFO};
    const char *slash = strrchr(color->topic, '/');
    size_t ns = slash != NULL ? (size_t)(slash - color->topic) + 1 : 0, i, hits = 0;
    tl_bag_chan_t *hit = NULL;
    int missing;
    if (b->o->info_topic == NULL && ns > 0) {
        for (i = 0; i < b->n_chans; i++) {
            tl_bag_chan_t *c = &b->chans[i];
            if (c->kind == TL_BAG_KIND_INFO && c->cdr && c->have_info && strlen(c->topic) > ns &&
                memcmp(c->topic, color->topic, ns) == 0 && strchr(c->topic + ns, '/') == NULL) {
                hit = c;
                hits++;
            }
        }
        if (hits == 1) {
            return hit;
        }
    }
    return tl_bag_choose(b, b->o->info_topic, kinds, 1, -1, "sensor_msgs/msg/CameraInfo",
                         "--info-topic", 0, &missing);
}
