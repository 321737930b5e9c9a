/*
 * The shared fixture of the check_mcap_*.c suites (mcap_fixture.c): a
 * scratch directory, the sample file, reading a file back entirely, and
 * the sweeps (round trip, truncation at every byte, damaged bytes) that
 * several suites run on plain and compressed samples.
 *
 * The sample file: 3 schemas, 3 channels (one added between chunks), one
 * metadata record, one attachment and 6 chunks ("frames") of 1 to 4
 * messages each, written by our writer; also the same frames without
 * finish() (what a power cut after the last flush leaves), and the same
 * sample with zstd or lz4 chunks.
 */
#ifndef TL_TEST_MCAP_FIXTURE_H
#define TL_TEST_MCAP_FIXTURE_H

#include <check.h>
#include <stddef.h>
#include <stdint.h>

#include "travlearn/mcap.h"

/* ck_assert records its location through a pipe at every call, a system
 * call each: the sweeps check millions of things, so they test
 * first and only call Check on failure. */
#define REQUIRE(cond, ...)                                                   \
    do {                                                                     \
        if (!(cond))                                                         \
            ck_abort_msg(__VA_ARGS__);                                       \
    } while (0)

/* A file in the suite's scratch directory (made at the first call). */
void tmp_path(char *out, size_t cap, const char *name);
/* The whole file, malloc'd (the caller frees). */
uint8_t *read_whole(const char *path, size_t *size);

/* ---- the sample ---------------------------------------------------------- */
#define MAX_MSGS 64
#define MAX_CHUNKS 16
#define MAX_PAYLOAD 48

typedef struct {
    uint16_t ch;
    uint32_t seq;
    uint64_t log_time, publish_time;
    size_t len;
    uint8_t data[MAX_PAYLOAD];
} msg_t;

typedef struct {
    uint8_t *buf;
    size_t size;
    int finished;
    size_t n_chunks;
    uint64_t chunk_off[MAX_CHUNKS];   /* file offset of each chunk */
    uint64_t chunk_end[MAX_CHUNKS];   /* end of the chunk record */
    size_t first_msg[MAX_CHUNKS], n_msg[MAX_CHUNKS];
    msg_t msgs[MAX_MSGS];
    size_t n_msgs;
    uint64_t bounds[256];             /* ends of top-level records */
    size_t n_bounds;
    uint64_t t_first, t_last;
    uint64_t ch_count[4];
} sample_t;

extern const char SCHEMA_A[], SCHEMA_B[], SCHEMA_C[];
extern const uint8_t ATTACHMENT[5];

/* Write the sample as tmp file `name`, finished (summary, footer) or not,
 * with chunks compressed by `compression` ("", "zstd", "lz4"), and read
 * it into s; make_sample is make_sample_c(.., ""). */
void make_sample_c(sample_t *s, int finish, const char *name, const char *compression);
void make_sample(sample_t *s, int finish, const char *name);
void sample_free(sample_t *s);
/* Is `compression` in this build? If not, the writer refuses it (and the
 * compressed tests have nothing more to check). */
int have_codec(const char *compression);

/* ---- reading everything --------------------------------------------------- */
#define MAX_EVENTS 64

typedef struct {
    int final_rc;
    uint64_t final_off;
    char final_msg[400];
    size_t n_events;
    int ev_code[MAX_EVENTS];
    uint64_t ev_off[MAX_EVENTS];
    uint64_t ev_resume[MAX_EVENTS];
    char ev_msg[4][400];
    size_t n_got;
    msg_t got[MAX_MSGS * 2];
    int got_in_chunk[MAX_MSGS * 2];
    uint64_t got_chunk[MAX_MSGS * 2];
    size_t n_records, n_chunks, n_mi, n_schemas, n_channels, n_metadata, n_attach;
    tl_mcap_reader_stats_t stats;
} readout_t;

/* Read to the end (or the first fatal status, which must be sticky). */
void read_all_r(tl_mcap_reader_t *r, readout_t *o);
void read_all_mem(const uint8_t *buf, size_t size, tl_mcap_on_damage_t mode, readout_t *o);
/* The same through a file (tmp "damaged.mcap"). */
void read_all_file(const uint8_t *buf, size_t size, tl_mcap_on_damage_t mode, readout_t *o);
/* The messages read are exactly those of the chunks with keep[f] set, in
 * order, each from inside its chunk. */
void expect_chunks(const sample_t *s, const readout_t *o, const int *keep, const char *what);
/* Was damage reported at off? Is off inside a range reported as damaged
 * and skipped? */
int has_event_at(const readout_t *o, uint64_t off);
int in_skipped_range(const readout_t *o, uint64_t off);

/* ---- sweeps --------------------------------------------------------------- */
/* Write the finished sample with `compression` and read it back (from a
 * file or from memory): everything, no damage. */
void check_roundtrip_c(int from_file, const char *compression);
/* Cut the file at every byte (every file_mode_every-th cut read from a
 * file, 0: none): see mcap_fixture.c. */
void check_truncations(const sample_t *s, int file_mode_every);
/* `trials` random damages of 1 to max_burst bytes: see mcap_fixture.c. */
void check_damage(const sample_t *s, uint64_t seed, int trials, int max_burst);

/* ---- the runner ----------------------------------------------------------- */
/* A test case of s with a timeout for sanitizer and emulator runs. */
TCase *mcap_tcase(Suite *s, const char *name);
/* Run s in a fresh scratch directory (removed after, unless
 * TL_MCAP_KEEP_TMP is set); the exit status for main. */
int mcap_run(Suite *s);

#endif /* TL_TEST_MCAP_FIXTURE_H */
