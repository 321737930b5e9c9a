/*
 * Point clouds in a bag (sensor_msgs/msg/PointCloud2, from a lidar or a
 * stereo camera) instead of depth images: the bag's /tf_static tree, the
 * transform from a cloud's frame to the camera's (the frame of its
 * CameraInfo: the optical frame, x right, y down, z forward), and each
 * cloud's finite points moved into that frame, for tl_cloud_to_points.
 *
 * Only /tf_static is read: sensors are fixed to the vehicle, and /tf's
 * transforms (odom -> base_link) move. A chain through the tree may go
 * either way along each link (child to parent, or parent to child).
 */
#include "import_internal.h"

#include <stdlib.h>
#include <string.h>

/* Links of a chain: no tf tree is deeper than this. */
#define TL_TF_MAX_DEPTH 64

typedef struct {
    tl_bag_t *b;
} tf_ctx_t;

static int tf_add(void *vctx, const char *parent, const char *child, const double t[3],
                  const double q[4])
{
    tl_bag_t *b = ((tf_ctx_t *)vctx)->b;
    tl_bag_tf_t *e;
    size_t i;
    for (i = 0; i < b->n_tf; i++) {
        if (strcmp(b->tf[i].child, child) == 0) {
            return TL_OK; /* static: the first is the one */
        }
    }
    if (b->n_tf == b->cap_tf) {
        size_t nc = b->cap_tf ? b->cap_tf * 2 : 16;
        tl_bag_tf_t *n = (tl_bag_tf_t *)realloc(b->tf, nc * sizeof *n);
        if (n == NULL) {
            tl_msgf(b->msg, b->msg_len, "out of memory");
            return TL_ERR_NOMEM;
        }
        b->tf = n;
        b->cap_tf = nc;
    }
    e = &b->tf[b->n_tf];
    snprintf(e->parent, sizeof e->parent, "%s", parent);
    snprintf(e->child, sizeof e->child, "%s", child);
    if (tl_rigid_from_quat(&e->pose, t, q) != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: /tf_static: the rotation of %s in %s is zero or not "
                "finite", b->o->bag, child, parent);
        return TL_ERR_INPUT;
    }
    b->n_tf++;
    return TL_OK;
}

int tl_bag_tf_take(tl_bag_t *b, tl_bag_chan_t *ch, const tl_mcap_message_t *m)
{
    tf_ctx_t ctx;
    char why[256];
    int rc;
    if (strcmp(ch->topic, "/tf_static") != 0) {
        return TL_OK;
    }
    ctx.b = b;
    why[0] = '\0';
    rc = tl_bag_decode_tf(m->data.data, (size_t)m->data.len, tf_add, &ctx, why, sizeof why);
    if (rc != TL_OK && why[0] != '\0') {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %llu: %s", b->o->bag, ch->topic,
                (unsigned long long)ch->n_msgs, why);
    }
    return rc;
}

/* frame's pose in the root of its tree (the transform taking its points
 * there), and that root's name. */
static int to_root(const tl_bag_t *b, const char *frame, tl_rigid_t *x, const char **root)
{
    int depth;
    tl_rigid_identity(x);
    *root = frame;
    for (depth = 0; depth < TL_TF_MAX_DEPTH; depth++) {
        size_t i;
        for (i = 0; i < b->n_tf && strcmp(b->tf[i].child, *root) != 0; i++) {
        }
        if (i == b->n_tf) {
            return TL_OK;
        }
        tl_rigid_compose(&b->tf[i].pose, x, x);
        *root = b->tf[i].parent;
    }
    return TL_ERR_INPUT; /* a loop */
}

int tl_bag_tf_lookup(tl_bag_t *b, const char *target, const char *source, tl_rigid_t *out)
{
    tl_rigid_t s_root, t_root, inv;
    const char *rs, *rt;
    size_t i, n = 0;
    char frames[512];
    if (strcmp(target, source) == 0) {
        tl_rigid_identity(out);
        return TL_OK;
    }
    if (to_root(b, source, &s_root, &rs) == TL_OK && to_root(b, target, &t_root, &rt) == TL_OK &&
        strcmp(rs, rt) == 0) {
        /* source -> root -> target */
        tl_rigid_invert(&t_root, &inv);
        tl_rigid_compose(&inv, &s_root, out);
        return TL_OK;
    }
    frames[0] = '\0';
    for (i = 0; i < b->n_tf && n < sizeof frames; i++) {
        n += (size_t)snprintf(frames + n, sizeof frames - n, "%s%s -> %s", i ? ", " : "",
                              b->tf[i].parent, b->tf[i].child);
    }
    tl_msgf(b->msg, b->msg_len, "%s: no /tf_static chain from the cloud's frame '%s' to the "
            "camera's frame '%s' (/tf_static: %s): give the transform with --cloud-transform",
            b->o->bag, source, target, b->n_tf ? frames : "none");
    return TL_ERR_INPUT;
}

static double get_coord(const uint8_t *p, uint8_t datatype, int big_endian)
{
    uint8_t bytes[8] = {0};
    size_t n = datatype == 8 ? 8u : 4u, i;
    for (i = 0; i < n; i++) {
        bytes[i] = big_endian ? p[n - 1 - i] : p[i];
    }
    /* (hosts are little endian: tl_cdr's readers assume it too) */
    if (n == 8) {
        double d;
        memcpy(&d, bytes, 8);
        return d;
    } else {
        float f;
        memcpy(&f, bytes, 4);
        return (double)f;
    }
}

int tl_bag_cloud_hold(tl_bag_t *b, const tl_bag_chan_t *ch, const tl_mcap_message_t *m,
                      const tl_rigid_t *xf, size_t index, tl_bag_held_t *h)
{
    tl_bag_cloud_t c;
    char why[256];
    uint64_t n;
    uint32_t row, col, k = 0;
    int rc = tl_bag_decode_cloud(m->data.data, (size_t)m->data.len, &c, why, sizeof why);
    if (rc != TL_OK) {
        tl_msgf(b->msg, b->msg_len, "%s: %s message %lu: %s", b->o->bag, ch->topic,
                (unsigned long)index + 1, why);
        return rc;
    }
    n = (uint64_t)c.width * c.height;
    memset(h, 0, sizeof *h);
    h->xyz = (double *)malloc((size_t)(n ? n : 1) * 3u * sizeof *h->xyz);
    if (h->xyz == NULL) {
        tl_msgf(b->msg, b->msg_len, "out of memory for a cloud of %llu points",
                (unsigned long long)n);
        return TL_ERR_NOMEM;
    }
    for (row = 0; row < c.height; row++) {
        for (col = 0; col < c.width; col++) {
            const uint8_t *p = c.data + (size_t)row * c.row_step + (size_t)col * c.point_step;
            double x = get_coord(p + c.offset[0], c.datatype[0], c.big_endian);
            double y = get_coord(p + c.offset[1], c.datatype[1], c.big_endian);
            double z = get_coord(p + c.offset[2], c.datatype[2], c.big_endian);
            double *o = h->xyz + (size_t)k * 3u;
            /* NaN and infinity mark no return in organised clouds. */
            if (!(x - x == 0.0 && y - y == 0.0 && z - z == 0.0)) {
                continue;
            }
            o[0] = xf->r[0] * x + xf->r[1] * y + xf->r[2] * z + xf->t[0];
            o[1] = xf->r[3] * x + xf->r[4] * y + xf->r[5] * z + xf->t[1];
            o[2] = xf->r[6] * x + xf->r[7] * y + xf->r[8] * z + xf->t[2];
            k++;
        }
    }
    h->n_xyz = k;
    h->held = 1;
    return TL_OK;
}
