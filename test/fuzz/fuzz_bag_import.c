/*
 * Fuzz target for the ROS 2 bag importer end to end (port/import/
 * import_bag.c, bag_*.c, over the MCAP reader and the log writer).
 *
 * The input is written to a scratch file and imported as a bag
 * (tl_import_bag) into a scratch log, with a given camera mount when the
 * input's size is odd and with the ground-plane fit otherwise. Whatever the
 * input:
 *  - TL_OK or a defined error with a message;
 *  - on TL_OK the log it wrote reads back complete with exactly the frames
 *    the result counts; on an error no log is left behind.
 * Seeds in corpus_bag_import/: bags in the layout of `ros2 bag record -s
 * mcap` as test/port/import/check_import_bag.c writes them (Image,
 * CameraInfo, Odometry, can_msgs Frame; uncompressed), tiny images.
 */
#define _POSIX_C_SOURCE 200809L /* mkdtemp */
#include "fuzz_util.h"

#include <unistd.h>

#include "travlearn/import.h"

static char tl_fz_dir[64];

static void tl_fz_remove_dir(void)
{
    (void)rmdir(tl_fz_dir);
}

static int tl_fz_write(const char *path, const uint8_t *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    int ok;
    if (f == NULL) {
        return 0;
    }
    ok = fwrite(data, 1, size, f) == size;
    return fclose(f) == 0 && ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    tl_import_bag_opts_t o;
    tl_import_result_t res;
    tl_mount_t m;
    char bag[96], out[96], msg[1024];
    int rc;
    if (tl_fz_dir[0] == '\0') {
        strcpy(tl_fz_dir, "/tmp/tl_fuzz_bag_XXXXXX");
        if (mkdtemp(tl_fz_dir) == NULL) {
            tl_fz_fail("cannot create a scratch directory");
        }
        atexit(tl_fz_remove_dir);
    }
    snprintf(bag, sizeof bag, "%s/in.mcap", tl_fz_dir);
    snprintf(out, sizeof out, "%s/out.mcap", tl_fz_dir);
    if (!tl_fz_write(bag, data, size)) {
        tl_fz_fail("cannot write the scratch bag");
    }
    memset(&o, 0, sizeof o);
    tl_import_common_default(&o.c);
    o.c.out_path = out;
    o.c.depth.step = 4;
    o.c.fit.iterations = 50;
    memset(&m, 0, sizeof m);
    m.height_mm = 1000;
    m.pitch = 1820;
    if (size & 1u) {
        o.c.mount = &m;
    }
    o.bag = bag;
    memset(&res, 0, sizeof res);
    tl_fz_msg_prime(msg, sizeof msg);
    rc = tl_import_bag(&o, &res, msg, sizeof msg);
    tl_fz_msg_ok(msg, sizeof msg);
    if (rc == TL_OK) {
        tl_log_reader_t *r = NULL;
        tl_log_frame_t fr;
        tl_log_status_t st;
        uint32_t n = 0;
        if (tl_log_reader_open(&r, out, NULL) != TL_OK) {
            tl_fz_fail("an imported log cannot be opened");
        }
        while (tl_log_read_frame(r, &fr) == 1) {
            n++;
        }
        tl_log_reader_status(r, &st);
        if (!st.complete || n != res.frames) {
            tl_fz_fail("an imported log does not read back whole");
        }
        tl_log_reader_close(r);
    } else {
        if (rc > 0) {
            tl_fz_fail("tl_import_bag returned a positive code");
        }
        if (access(out, F_OK) == 0) {
            tl_fz_fail("a failed import left its log behind");
        }
    }
    (void)unlink(out);
    (void)unlink(bag);
    return 0;
}
