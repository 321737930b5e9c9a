/*
 * Soak of the core: many simulated frames through one tl_state_t, as a
 * benchmark that prints its numbers (not a timed test).
 *
 *   tl_soak [--frames N] [--repeats R] [--size WxH] [--scenario NAME]
 *           [--memory-only]
 *
 * The simulator (tools/sim) renders the scenario's route once (at most
 * TL_SOAK_POOL frames of it, at WxH, default 160x120, kept as the core's
 * inputs); the soak then steps the route forwards and backwards, again
 * and again (the vehicle never jumps: a jump back to the start would clear
 * the whole map at every lap), its time advancing, N times
 * (default 100000) through a fresh core, R times (default 3). It reports:
 *  - memory: the process's resident set (/proc/self/statm) after the
 *    warm-up (the first pass over the route, or the first tenth of the
 *    frames if longer: by then every page of the state the frames reach
 *    has been touched) and at its largest afterwards; "flat" when it grew
 *    by no more than 64 KiB (the core allocates nothing: its state is the
 *    caller's, fixed at compile time);
 *  - time: for each frame the minimum over the R repeats of its tl_step
 *    time (the thread's CPU time, CLOCK_THREAD_CPUTIME_ID: so a frame's
 *    figure is what it costs, not what the machine's other work added),
 *    then the median, p99 and the worst of those over all frames, their
 *    ratio, "within 1.5 x" or not, and the five slowest frames;
 *  - that every repeat ended with the same state digest (bit-exact).
 * The last lines read "soak: memory flat|GREW ..." and "soak: worst step
 * ... x the median". Exit 1 when memory grew, the digests differ or a step
 * failed; the time ratio is reported, not enforced (--memory-only skips
 * timing: ctest's soak_short runs 3000 frames that way).
 */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim/sim_args.h"
#include "sim/sim_world.h"
#include "travlearn/core.h"

#define TL_SOAK_POOL 400u

static tl_state_t st;
static tl_output_t out;

/* One rendered frame kept as the core's input (the simulator's frame holds
 * much more: scene, truth, scratch). */
typedef struct {
    tl_frame_t f;
    uint8_t *rgb;
    tl_point_t *points;
    tl_bump_t bumps[TL_SIM_MAX_BUMPS];
} tl_soak_frame_t;

static int keep(const tl_sim_frame_t *sf, tl_soak_frame_t *k)
{
    size_t img = (size_t)sf->width * sf->height * 3u;
    tl_sim_frame_input(sf, &k->f);
    k->rgb = (uint8_t *)malloc(img);
    k->points = (tl_point_t *)malloc((sf->n_points ? sf->n_points : 1u) * sizeof *k->points);
    if (k->rgb == NULL || k->points == NULL) {
        return -1;
    }
    memcpy(k->rgb, k->f.image.data, img);
    k->f.image.data = k->rgb;
    k->f.image.stride = (uint32_t)sf->width * 3u;
    if (k->f.n_points) /* memcpy from NULL is undefined even for 0 bytes */
        memcpy(k->points, k->f.points, k->f.n_points * sizeof *k->points);
    k->f.points = k->points;
    if (k->f.n_bumps > TL_SIM_MAX_BUMPS) {
        return -1;
    }
    if (k->f.n_bumps)
        memcpy(k->bumps, k->f.bumps, k->f.n_bumps * sizeof *k->bumps);
    k->f.bumps = k->bumps;
    return 0;
}

static long rss_kib(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long size = 0, res = 0;
    if (f == NULL) {
        return -1;
    }
    if (fscanf(f, "%ld %ld", &size, &res) != 2) {
        res = -1;
    }
    fclose(f);
    return res < 0 ? -1 : res * 4; /* 4 KiB pages */
}

static uint64_t now_ns(void)
{
    struct timespec ts;
    /* The thread's CPU time: on a shared machine the time the scheduler
     * gives to other processes in the middle of a step does not count. */
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* Frame k of the soak: the route forwards, then backwards, and so on. */
static uint32_t lap_index(uint32_t k, uint32_t route)
{
    uint32_t lap = route > 1u ? 2u * route - 2u : 1u, i = k % lap;
    return i < route ? i : lap - i;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv)
{
    const char *scenario = "fences";
    uint32_t frames = 100000u, repeats = 3u, w = 160u, h = 120u, route, k, r;
    int memory_only = 0, i, bad = 0;
    tl_sim_world_t *world = NULL;
    tl_sim_frame_t sf;
    tl_soak_frame_t *pool;
    uint64_t *best, *sorted, digest0 = 0;
    uint32_t warm;
    long rss_warm = 0, rss_max = 0;
    char msg[512];

    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
            frames = (uint32_t)strtoul(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
            repeats = (uint32_t)strtoul(argv[++i], NULL, 10);
        } else if (strcmp(argv[i], "--size") == 0 && i + 1 < argc) {
            if (tl_sim_parse_size(argv[++i], &w, &h, msg, sizeof msg) != TL_OK) {
                fprintf(stderr, "tl_soak: %s\n", msg);
                return 2;
            }
        } else if (strcmp(argv[i], "--scenario") == 0 && i + 1 < argc) {
            scenario = argv[++i];
        } else if (strcmp(argv[i], "--memory-only") == 0) {
            memory_only = 1;
        } else {
            fprintf(stderr, "usage: tl_soak [--frames N] [--repeats R] [--size WxH] "
                            "[--scenario NAME] [--memory-only]\n");
            return 2;
        }
    }
    if (frames < 10u || repeats < 1u) {
        fprintf(stderr, "tl_soak: at least 10 frames and 1 repeat\n");
        return 2;
    }
    if (memory_only) {
        repeats = 1;
    }
    if (tl_sim_world_create(&world, scenario, 1, w, h, msg, sizeof msg) != TL_OK) {
        fprintf(stderr, "tl_soak: %s\n", msg);
        return 1;
    }
    route = tl_sim_world_route_frames(world);
    if (route == 0u) {
        route = 1u;
    }
    if (route > TL_SOAK_POOL) {
        route = TL_SOAK_POOL;
    }
    if (route > frames) {
        route = frames;
    }
    pool = (tl_soak_frame_t *)calloc(route, sizeof *pool);
    best = (uint64_t *)malloc(frames * sizeof *best);
    sorted = (uint64_t *)malloc(frames * sizeof *sorted);
    if (pool == NULL || best == NULL || sorted == NULL) {
        fprintf(stderr, "tl_soak: out of memory\n");
        return 1;
    }
    memset(&sf, 0, sizeof sf);
    if (tl_sim_frame_alloc(world, &sf, msg, sizeof msg) != TL_OK) {
        fprintf(stderr, "tl_soak: %s\n", msg);
        return 1;
    }
    for (k = 0; k < route; k++) {
        if (tl_sim_render(world, k, &sf) != TL_OK || keep(&sf, &pool[k]) != 0) {
            fprintf(stderr, "tl_soak: rendering frame %lu failed\n", (unsigned long)k);
            return 1;
        }
    }
    tl_sim_frame_free(&sf);
    printf("soak: %s %lux%lu, a route of %lu frames rendered once, %lu frames x %lu "
           "repeat(s)\n",
           scenario, (unsigned long)w, (unsigned long)h, (unsigned long)route,
           (unsigned long)frames, (unsigned long)repeats);
    for (k = 0; k < frames; k++) {
        best[k] = UINT64_MAX;
    }
    warm = frames / 10u > route ? frames / 10u : route;
    if (warm >= frames) {
        warm = frames / 2u;
    }
    for (r = 0; r < repeats; r++) {
        uint64_t digest;
        if (tl_init(&st, tl_sim_world_config(world)) != TL_OK) {
            fprintf(stderr, "tl_soak: tl_init failed\n");
            return 1;
        }
        for (k = 0; k < frames; k++) {
            tl_frame_t f = pool[lap_index(k, route)].f;
            uint64_t t0, t1;
            int rc;
            f.t_ns = (uint64_t)k * 100000000u; /* time goes on past the route */
            t0 = now_ns();
            rc = tl_step(&st, &f, &out);
            t1 = now_ns();
            if (rc != TL_OK) {
                fprintf(stderr, "tl_soak: frame %lu: %s\n", (unsigned long)k, tl_strerror(rc));
                return 1;
            }
            if (t1 - t0 < best[k]) {
                best[k] = t1 - t0;
            }
            if (k == warm && r == 0u) {
                rss_warm = rss_kib();
                rss_max = rss_warm;
            } else if (k > warm && (k % 1000u == 0u || k + 1u == frames)) {
                long now = rss_kib();
                if (now > rss_max) {
                    rss_max = now;
                }
            }
        }
        digest = tl_state_digest(&st);
        if (r == 0) {
            digest0 = digest;
        } else if (digest != digest0) {
            printf("soak: repeat %lu ended with state digest %016llx, repeat 0 with %016llx\n",
                   (unsigned long)r, (unsigned long long)digest, (unsigned long long)digest0);
            bad = 1;
        }
    }
    printf("soak: final state digest %016llx (%lu models), the same in every repeat: %s\n",
           (unsigned long long)digest0, (unsigned long)tl_model_count(&st), bad ? "NO" : "yes");
    if (rss_warm <= 0) {
        printf("soak: memory not measured (/proc/self/statm unreadable)\n");
    } else if (rss_max - rss_warm > 64) {
        printf("soak: memory GREW from %ld KiB after %lu frames to %ld KiB\n", rss_warm,
               (unsigned long)(warm), rss_max);
        bad = 1;
    } else {
        printf("soak: memory flat: %ld KiB after %lu frames, at most %ld KiB to the end\n",
               rss_warm, (unsigned long)(warm), rss_max);
    }
    if (!memory_only) {
        uint64_t med, worst;
        uint32_t worst_k = 0;
        memcpy(sorted, best, frames * sizeof *sorted);
        qsort(sorted, frames, sizeof *sorted, cmp_u64);
        med = sorted[frames / 2u];
        worst = sorted[frames - 1u];
        for (k = 0; k < frames; k++) {
            if (best[k] == worst) {
                worst_k = k;
                break;
            }
        }
        printf("soak: per-frame minimum over %lu repeats: median %.3f ms, p99 %.3f ms, "
               "worst %.3f ms (frame %lu)\n",
               (unsigned long)repeats, (double)med / 1e6,
               (double)sorted[(uint64_t)frames * 99u / 100u] / 1e6, (double)worst / 1e6,
               (unsigned long)worst_k);
        {
            /* The slowest frames, to find what makes them slow. */
            uint32_t j, shown = 0;
            printf("soak: slowest frames (index: ms):");
            for (j = frames; j-- > 0 && shown < 5u;) {
                uint64_t t = sorted[j];
                for (k = 0; k < frames; k++) {
                    if (best[k] == t) {
                        printf(" %lu: %.3f", (unsigned long)k, (double)t / 1e6);
                        shown++;
                        break;
                    }
                }
                while (j > 0 && sorted[j - 1u] == t) {
                    j--;
                }
            }
            printf("\n");
        }
        printf("soak: worst step %.2f x the median: %s\n",
               med ? (double)worst / (double)med : 0.0,
               worst * 2u <= med * 3u ? "within 1.5 x" : "ABOVE 1.5 x");
    }
    for (k = 0; k < route; k++) {
        free(pool[k].rgb);
        free(pool[k].points);
    }
    free(pool);
    free(best);
    free(sorted);
    tl_sim_world_free(world);
    return bad;
}
