/*
 * `travlearn label LOG --out GT.csv [--points-per-frame N] [--seed S]
 *                    [--points FILE] [--labeler NAME]`
 *
 * A person labels ground truth by the paper's protocol: for each frame a
 * few random pixels, one at a time, each Ground, Obstacle or Unknown; or
 * the pixels of a given file (--points, e.g. the simulator's ground truth,
 * so that eval can compare the person with it). The points and the file
 * are tools/label/ (label.h); this file is the window and its keys.
 *
 * The window (port/opencv/gui_render.c) never covers the judged pixel: a
 * crosshair with a gap points at it, and a zoom inset shows its
 * neighbourhood pixel by pixel. Closing the window ends the session as q
 * does: every record is on disk as soon as it is made. The options and the
 * keys' help are in the command's table (tools/common/cli_tables.c).
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "common/cli_tables.h"
#include "label/label.h"
#include "travlearn/image.h"
#include "travlearn/log.h"

#define LABEL_TITLE "travlearn label"
#define LABEL_VIEW_W 1024u
#define LABEL_VIEW_H 720u
#define LABEL_GOTO_DIGITS 10u

/* ---- the session ---------------------------------------------------------- */

typedef struct {
    const char *log_path, *out_path, *points_path, *labeler;
    uint64_t seed;
    uint32_t per_frame;
    uint32_t frames, width, height;
    tl_label_points_t pts;
    tl_label_file_t file;
    uint32_t frame, point;      /* what is being labelled; frame == frames: all done */
    tl_log_reader_t *reader;
    tl_log_frame_t cur;
    int have_cur;
    int verbosity;              /* -1 --quiet, 0, 1 --verbose */
    int entering;               /* typing a frame number for "go to frame" */
    char typed[LABEL_GOTO_DIGITS + 1];
    char status[160];
} session_t;

static void point_xy(const session_t *s, uint32_t *x, uint32_t *y)
{
    tl_label_points_get(&s->pts, s->frame, s->point, x, y);
}

/* Enter frame k (the first with points at or after it) at its first point
 * this labeller has not labelled (its first point when all are). */
static void enter_frame(session_t *s, uint32_t k)
{
    uint32_t i, n, x, y;
    k = tl_label_points_next_frame(&s->pts, k);
    s->frame = k;
    s->point = 0;
    n = tl_label_points_count(&s->pts, k);
    for (i = 0; i < n; i++) {
        tl_label_points_get(&s->pts, k, i, &x, &y);
        if (!tl_label_file_find_mine(&s->file, k, x, y)) {
            s->point = i;
            return;
        }
    }
}

/* Point `point` of frame `frame`, carrying over to the next frame. */
static void go_to(session_t *s, uint32_t frame, uint32_t point)
{
    if (point >= tl_label_points_count(&s->pts, frame)) {
        enter_frame(s, frame + 1u);
        return;
    }
    s->frame = frame;
    s->point = point;
}

static void prev_point(session_t *s)
{
    int64_t f;
    if (s->frame < s->frames && s->point > 0) {
        s->point--;
        return;
    }
    if (s->frame >= s->frames)
        f = tl_label_points_prev_frame(&s->pts, s->frames);
    else if (s->frame == 0)
        f = -1;
    else
        f = tl_label_points_prev_frame(&s->pts, s->frame - 1u);
    if (f < 0) {
        snprintf(s->status, sizeof s->status, "this is the first point");
        return;
    }
    s->frame = (uint32_t)f;
    s->point = tl_label_points_count(&s->pts, (uint32_t)f) - 1u;
}

static void prev_frame(session_t *s)
{
    int64_t f = -1;
    if (s->frame >= s->frames)
        f = tl_label_points_prev_frame(&s->pts, s->frames);
    else if (s->frame > 0)
        f = tl_label_points_prev_frame(&s->pts, s->frame - 1u);
    if (f < 0) {
        snprintf(s->status, sizeof s->status, "this is the first frame with points");
        return;
    }
    enter_frame(s, (uint32_t)f);
}

static void go_to_typed(session_t *s)
{
    char *end;
    unsigned long long k;
    s->entering = 0;
    if (s->typed[0] == '\0')
        return;
    errno = 0;
    k = strtoull(s->typed, &end, 10);
    if (errno || *end || k >= s->frames) {
        snprintf(s->status, sizeof s->status, "no frame %s: the log has frames 0..%u", s->typed,
                 s->frames - 1u);
        return;
    }
    if (tl_label_points_count(&s->pts, (uint32_t)k) == 0) {
        snprintf(s->status, sizeof s->status, "frame %llu has no points to label", k);
        return;
    }
    enter_frame(s, (uint32_t)k);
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

/* The points, the file, and where this labeller stopped. */
static int start(session_t *s, char *msg, size_t msg_len)
{
    tl_gt_limits_t lim;
    const tl_gt_point_t *last;
    int rc, idx;
    if (s->points_path) {
        rc = tl_label_points_read(&s->pts, s->points_path, s->frames, s->width, s->height, msg,
                                  msg_len);
        if (rc != TL_OK)
            return rc;
    } else {
        tl_label_points_seeded(&s->pts, s->seed, s->per_frame, s->frames, s->width, s->height);
    }
    memset(&lim, 0, sizeof lim);
    lim.n_frames = s->frames;
    lim.width = s->width;
    lim.height = s->height;
    rc = tl_label_file_open(&s->file, s->out_path, s->labeler, &lim, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    last = tl_label_file_last_mine(&s->file);
    if (!last) {
        enter_frame(s, 0);
        if (s->file.rows.n && s->verbosity >= 0)
            printf("%s: %zu rows of other labellers kept; %s starts at frame %u\n", s->out_path,
                   s->file.rows.n, s->labeler, s->frame);
        return TL_OK;
    }
    idx = tl_label_points_index(&s->pts, last->frame, last->x, last->y);
    if (idx < 0) {
        if (s->points_path)
            snprintf(msg, msg_len,
                     "%s: the last row of labeler %s (frame %u, x %u, y %u) is not one of the "
                     "points of %s: resume with the same --points, or use another --labeler",
                     s->out_path, s->labeler, last->frame, last->x, last->y, s->points_path);
        else
            snprintf(msg, msg_len,
                     "%s: the last row of labeler %s (frame %u, x %u, y %u) is not one of the "
                     "points --seed %llu --points-per-frame %u gives for that frame: resume "
                     "with the options used before, or use another --labeler",
                     s->out_path, s->labeler, last->frame, last->x, last->y,
                     (unsigned long long)s->seed, s->per_frame);
        return TL_ERR_INPUT;
    }
    go_to(s, last->frame, (uint32_t)idx + 1u);
    if (s->verbosity < 0)
        return TL_OK;
    if (s->frame < s->frames)
        printf("%s: resuming %s after %zu labels, at frame %u point %u\n", s->out_path,
               s->labeler, tl_label_file_mine(&s->file), s->frame, s->point + 1);
    else
        printf("%s: resuming %s after %zu labels: every point is labelled (p or j to go "
               "back)\n",
               s->out_path, s->labeler, tl_label_file_mine(&s->file));
    return TL_OK;
}

static int record(session_t *s, char label, char *msg, size_t msg_len)
{
    tl_gt_point_t p;
    const tl_gt_point_t *was;
    char before = 0;
    int rc;
    memset(&p, 0, sizeof p);
    p.frame = s->frame;
    point_xy(s, &p.x, &p.y);
    p.label = label;
    was = tl_label_file_find_mine(&s->file, p.frame, p.x, p.y);
    if (was)
        before = was->label;
    rc = tl_label_file_record(&s->file, &p, msg, msg_len);
    if (rc != TL_OK)
        return rc;
    if (before)
        snprintf(s->status, sizeof s->status, "%u:%u,%u %c -> %c", p.frame, p.x, p.y, before,
                 label);
    else
        snprintf(s->status, sizeof s->status, "%u:%u,%u=%c", p.frame, p.x, p.y, label);
    if (s->verbosity > 0)
        printf("label: frame %u x %u y %u %c\n", p.frame, p.x, p.y, label);
    go_to(s, s->frame, s->point + 1u);
    return TL_OK;
}

static int undo(session_t *s, char *msg, size_t msg_len)
{
    tl_gt_point_t gone;
    int idx, rc = tl_label_file_undo(&s->file, &gone, msg, msg_len);
    if (rc == 1) {
        snprintf(s->status, sizeof s->status, "nothing to undo");
        return TL_OK;
    }
    if (rc != TL_OK)
        return rc;
    idx = tl_label_points_index(&s->pts, gone.frame, gone.x, gone.y);
    if (idx >= 0) {
        s->frame = gone.frame;
        s->point = (uint32_t)idx;
    }
    snprintf(s->status, sizeof s->status, "undone %u:%u,%u=%c", gone.frame, gone.x, gone.y,
             gone.label);
    return TL_OK;
}

/* ---- the window ------------------------------------------------------------ */

static void label_rgb(char label, uint8_t *rgb)
{
    rgb[0] = 170; /* U: light grey */
    rgb[1] = 170;
    rgb[2] = 170;
    if (label == 'G') {
        rgb[0] = 0;
        rgb[1] = 230;
        rgb[2] = 0;
    } else if (label == 'O') {
        rgb[0] = 255;
        rgb[1] = 40;
        rgb[2] = 40;
    }
}

static int show(session_t *s, char *msg, size_t msg_len)
{
    tl_gui_view_t v;
    tl_gui_mark_t *marks;
    tl_img_t img;
    char info[400], help[240];
    size_t i, n_marks = 0, mine = tl_label_file_mine(&s->file);
    int64_t shown = s->frame < s->frames ? (int64_t)s->frame
                                         : tl_label_points_prev_frame(&s->pts, s->frames);
    uint32_t k = shown < 0 ? 0u : (uint32_t)shown, x = 0, y = 0;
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
    marks = malloc((s->file.rows.n ? s->file.rows.n : 1) * sizeof *marks);
    if (!marks) {
        snprintf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    for (i = 0; i < s->file.rows.n; i++) {
        const tl_gt_point_t *p = &s->file.rows.points[i];
        if (p->frame == k && strcmp(p->labeler, s->labeler) == 0) {
            marks[n_marks].x = p->x;
            marks[n_marks].y = p->y;
            label_rgb(p->label, marks[n_marks].rgb);
            n_marks++;
        }
    }
    memset(&v, 0, sizeof v);
    v.max_w = LABEL_VIEW_W;
    v.max_h = LABEL_VIEW_H;
    v.focus_x = v.focus_y = -1;
    v.marks = marks;
    v.n_marks = n_marks;
    if (s->frame < s->frames) {
        const tl_gt_point_t *was;
        point_xy(s, &x, &y);
        was = tl_label_file_find_mine(&s->file, s->frame, x, y);
        v.focus_x = (int32_t)x;
        v.focus_y = (int32_t)y;
        snprintf(info, sizeof info,
                 "frame %u (of 0..%u)\npoint %u of %u: x %u, y %u\n%s%c\n%s: %zu labels\n%s",
                 s->frame, s->frames - 1u, s->point + 1u,
                 tl_label_points_count(&s->pts, s->frame), x, y,
                 was ? "labelled before: " : "not labelled yet", was ? was->label : ' ',
                 s->labeler, mine, s->status);
    } else {
        snprintf(info, sizeof info, "all frames done\n(frame %u shown)\n%s: %zu labels\n%s", k,
                 s->labeler, mine, s->status);
    }
    v.info = info;
    if (s->entering)
        snprintf(help, sizeof help,
                 "go to frame: %s_   (0..%u; Enter goes there, Esc cancels)\n"
                 "g ground   o obstacle   u unknown   backspace undo   q save and quit",
                 s->typed, s->frames - 1u);
    else
        snprintf(help, sizeof help,
                 "g ground   o obstacle   u unknown   backspace undo   q save and quit\n"
                 "right/left next/previous point   n/p next/previous frame   j go to frame");
    v.help = help;
    /* the frame as the port layer's image (read only: the window copies it) */
    memset(&img, 0, sizeof img);
    img.width = im->width;
    img.height = im->height;
    img.channels = 3;
    img.depth_bytes = 1;
    img.stride = im->stride;
    img.data = (uint8_t *)(uintptr_t)im->data;
    rc = tl_gui_show(LABEL_TITLE, &img, &v, NULL);
    free(marks);
    if (rc != TL_OK)
        snprintf(msg, msg_len, "cannot show the frame: %s", tl_log_strerror(rc));
    return rc;
}

/* Keys while a frame number is typed; 1 when the key was taken. */
static int typed_key(session_t *s, int key)
{
    size_t n = strlen(s->typed);
    if (!s->entering)
        return 0;
    if (key >= '0' && key <= '9') {
        if (n < LABEL_GOTO_DIGITS) {
            s->typed[n] = (char)key;
            s->typed[n + 1] = '\0';
        }
    } else if (key == TL_KEY_BACKSPACE || key == TL_KEY_DELETE) {
        if (n > 0)
            s->typed[n - 1] = '\0';
    } else if (key == TL_KEY_ENTER || key == '\n') {
        go_to_typed(s);
    } else if (key == TL_KEY_ESCAPE) {
        s->entering = 0;
    } else {
        snprintf(s->status, sizeof s->status, "type the frame number, then Enter (Esc cancels)");
    }
    return 1;
}

/* One key; *quit set by q. */
static int on_key(session_t *s, int key, int *quit, char *msg, size_t msg_len)
{
    if (typed_key(s, key))
        return TL_OK;
    switch (key) {
    case 'g': case 'G':
    case 'o': case 'O':
    case 'u': case 'U':
        if (s->frame < s->frames)
            return record(s, (char)(key & ~0x20), msg, msg_len);
        snprintf(s->status, sizeof s->status, "all frames are done: p or j to go back");
        return TL_OK;
    case 'n': case 'N': case TL_KEY_PAGE_DOWN:
        if (s->frame < s->frames)
            enter_frame(s, s->frame + 1u);
        return TL_OK;
    case 'p': case 'P': case TL_KEY_PAGE_UP:
        prev_frame(s);
        return TL_OK;
    case TL_KEY_RIGHT:
        if (s->frame < s->frames)
            go_to(s, s->frame, s->point + 1u);
        return TL_OK;
    case TL_KEY_LEFT:
        prev_point(s);
        return TL_OK;
    case 'j': case 'J':
        s->entering = 1;
        s->typed[0] = '\0';
        return TL_OK;
    case TL_KEY_BACKSPACE:
    case TL_KEY_DELETE:
        return undo(s, msg, msg_len);
    case 'q': case 'Q':
        *quit = 1;
        return TL_OK;
    default:
        snprintf(s->status, sizeof s->status, "key %d does nothing", key);
        return TL_OK;
    }
}

/* --verbose: where each key left the session, one line (scripts driving the
 * window wait for it before the next key: highgui keeps one pending key). */
static void say_where(const session_t *s, int key)
{
    if (s->entering)
        printf("key %d: go to frame %s_\n", key, s->typed);
    else if (s->frame < s->frames)
        printf("key %d: frame %u point %u of %u%s%s\n", key, s->frame, s->point + 1u,
               tl_label_points_count(&s->pts, s->frame), s->status[0] ? ": " : "", s->status);
    else
        printf("key %d: all frames done%s%s\n", key, s->status[0] ? ": " : "", s->status);
    fflush(stdout);
}

/* ---- the command ---------------------------------------------------------- */

int tl_cmd_label(int argc, char **argv)
{
    session_t s;
    char msg[512];
    const char *user = getenv("USER");
    int rc, quit = 0, closed = 0, opened = 0, shown = 0;
    tl_cli_args_t args;

    memset(&s, 0, sizeof s);
    rc = tl_cli_start(&tl_cli_label, argc, argv, &args, NULL);
    if (rc != TL_CLI_GO)
        return TL_CLI_EXIT(rc);
    s.log_path = args.operands[0];
    s.out_path = tl_cli_text(&args, TL_LABEL_OUT);
    s.points_path = tl_cli_text(&args, TL_LABEL_POINTS);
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
    if (s.per_frame > TL_LABEL_MAX_POINTS) {
        tl_cli_usage_error(&tl_cli_label, "--points-per-frame: at most %u", TL_LABEL_MAX_POINTS);
        return TL_EXIT_USAGE;
    }
    if (s.points_path && (tl_cli_given(&args, TL_LABEL_SEED) ||
                          tl_cli_given(&args, TL_LABEL_POINTS_PER_FRAME))) {
        tl_cli_usage_error(&tl_cli_label, "--points FILE gives the pixels: --seed and "
                                          "--points-per-frame pick random ones instead");
        return TL_EXIT_USAGE;
    }
    if (!tl_gt_labeler_valid(s.labeler)) {
        fprintf(stderr, "travlearn label: --labeler \"%s\": use 1 to %u letters, digits or "
                        ". _ - + @\n", s.labeler, TL_GT_LABELER_MAX);
        return TL_EXIT_USAGE;
    }

    /* Nothing is written before the first label: a start that fails here
     * leaves no file behind. */
    rc = count_frames(&s, msg, sizeof msg);
    if (rc == TL_OK && s.frames == 0) {
        snprintf(msg, sizeof msg, "%s: the log has no frames", s.log_path);
        rc = TL_ERR_FORMAT;
    }
    if (rc == TL_OK)
        rc = start(&s, msg, sizeof msg);
    if (rc == TL_OK && (rc = tl_gui_open(LABEL_TITLE, msg, sizeof msg)) == TL_OK)
        opened = 1;
    while (rc == TL_OK && !quit) {
        int key;
        rc = show(&s, msg, sizeof msg);
        if (rc != TL_OK)
            break;
        if (s.verbosity > 0 && !shown++) {
            printf("window: showing the first frame, waiting for keys\n");
            fflush(stdout);
        }
        do {
            key = tl_gui_wait_key(100);
            if (key < 0 && !tl_gui_is_open(LABEL_TITLE))
                closed = quit = 1;
        } while (key < 0 && !closed);
        if (closed)
            break;
        s.status[0] = '\0';
        rc = on_key(&s, key, &quit, msg, sizeof msg);
        if (rc == TL_OK && s.verbosity > 0)
            say_where(&s, key);
    }
    {
        char cmsg[512];
        size_t mine = tl_label_file_mine(&s.file);
        int crc = tl_label_file_close(&s.file, cmsg, sizeof cmsg);
        if (crc != TL_OK && rc == TL_OK) {
            rc = crc;
            snprintf(msg, sizeof msg, "%s", cmsg);
        }
        if (rc == TL_OK)
            printf("%s: %zu labels by %s saved%s\n", s.out_path, mine, s.labeler,
                   closed ? " (the window was closed)" : "");
    }
    if (opened)
        tl_gui_close(LABEL_TITLE);
    tl_log_reader_close(s.reader);
    tl_label_points_free(&s.pts);
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn label: %s\n", msg);
        return TL_EXIT_FAIL;
    }
    return TL_EXIT_OK;
}
