/*
 * The ground-truth file of a labelling session (see label.h): appended and
 * fsync'ed record by record, created only by the first record, rewritten
 * whole (temporary name, then rename) to take a row out.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "label.h"

static int is_mine(const tl_label_file_t *f, size_t i)
{
    return strcmp(f->rows.points[i].labeler, f->labeler) == 0;
}

static int sync_file(FILE *fp)
{
    if (fflush(fp) != 0)
        return -1;
    return fsync(fileno(fp));
}

int tl_label_file_open(tl_label_file_t *f, const char *path, const char *labeler,
                       const tl_gt_limits_t *lim, char *msg, size_t msg_len)
{
    struct stat sb;
    int rc;
    memset(f, 0, sizeof *f);
    f->path = path;
    f->labeler = labeler;
    if (stat(path, &sb) != 0) {
        if (errno == ENOENT)
            return TL_OK; /* created by the first record */
        snprintf(msg, msg_len, "%s: %s", path, strerror(errno));
        return TL_ERR_IO;
    }
    if (sb.st_size == 0)
        return TL_OK;
    rc = tl_gt_read_file(path, lim, &f->rows, msg, msg_len);
    if (rc != TL_OK)
        tl_gt_set_free(&f->rows);
    return rc;
}

size_t tl_label_file_mine(const tl_label_file_t *f)
{
    size_t i, n = 0;
    for (i = 0; i < f->rows.n; i++)
        n += (size_t)is_mine(f, i);
    return n;
}

const tl_gt_point_t *tl_label_file_last_mine(const tl_label_file_t *f)
{
    size_t i = f->rows.n;
    while (i-- > 0)
        if (is_mine(f, i))
            return &f->rows.points[i];
    return NULL;
}

static size_t find_mine(const tl_label_file_t *f, uint32_t frame, uint32_t x, uint32_t y)
{
    size_t i;
    for (i = 0; i < f->rows.n; i++) {
        const tl_gt_point_t *p = &f->rows.points[i];
        if (p->frame == frame && p->x == x && p->y == y && is_mine(f, i))
            return i;
    }
    return (size_t)-1;
}

const tl_gt_point_t *tl_label_file_find_mine(const tl_label_file_t *f, uint32_t frame,
                                             uint32_t x, uint32_t y)
{
    size_t i = find_mine(f, frame, x, y);
    return i == (size_t)-1 ? NULL : &f->rows.points[i];
}

/* Open for appending: a new or empty file gets the header; an existing one
 * whose last byte is not a newline gets one (issue 13: the next record
 * used to join that line, and the file could no longer be read). */
static int open_append(tl_label_file_t *f, char *msg, size_t msg_len)
{
    struct stat sb;
    int fresh = stat(f->path, &sb) != 0 || sb.st_size == 0, last = '\n';
    /* "a+": writes always go to the end, and the last byte can be read */
    f->fp = fopen(f->path, "a+");
    if (!f->fp) {
        snprintf(msg, msg_len, "%s: cannot open for appending: %s", f->path, strerror(errno));
        return TL_ERR_IO;
    }
    if (!fresh && fseek(f->fp, -1L, SEEK_END) == 0)
        last = fgetc(f->fp);
    if (fresh ? tl_gt_write_header(f->fp) != TL_OK
              : (last != '\n' && (fseek(f->fp, 0L, SEEK_END) != 0 || fputc('\n', f->fp) == EOF))) {
        snprintf(msg, msg_len, "%s: cannot write: %s", f->path, strerror(errno));
        return TL_ERR_IO;
    }
    return TL_OK;
}

static int add_row(tl_label_file_t *f, const tl_gt_point_t *p)
{
    if (f->rows.n == f->rows.cap) {
        size_t cap = f->rows.cap ? f->rows.cap * 2 : 64;
        tl_gt_point_t *np = realloc(f->rows.points, cap * sizeof *np);
        if (!np)
            return TL_ERR_NOMEM;
        f->rows.points = np;
        f->rows.cap = cap;
    }
    f->rows.points[f->rows.n++] = *p;
    return TL_OK;
}

static void remove_row(tl_label_file_t *f, size_t i)
{
    memmove(&f->rows.points[i], &f->rows.points[i + 1],
            (f->rows.n - i - 1) * sizeof f->rows.points[0]);
    f->rows.n--;
}

/* Write the rows whole under a temporary name and rename: old or new,
 * never half. Appending resumes at the next record. */
static int rewrite(tl_label_file_t *f, char *msg, size_t msg_len)
{
    if (f->fp) {
        int bad = fclose(f->fp) != 0;
        f->fp = NULL;
        if (bad) {
            snprintf(msg, msg_len, "%s: close failed: %s", f->path, strerror(errno));
            return TL_ERR_IO;
        }
    }
    return tl_gt_write_file(f->path, f->rows.points, f->rows.n, msg, msg_len);
}

int tl_label_file_record(tl_label_file_t *f, const tl_gt_point_t *p, char *msg, size_t msg_len)
{
    size_t old = find_mine(f, p->frame, p->x, p->y);
    tl_gt_point_t q = *p;
    int rc;
    snprintf(q.labeler, sizeof q.labeler, "%s", f->labeler);
    if (old != (size_t)-1) {
        tl_gt_point_t keep = f->rows.points[old];
        remove_row(f, old);
        if (add_row(f, &q) != TL_OK) {
            snprintf(msg, msg_len, "out of memory");
            return TL_ERR_NOMEM;
        }
        rc = rewrite(f, msg, msg_len);
        if (rc != TL_OK) {
            /* the file is the old one: so are the rows */
            f->rows.n--;
            memmove(&f->rows.points[old + 1], &f->rows.points[old],
                    (f->rows.n - old) * sizeof f->rows.points[0]);
            f->rows.points[old] = keep;
            f->rows.n++;
        }
        return rc;
    }
    if (!f->fp && (rc = open_append(f, msg, msg_len)) != TL_OK)
        return rc;
    rc = tl_gt_write_point(f->fp, &q);
    if (rc == TL_OK && sync_file(f->fp) != 0)
        rc = TL_ERR_IO;
    if (rc != TL_OK) {
        snprintf(msg, msg_len, "%s: cannot write a record: %s", f->path, strerror(errno));
        return rc;
    }
    if (add_row(f, &q) != TL_OK) {
        snprintf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    return TL_OK;
}

int tl_label_file_undo(tl_label_file_t *f, tl_gt_point_t *gone, char *msg, size_t msg_len)
{
    size_t i = f->rows.n, last = (size_t)-1;
    int rc;
    while (i-- > 0)
        if (is_mine(f, i)) {
            last = i;
            break;
        }
    if (last == (size_t)-1)
        return 1;
    *gone = f->rows.points[last];
    remove_row(f, last);
    rc = rewrite(f, msg, msg_len);
    if (rc != TL_OK) {
        /* the file is the old one: so are the rows (room is there) */
        memmove(&f->rows.points[last + 1], &f->rows.points[last],
                (f->rows.n - last) * sizeof f->rows.points[0]);
        f->rows.points[last] = *gone;
        f->rows.n++;
    }
    return rc;
}

int tl_label_file_close(tl_label_file_t *f, char *msg, size_t msg_len)
{
    int rc = TL_OK;
    if (f->fp) {
        if (sync_file(f->fp) != 0) {
            snprintf(msg, msg_len, "%s: sync failed: %s", f->path, strerror(errno));
            rc = TL_ERR_IO;
        }
        if (fclose(f->fp) != 0 && rc == TL_OK) {
            snprintf(msg, msg_len, "%s: close failed: %s", f->path, strerror(errno));
            rc = TL_ERR_IO;
        }
        f->fp = NULL;
    }
    tl_gt_set_free(&f->rows);
    return rc;
}
