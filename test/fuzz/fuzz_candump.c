/*
 * Fuzz target for candump logs and the bumper layout (port/vehicle/candump.c,
 * bumper_can.c).
 *
 * The first line of the input is a bumper layout spec
 * (tl_bumper_layout_parse, on top of the default), the rest a candump log
 * (tl_candump_parse). NUL bytes become spaces: the file reader refuses them
 * before the parser sees a candump log. Whatever the input:
 *  - the log parses or fails with a message, and then holds no frame it
 *    did not report; a parsed log has times that never go backwards, ids
 *    within 11 / 29 bits, dlc <= 8 (15 only as CAN FD is refused) and line
 *    numbers that increase;
 *  - every frame goes through tl_bumper_can_map with the parsed layout (or
 *    the default): TL_OK with at most TL_BUMPS_PER_FRAME_MAX valid events,
 *    1 (not the bumper frame) or TL_ERR_INPUT, a message terminated.
 * Seeds in corpus_candump/: candump -l lines of every kind, layouts.
 */
#include "fuzz_util.h"

#include "travlearn/vehicle.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tl_bumper_layout_t lay;
    tl_bumper_state_t bst;
    tl_can_log_t log;
    char msg[256], spec[256];
    size_t i, nl = 0;
    char *text = tl_fz_text_nonul(data, size);
    int rc;
    if (text == NULL) {
        return 0;
    }
    while (nl < size && text[nl] != '\n') {
        nl++;
    }
    i = nl < sizeof spec - 1u ? nl : sizeof spec - 1u;
    memcpy(spec, text, i);
    spec[i] = '\0';
    tl_bumper_layout_default(&lay);
    tl_fz_msg_prime(msg, sizeof msg);
    if (tl_bumper_layout_parse(spec, &lay, msg, sizeof msg) != TL_OK) {
        tl_fz_msg_ok(msg, sizeof msg);
        tl_bumper_layout_default(&lay);
    } else if (lay.dlc > 8u || lay.id > 0x1FFFFFFFu) {
        tl_fz_fail("a parsed bumper layout is out of range");
    }

    memset(&log, 0, sizeof log);
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_candump_parse(text + nl, size - nl, "fuzz", &log, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    if (rc == TL_OK) {
        for (i = 0; i < log.n; i++) {
            const tl_can_frame_t *f = &log.f[i];
            /* an error frame's id holds error classes (29 bits), not an address */
            if (f->dlc > 8u || f->id > (f->is_extended || f->is_error ? 0x1FFFFFFFu : 0x7FFu)) {
                tl_fz_fail("a parsed CAN frame is out of range");
            }
            if (i > 0 && (f->t_ns < log.f[i - 1].t_ns || log.line[i] <= log.line[i - 1])) {
                tl_fz_fail("CAN frames out of order");
            }
        }
        memset(&bst, 0, sizeof bst);
        for (i = 0; i < log.n; i++) {
            tl_bump_t bumps[TL_BUMPS_PER_FRAME_MAX];
            uint32_t n = 0, k;
            tl_fz_msg_prime(msg, sizeof msg);
            rc = tl_bumper_can_map(&lay, &bst, &log.f[i], bumps, &n, msg, sizeof msg);
            tl_fz_msg_ok(msg, sizeof msg);
            if (rc == TL_OK) {
                if (n > TL_BUMPS_PER_FRAME_MAX) {
                    tl_fz_fail("too many bump events from one frame");
                }
                for (k = 0; k < n; k++) {
                    if (bumps[k].kind > 1u || bumps[k].side > 2u) {
                        tl_fz_fail("an invalid bump event");
                    }
                }
            } else if (rc != 1 && rc != TL_ERR_INPUT) {
                tl_fz_fail("tl_bumper_can_map returned an undefined code");
            }
        }
    } else if (rc != TL_ERR_INPUT && rc != TL_ERR_UNSUPPORTED && rc != TL_ERR_NOMEM) {
        tl_fz_fail("tl_candump_parse returned an undefined code");
    }
    tl_can_log_free(&log);
    free(text);
    return 0;
}
