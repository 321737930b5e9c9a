/*
 * devdata_sheet: the labelling aid behind test/data/devdata/ (see its
 * README.md). Not a test: a helper a person (or an AI engineer) runs to
 * pick ground-truth pixels by the paper's protocol and to look at them.
 *
 *   devdata_sheet pick SEED PER_FRAME DIR
 *       prints "frame,x,y" for PER_FRAME random pixels of every frame of
 *       DIR/color (frames in the importer's order: sorted by name), drawn
 *       from splitmix64 seeded with SEED xor the FNV-1a hash of DIR's last
 *       path component: x = next() % width, then y = next() % height.
 *   devdata_sheet sheet DIR POINTS.csv FIRST COUNT OUT.png
 *       draws points FIRST .. FIRST + COUNT - 1 of POINTS.csv (rows
 *       "frame,x,y[,...]", header optional) as numbered panels, two per row:
 *       a context view (a third of the frame's width and half its height
 *       around the point, scaled down) and a 4x zoom of the 48 x 48 pixels
 *       around it, both with a crosshair that leaves the pixel itself
 *       visible. Labels are never derived here: the panels show the colour
 *       image only.
 *   devdata_sheet range DIR LABELS.csv RADIUS
 *       the labeller test set: prints "frame,x,y,label,u,v,depth_mm" for
 *       every G or O row of LABELS.csv (frame,x,y,label,labeler) that has a
 *       valid depth pixel within RADIUS pixels (Euclidean) in DIR/depth, the
 *       nearest one (ties: the lowest row, then column).
 */
#define _POSIX_C_SOURCE 200809L

#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "travlearn/image.h"

#define MAX_FRAMES 4096
#define CTX_W 256
#define CTX_H 192
#define ZOOM_SRC 48
#define ZOOM 4
#define PANEL_W (CTX_W + ZOOM_SRC * ZOOM + 24)
#define PANEL_H (ZOOM_SRC * ZOOM + 8)
#define COLS 2

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static uint64_t fnv1a(const char *s)
{
    uint64_t h = 0xcbf29ce484222325ull;
    for (; *s; s++) {
        h ^= (uint8_t)*s;
        h *= 0x100000001b3ull;
    }
    return h;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The colour files of dir/color, sorted (the importer's frame order). */
static size_t list_colors(const char *dir, char **names, size_t max)
{
    char path[4096];
    DIR *d;
    struct dirent *e;
    size_t n = 0;
    snprintf(path, sizeof path, "%s/color", dir);
    d = opendir(path);
    if (!d) {
        fprintf(stderr, "devdata_sheet: cannot open %s\n", path);
        exit(1);
    }
    while ((e = readdir(d)) != NULL && n < max)
        if (e->d_name[0] != '.')
            names[n++] = strdup(e->d_name);
    closedir(d);
    qsort(names, n, sizeof *names, cmp_str);
    return n;
}

static void read_color(const char *dir, const char *name, tl_img_t *img)
{
    char path[4096], msg[512];
    snprintf(path, sizeof path, "%s/color/%s", dir, name);
    if (tl_img_read(path, 3, 1, 0, 0, img, msg, sizeof msg) != TL_OK) {
        fprintf(stderr, "devdata_sheet: %s\n", msg);
        exit(1);
    }
}

static const char *base_name(const char *dir)
{
    size_t n = strlen(dir);
    const char *p;
    while (n > 1 && dir[n - 1] == '/')
        n--;
    for (p = dir + n; p > dir && p[-1] != '/'; p--)
        ;
    return p;
}

static int pick(uint64_t seed, unsigned per_frame, const char *dir)
{
    char *names[MAX_FRAMES], stem[256];
    size_t n = list_colors(dir, names, MAX_FRAMES), i;
    unsigned k;
    const char *b = base_name(dir);
    uint64_t s;
    size_t bl = strlen(b);
    while (bl > 0 && b[bl - 1] == '/')
        bl--;
    snprintf(stem, sizeof stem, "%.*s", (int)bl, b);
    s = seed ^ fnv1a(stem);
    printf("frame,x,y\n");
    for (i = 0; i < n; i++) {
        tl_img_t img;
        read_color(dir, names[i], &img);
        for (k = 0; k < per_frame; k++) {
            uint32_t x = (uint32_t)(splitmix64(&s) % img.width);
            uint32_t y = (uint32_t)(splitmix64(&s) % img.height);
            printf("%zu,%u,%u\n", i, x, y);
        }
        tl_img_free(&img);
        free(names[i]);
    }
    return 0;
}

/* ---- drawing ------------------------------------------------------------ */

typedef struct {
    uint32_t w, h;
    uint8_t *p;
} canvas_t;

static void put(canvas_t *c, int x, int y, uint8_t r, uint8_t g, uint8_t b)
{
    uint8_t *q;
    if (x < 0 || y < 0 || (uint32_t)x >= c->w || (uint32_t)y >= c->h)
        return;
    q = c->p + ((size_t)y * c->w + (size_t)x) * 3;
    q[0] = r;
    q[1] = g;
    q[2] = b;
}

/* 3 x 5 digits, rows top down, bit 2 = left column. */
static const uint8_t digits[10][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};

static void draw_number(canvas_t *c, int x, int y, unsigned v)
{
    char s[16];
    int i, r, col, k;
    snprintf(s, sizeof s, "%u", v);
    for (i = 0; s[i]; i++)
        for (r = 0; r < 5; r++)
            for (col = 0; col < 3; col++)
                if (digits[s[i] - '0'][r] & (4 >> col))
                    for (k = 0; k < 9; k++)
                        put(c, x + i * 12 + col * 3 + k % 3, y + r * 3 + k / 3, 255, 255, 255);
}

/* A crosshair at (cx, cy) with arms from gap to len pixels, in red with a
 * black outline so it shows on any colour. */
static void crosshair(canvas_t *c, int cx, int cy, int gap, int len)
{
    int d, t;
    for (d = gap; d <= len; d++)
        for (t = -1; t <= 1; t++) {
            uint8_t v = t == 0 ? 255 : 0;
            put(c, cx + d, cy + t, v, 0, 0);
            put(c, cx - d, cy + t, v, 0, 0);
            put(c, cx + t, cy + d, v, 0, 0);
            put(c, cx + t, cy - d, v, 0, 0);
        }
}

static void panel(canvas_t *c, int ox, int oy, const tl_img_t *img, uint32_t px, uint32_t py,
                  unsigned number)
{
    /* context: a region of width/3 x height/2 centred on the point, clamped
     * to the image, scaled (nearest) to fit CTX_W x CTX_H */
    uint32_t rw = img->width / 3, rh = img->height / 2;
    int64_t x0 = (int64_t)px - rw / 2, y0 = (int64_t)py - rh / 2;
    double sc;
    uint32_t dw, dh, x, y;
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x0 + rw > img->width) x0 = img->width - rw;
    if (y0 + rh > img->height) y0 = img->height - rh;
    sc = (double)CTX_W / rw < (double)CTX_H / rh ? (double)CTX_W / rw : (double)CTX_H / rh;
    dw = (uint32_t)(rw * sc);
    dh = (uint32_t)(rh * sc);
    for (y = 0; y < dh; y++)
        for (x = 0; x < dw; x++) {
            uint32_t sx = (uint32_t)x0 + (uint32_t)(x / sc), sy = (uint32_t)y0 + (uint32_t)(y / sc);
            const uint8_t *q = img->data + (size_t)sy * img->stride + (size_t)sx * 3;
            put(c, ox + 20 + (int)x, oy + 4 + (int)y, q[0], q[1], q[2]);
        }
    crosshair(c, ox + 20 + (int)(((double)px - (double)x0 + 0.5) * sc),
              oy + 4 + (int)(((double)py - (double)y0 + 0.5) * sc), 5, 16);
    /* zoom: ZOOM_SRC pixels around the point, each ZOOM x ZOOM */
    for (y = 0; y < ZOOM_SRC * ZOOM; y++)
        for (x = 0; x < ZOOM_SRC * ZOOM; x++) {
            int64_t sx = (int64_t)px - ZOOM_SRC / 2 + x / ZOOM;
            int64_t sy = (int64_t)py - ZOOM_SRC / 2 + y / ZOOM;
            int zx = ox + 24 + CTX_W + (int)x, zy = oy + 4 + (int)y;
            if (sx < 0 || sy < 0 || sx >= img->width || sy >= img->height) {
                put(c, zx, zy, 40, 40, 40);
            } else {
                const uint8_t *q = img->data + (size_t)sy * img->stride + (size_t)sx * 3;
                put(c, zx, zy, q[0], q[1], q[2]);
            }
        }
    crosshair(c, ox + 24 + CTX_W + (ZOOM_SRC / 2) * ZOOM + ZOOM / 2,
              oy + 4 + (ZOOM_SRC / 2) * ZOOM + ZOOM / 2, 2 * ZOOM + 2, 40);
    draw_number(c, ox + 2, oy + 6, number);
}

static int sheet(const char *dir, const char *points, unsigned first, unsigned count,
                 const char *out)
{
    char *names[MAX_FRAMES], line[512], msg[512];
    size_t n = list_colors(dir, names, MAX_FRAMES);
    FILE *fp = fopen(points, "r");
    unsigned idx = 0, drawn = 0, fr_loaded = (unsigned)-1;
    canvas_t c;
    tl_img_t img, outimg;
    memset(&img, 0, sizeof img);
    if (!fp) {
        fprintf(stderr, "devdata_sheet: cannot open %s\n", points);
        return 1;
    }
    c.w = COLS * PANEL_W;
    c.h = ((count + COLS - 1) / COLS) * PANEL_H;
    c.p = calloc((size_t)c.w * c.h * 3, 1);
    while (fgets(line, sizeof line, fp) && drawn < count) {
        unsigned f, x, y;
        if (sscanf(line, "%u,%u,%u", &f, &x, &y) != 3)
            continue;
        if (idx++ < first)
            continue;
        if (f >= n) {
            fprintf(stderr, "devdata_sheet: frame %u: only %zu frames\n", f, n);
            return 1;
        }
        if (f != fr_loaded) {
            if (img.data)
                tl_img_free(&img);
            read_color(dir, names[f], &img);
            fr_loaded = f;
        }
        panel(&c, (int)(drawn % COLS) * PANEL_W, (int)(drawn / COLS) * PANEL_H, &img, x, y,
              first + drawn);
        drawn++;
    }
    fclose(fp);
    outimg.width = c.w;
    outimg.height = c.h;
    outimg.channels = 3;
    outimg.depth_bytes = 1;
    outimg.stride = c.w * 3;
    outimg.data = c.p;
    if (tl_img_write_png(out, &outimg, msg, sizeof msg) != TL_OK) {
        fprintf(stderr, "devdata_sheet: %s\n", msg);
        return 1;
    }
    free(c.p);
    if (img.data)
        tl_img_free(&img);
    return 0;
}

static int range(const char *dir, const char *labels, unsigned radius)
{
    char *names[MAX_FRAMES], line[512], path[4096], msg[512];
    size_t n = list_colors(dir, names, MAX_FRAMES);
    FILE *fp = fopen(labels, "r");
    unsigned loaded = (unsigned)-1;
    tl_img_t d;
    memset(&d, 0, sizeof d);
    if (!fp) {
        fprintf(stderr, "devdata_sheet: cannot open %s\n", labels);
        return 1;
    }
    printf("frame,x,y,label,u,v,depth_mm\n");
    while (fgets(line, sizeof line, fp)) {
        unsigned f, x, y, best_d2 = UINT32_MAX, bu = 0, bv = 0, bz = 0;
        char lab;
        int dy, dx;
        if (sscanf(line, "%u,%u,%u,%c", &f, &x, &y, &lab) != 4 || (lab != 'G' && lab != 'O'))
            continue;
        if (f >= n)
            return 1;
        if (f != loaded) {
            char stem[256], *dot;
            snprintf(stem, sizeof stem, "%s", names[f]);
            dot = strrchr(stem, '.');
            if (dot)
                *dot = '\0';
            if (d.data)
                tl_img_free(&d);
            snprintf(path, sizeof path, "%s/depth/%s.png", dir, stem);
            if (tl_img_read(path, 1, 2, 0, 0, &d, msg, sizeof msg) != TL_OK) {
                fprintf(stderr, "devdata_sheet: %s\n", msg);
                return 1;
            }
            loaded = f;
        }
        for (dy = -(int)radius; dy <= (int)radius; dy++)
            for (dx = -(int)radius; dx <= (int)radius; dx++) {
                int u = (int)x + dx, v = (int)y + dy;
                unsigned d2 = (unsigned)(dx * dx + dy * dy);
                uint16_t z;
                if (u < 0 || v < 0 || (uint32_t)u >= d.width || (uint32_t)v >= d.height ||
                    d2 > radius * radius)
                    continue;
                memcpy(&z, d.data + (size_t)v * d.stride + (size_t)u * 2, 2);
                if (z != 0 && d2 < best_d2) {
                    best_d2 = d2;
                    bu = (unsigned)u;
                    bv = (unsigned)v;
                    bz = z;
                }
            }
        if (best_d2 != UINT32_MAX)
            printf("%u,%u,%u,%c,%u,%u,%u\n", f, x, y, lab, bu, bv, bz);
    }
    fclose(fp);
    if (d.data)
        tl_img_free(&d);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 5 && strcmp(argv[1], "range") == 0)
        return range(argv[2], argv[3], (unsigned)atoi(argv[4]));
    if (argc == 5 && strcmp(argv[1], "pick") == 0)
        return pick(strtoull(argv[2], NULL, 0), (unsigned)atoi(argv[3]), argv[4]);
    if (argc == 7 && strcmp(argv[1], "sheet") == 0)
        return sheet(argv[2], argv[3], (unsigned)atoi(argv[4]), (unsigned)atoi(argv[5]),
                     argv[6]);
    fprintf(stderr, "usage: devdata_sheet pick SEED PER_FRAME DIR\n"
                    "       devdata_sheet sheet DIR POINTS.csv FIRST COUNT OUT.png\n"
                    "       devdata_sheet range DIR LABELS.csv RADIUS\n");
    return 2;
}
