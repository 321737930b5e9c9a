/*
 * The per-point output file: the ground-truth fields, then what the system
 * said there and why.
 */
#include <errno.h>
#include <string.h>

#include "eval.h"
#include "travlearn/port.h"

/* Quote a CSV field only when it needs it (RFC 4180). */
static void put_field(FILE *fp, const char *s)
{
    if (strpbrk(s, ",\"\r\n") == NULL) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

int tl_eval_write_points_fp(FILE *fp, const tl_eval_run_t *run)
{
    size_t i;
    fprintf(fp, "frame,x,y,label,labeler,system,model,distance,outcome,boundary_px,range_label,"
                "log\n");
    for (i = 0; i < run->n_points; i++) {
        const tl_eval_point_t *p = &run->points[i];
        const char *log = p->log < run->n_logs ? run->logs[p->log].log_path : "";
        fprintf(fp, "%u,%u,%u,%c,", p->frame, p->x, p->y, tl_eval_class_letter(p->person));
        put_field(fp, p->labeler);
        fprintf(fp, ",%c,", tl_eval_class_letter(p->system));
        /* model and match distance only where a window had a nearest model */
        if (p->in_grid && p->model != TL_NO_MODEL)
            fprintf(fp, "%u,%.6f,", p->model, (double)p->distance / (double)TL_DIST_ONE);
        else
            fprintf(fp, ",,");
        fprintf(fp, "%s,", tl_eval_outcome_name((tl_outcome_t)p->outcome));
        if (p->bd_status == TL_BD_OK)
            fprintf(fp, "%.1f,", p->bd_px);
        else
            fprintf(fp, "%s,", p->bd_status == TL_BD_NONE ? "none" : "outside");
        fprintf(fp, "%c,",
                p->range_label == TL_LABEL_NONE ? '-' : tl_eval_class_letter(p->range_label));
        put_field(fp, log);
        fputc('\n', fp);
    }
    return ferror(fp) ? -1 : 0;
}

int tl_eval_write_points_csv(const char *path, const tl_eval_run_t *run, char *msg,
                             size_t msg_len)
{
    return tl_eval_write_file(path, tl_eval_write_points_fp, run, msg, msg_len);
}
