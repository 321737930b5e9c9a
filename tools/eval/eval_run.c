/*
 * Evaluating one log: read its ground truth, replay it through
 * tl_log_replay from the model set its run started from (or the caller's),
 * and score each ground-truth point with the
 * output of the step of its frame (what had been learned so far, as in the
 * paper). With ablation, the replay is repeated once per variant config.
 */
#include <stdlib.h>
#include <string.h>

#include "eval.h"
#include "common/gt_csv.h"
#include "common/progress.h"
#include "travlearn/config_file.h"
#include "travlearn/log.h"

uint32_t tl_eval_ablation_variants(const tl_config_t *base, tl_config_t *cfgs,
                                   char names[][TL_EVAL_NAME_LEN], uint32_t max)
{
    uint32_t n = 0;
#define VARIANT(label)                                                                   \
    if (n < max) {                                                                       \
        cfgs[n] = *base;                                                                 \
        snprintf(names[n], TL_EVAL_NAME_LEN, "%s", label);                               \
        n++;                                                                             \
    }                                                                                    \
    if (n <= max)
    VARIANT("as configured") {}
    VARIANT("texture off (w_texture=0)") { cfgs[n - 1].w_texture = 0; }
    VARIANT("colour off (w_color=0)") { cfgs[n - 1].w_color = 0; }
    VARIANT("colour only (w_intensity=w_texture=w_contrast=0)") {
        cfgs[n - 1].w_intensity = 0;
        cfgs[n - 1].w_texture = 0;
        cfgs[n - 1].w_contrast = 0;
    }
    VARIANT("singleton removal on") { cfgs[n - 1].remove_singletons = 1; }
    VARIANT("singleton removal off") { cfgs[n - 1].remove_singletons = 0; }
#undef VARIANT
    return n;
}

/* Row order for grouping rows by pixel: frame, y, x, then file order. */
typedef struct {
    const tl_gt_point_t *p;
    size_t row;
} gt_ref_t;

static int gt_ref_cmp(const void *a, const void *b)
{
    const gt_ref_t *x = a, *y = b;
    if (x->p->frame != y->p->frame)
        return x->p->frame < y->p->frame ? -1 : 1;
    if (x->p->y != y->p->y)
        return x->p->y < y->p->y ? -1 : 1;
    if (x->p->x != y->p->x)
        return x->p->x < y->p->x ? -1 : 1;
    return x->row < y->row ? -1 : (x->row > y->row ? 1 : 0);
}

typedef struct {
    tl_eval_run_t *run;
    tl_eval_log_t *lg;          /* NULL in a variant pass: count only */
    uint32_t log_index;
    tl_eval_point_t *pts;       /* scored points, ordered by frame */
    size_t n_pts, next;
    tl_eval_counts_t *counts;   /* variant pass: where the counts go */
    int failed;                 /* out of memory */
    tl_log_reader_t *reader;    /* for the progress bar */
    tl_progress_t progress;
} eval_ctx_t;

static int score(eval_ctx_t *c, tl_eval_point_t *p, const tl_output_t *out, const tl_frame_t *f)
{
    if (out) {
        tl_eval_point_classify(p, out, f);
    } else {
        /* a frame that was never stepped (lost from the log): nothing said */
        p->in_grid = 0;
        p->system = TL_CLASS_UNKNOWN;
        p->model = TL_NO_MODEL;
        p->distance = 0;
        p->outcome = (uint8_t)tl_eval_outcome(p->person, p->system);
        p->bd_status = TL_BD_OUTSIDE;
        p->bd_px = 0.0;
        p->range_label = TL_LABEL_NONE;
    }
    if (!c->lg) {
        tl_eval_counts_add(c->counts, p->person, p->system, p->in_grid);
        return 0;
    }
    tl_eval_log_add_point(c->lg, p);
    if (tl_eval_run_add_point(c->run, p) != 0) {
        c->failed = 1;
        return TL_ERR_NOMEM;
    }
    return 0;
}

static int on_step(void *ctx, const tl_log_replay_step_t *step)
{
    eval_ctx_t *c = ctx;
    uint32_t frame = step->in->index, usable = 0, wrong = 0;
    uint64_t pos, size;
    size_t first;
    int rc;
    tl_log_reader_progress(c->reader, &pos, &size);
    (void)size;
    tl_progress_update(&c->progress, pos);
    if (c->lg && frame < c->lg->frames) {
        c->lg->series_models[frame] = step->digest.n_models;
        c->lg->series_t_ns[frame] = step->in->frame.t_ns;
    }
    while (c->next < c->n_pts && c->pts[c->next].frame < frame)
        if ((rc = score(c, &c->pts[c->next++], NULL, NULL)) != 0)
            return rc;
    first = c->next;
    while (c->next < c->n_pts && c->pts[c->next].frame == frame) {
        const tl_eval_point_t *p = &c->pts[c->next];
        if ((rc = score(c, &c->pts[c->next++], step->out, &step->in->frame)) != 0)
            return rc;
        usable += p->outcome != TL_OUTCOME_UNUSABLE;
        wrong += p->outcome != TL_OUTCOME_UNUSABLE && p->outcome != TL_OUTCOME_CORRECT;
    }
    /* the frame's points are scored: the report may keep it */
    if (c->next > first && c->lg && c->run->max_snapshots &&
        tl_eval_run_offer_snapshot(c->run, c->log_index, frame, step->in->frame.t_ns,
                                   &step->in->frame.image, step->out, usable, wrong) < 0) {
        c->failed = 1;
        return TL_ERR_NOMEM;
    }
    return 0;
}

/* What the first pass found: the frames (so the ground truth can be
 * checked against the log before anything is replayed). */
typedef struct {
    uint32_t frames;            /* last index + 1 */
    uint32_t *index;            /* the indices read, in order (malloc'd) */
    uint32_t n;
    int recovered;              /* truncated or damaged: these are what was recovered */
} log_frames_t;

/* A damaged chunk is skipped, so a damaged log is scored on the frames
 * that could be read, as a truncated one is. */
static void reader_opts(tl_log_reader_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->on_corrupt = TL_LOG_ON_CORRUPT_SKIP;
}

static int count_frames(const char *path, log_frames_t *lf, tl_config_t *cfg, char *msg,
                        size_t msg_len)
{
    tl_log_reader_t *r = NULL;
    tl_log_reader_opts_t ro;
    tl_log_frame_t f;
    tl_log_status_t ls;
    uint32_t cap = 0;
    int rc;
    memset(lf, 0, sizeof *lf);
    reader_opts(&ro);
    rc = tl_log_reader_open(&r, path, &ro);
    if (rc != TL_OK) {
        snprintf(msg, msg_len, "%s: %s", path, r ? tl_log_reader_error(r) : tl_log_strerror(rc));
        tl_log_reader_close(r);
        return rc;
    }
    *cfg = *tl_log_config(r);
    while ((rc = tl_log_read_frame(r, &f)) == 1) {
        if (lf->n == cap) {
            uint32_t *ni;
            cap = cap ? 2 * cap : 256;
            ni = (uint32_t *)realloc(lf->index, cap * sizeof *ni);
            if (ni == NULL) {
                rc = TL_ERR_NOMEM;
                snprintf(msg, msg_len, "%s: out of memory", path);
                break;
            }
            lf->index = ni;
        }
        lf->index[lf->n++] = f.index;
        lf->frames = f.index + 1;
    }
    tl_log_reader_status(r, &ls);
    if (rc < 0 && rc != TL_ERR_NOMEM) {
        snprintf(msg, msg_len, "%s: %s", path, tl_log_reader_error(r));
    } else if (rc == 0 && lf->n == 0) {
        const char *kind = tl_log_meta_get(r, "log_kind");
        snprintf(msg, msg_len, "%s holds no frames%s", path,
                 kind && strcmp(kind, "replay_output") == 0
                     ? ": it is the outputs of a replay (travlearn replay --out), not a log"
                     : "");
        rc = TL_ERR_INPUT;
    } else if (rc == 0 && !ls.complete) {
        lf->recovered = 1;
        if (ls.truncated)
            fprintf(stderr, "travlearn eval: warning: %s is truncated: scoring the %u frames "
                            "recovered (reading stopped at byte %llu)\n",
                    path, lf->n, (unsigned long long)ls.stop_offset);
        else
            fprintf(stderr, "travlearn eval: warning: %s is damaged: scoring the %u frames "
                            "recovered (%u lost)\n",
                    path, lf->n, ls.frames_corrupt);
    }
    tl_log_reader_close(r);
    if (rc < 0) {
        free(lf->index);
        lf->index = NULL;
        return rc;
    }
    return TL_OK;
}

static int has_frame(const log_frames_t *lf, uint32_t frame)
{
    uint32_t lo = 0, hi = lf->n;
    while (lo < hi) { /* indices increase */
        uint32_t mid = lo + (hi - lo) / 2;
        if (lf->index[mid] == frame)
            return 1;
        if (lf->index[mid] < frame)
            lo = mid + 1;
        else
            hi = mid;
    }
    return 0;
}

/* The ground truth of frames a truncated or damaged log lost cannot be
 * scored: drop it, and say how much. */
static void drop_lost(const char *log_path, const log_frames_t *lf, tl_gt_set_t *gt)
{
    size_t i, kept = 0;
    for (i = 0; i < gt->n; i++)
        if (has_frame(lf, gt->points[i].frame))
            gt->points[kept++] = gt->points[i];
    if (kept < gt->n)
        fprintf(stderr, "travlearn eval: warning: %s: %lu ground-truth rows of frames the log "
                        "lost are not scored\n",
                log_path, (unsigned long)(gt->n - kept));
    gt->n = kept;
}

static int replay(const char *path, const char *what, const tl_config_t *cfg,
                  const tl_eval_opts_t *opts, eval_ctx_t *c, tl_state_t *st, tl_output_t *out,
                  char *msg, size_t msg_len)
{
    tl_log_reader_t *r = NULL;
    tl_log_replay_opts_t ro;
    tl_log_reader_opts_t rdo;
    char why[400];
    uint64_t pos, size;
    int rc;
    reader_opts(&rdo);
    rc = tl_log_reader_open(&r, path, &rdo);
    if (rc != TL_OK) {
        snprintf(msg, msg_len, "%s: %s", path, r ? tl_log_reader_error(r) : tl_log_strerror(rc));
        tl_log_reader_close(r);
        return rc;
    }
    memset(&ro, 0, sizeof ro);
    ro.config = cfg;
    ro.no_digests = 1; /* evaluation reads the outputs, never the digests */
    if (opts) {
        ro.models = opts->models;
        ro.models_len = opts->models_len;
    }
    ro.on_step = on_step;
    ro.ctx = c;
    why[0] = '\0';
    c->reader = r;
    tl_log_reader_progress(r, &pos, &size);
    tl_progress_begin(&c->progress, what, size, 1);
    tl_progress_unit(&c->progress, "bytes");
    rc = tl_log_replay(r, st, out, &ro, NULL, why, sizeof why);
    tl_progress_end(&c->progress);
    c->reader = NULL;
    if (rc != TL_OK) {
        if (c->failed)
            snprintf(msg, msg_len, "%s: out of memory", path);
        else
            snprintf(msg, msg_len, "%s: replay failed: %s", path,
                     why[0] ? why : tl_log_strerror(rc));
        tl_log_reader_close(r);
        return rc < 0 ? rc : TL_ERR_IO;
    }
    tl_log_reader_close(r);
    /* points of frames the replay never reached (a truncated log) */
    while (c->next < c->n_pts)
        if ((rc = score(c, &c->pts[c->next++], NULL, NULL)) != 0)
            return rc;
    return TL_OK;
}

/* Does a variant change nothing the evaluation depends on? (Fields are
 * compared, not bytes: struct copies need not copy padding.) */
static int same_weights(const tl_config_t *a, const tl_config_t *b)
{
    return a->w_color == b->w_color && a->w_intensity == b->w_intensity &&
           a->w_texture == b->w_texture && a->w_contrast == b->w_contrast &&
           a->remove_singletons == b->remove_singletons;
}

int tl_eval_add_log(tl_eval_run_t *run, const char *log_path, const char *gt_path,
                    const tl_eval_opts_t *opts, char *msg, size_t msg_len)
{
    tl_config_t base, cfgs[TL_EVAL_MAX_VARIANTS];
    char names[TL_EVAL_MAX_VARIANTS][TL_EVAL_NAME_LEN];
    uint32_t frames, n_var = 0, v;
    log_frames_t lf;
    tl_gt_set_t gt;
    tl_gt_limits_t lim;
    gt_ref_t *refs = NULL;
    tl_eval_point_t *pts = NULL;
    size_t n_pts = 0, i, j, n_points_before = run->n_points;
    tl_state_t *st = NULL;
    tl_output_t *out = NULL;
    tl_eval_log_t *lg = NULL;
    eval_ctx_t c;
    const char *field = NULL;
    int rc;
    uint32_t gt_frames = 0;

    memset(&gt, 0, sizeof gt);
    rc = count_frames(log_path, &lf, &base, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    frames = lf.frames;
    if (opts && opts->config_path) {
        rc = tl_config_file_read(opts->config_path, &base, msg, msg_len);
        if (rc != TL_OK) {
            free(lf.index);
            return rc;
        }
    }
    if (tl_config_check(&base, &field) != TL_OK) {
        snprintf(msg, msg_len, "%s: the config is invalid in field '%s'", log_path,
                 field ? field : "?");
        free(lf.index);
        return TL_ERR_CONFIG;
    }
    memset(&lim, 0, sizeof lim);
    lim.n_frames = lf.recovered ? 0 : frames; /* a recovered log lost its last frames */
    lim.width = base.image_width;
    lim.height = base.image_height;
    rc = tl_gt_read_file(gt_path, &lim, &gt, msg, msg_len);
    if (rc != TL_OK) {
        tl_gt_set_free(&gt); /* empty, but it may hold its buffer */
        free(lf.index);
        return rc;
    }
    if (lf.recovered)
        drop_lost(log_path, &lf, &gt);
    free(lf.index);
    lf.index = NULL;

    refs = malloc((gt.n ? gt.n : 1) * sizeof *refs);
    pts = malloc((gt.n ? gt.n : 1) * sizeof *pts);
    st = malloc(sizeof *st);
    out = malloc(sizeof *out);
    lg = tl_eval_run_add_log(run, frames);
    if (!refs || !pts || !st || !out || !lg) {
        snprintf(msg, msg_len, "%s: out of memory", log_path);
        rc = TL_ERR_NOMEM;
        goto fail;
    }
    lg->recovered = lf.recovered;
    snprintf(lg->log_path, sizeof lg->log_path, "%s", log_path);
    snprintf(lg->gt_path, sizeof lg->gt_path, "%s", gt_path);
    lg->window = tl_config_window(&base);
    lg->gt_rows = gt.n;

    /* One scored point per pixel: the first row there; other labellers'
     * rows at the same pixel are compared with it and with each other. */
    for (i = 0; i < gt.n; i++) {
        refs[i].p = &gt.points[i];
        refs[i].row = i;
    }
    qsort(refs, gt.n, sizeof *refs, gt_ref_cmp);
    for (i = 0; i < gt.n; i = j) {
        const tl_gt_point_t *first = refs[i].p;
        tl_eval_point_t *p = &pts[n_pts++];
        size_t a, b;
        for (j = i + 1; j < gt.n && refs[j].p->frame == first->frame && refs[j].p->x == first->x &&
                        refs[j].p->y == first->y;
             j++)
            ;
        /* qsort is not stable, but the row index breaks ties: refs[i] is
         * the first row in the file at this pixel. */
        memset(p, 0, sizeof *p);
        p->log = run->n_logs - 1;
        p->frame = first->frame;
        p->x = first->x;
        p->y = first->y;
        p->person = (uint8_t)tl_eval_class_from_letter(first->label);
        snprintf(p->labeler, sizeof p->labeler, "%s", first->labeler);
        if (i == 0 || refs[i - 1].p->frame != first->frame)
            gt_frames++;
        lg->extra_rows += j - i - 1;
        for (a = i; a < j; a++) {
            int dup = 0;
            for (b = i; b < a; b++)
                dup |= strcmp(refs[b].p->labeler, refs[a].p->labeler) == 0;
            if (dup)
                continue; /* the same labeller twice: their first row counts */
            for (b = i; b < a; b++) {
                size_t k;
                int bdup = 0;
                for (k = i; k < b; k++)
                    bdup |= strcmp(refs[k].p->labeler, refs[b].p->labeler) == 0;
                if (bdup)
                    continue;
                tl_eval_log_add_pair(lg, refs[b].p->labeler,
                                     (uint8_t)tl_eval_class_from_letter(refs[b].p->label),
                                     refs[a].p->labeler,
                                     (uint8_t)tl_eval_class_from_letter(refs[a].p->label));
            }
        }
    }
    lg->gt_frames = gt_frames;
    free(refs);
    refs = NULL;

    memset(&c, 0, sizeof c);
    c.run = run;
    c.lg = lg;
    c.log_index = run->n_logs - 1;
    c.pts = pts;
    c.n_pts = n_pts;
    rc = replay(log_path, "eval", &base, opts, &c, st, out, msg, msg_len);
    if (rc != TL_OK)
        goto fail;
    lg->have_times = 1;
    lg->config = base;
    lg->have_config = 1;

    if (opts && opts->ablation) {
        n_var = tl_eval_ablation_variants(&base, cfgs, names, TL_EVAL_MAX_VARIANTS);
        for (v = 0; v < n_var; v++) {
            tl_eval_variant_t *var = &lg->variants[lg->n_variants];
            memset(var, 0, sizeof *var);
            snprintf(var->name, sizeof var->name, "%.*s", (int)(sizeof var->name - 1), names[v]);
            if (same_weights(&cfgs[v], &base)) {
                /* the same config as the evaluation above: same counts */
                var->counts = lg->counts;
            } else if (tl_config_check(&cfgs[v], &field) != TL_OK) {
                fprintf(stderr, "travlearn eval: %s: ablation variant \"%s\" left out: its "
                                "config is invalid in field '%s'\n",
                        log_path, names[v], field ? field : "?");
                continue;
            } else {
                for (i = 0; i < n_pts; i++) {
                    pts[i].system = TL_CLASS_UNKNOWN;
                    pts[i].in_grid = 0;
                }
                memset(&c, 0, sizeof c);
                c.run = run;
                c.pts = pts;
                c.n_pts = n_pts;
                c.counts = &var->counts;
                rc = replay(log_path, names[v], &cfgs[v], opts, &c, st, out, msg, msg_len);
                if (rc != TL_OK)
                    goto fail;
            }
            lg->n_variants++;
        }
        run->ablation = 1;
    }
    free(pts);
    free(st);
    free(out);
    tl_gt_set_free(&gt);
    return TL_OK;

fail:
    if (lg) {
        tl_eval_run_drop_snapshots(run, run->n_logs - 1);
        run->n_logs--;
        tl_eval_log_free(lg);
    }
    run->n_points = n_points_before;
    free(refs);
    free(pts);
    free(st);
    free(out);
    tl_gt_set_free(&gt);
    return rc;
}
