/*
 * `travlearn label LOG --out GT.csv [--points-per-frame N] [--seed S]
 *                    [--labeler NAME]`
 *
 * A person labels ground truth by the paper's protocol: for each frame a
 * few random pixels, one at a time, each Ground, Obstacle or Unknown. The
 * points of frame k are a pure function of (seed, k, point index), so a
 * resumed session, a second labeller with the same seed, and the simulator's
 * ground truth can all name the same pixels.
 *
 * Crash safety: every record is appended, flushed and fsync'ed as it is
 * made. Undo removes the labeller's last record by rewriting the file under
 * a temporary name and renaming it over the old one, so the file is always
 * either the old or the new content. An existing file is resumed after the
 * labeller's last record (rows of other labellers are kept as they are).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "commands.h"
#include "common/cli_tables.h"
#include "common/gt_csv.h"
#include "travlearn/log.h"
#include "travlearn/image.h"

#define LABEL_MAX_POINTS 64u /* --points-per-frame's bound in tools/common/cli_tables.c */
#define LABEL_VIEW_W 1024u
#define LABEL_VIEW_H 720u
#define KEY_BACKSPACE 8
#define KEY_DELETE 127

/* ---- the points of a frame ----------------------------------------------- */

static uint64_t mix64(uint64_t z)
{
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* n distinct pixels of frame k (distinct while the image has n pixels). */
static void frame_points(uint64_t seed, uint32_t frame, uint32_t n, uint32_t w, uint32_t h,
                         uint32_t *xs, uint32_t *ys)
{
    uint32_t i, j, attempt;
    for (i = 0; i < n; i++) {
        for (attempt = 0;; attempt++) {
            uint64_t r =
                mix64(seed ^ mix64(((uint64_t)frame << 32) ^ ((uint64_t)i << 16) ^ attempt));
            int clash = 0;
            xs[i] = (uint32_t)((r & 0xFFFFFFFFu) % w);
            ys[i] = (uint32_t)((r >> 32) % h);
            for (j = 0; j < i; j++)
                clash |= xs[j] == xs[i] && ys[j] == ys[i];
            if (!clash || attempt >= 64 || (uint64_t)w * h <= i)
                break;
        }
    }
}

/* ---- the session ---------------------------------------------------------- */

typedef struct {
    const char *log_path, *out_path, *labeler;
    uint64_t seed;
    uint32_t per_frame;
    uint32_t frames, width, height;
    tl_gt_set_t rows;           /* the whole file, in file order */
    FILE *fp;                   /* appending to out_path */
    uint32_t frame, point;      /* what is being labelled now */
    uint32_t xs[LABEL_MAX_POINTS], ys[LABEL_MAX_POINTS];
    tl_log_reader_t *reader;
    tl_log_frame_t cur;
    int have_cur;
    int verbosity;              /* -1 --quiet, 0, 1 --verbose */
    char status[160];
} session_t;

static int is_mine(const session_t *s, size_t i)
{
    return strcmp(s->rows.points[i].labeler, s->labeler) == 0;
}

static int point_index(const session_t *s, const tl_gt_point_t *p)
{
    uint32_t xs[LABEL_MAX_POINTS], ys[LABEL_MAX_POINTS], i;
    frame_points(s->seed, p->frame, s->per_frame, s->width, s->height, xs, ys);
    for (i = 0; i < s->per_frame; i++)
        if (xs[i] == p->x && ys[i] == p->y)
            return (int)i;
    return -1;
}

/* Move to point `point` of frame `frame`, carrying over to the next frame. */
static void go_to(session_t *s, uint32_t frame, uint32_t point)
{
    if (point >= s->per_frame) {
        frame++;
        point = 0;
    }
    s->frame = frame;
    s->point = point;
    if (frame < s->frames)
        frame_points(s->seed, frame, s->per_frame, s->width, s->height, s->xs, s->ys);
}

static int open_reader(session_t *s, char *msg, size_t msg_len)
{
    int rc;
    tl_log_reader_close(s->reader);
    s->reader = NULL;
    s->have_cur = 0;
    rc = tl_log_reader_open(&s->reader, s->log_path, NULL);
    if (rc != TL_OK)
        snprintf(msg, msg_len, "%s: %s", s->log_path,
                 s->reader ? tl_log_reader_error(s->reader) : tl_log_strerror(rc));
    return rc;
}

/* Make s->cur frame `k`, reopening the log to go backwards. */
static int load_frame(session_t *s, uint32_t k, char *msg, size_t msg_len)
{
    int rc;
    if (s->have_cur && s->cur.index == k)
        return TL_OK;
    if (!s->reader || (s->have_cur && s->cur.index > k)) {
        rc = open_reader(s, msg, msg_len);
        if (rc != TL_OK)
            return rc;
    }
    for (;;) {
        rc = tl_log_read_frame(s->reader, &s->cur);
        if (rc < 0) {
            snprintf(msg, msg_len, "%s: %s", s->log_path, tl_log_reader_error(s->reader));
            s->have_cur = 0;
            return rc;
        }
        if (rc == 0) {
            snprintf(msg, msg_len, "%s: frame %u is missing", s->log_path, k);
            s->have_cur = 0;
            return TL_ERR_TRUNCATED;
        }
        s->have_cur = 1;
        if (s->cur.index == k)
            return TL_OK;
        if (s->cur.index > k) {
            snprintf(msg, msg_len, "%s: frame %u could not be read", s->log_path, k);
            return TL_ERR_CORRUPT;
        }
    }
}

static int count_frames(session_t *s, char *msg, size_t msg_len)
{
    tl_log_frame_t f;
    const tl_config_t *cfg;
    int rc = open_reader(s, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    cfg = tl_log_config(s->reader);
    s->width = cfg->image_width;
    s->height = cfg->image_height;
    s->frames = 0;
    while ((rc = tl_log_read_frame(s->reader, &f)) == 1)
        s->frames = f.index + 1;
    if (rc < 0) {
        snprintf(msg, msg_len, "%s: %s", s->log_path, tl_log_reader_error(s->reader));
        return rc;
    }
    if (s->width == 0 || s->height == 0) {
        snprintf(msg, msg_len, "%s: the log's config has no image size", s->log_path);
        return TL_ERR_FORMAT;
    }
    return open_reader(s, msg, msg_len);
}

static int sync_file(FILE *fp)
{
    if (fflush(fp) != 0)
        return -1;
    return fsync(fileno(fp));
}

static int open_append(session_t *s, char *msg, size_t msg_len)
{
    struct stat sb;
    int fresh = stat(s->out_path, &sb) != 0 || sb.st_size == 0, last = '\n';
    /* "a+": appends always go to the end, and the last byte can be read */
    s->fp = fopen(s->out_path, "a+");
    if (!s->fp) {
        snprintf(msg, msg_len, "%s: cannot open for appending: %s", s->out_path, strerror(errno));
        return TL_ERR_IO;
    }
    if (!fresh && fseek(s->fp, -1L, SEEK_END) == 0)
        last = fgetc(s->fp);
    if (fresh && (tl_gt_write_header(s->fp) != TL_OK || sync_file(s->fp) != 0)) {
        snprintf(msg, msg_len, "%s: cannot write: %s", s->out_path, strerror(errno));
        return TL_ERR_IO;
    }
    /* A file whose last line has no newline (saved so by an editor or
     * another tool): end that line, or the next record would join it. */
    if (!fresh && last != '\n' &&
        (fseek(s->fp, 0L, SEEK_END) != 0 || fputc('\n', s->fp) == EOF || sync_file(s->fp) != 0)) {
        snprintf(msg, msg_len, "%s: cannot write: %s", s->out_path, strerror(errno));
        return TL_ERR_IO;
    }
    return TL_OK;
}

/* Read an existing file and find where this labeller stopped. */
static int resume(session_t *s, char *msg, size_t msg_len)
{
    tl_gt_limits_t lim;
    struct stat sb;
    size_t i, last = (size_t)-1, mine = 0;
    int rc, idx;
    go_to(s, 0, 0);
    if (stat(s->out_path, &sb) != 0 || sb.st_size == 0)
        return TL_OK;
    memset(&lim, 0, sizeof lim);
    lim.n_frames = s->frames;
    lim.width = s->width;
    lim.height = s->height;
    rc = tl_gt_read_file(s->out_path, &lim, &s->rows, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    for (i = 0; i < s->rows.n; i++)
        if (is_mine(s, i)) {
            last = i;
            mine++;
        }
    if (mine == 0) {
        if (s->verbosity >= 0)
            printf("%s: %zu rows of other labellers kept; %s starts at frame 0\n",
                   s->out_path, s->rows.n, s->labeler);
        return TL_OK;
    }
    idx = point_index(s, &s->rows.points[last]);
    if (idx < 0) {
        snprintf(msg, msg_len,
                 "%s: row %zu (frame %u, x %u, y %u), the last of labeler %s, is not one of the "
                 "points --seed %llu --points-per-frame %u gives for that frame: resume with the "
                 "options used before, or use another --labeler",
                 s->out_path, last + 1, s->rows.points[last].frame, s->rows.points[last].x,
                 s->rows.points[last].y, s->labeler, (unsigned long long)s->seed, s->per_frame);
        return TL_ERR_INPUT;
    }
    go_to(s, s->rows.points[last].frame, (uint32_t)idx + 1u);
    if (s->verbosity >= 0)
        printf("%s: resuming %s after %zu labels, at frame %u point %u\n", s->out_path,
               s->labeler, mine, s->frame, s->point + 1);
    return TL_OK;
}

static int add_row(session_t *s, const tl_gt_point_t *p)
{
    if (s->rows.n == s->rows.cap) {
        size_t cap = s->rows.cap ? s->rows.cap * 2 : 64;
        tl_gt_point_t *np = realloc(s->rows.points, cap * sizeof *np);
        if (!np)
            return TL_ERR_NOMEM;
        s->rows.points = np;
        s->rows.cap = cap;
    }
    s->rows.points[s->rows.n++] = *p;
    return TL_OK;
}

static int record(session_t *s, char label, char *msg, size_t msg_len)
{
    tl_gt_point_t p;
    int rc;
    memset(&p, 0, sizeof p);
    p.frame = s->frame;
    p.x = s->xs[s->point];
    p.y = s->ys[s->point];
    p.label = label;
    snprintf(p.labeler, sizeof p.labeler, "%s", s->labeler);
    rc = tl_gt_write_point(s->fp, &p);
    if (rc == TL_OK && sync_file(s->fp) != 0)
        rc = TL_ERR_IO;
    if (rc != TL_OK) {
        snprintf(msg, msg_len, "%s: cannot write a record: %s", s->out_path, strerror(errno));
        return rc;
    }
    rc = add_row(s, &p);
    if (rc != TL_OK) {
        snprintf(msg, msg_len, "out of memory");
        return rc;
    }
    snprintf(s->status, sizeof s->status, "%u:%u,%u=%c", p.frame, p.x, p.y, label);
    if (s->verbosity > 0)
        printf("label: frame %u x %u y %u %c\n", p.frame, p.x, p.y, label);
    go_to(s, s->frame, s->point + 1);
    return TL_OK;
}

static int undo(session_t *s, char *msg, size_t msg_len)
{
    size_t i, last = (size_t)-1;
    tl_gt_point_t gone;
    int rc, idx;
    for (i = 0; i < s->rows.n; i++)
        if (is_mine(s, i))
            last = i;
    if (last == (size_t)-1) {
        snprintf(s->status, sizeof s->status, "nothing to undo");
        return TL_OK;
    }
    gone = s->rows.points[last];
    memmove(&s->rows.points[last], &s->rows.points[last + 1],
            (s->rows.n - last - 1) * sizeof s->rows.points[0]);
    s->rows.n--;
    /* rewrite under a temporary name and rename: old or new, never half */
    if (fclose(s->fp) != 0) {
        s->fp = NULL;
        snprintf(msg, msg_len, "%s: close failed: %s", s->out_path, strerror(errno));
        return TL_ERR_IO;
    }
    s->fp = NULL;
    rc = tl_gt_write_file(s->out_path, s->rows.points, s->rows.n, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    rc = open_append(s, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    idx = point_index(s, &gone);
    go_to(s, gone.frame, idx < 0 ? 0u : (uint32_t)idx);
    snprintf(s->status, sizeof s->status, "undone %u:%u,%u=%c", gone.frame, gone.x, gone.y,
             gone.label);
    return TL_OK;
}

/* ---- drawing -------------------------------------------------------------- */

static void put_px(tl_img_t *img, int64_t x, int64_t y, uint8_t r, uint8_t g, uint8_t b)
{
    uint8_t *p;
    if (x < 0 || y < 0 || x >= (int64_t)img->width || y >= (int64_t)img->height)
        return;
    p = img->data + (size_t)y * img->stride + (size_t)x * 3u;
    p[0] = r;
    p[1] = g;
    p[2] = b;
}

/* A ring of radii (r0, r1] around the pixel (cx, cy): the pixel itself
 * stays visible. */
static void ring(tl_img_t *img, int64_t cx, int64_t cy, int64_t r0, int64_t r1, uint8_t r,
                 uint8_t g, uint8_t b)
{
    int64_t x, y;
    for (y = -r1; y <= r1; y++)
        for (x = -r1; x <= r1; x++) {
            int64_t d2 = x * x + y * y;
            if (d2 > r0 * r0 && d2 <= r1 * r1)
                put_px(img, cx + x, cy + y, r, g, b);
        }
}

static void dot(tl_img_t *img, int64_t cx, int64_t cy, int64_t half, char label)
{
    int64_t x, y;
    uint8_t r = 160, g = 160, b = 160;          /* U: grey */
    if (label == 'G') { r = 0; g = 220; b = 0; }
    if (label == 'O') { r = 230; g = 0; b = 0; }
    for (y = -half; y <= half; y++)
        for (x = -half; x <= half; x++)
            put_px(img, cx + x, cy + y, r, g, b);
}

static int show(session_t *s, tl_img_t *canvas, char *msg, size_t msg_len)
{
    const char *title = "travlearn label";
    char text[320];
    uint32_t y, unit;
    size_t i, mine = 0;
    uint32_t k = s->frame < s->frames ? s->frame : s->frames - 1;
    const tl_image_t *im;
    int rc = load_frame(s, k, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    im = &s->cur.frame.image;
    if (!im->data || im->width == 0 || im->height == 0 || im->stride < (uint32_t)im->width * 3u) {
        snprintf(msg, msg_len, "%s: frame %u has no image", s->log_path, k);
        return TL_ERR_FORMAT;
    }
    if (im->width != s->width || im->height != s->height) {
        snprintf(msg, msg_len, "%s: frame %u is %ux%u, the log's config says %ux%u", s->log_path,
                 k, im->width, im->height, s->width, s->height);
        return TL_ERR_FORMAT;
    }
    if (canvas->width != im->width || canvas->height != im->height) {
        free(canvas->data);
        canvas->width = im->width;
        canvas->height = im->height;
        canvas->channels = 3;
        canvas->depth_bytes = 1;
        canvas->stride = (uint32_t)im->width * 3u;
        canvas->data = malloc((size_t)canvas->stride * im->height);
        if (!canvas->data) {
            canvas->width = canvas->height = 0;
            snprintf(msg, msg_len, "out of memory");
            return TL_ERR_NOMEM;
        }
    }
    for (y = 0; y < im->height; y++)
        memcpy(canvas->data + (size_t)y * canvas->stride, im->data + (size_t)y * im->stride,
               canvas->stride);
    unit = (im->width > im->height ? im->width : im->height) / 160u;
    if (unit < 1)
        unit = 1;
    for (i = 0; i < s->rows.n; i++) {
        const tl_gt_point_t *p = &s->rows.points[i];
        if (is_mine(s, i)) {
            mine++;
            if (p->frame == k)
                dot(canvas, p->x, p->y, unit, p->label);
        }
    }
    if (s->frame < s->frames) {
        int64_t cx = s->xs[s->point], cy = s->ys[s->point];
        ring(canvas, cx, cy, 2 * unit, 4 * unit, 0, 0, 0);
        ring(canvas, cx, cy, 4 * unit, 5 * unit, 0, 255, 255);
        ring(canvas, cx, cy, 5 * unit, 6 * unit, 0, 0, 0);
        snprintf(text, sizeof text,
                 "frame %u/%u pt %u/%u | g=ground o=obstacle u=unknown n=next frame "
                 "bksp=undo q=save+quit | %s %zu%s%s",
                 s->frame, s->frames - 1, s->point + 1, s->per_frame, s->labeler, mine,
                 s->status[0] ? " | " : "", s->status);
    } else {
        snprintf(text, sizeof text, "all %u frames done | bksp=undo q=save+quit | %s %zu%s%s",
                 s->frames, s->labeler, mine, s->status[0] ? " | " : "", s->status);
    }
    rc = tl_gui_show(title, canvas, LABEL_VIEW_W, LABEL_VIEW_H, text, NULL);
    if (rc != TL_OK)
        snprintf(msg, msg_len, "cannot show the frame: %s", tl_log_strerror(rc));
    return rc;
}

/* ---- the command ---------------------------------------------------------- */

int tl_cmd_label(int argc, char **argv)
{
    session_t s;
    tl_img_t canvas;
    char msg[512];
    const char *user = getenv("USER");
    int rc, quit = 0;
    tl_cli_args_t args;

    memset(&s, 0, sizeof s);
    memset(&canvas, 0, sizeof canvas);
    rc = tl_cli_start(&tl_cli_label, argc, argv, &args, NULL);
    if (rc != TL_CLI_GO)
        return TL_CLI_EXIT(rc);
    rc = TL_OK;
    s.log_path = args.operands[0];
    s.out_path = tl_cli_text(&args, TL_LABEL_OUT);
    s.seed = args.v[TL_LABEL_SEED].u;
    s.per_frame = (uint32_t)args.v[TL_LABEL_POINTS_PER_FRAME].u;
    s.labeler = tl_cli_given(&args, TL_LABEL_LABELER) ? tl_cli_text(&args, TL_LABEL_LABELER)
                : user && tl_gt_labeler_valid(user)    ? user
                                                       : "person";
    s.verbosity = args.verbosity;
    if (!s.out_path) {
        tl_cli_usage_error(&tl_cli_label, "--out GT.csv is required");
        return TL_EXIT_USAGE;
    }
    if (tl_cli_check_files(&args) != 0) /* --out is not LOG */
        return TL_EXIT_FAIL;
    if (s.per_frame > LABEL_MAX_POINTS) {
        tl_cli_usage_error(&tl_cli_label, "--points-per-frame: at most %u", LABEL_MAX_POINTS);
        return TL_EXIT_USAGE;
    }
    if (!tl_gt_labeler_valid(s.labeler)) {
        fprintf(stderr, "travlearn label: --labeler \"%s\": use 1 to %u letters, digits or "
                        ". _ - + @\n", s.labeler, TL_GT_LABELER_MAX);
        return TL_EXIT_USAGE;
    }

    rc = count_frames(&s, msg, sizeof msg);
    if (rc == TL_OK && s.frames == 0) {
        snprintf(msg, sizeof msg, "%s: the log has no frames", s.log_path);
        rc = TL_ERR_FORMAT;
    }
    if (rc == TL_OK)
        rc = resume(&s, msg, sizeof msg);
    if (rc == TL_OK)
        rc = open_append(&s, msg, sizeof msg);
    if (rc == TL_OK)
        rc = tl_gui_open("travlearn label", msg, sizeof msg);
    while (rc == TL_OK && !quit) {
        int key;
        rc = show(&s, &canvas, msg, sizeof msg);
        if (rc != TL_OK)
            break;
        do {
            key = tl_gui_wait_key(100);
        } while (key < 0);
        s.status[0] = '\0';
        switch (key) {
        case 'g': case 'G':
        case 'o': case 'O':
        case 'u': case 'U':
            if (s.frame < s.frames)
                rc = record(&s, (char)(key & ~0x20), msg, sizeof msg);
            break;
        case 'n': case 'N':
            if (s.frame < s.frames)
                go_to(&s, s.frame + 1, 0);
            break;
        case KEY_BACKSPACE:
        case KEY_DELETE:
            rc = undo(&s, msg, sizeof msg);
            break;
        case 'q': case 'Q':
            quit = 1;
            break;
        default:
            snprintf(s.status, sizeof s.status, "key %d does nothing", key);
            break;
        }
    }
    if (s.fp) {
        /* every record is on disk already; this is the last check */
        if ((sync_file(s.fp) != 0 || fclose(s.fp) != 0) && rc == TL_OK) {
            snprintf(msg, sizeof msg, "%s: close failed: %s", s.out_path, strerror(errno));
            rc = TL_ERR_IO;
        }
    }
    tl_gui_close("travlearn label");
    tl_log_reader_close(s.reader);
    free(canvas.data);
    if (rc == TL_OK) {
        size_t n = 0, k;
        for (k = 0; k < s.rows.n; k++)
            n += (size_t)is_mine(&s, k);
        printf("%s: %zu labels by %s saved\n", s.out_path, n, s.labeler);
    }
    tl_gt_set_free(&s.rows);
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn label: %s\n", msg);
        return TL_EXIT_FAIL;
    }
    return TL_EXIT_OK;
}
