/*
 * The output policy of every writer (see port.h): the same-file check
 * (tl_files_*) and temporary file + rename (tl_out_*).
 *
 * Why a temporary name of our own rather than mkstemp: it is created with
 * O_CREAT | O_EXCL and mode 0666, so the umask applies as it would to the
 * target itself (mkstemp's 0600 would need the process umask read back),
 * and it keeps the target's extension, so writers that pick the format by
 * extension (image writers) and people who find it after a crash see what
 * it is.
 */
#define _XOPEN_SOURCE 700 /* realpath, fchmod */

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "travlearn/port.h"

/* ---- same file ------------------------------------------------------------ */

struct tl_file_entry {
    int exists;         /* 1: (dev, ino) is the file's; 0: the folder's, with base */
    uint64_t dev, ino;
    int chardev;        /* a character device (/dev/null): never "the same file" */
    char *base;         /* the name in its folder when the file does not exist */
    char *path;         /* as given, for messages */
    char *role;         /* "--out", "LOG", ... for messages */
    int output;
};

void tl_files_init(tl_files_t *f) { memset(f, 0, sizeof *f); }

void tl_files_free(tl_files_t *f)
{
    size_t i;
    if (f == NULL)
        return;
    for (i = 0; i < f->n; i++) {
        free(f->e[i].base);
        free(f->e[i].path);
        free(f->e[i].role);
    }
    free(f->e);
    memset(f, 0, sizeof *f);
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = (char *)malloc(n);
    if (d != NULL)
        memcpy(d, s, n);
    return d;
}

/* The folder part of path ("." when there is none) into buf. */
static void dir_of(const char *path, char *buf, size_t len)
{
    const char *slash = strrchr(path, '/');
    size_t n;
    if (slash == NULL) {
        snprintf(buf, len, ".");
        return;
    }
    n = slash == path ? 1 : (size_t)(slash - path);
    if (n >= len)
        n = len - 1;
    memcpy(buf, path, n);
    buf[n] = '\0';
}

static const char *base_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash != NULL ? slash + 1 : path;
}

static int same(const struct tl_file_entry *a, const struct tl_file_entry *b)
{
    if (a->exists != b->exists || a->dev != b->dev || a->ino != b->ino)
        return 0;
    if (a->exists)
        return !a->chardev;
    return strcmp(a->base, b->base) == 0;
}

int tl_files_add(tl_files_t *f, const char *path, const char *role, int output, char *msg,
                 size_t msg_len)
{
    struct tl_file_entry e;
    struct stat sb;
    size_t i;
    if (f == NULL || path == NULL) {
        tl_msgf(msg, msg_len, "tl_files_add: NULL argument");
        return TL_ERR_NULL;
    }
    memset(&e, 0, sizeof e);
    if (stat(path, &sb) == 0) {
        e.exists = 1;
        e.dev = (uint64_t)sb.st_dev;
        e.ino = (uint64_t)sb.st_ino;
        e.chardev = S_ISCHR(sb.st_mode);
    } else {
        /* Not there (yet): the same name in the same folder is the same
         * file, however the folder is spelled. An input that is missing is
         * its reader's to report. */
        char dir[PATH_MAX];
        dir_of(path, dir, sizeof dir);
        if (!output || stat(dir, &sb) != 0)
            return TL_OK;
        e.dev = (uint64_t)sb.st_dev;
        e.ino = (uint64_t)sb.st_ino;
        e.base = dup_str(base_of(path));
        if (e.base == NULL) {
            tl_msgf(msg, msg_len, "out of memory");
            return TL_ERR_NOMEM;
        }
    }
    for (i = 0; i < f->n; i++) {
        const struct tl_file_entry *o = &f->e[i];
        if ((output || o->output) && same(&e, o)) {
            if (output && o->output)
                tl_msgf(msg, msg_len, "%s %s and %s %s are the same file: two outputs cannot "
                        "share one", o->role, o->path, role, path);
            else
                tl_msgf(msg, msg_len, "%s %s is the same file as %s %s: refusing to write over "
                        "an input", output ? role : o->role, output ? path : o->path,
                        output ? o->role : role, output ? o->path : path);
            free(e.base);
            return TL_ERR_INPUT;
        }
    }
    if (f->n == f->cap) {
        size_t cap = f->cap ? 2 * f->cap : 8;
        struct tl_file_entry *ne =
            (struct tl_file_entry *)realloc(f->e, cap * sizeof *ne);
        if (ne == NULL) {
            free(e.base);
            tl_msgf(msg, msg_len, "out of memory");
            return TL_ERR_NOMEM;
        }
        f->e = ne;
        f->cap = cap;
    }
    e.path = dup_str(path);
    e.role = dup_str(role != NULL ? role : "file");
    e.output = output;
    if (e.path == NULL || e.role == NULL) {
        free(e.base);
        free(e.path);
        free(e.role);
        tl_msgf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    f->e[f->n++] = e;
    return TL_OK;
}

int tl_files_input(tl_files_t *f, const char *path, const char *role, char *msg, size_t msg_len)
{
    return tl_files_add(f, path, role, 0, msg, msg_len);
}

int tl_files_output(tl_files_t *f, const char *path, const char *role, char *msg,
                    size_t msg_len)
{
    return tl_files_add(f, path, role, 1, msg, msg_len);
}

/* ---- temporary file + rename ---------------------------------------------------- */

void tl_out_init(tl_out_t *o) { memset(o, 0, sizeof *o); }

/* "<dir>/<stem>.partial-<pid>-<n><ext>" beside target. */
static int temp_name(const char *target, unsigned n, char *buf, size_t len)
{
    const char *base = base_of(target), *dot = strrchr(base, '.');
    size_t stem = dot != NULL && dot != base ? (size_t)(dot - target) : strlen(target);
    int w = snprintf(buf, len, "%.*s.partial-%ld-%u%s", (int)stem, target, (long)getpid(), n,
                     dot != NULL && dot != base ? dot : "");
    return w > 0 && (size_t)w < len ? 0 : -1;
}

/* o writes path itself. */
static int write_in_place(tl_out_t *o, const char *path, char *msg, size_t msg_len)
{
    o->path = dup_str(path);
    o->in_place = 1;
    if (o->path == NULL) {
        tl_msgf(msg, msg_len, "out of memory");
        tl_out_abort(o);
        return TL_ERR_NOMEM;
    }
    return TL_OK;
}

int tl_out_begin(tl_out_t *o, const char *target, unsigned flags, char *msg, size_t msg_len)
{
    struct stat sb, lsb;
    char real[PATH_MAX];
    const char *dest = target;
    int exists;
    unsigned n;
    if (o == NULL || target == NULL || target[0] == '\0') {
        tl_msgf(msg, msg_len, "tl_out_begin: no file name");
        return TL_ERR_NULL;
    }
    memset(o, 0, sizeof *o);
    o->target = dup_str(target);
    if (o->target == NULL) {
        tl_msgf(msg, msg_len, "out of memory");
        return TL_ERR_NOMEM;
    }
    exists = stat(target, &sb) == 0;
    if (!exists && lstat(target, &sb) == 0 && S_ISLNK(sb.st_mode)) {
        tl_msgf(msg, msg_len, "%s: a symbolic link to a missing file: refusing to write "
                "through it", target);
        tl_out_abort(o);
        return TL_ERR_INPUT;
    }
    if (exists && (S_ISCHR(sb.st_mode) || S_ISFIFO(sb.st_mode))) {
        /* /dev/null, a pipe (also through a link, /dev/stdout): written as
         * it is, never replaced by a file */
        return write_in_place(o, target, msg, msg_len);
    }
    if (exists && !S_ISREG(sb.st_mode)) {
        tl_msgf(msg, msg_len, "%s: %s, not a file: refusing to write it", target,
                S_ISDIR(sb.st_mode) ? "a folder" : S_ISBLK(sb.st_mode) ? "a block device"
                                                                        : "a socket");
        tl_out_abort(o);
        return TL_ERR_INPUT;
    }
    /* A symbolic link is kept: the file it points at is replaced. */
    if (exists && lstat(target, &lsb) == 0 && S_ISLNK(lsb.st_mode)) {
        if (realpath(target, real) == NULL) {
            tl_msgf(msg, msg_len, "%s: cannot follow the link: %s", target, strerror(errno));
            tl_out_abort(o);
            return TL_ERR_IO;
        }
        dest = real;
    }
    o->dest = dup_str(dest);
    if (o->dest == NULL) {
        tl_msgf(msg, msg_len, "out of memory");
        tl_out_abort(o);
        return TL_ERR_NOMEM;
    }
    if (flags & TL_OUT_IN_PLACE) {
        int fd = open(dest, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
        if (fd < 0) {
            tl_msgf(msg, msg_len, "%s: cannot create: %s", target, strerror(errno));
            tl_out_abort(o);
            return TL_ERR_IO;
        }
        (void)close(fd);
        return write_in_place(o, dest, msg, msg_len);
    }
    o->path = (char *)malloc(strlen(dest) + 48);
    if (o->path == NULL) {
        tl_msgf(msg, msg_len, "out of memory");
        tl_out_abort(o);
        return TL_ERR_NOMEM;
    }
    for (n = 0;; n++) {
        int fd;
        if (temp_name(dest, n, o->path, strlen(dest) + 48) != 0) {
            tl_msgf(msg, msg_len, "%s: name too long", target);
            tl_out_abort(o);
            return TL_ERR_INPUT;
        }
        fd = open(o->path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            /* the old file's permissions carry over to its replacement */
            if (exists)
                (void)fchmod(fd, sb.st_mode & 07777);
            (void)close(fd);
            o->created = 1;
            return TL_OK;
        }
        if (errno != EEXIST || n >= 1000) {
            tl_msgf(msg, msg_len, "%s: cannot create %s: %s", target, o->path, strerror(errno));
            tl_out_abort(o);
            return TL_ERR_IO;
        }
    }
}

/* fsync by name (the writer has closed its descriptor). */
static int sync_path(const char *path, int dir)
{
    int fd = open(path, (dir ? O_RDONLY : O_WRONLY) | O_CLOEXEC), rc;
    if (fd < 0)
        return -1;
    rc = fsync(fd);
    if (rc != 0 && dir && (errno == EINVAL || errno == EROFS || errno == EBADF))
        rc = 0; /* some file systems cannot sync a folder */
    (void)close(fd);
    return rc;
}

int tl_out_commit(tl_out_t *o, char *msg, size_t msg_len)
{
    char dir[PATH_MAX];
    int rc = TL_OK;
    if (o == NULL || o->path == NULL) {
        tl_msgf(msg, msg_len, "tl_out_commit: nothing begun");
        return TL_ERR_STATE;
    }
    if (!o->in_place) {
        /* On disk before the name moves, so a power cut leaves the old
         * file or the whole new one. */
        if (sync_path(o->path, 0) != 0) {
            tl_msgf(msg, msg_len, "%s: cannot sync %s: %s", o->target, o->path, strerror(errno));
            rc = TL_ERR_IO;
        } else if (rename(o->path, o->dest) != 0) {
            tl_msgf(msg, msg_len, "%s: cannot rename %s to it: %s", o->target, o->path,
                    strerror(errno));
            rc = TL_ERR_IO;
        } else {
            o->created = 0;
            dir_of(o->dest, dir, sizeof dir);
            (void)sync_path(dir, 1);
        }
    }
    tl_out_abort(o); /* removes the temporary file if it is still there */
    return rc;
}

void tl_out_abort(tl_out_t *o)
{
    if (o == NULL)
        return;
    if (o->created && o->path != NULL)
        (void)unlink(o->path);
    free(o->target);
    free(o->dest);
    free(o->path);
    memset(o, 0, sizeof *o);
}

void tl_out_msg_target(const tl_out_t *o, char *msg, size_t msg_len)
{
    char *at, *rest;
    size_t tl;
    if (o == NULL || o->path == NULL || o->target == NULL || msg == NULL || o->in_place)
        return;
    at = strstr(msg, o->path);
    if (at == NULL)
        return;
    rest = dup_str(at + strlen(o->path));
    tl = strlen(o->target);
    if (rest != NULL && (size_t)(at - msg) + tl + strlen(rest) < msg_len) {
        memcpy(at, o->target, tl);
        memcpy(at + tl, rest, strlen(rest) + 1);
    }
    free(rest);
}

FILE *tl_out_fopen(tl_out_t *o, const char *target, unsigned flags, char *msg, size_t msg_len)
{
    FILE *fp;
    int rc = tl_out_begin(o, target, flags, msg, msg_len);
    if (rc != TL_OK)
        return NULL;
    fp = fopen(o->path, "wb");
    if (fp == NULL) {
        tl_msgf(msg, msg_len, "%s: cannot create: %s", target, strerror(errno));
        tl_out_abort(o);
    }
    return fp;
}

int tl_out_fclose(tl_out_t *o, FILE *fp, int ok, char *msg, size_t msg_len)
{
    int bad = fp == NULL;
    const char *why = NULL;
    if (fp != NULL) {
        bad = fflush(fp) != 0 || ferror(fp);
        if (bad)
            why = strerror(errno);
        if (fclose(fp) != 0 && !bad) {
            bad = 1;
            why = strerror(errno);
        }
    }
    if (!ok) {
        tl_out_abort(o);
        return TL_OK;
    }
    if (bad) {
        tl_msgf(msg, msg_len, "%s: write failed: %s", o->target ? o->target : "?",
                why ? why : "?");
        tl_out_abort(o);
        return TL_ERR_IO;
    }
    return tl_out_commit(o, msg, msg_len);
}
