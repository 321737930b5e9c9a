/* travlearn sim: render a scenario into a log (and ground truth). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "common/cli_tables.h"
#include "common/progress.h"
#include "sim/sim_args.h"
#include "sim/sim_world.h"
#include "travlearn/log.h"
#include "travlearn/port.h"
#include "travlearn/image.h"

/* After the options in --help: the scenarios. */
static void list_scenarios(FILE *out)
{
    size_t i;
    fprintf(out, "scenarios:\n");
    for (i = 0; i < tl_sim_scenario_count(); i++) {
        fprintf(out, "  %-10s %s\n", tl_sim_scenario_name(i), tl_sim_scenario_summary(i));
    }
}

/* The truth picture: the image dimmed and tinted by truth label, with the
 * labelled stereo points as dots (cyan ground, magenta obstacle). */
static void truth_picture(const tl_sim_frame_t *f, uint8_t *rgb)
{
    size_t i, n = (size_t)f->width * f->height;
    for (i = 0; i < n; i++) {
        uint32_t g = ((uint32_t)f->rgb[3 * i] + f->rgb[3 * i + 1] + f->rgb[3 * i + 2]) / 6u;
        uint8_t t = f->truth[i];
        rgb[3 * i] = (uint8_t)(t == TL_SIM_TRUTH_OBSTACLE ? 128u + g : g / 2u);
        rgb[3 * i + 1] = (uint8_t)(t == TL_SIM_TRUTH_GROUND ? 96u + g : g / 2u);
        rgb[3 * i + 2] = (uint8_t)(g / 2u);
    }
    for (i = 0; i < f->n_points; i++) {
        size_t p = (size_t)f->points[i].v * f->width + f->points[i].u;
        int obst = f->points[i].label == TL_LABEL_OBSTACLE;
        rgb[3 * p] = obst ? 255u : 0u;
        rgb[3 * p + 1] = obst ? 0u : 255u;
        rgb[3 * p + 2] = 255u;
    }
}

static int write_pngs(const char *dir, const tl_sim_frame_t *f, uint8_t *scratch)
{
    char path[4096], msg[512];
    tl_img_t img;
    int rc;
    memset(&img, 0, sizeof(img));
    img.width = f->width;
    img.height = f->height;
    img.channels = 3;
    img.depth_bytes = 1;
    img.stride = (uint32_t)f->width * 3u;
    img.data = f->rgb;
    (void)snprintf(path, sizeof(path), "%s/frame_%05lu.png", dir, (unsigned long)f->index);
    rc = tl_img_write_png(path, &img, msg, sizeof(msg));
    if (rc == TL_OK) {
        truth_picture(f, scratch);
        img.data = scratch;
        (void)snprintf(path, sizeof(path), "%s/truth_%05lu.png", dir, (unsigned long)f->index);
        rc = tl_img_write_png(path, &img, msg, sizeof(msg));
    }
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn sim: %s\n", msg);
    }
    return rc;
}

int tl_cmd_sim(int argc, char **argv)
{
    tl_sim_args_t a;
    tl_sim_world_t *w = NULL;
    tl_sim_frame_t f;
    tl_log_writer_t *lw = NULL;
    tl_state_t *core = NULL;
    tl_output_t *core_out = NULL;
    tl_step_digest_t digest;
    tl_gt_point_t *gt = NULL;
    FILE *gt_file = NULL, *models_file = NULL;
    tl_out_t gt_out, models_out;
    uint8_t *pic = NULL;
    uint8_t *models = NULL;
    size_t models_len = 0;
    tl_progress_t prog;
    char msg[1024], source[256];
    uint32_t frames, k;
    uint64_t n_points = 0, n_bumps = 0;
    size_t n_gt = 0;
    int rc, status = TL_EXIT_FAIL;

    memset(&f, 0, sizeof(f));
    tl_out_init(&gt_out);
    tl_out_init(&models_out);
    if (tl_sim_args_parse(argc, argv, &a, msg, sizeof(msg)) != TL_OK) {
        tl_cli_usage_error(&tl_cli_sim, "%s", msg);
        return TL_EXIT_USAGE;
    }
    if (a.help) {
        tl_cli_help(stdout, &tl_cli_sim, list_scenarios);
        return TL_EXIT_OK;
    }
    if (tl_cli_check_files(&a.cli) != 0) { /* --out and --gt are not the same file */
        return TL_EXIT_FAIL;
    }
    if (a.list) {
        size_t i;
        for (i = 0; i < tl_sim_scenario_count(); i++) {
            printf("%-10s %s\n", tl_sim_scenario_name(i), tl_sim_scenario_summary(i));
        }
        return TL_EXIT_OK;
    }
    rc = tl_sim_world_create(&w, a.scenario, a.seed, a.width, a.height, msg, sizeof(msg));
    if (rc != TL_OK) {
        fprintf(stderr, "travlearn sim: %s\n", msg);
        return rc == TL_ERR_INPUT || rc == TL_ERR_IMAGE_CAPACITY || rc == TL_ERR_IMAGE_SIZE
                   ? TL_EXIT_USAGE
                   : TL_EXIT_FAIL;
    }
    frames = a.frames > 0u ? a.frames : tl_sim_world_route_frames(w);
    if (tl_sim_frame_alloc(w, &f, msg, sizeof(msg)) != TL_OK) {
        fprintf(stderr, "travlearn sim: %s\n", msg);
        goto done;
    }
    if (a.gt != NULL) {
        /* Streamed by the output policy (port.h): a bad path fails at
         * once, and a failed run leaves no GT.csv and the old one whole. */
        gt = (tl_gt_point_t *)malloc((a.gt_points > 0u ? a.gt_points : 1u) * sizeof(*gt));
        if (gt == NULL) {
            fprintf(stderr, "travlearn sim: out of memory\n");
            goto done;
        }
        gt_file = tl_out_fopen(&gt_out, a.gt, 0, msg, sizeof msg);
        if (gt_file == NULL) {
            fprintf(stderr, "travlearn sim: %s\n", msg);
            goto done;
        }
        if (tl_gt_write_header(gt_file) != TL_OK) {
            fprintf(stderr, "travlearn sim: %s: write failed: %s\n", a.gt, strerror(errno));
            goto done;
        }
    }
    if (a.png_dir != NULL) {
        pic = (uint8_t *)malloc((size_t)a.width * a.height * 3u);
        if (pic == NULL) {
            fprintf(stderr, "travlearn sim: out of memory\n");
            goto done;
        }
    }
    if (a.models != NULL) {
        rc = tl_models_file_read(a.models, &models, &models_len, msg, sizeof(msg));
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn sim: %s\n", msg);
            goto done;
        }
    }
    if (a.out != NULL || a.save_models != NULL) {
        /* Step a core as the vehicle would, so the log carries the digests
         * of every step and `replay --verify` can check them (and there are
         * models to save). */
        core = (tl_state_t *)malloc(sizeof(*core));
        core_out = (tl_output_t *)malloc(sizeof(*core_out));
        if (core == NULL || core_out == NULL) {
            fprintf(stderr, "travlearn sim: out of memory\n");
            goto done;
        }
        rc = tl_init(core, tl_sim_world_config(w));
        if (rc == TL_OK && models != NULL) {
            tl_models_info_t info;
            rc = tl_models_load(core, models, models_len, &info);
            if (rc != TL_OK) {
                tl_models_explain(rc, &info, a.models, msg, sizeof(msg));
                fprintf(stderr, "travlearn sim: %s\n", msg);
                goto done;
            }
        }
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn sim: core: %s\n", tl_strerror(rc));
            goto done;
        }
    }
    if (a.out != NULL) {
        tl_log_meta_t meta;
        tl_log_writer_opts_t opts;
        (void)snprintf(source, sizeof(source), "sim scenario=%s seed=%llu size=%lux%lu frames=%lu",
                       a.scenario, (unsigned long long)a.seed, (unsigned long)a.width,
                       (unsigned long)a.height, (unsigned long)frames);
        memset(&meta, 0, sizeof(meta));
        meta.source = source;
        meta.start_models = models;
        meta.start_models_len = models_len;
        if (a.models != NULL) {
            const char *base = strrchr(a.models, '/');
            meta.start_models_source = base != NULL ? base + 1 : a.models;
        }
        memset(&opts, 0, sizeof(opts));
        rc = tl_log_writer_open(&lw, a.out, tl_sim_world_config(w), &meta, &opts);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn sim: %s\n", tl_log_writer_error(lw));
            goto done;
        }
    }

    tl_progress_begin(&prog, "sim", frames, a.verbosity == 0);
    tl_progress_unit(&prog, "frames");
    for (k = 0; k < frames; k++) {
        tl_frame_t in;
        tl_can_frame_t can;
        rc = tl_sim_render(w, k, &f);
        if (rc != TL_OK) {
            tl_progress_end(&prog);
            fprintf(stderr, "travlearn sim: frame %lu: %s\n", (unsigned long)k, tl_strerror(rc));
            goto done;
        }
        n_points += f.n_points;
        n_bumps += f.n_bumps;
        if (a.verbosity > 0) {
            printf("frame %lu: %lu stereo points, %lu bump events\n", (unsigned long)k,
                   (unsigned long)f.n_points, (unsigned long)f.n_bumps);
        }
        if (core != NULL) {
            tl_sim_frame_input(&f, &in);
            tl_sim_bumper_can(&f, &can);
            rc = tl_step(core, &in, core_out);
            if (rc != TL_OK) {
                tl_progress_end(&prog);
                fprintf(stderr, "travlearn sim: frame %lu: core: %s\n", (unsigned long)k,
                        tl_strerror(rc));
                goto done;
            }
        }
        if (lw != NULL) {
            digest.output_digest = tl_output_digest(core_out);
            digest.state_digest = tl_state_digest(core);
            digest.n_models = tl_model_count(core);
            rc = tl_log_write_frame(lw, &in, &can, 1, &digest);
            if (rc != TL_OK) {
                tl_progress_end(&prog);
                fprintf(stderr, "travlearn sim: %s: frame %lu: %s\n", a.out, (unsigned long)k,
                        tl_log_writer_error(lw));
                goto done;
            }
        }
        if (gt_file != NULL) {
            uint32_t i;
            rc = tl_sim_gt_points(w, &f, a.gt_points, a.gt_noise_ppm, gt);
            for (i = 0; rc == TL_OK && i < a.gt_points; i++) {
                rc = tl_gt_write_point(gt_file, &gt[i]);
            }
            if (rc != TL_OK) {
                tl_progress_end(&prog);
                fprintf(stderr, "travlearn sim: %s: frame %lu: %s\n", a.gt, (unsigned long)k,
                        rc == TL_ERR_IO ? strerror(errno) : tl_strerror(rc));
                goto done;
            }
            n_gt += a.gt_points;
        }
        if (pic != NULL && write_pngs(a.png_dir, &f, pic) != TL_OK) {
            tl_progress_end(&prog);
            goto done;
        }
        tl_progress_update(&prog, (uint64_t)k + 1u);
    }
    tl_progress_end(&prog);
    /* Every output written before any is put in place: a full disk (or
     * /dev/full) under GT.csv must not leave a new log and no truth. */
    if (gt_file != NULL && (fflush(gt_file) != 0 || ferror(gt_file))) {
        fprintf(stderr, "travlearn sim: %s: write failed: %s\n", a.gt, strerror(errno));
        goto done;
    }
    if (a.save_models != NULL) {
        models_file = tl_models_file_open(&models_out, a.save_models, core, msg, sizeof msg);
        if (models_file == NULL || fflush(models_file) != 0) {
            fprintf(stderr, "travlearn sim: %s\n", models_file == NULL ? msg : a.save_models);
            goto done;
        }
    }
    if (lw != NULL) {
        rc = tl_log_writer_finish(lw);
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn sim: %s: %s\n", a.out, tl_log_writer_error(lw));
            goto done;
        }
    }
    if (gt_file != NULL) {
        rc = tl_out_fclose(&gt_out, gt_file, 1, msg, sizeof msg);
        gt_file = NULL;
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn sim: %s\n", msg);
            goto done;
        }
    }
    if (models_file != NULL) {
        rc = tl_out_fclose(&models_out, models_file, 1, msg, sizeof msg);
        models_file = NULL;
        if (rc != TL_OK) {
            fprintf(stderr, "travlearn sim: %s\n", msg);
            goto done;
        }
    }
    printf("sim: %s seed %llu: %lu frames %lux%lu, %llu stereo points, %llu bump events\n",
           a.scenario, (unsigned long long)a.seed, (unsigned long)frames, (unsigned long)a.width,
           (unsigned long)a.height, (unsigned long long)n_points, (unsigned long long)n_bumps);
    if (a.out != NULL) {
        printf("log: %s\n", a.out);
    }
    if (a.gt != NULL) {
        printf("ground truth: %s (%lu points)\n", a.gt, (unsigned long)n_gt);
    }
    if (a.png_dir != NULL) {
        printf("pictures: %s\n", a.png_dir);
    }
    if (a.models != NULL) {
        printf("started from: %s\n", a.models);
    }
    if (a.save_models != NULL) {
        printf("models: %s (%u)\n", a.save_models, (unsigned)tl_model_count(core));
    }
    status = TL_EXIT_OK;
done:
    if (lw != NULL) {
        if (status == TL_EXIT_OK) {
            (void)tl_log_writer_close(lw);
        } else {
            /* nothing left behind; the old log stays whole */
            tl_log_writer_abandon(lw);
        }
    }
    if (gt_file != NULL) {
        (void)tl_out_fclose(&gt_out, gt_file, 0, NULL, 0); /* removed: nothing left behind */
    }
    tl_out_abort(&gt_out);
    if (models_file != NULL) {
        (void)tl_out_fclose(&models_out, models_file, 0, NULL, 0);
    }
    tl_out_abort(&models_out);
    free(models);
    free(gt);
    free(pic);
    free(core);
    free(core_out);
    tl_sim_frame_free(&f);
    tl_sim_world_free(w);
    return status;
}
