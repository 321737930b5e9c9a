/*
 * What the devdata suites share: where the labels are (test/data/devdata/,
 * found from this header's path), the folders of the set and how each is
 * mounted (as scripts/devdata_eval.sh imports them), and a reader of the
 * small CSV files there.
 */
#ifndef TL_DEVDATA_CHECK_H
#define TL_DEVDATA_CHECK_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tl_check.h"

typedef struct {
    const char *name;
    const char *mount; /* NULL: the importer's ground fit */
} devdata_folder_t;

/* The order and mountings of scripts/devdata_eval.sh. */
static const devdata_folder_t devdata_folders[] = {
    {"kitti_0926_sfnd", "height=1.65,pitch=0,roll=0"},
    {"rellis_example", NULL},
    {"rellis_example_960", NULL},
    {"monoforce_husky", NULL},
    {"monoforce_marv", NULL},
    {"monoforce_tradr", NULL},
};
#define N_DEVDATA (sizeof devdata_folders / sizeof devdata_folders[0])

/* <repo>/test/data/devdata/<file> */
static inline void devdata_label_path(char *buf, size_t len, const char *file)
{
    char here[900];
    char *slash;
    snprintf(here, sizeof here, "%.880s", __FILE__); /* <repo>/test/tools/devdata/this.h */
    slash = strrchr(here, '/');
    if (slash != NULL)
        *slash = '\0';
    snprintf(buf, len, "%.700s/../../data/devdata/%s", here, file);
}

/* One row of a labels file (frame,x,y,label,labeler) or of labeller.csv
 * (folder,frame,x,y,label,u,v,depth_mm). */
typedef struct {
    char folder[64];
    unsigned frame, x, y, u, v, depth_mm;
    char label;
} devdata_row_t;

/* Read a labels file (labeller = 0) or labeller.csv (labeller = 1); the
 * header line is checked. Returns the rows (free()), *n their count. */
static inline devdata_row_t *devdata_read(const char *file, int labeller, size_t *n)
{
    char path[1024], line[512];
    FILE *fp;
    size_t cap = 64;
    devdata_row_t *rows = malloc(cap * sizeof *rows);
    devdata_label_path(path, sizeof path, file);
    fp = fopen(path, "r");
    ck_assert_msg(fp != NULL, "cannot open %s", path);
    ck_assert_ptr_nonnull(rows);
    ck_assert_ptr_nonnull(fgets(line, sizeof line, fp));
    ck_assert_str_eq(line, labeller ? "folder,frame,x,y,label,u,v,depth_mm\n"
                                    : "frame,x,y,label,labeler\n");
    *n = 0;
    while (fgets(line, sizeof line, fp)) {
        devdata_row_t r;
        char who[64];
        int got;
        memset(&r, 0, sizeof r);
        if (labeller)
            got = sscanf(line, "%63[^,],%u,%u,%u,%c,%u,%u,%u", r.folder, &r.frame, &r.x, &r.y,
                         &r.label, &r.u, &r.v, &r.depth_mm) == 8;
        else
            got = sscanf(line, "%u,%u,%u,%c,%63s", &r.frame, &r.x, &r.y, &r.label, who) == 5 &&
                  strcmp(who, "ai-engineer-crops") == 0;
        ck_assert_msg(got, "%s: bad line: %s", path, line);
        ck_assert_msg(r.label == 'G' || r.label == 'O' || r.label == 'U', "%s: %s", path, line);
        if (*n == cap) {
            cap *= 2;
            rows = realloc(rows, cap * sizeof *rows);
            ck_assert_ptr_nonnull(rows);
        }
        rows[(*n)++] = r;
    }
    fclose(fp);
    return rows;
}

#endif
