/*
 * travlearn MCAP: a generic MCAP writer and a streamed, damage-tolerant
 * MCAP reader (port layer, C99 + POSIX file I/O).
 *
 * Format: ../shared/mcap/spec.md (MCAP major version 0). Chunks are written
 * uncompressed (compression "") unless the writer options ask for "zstd"
 * or "lz4", each with the CRC-32 of its uncompressed records. The reader
 * reads "", "zstd" (a zstd frame) and "lz4" (an LZ4 frame, LZ4F) chunks
 * when the build has libzstd / liblz4 (tl_mcap_compression_supported());
 * other compressions are damage of kind TL_MCAP_ERR_UNSUPPORTED.
 *
 * Writer
 * ------
 *   tl_mcap_writer_open()          magic + Header
 *   tl_mcap_writer_add_schema()    Schema record, written at once (outside
 *   tl_mcap_writer_add_channel()   chunks) so that a reader of a truncated
 *                                  file sees it; repeated in the summary
 *   tl_mcap_writer_write_metadata()/_write_attachment()
 *                                  written in call order (the pending chunk,
 *                                  if any, is flushed first)
 *   tl_mcap_writer_write_message() appended to the pending chunk
 *   tl_mcap_writer_flush_chunk()   Chunk record (with uncompressed_crc), then
 *                                  one MessageIndex per channel, then write()
 *                                  to the OS and optionally fdatasync. Once it
 *                                  returns TL_MCAP_OK the chunk survives a
 *                                  crash of the process (and, with fsync, a
 *                                  power cut).
 *   tl_mcap_writer_finish()        pending chunk, DataEnd (data section CRC),
 *                                  summary (Schemas, Channels, Statistics,
 *                                  ChunkIndexes, AttachmentIndexes,
 *                                  MetadataIndexes), SummaryOffsets, Footer
 *                                  (summary CRC), magic
 *   tl_mcap_writer_free()          release; a writer freed without finish
 *                                  leaves a truncated but readable file
 * Every write is checked. The first failure (e.g. ENOSPC) is sticky: every
 * later call returns the same code and writes nothing; what was flushed
 * before stays readable (the reader reports a truncation after it).
 * Output is deterministic: the same calls give the same bytes.
 *
 * Reader
 * ------
 * Over a file (pread, whole records into a buffer) or a memory buffer (zero
 * copy). tl_mcap_reader_next() yields the records in file order. A Chunk is
 * verified as a whole (bounds, CRC when non-zero, every inner record parsed,
 * message times inside [message_start_time, message_end_time]) before
 * anything of it is yielded: first the Chunk record itself, then its inner
 * records (in_chunk = 1). So a chunk is read entirely or not at all. The
 * caller skips the record types it does not want (e.g. Chunk, MessageIndex).
 * Unknown opcodes (reserved/private) are skipped silently; records with
 * extra trailing bytes are accepted (fields added by later writers).
 *
 * tl_mcap_reader_next() returns:
 *   TL_MCAP_OK         a record is in *rec
 *   TL_MCAP_END        the Footer and the trailing magic were read: end of a
 *                      complete file
 *   TL_MCAP_TRUNCATED  the file ends early (power cut, full disk): every
 *                      record before tl_mcap_reader_error_offset() was read;
 *                      that offset is the end of the last complete record,
 *                      i.e. where the damaged/missing part starts
 *   TL_MCAP_SKIPPED    (on_damage = SKIP) a damaged record or chunk was
 *                      skipped; tl_mcap_reader_error_offset() is its file
 *                      offset, _error_code() its kind (TL_MCAP_ERR_CORRUPT,
 *                      _UNSUPPORTED, _LIMIT), _errmsg() says what and where,
 *                      e.g. "chunk at byte 1234: CRC mismatch (stored
 *                      0x1a2b3c4d, computed 0x0badf00d)". Call next() again
 *                      to go on with the next readable record.
 *   < 0                an error (on_damage = STOP: the damage kind, with the
 *                      same message; or TL_MCAP_ERR_IO, _FORMAT, _NOMEM).
 *                      Fatal: further calls return the same code.
 * END and TRUNCATED are sticky too.
 *
 * After damage in SKIP mode the reader resynchronises. When the summary is
 * present and its CRC verifies, it lists where chunks, message indexes,
 * attachments, metadata, DataEnd and the footer start: those are the
 * resume points, and they also expose damage no CRC covers (a changed
 * opcode or length) - so in a complete file every damaged chunk is
 * reported at its own offset. Without a usable summary (a cut file) it
 * prefers a chunk whose CRC verifies found within the damaged record's
 * extent, then the record after it (visited if it is a chunk, so that its
 * own damage is reported), then scans on for the next sound chunk. The
 * skipped bytes are [error_offset, resume_offset). A record that runs past
 * the end of a cut file is the truncation point unless a sound chunk
 * follows (then it was damage). The data section CRC (DataEnd), the
 * summary CRC (Footer), attachment CRCs and MessageIndex entries (against
 * the chunk before them) are checked too, so any damaged byte of a
 * complete file is reported. A record that only looks like another type
 * but holds a sound chunk (damaged opcode) is reported as a damaged chunk.
 * Arbitrary input never makes the reader crash, loop or read out of
 * bounds; allocations are capped by max_record_bytes and the file size.
 *
 * Compressed chunks are decompressed whole before the checks above (the
 * CRC is that of the uncompressed records). Their uncompressed_size is
 * trusted only up to max_record_bytes (beyond: TL_MCAP_ERR_LIMIT damage)
 * and up to what the stored bytes can expand to (zstd 32768x, lz4 256x;
 * beyond: TL_MCAP_ERR_CORRUPT). A stream that does not decode, or decodes
 * to another size, is TL_MCAP_ERR_CORRUPT damage of that chunk, e.g.
 * "chunk at byte 1234: zstd data is corrupt (Corrupted block detected)".
 * Records inside a compressed chunk have no file offset of their own: their
 * `offset` is the chunk's (chunk_data_offset locates them).
 *
 * Checks beyond the spec (all hold for files of conforming writers): a
 * chunk's message_start/end_time equal its messages' min/max log_time; a
 * chunk holds only Schema, Channel, Message and unknown (>= 0x10) records;
 * a Schema with id 0 is ignored (spec) and not yielded.
 *
 * Pointers in a record (strings, bytes, maps) point into the reader's
 * buffer (or the caller's memory buffer) and stay valid until the next call
 * of tl_mcap_reader_next() or tl_mcap_reader_close(). Strings are NOT NUL
 * terminated.
 *
 * All functions return negative codes on error; none of them aborts.
 */
#ifndef TRAVLEARN_MCAP_H
#define TRAVLEARN_MCAP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------ */
/* Status and error codes. The error values equal the port-layer codes of   */
/* travlearn/log.h (TL_ERR_IO = -20 ...) so the log layer can pass them on. */
/* ------------------------------------------------------------------------ */
enum {
    TL_MCAP_OK = 0,
    TL_MCAP_END = 1,             /* reader: end of a complete file */
    TL_MCAP_TRUNCATED = 2,       /* reader: the file ends early (non-fatal) */
    TL_MCAP_SKIPPED = 3,         /* reader: damage skipped, call next again */

    TL_MCAP_ERR_NULL = -1,       /* a required pointer is NULL (= TL_ERR_NULL) */
    TL_MCAP_ERR_STATE = -6,      /* writer already finished (= TL_ERR_STATE) */
    TL_MCAP_ERR_ARG = -7,        /* an argument is out of range: unknown
                                    schema/channel id, string longer than
                                    4 GiB... (= TL_ERR_INPUT) */
    TL_MCAP_ERR_IO = -20,        /* open/read/write/sync failed (errno text
                                    in the message) */
    TL_MCAP_ERR_FORMAT = -21,    /* not an MCAP file (bad leading magic) */
    TL_MCAP_ERR_CORRUPT = -22,   /* a CRC or structure check failed */
    TL_MCAP_ERR_TRUNCATED = -23, /* tl_mcap_reader_summary: no valid footer */
    TL_MCAP_ERR_NOMEM = -25,
    TL_MCAP_ERR_UNSUPPORTED = -26, /* chunk compression this build cannot
                                      read (unknown name, or zstd/lz4 in a
                                      build without libzstd/liblz4) */
    TL_MCAP_ERR_LIMIT = -27      /* record larger than max_record_bytes, or
                                    more than 65535 schemas/channels */
};

/* A static name for a status or error code (never NULL). */
const char *tl_mcap_strerror(int code);

/* ------------------------------------------------------------------------ */
/* Format constants                                                         */
/* ------------------------------------------------------------------------ */
#define TL_MCAP_MAGIC "\x89MCAP0\r\n"
#define TL_MCAP_MAGIC_SIZE 8u
#define TL_MCAP_RECORD_PREFIX 9u     /* opcode (1) + content length (8) */

enum {
    TL_MCAP_OP_HEADER = 0x01,
    TL_MCAP_OP_FOOTER = 0x02,
    TL_MCAP_OP_SCHEMA = 0x03,
    TL_MCAP_OP_CHANNEL = 0x04,
    TL_MCAP_OP_MESSAGE = 0x05,
    TL_MCAP_OP_CHUNK = 0x06,
    TL_MCAP_OP_MESSAGE_INDEX = 0x07,
    TL_MCAP_OP_CHUNK_INDEX = 0x08,
    TL_MCAP_OP_ATTACHMENT = 0x09,
    TL_MCAP_OP_ATTACHMENT_INDEX = 0x0A,
    TL_MCAP_OP_STATISTICS = 0x0B,
    TL_MCAP_OP_METADATA = 0x0C,
    TL_MCAP_OP_METADATA_INDEX = 0x0D,
    TL_MCAP_OP_SUMMARY_OFFSET = 0x0E,
    TL_MCAP_OP_DATA_END = 0x0F
};

/* The record type name as in the conformance suite ("Header", "Chunk",
 * "MessageIndex"...), or "Unknown". */
const char *tl_mcap_opcode_name(uint8_t opcode);

/* 1 if this build reads and writes chunks with this compression ("" and
 * NULL: always; "zstd", "lz4": when built with libzstd / liblz4), else 0. */
int tl_mcap_compression_supported(const char *name);

/* CRC-32 (IEEE 802.3, zlib's crc32). Chainable: start with crc = 0,
 * crc = tl_crc32(crc, part, n) for each part. */
uint32_t tl_crc32(uint32_t crc, const void *data, size_t n);

/* The CRC of A followed by B from crc_a = tl_crc32(0, A), crc_b =
 * tl_crc32(0, B) and B's length, without reading either (zlib's
 * crc32_combine; about 2 * log2(len_b) carry-less products of 32 bits).
 * The reader uses it so that a chunk's records, checked by the chunk's own
 * CRC, are not read a second time for the data-section CRC. */
uint32_t tl_crc32_combine(uint32_t crc_a, uint32_t crc_b, uint64_t len_b);

/* ------------------------------------------------------------------------ */
/* Views into record bytes (no allocation)                                  */
/* ------------------------------------------------------------------------ */
typedef struct {
    const char *data;            /* not NUL-terminated; may be NULL if len 0 */
    uint32_t len;
} tl_mcap_str_t;

typedef struct {
    const uint8_t *data;         /* may be NULL if len 0 */
    uint64_t len;
} tl_mcap_bytes_t;

/* A serialized map or array, already validated by the reader: `size`
 * bytes of entries at `data`, `count` entries. Which iterator applies is
 * given by the field's type below. */
typedef struct {
    const uint8_t *data;
    uint32_t size;
    uint32_t count;
} tl_mcap_map_t;

/* Map<string, string>: *cursor starts at 0. Returns 1 and the next entry,
 * or 0 at the end. */
int tl_mcap_strmap_next(const tl_mcap_map_t *m, uint32_t *cursor,
                        tl_mcap_str_t *key, tl_mcap_str_t *value);
/* Map<string, string>: 1 and *value if `key` (NUL-terminated) is present,
 * else 0 (the first entry wins if duplicated). */
int tl_mcap_strmap_find(const tl_mcap_map_t *m, const char *key, tl_mcap_str_t *value);
/* Map<uint16, uint64>: entry i < count. */
void tl_mcap_idmap_get(const tl_mcap_map_t *m, uint32_t i, uint16_t *key, uint64_t *value);
/* Array<Tuple<Timestamp, uint64>> of a MessageIndex: entry i < count. */
void tl_mcap_msgidx_get(const tl_mcap_map_t *m, uint32_t i, uint64_t *log_time,
                        uint64_t *offset);

/* 1 if the string equals the NUL-terminated `s`. */
int tl_mcap_str_eq(tl_mcap_str_t a, const char *s);

/* ------------------------------------------------------------------------ */
/* Parsed records (field names as in the spec)                              */
/* ------------------------------------------------------------------------ */
typedef struct { tl_mcap_str_t profile, library; } tl_mcap_header_t;
typedef struct {
    uint64_t summary_start, summary_offset_start;
    uint32_t summary_crc;
} tl_mcap_footer_t;
typedef struct {
    uint16_t id;
    tl_mcap_str_t name, encoding;
    tl_mcap_bytes_t data;
} tl_mcap_schema_t;
typedef struct {
    uint16_t id, schema_id;
    tl_mcap_str_t topic, message_encoding;
    tl_mcap_map_t metadata;              /* Map<string, string> */
} tl_mcap_channel_t;
typedef struct {
    uint16_t channel_id;
    uint32_t sequence;
    uint64_t log_time, publish_time;
    tl_mcap_bytes_t data;
} tl_mcap_message_t;
typedef struct {
    uint64_t message_start_time, message_end_time;
    uint64_t uncompressed_size;
    uint32_t uncompressed_crc;
    tl_mcap_str_t compression;
    tl_mcap_bytes_t records;             /* as stored: compressed if
                                            compression is not "" (then
                                            uncompressed_size, not
                                            records.len, is the size of what
                                            the inner records span) */
} tl_mcap_chunk_t;
typedef struct {
    uint16_t channel_id;
    tl_mcap_map_t records;               /* tl_mcap_msgidx_get */
} tl_mcap_message_index_t;
typedef struct {
    uint64_t message_start_time, message_end_time;
    uint64_t chunk_start_offset, chunk_length;
    tl_mcap_map_t message_index_offsets; /* tl_mcap_idmap_get */
    uint64_t message_index_length;
    tl_mcap_str_t compression;
    uint64_t compressed_size, uncompressed_size;
} tl_mcap_chunk_index_t;
typedef struct {
    uint64_t log_time, create_time;
    tl_mcap_str_t name, media_type;
    tl_mcap_bytes_t data;
    uint32_t crc;                        /* verified by the reader when non-zero */
} tl_mcap_attachment_t;
typedef struct {
    uint64_t offset, length, log_time, create_time, data_size;
    tl_mcap_str_t name, media_type;
} tl_mcap_attachment_index_t;
typedef struct {
    uint64_t message_count;
    uint16_t schema_count;
    uint32_t channel_count, attachment_count, metadata_count, chunk_count;
    uint64_t message_start_time, message_end_time;
    tl_mcap_map_t channel_message_counts; /* tl_mcap_idmap_get */
} tl_mcap_statistics_t;
typedef struct {
    tl_mcap_str_t name;
    tl_mcap_map_t metadata;              /* Map<string, string> */
} tl_mcap_metadata_t;
typedef struct {
    uint64_t offset, length;
    tl_mcap_str_t name;
} tl_mcap_metadata_index_t;
typedef struct {
    uint8_t group_opcode;
    uint64_t group_start, group_length;
} tl_mcap_summary_offset_t;
typedef struct { uint32_t data_section_crc; } tl_mcap_data_end_t;

typedef struct {
    uint8_t opcode;              /* TL_MCAP_OP_* */
    uint64_t offset;             /* file offset of the record's opcode byte
                                    (also for records inside an uncompressed
                                    chunk; inside a compressed chunk: the
                                    chunk's offset) */
    uint64_t length;             /* content length (without the 9-byte prefix) */
    const uint8_t *content;      /* the raw content, `length` bytes */
    int in_chunk;                /* 1 for records yielded from inside a chunk */
    uint64_t chunk_offset;       /* in_chunk: file offset of the Chunk record */
    uint64_t chunk_data_offset;  /* in_chunk: offset within the chunk's
                                    uncompressed records (what MessageIndex
                                    entries hold) */
    union {
        tl_mcap_header_t header;
        tl_mcap_footer_t footer;
        tl_mcap_schema_t schema;
        tl_mcap_channel_t channel;
        tl_mcap_message_t message;
        tl_mcap_chunk_t chunk;
        tl_mcap_message_index_t message_index;
        tl_mcap_chunk_index_t chunk_index;
        tl_mcap_attachment_t attachment;
        tl_mcap_attachment_index_t attachment_index;
        tl_mcap_statistics_t statistics;
        tl_mcap_metadata_t metadata;
        tl_mcap_metadata_index_t metadata_index;
        tl_mcap_summary_offset_t summary_offset;
        tl_mcap_data_end_t data_end;
    } u;
} tl_mcap_record_t;

/* ------------------------------------------------------------------------ */
/* Writer                                                                   */
/* ------------------------------------------------------------------------ */
typedef struct tl_mcap_writer tl_mcap_writer_t;

typedef struct {
    const char *profile;         /* Header.profile, e.g. "ros2"; NULL = "" */
    const char *library;         /* Header.library; NULL = "" */
    int fsync_each_chunk;        /* fdatasync after every chunk and at finish */
    const char *compression;     /* chunk compression: "" (default; NULL is
                                    the same), "zstd" or "lz4". Compressed
                                    bytes depend on the library's version;
                                    uncompressed output is byte-stable. */
} tl_mcap_writer_options_t;

/* A key/value pair for Map<string, string> fields (NUL-terminated). */
typedef struct {
    const char *key;
    const char *value;
} tl_mcap_kv_t;

/* Defaults: profile "", library "", no fsync, compression "". */
void tl_mcap_writer_options_default(tl_mcap_writer_options_t *opts);

/* Where a writer's bytes go: a small table of functions and a context
 * (littlefs-style), so a test can make the output fail or stop after N
 * writes and check what a power cut leaves. tl_mcap_writer_open uses a file
 * descriptor behind the same table. Every function returns TL_MCAP_OK or a
 * negative code (TL_MCAP_ERR_IO) with msg filled (the writer makes that its
 * sticky error). The writer calls:
 *   write  with all of one record's bytes, or all of a chunk's header,
 *          body or message indexes; it must take all n bytes or fail;
 *   flush  (may be NULL) when a chunk, or the summary and footer, is
 *          complete: what the port buffers must reach the OS before the
 *          writer reports the chunk written;
 *   sync   (may be NULL: nothing more durable to get) after flush, when the
 *          options ask for fsync_each_chunk;
 *   close  (may be NULL) once, from finish or free. */
typedef struct tl_mcap_io_s {
    int (*write)(void *ctx, const void *data, size_t n, char *msg, size_t msg_len);
    int (*flush)(void *ctx, char *msg, size_t msg_len);
    int (*sync)(void *ctx, char *msg, size_t msg_len);
    int (*close)(void *ctx, char *msg, size_t msg_len);
    void *ctx;
} tl_mcap_io_t;

/* Create or truncate `path`, write the magic and the Header. On success
 * *out is the writer; on failure *out = NULL and, if err != NULL, a
 * NUL-terminated description goes to err[0..errcap). opts may be NULL.
 * An unknown compression is TL_MCAP_ERR_ARG; "zstd"/"lz4" in a build
 * without the library TL_MCAP_ERR_UNSUPPORTED (nothing is created). */
int tl_mcap_writer_open(tl_mcap_writer_t **out, const char *path,
                        const tl_mcap_writer_options_t *opts, char *err, size_t errcap);
/* The same over an I/O port (copied; its context must outlive the writer).
 * name says what the output is in messages. Nothing is created: the
 * header is the port's first write. */
int tl_mcap_writer_open_io(tl_mcap_writer_t **out, const tl_mcap_io_t *io, const char *name,
                           const tl_mcap_writer_options_t *opts, char *err, size_t errcap);

/* Add a schema; *id gets its id (1, 2, ...). `data` may be NULL if len 0. */
int tl_mcap_writer_add_schema(tl_mcap_writer_t *w, const char *name, const char *encoding,
                              const void *data, size_t len, uint16_t *id);
/* Add a channel; schema_id is 0 (no schema) or an id from add_schema.
 * *id gets its id (1, 2, ...). metadata may be NULL if n_metadata is 0. */
int tl_mcap_writer_add_channel(tl_mcap_writer_t *w, uint16_t schema_id, const char *topic,
                               const char *message_encoding, const tl_mcap_kv_t *metadata,
                               size_t n_metadata, uint16_t *id);
/* A Metadata record (indexed by a MetadataIndex in the summary). */
int tl_mcap_writer_write_metadata(tl_mcap_writer_t *w, const char *name,
                                  const tl_mcap_kv_t *kv, size_t n_kv);
/* An Attachment record (with its CRC; indexed in the summary). */
int tl_mcap_writer_write_attachment(tl_mcap_writer_t *w, const char *name,
                                    const char *media_type, uint64_t log_time,
                                    uint64_t create_time, const void *data, size_t len);
/* Append a message to the pending chunk (nothing reaches the file before
 * tl_mcap_writer_flush_chunk). channel_id must come from add_channel. */
int tl_mcap_writer_write_message(tl_mcap_writer_t *w, uint16_t channel_id, uint32_t sequence,
                                 uint64_t log_time, uint64_t publish_time,
                                 const void *data, size_t len);
/* End the pending chunk: Chunk + MessageIndex records, written to the OS
 * (and fdatasync'd if asked). No-op if no message is pending. */
int tl_mcap_writer_flush_chunk(tl_mcap_writer_t *w);

/* Bytes written to the file so far (the offset of the next record). */
uint64_t tl_mcap_writer_offset(const tl_mcap_writer_t *w);
/* Chunks written so far, and the file offset of the last one (0 if none). */
uint32_t tl_mcap_writer_chunk_count(const tl_mcap_writer_t *w);
uint64_t tl_mcap_writer_last_chunk_offset(const tl_mcap_writer_t *w);

/* Flush the pending chunk and write DataEnd, summary, summary offsets,
 * footer and magic; close the file. After it only _errmsg and _free. */
int tl_mcap_writer_finish(tl_mcap_writer_t *w);
/* Close the file (without a summary if not finished) and free. NULL ok. */
void tl_mcap_writer_free(tl_mcap_writer_t *w);
/* finish + free: returns finish's code. NULL gives TL_MCAP_ERR_NULL. */
int tl_mcap_writer_close(tl_mcap_writer_t *w);
/* The first error's description, "" if none (never NULL). */
const char *tl_mcap_writer_errmsg(const tl_mcap_writer_t *w);

/* ------------------------------------------------------------------------ */
/* Reader                                                                   */
/* ------------------------------------------------------------------------ */
typedef struct tl_mcap_reader tl_mcap_reader_t;

typedef enum {
    TL_MCAP_ON_DAMAGE_STOP = 0,  /* damage is a fatal error */
    TL_MCAP_ON_DAMAGE_SKIP = 1   /* report TL_MCAP_SKIPPED, then go on */
} tl_mcap_on_damage_t;

#define TL_MCAP_DEFAULT_MAX_RECORD (512ull * 1024u * 1024u)

typedef struct {
    tl_mcap_on_damage_t on_damage;
    int verify_crcs;             /* chunk, attachment, data section and
                                    summary CRCs (default 1) */
    uint64_t max_record_bytes;   /* larger records are damage of kind
                                    TL_MCAP_ERR_LIMIT (default
                                    TL_MCAP_DEFAULT_MAX_RECORD) */
} tl_mcap_reader_options_t;

/* Defaults: STOP, verify CRCs, TL_MCAP_DEFAULT_MAX_RECORD. */
void tl_mcap_reader_options_default(tl_mcap_reader_options_t *opts);

/* Open a file, or a memory buffer that must outlive the reader. Only I/O
 * and allocation failures fail here (*out = NULL, message in err if
 * given); format problems are reported by tl_mcap_reader_next(). The tail
 * (footer, magic, summary) is examined here. opts may be NULL. */
int tl_mcap_reader_open(tl_mcap_reader_t **out, const char *path,
                        const tl_mcap_reader_options_t *opts, char *err, size_t errcap);
int tl_mcap_reader_open_mem(tl_mcap_reader_t **out, const void *data, size_t len,
                            const tl_mcap_reader_options_t *opts, char *err, size_t errcap);
void tl_mcap_reader_close(tl_mcap_reader_t *r);   /* NULL ok */

/* The next record in file order; see the return codes at the top. */
int tl_mcap_reader_next(tl_mcap_reader_t *r, tl_mcap_record_t *rec);

/* About the last non-OK return of next(): its code (for SKIPPED the damage
 * kind), the file offset it concerns (truncation: where reading stopped;
 * damage: the damaged record or chunk), and a message ("" if none). */
int tl_mcap_reader_error_code(const tl_mcap_reader_t *r);
uint64_t tl_mcap_reader_error_offset(const tl_mcap_reader_t *r);
const char *tl_mcap_reader_errmsg(const tl_mcap_reader_t *r);
/* After TL_MCAP_SKIPPED: where reading goes on. The bytes in
 * [error_offset, resume_offset) were skipped as damaged: in a file
 * without a usable summary a damaged chunk whose opcode was destroyed
 * cannot be named, but it lies in such a range. */
uint64_t tl_mcap_reader_resume_offset(const tl_mcap_reader_t *r);

/* Counters of what next() has done so far. */
typedef struct {
    uint64_t records;            /* records yielded (inner ones included) */
    uint64_t messages;           /* Message records yielded */
    uint32_t chunks;             /* chunks verified and yielded */
    uint32_t damaged;            /* damage reports (SKIPPED or STOP) */
    uint32_t damaged_chunks;     /* of which chunks */
    uint64_t file_size;
    uint64_t position;           /* offset of the next top-level record */
} tl_mcap_reader_stats_t;
void tl_mcap_reader_stats(const tl_mcap_reader_t *r, tl_mcap_reader_stats_t *st);

/* The summary, for `info` without reading the whole file. Examined at
 * open: the file ends with a Footer and the magic (has_footer), and the
 * summary CRC verifies or is 0 (summary_ok). */
typedef struct {
    int has_footer;              /* Footer + trailing magic present */
    int summary_ok;              /* ...and the summary CRC verified (or was 0) */
    tl_mcap_footer_t footer;
    int has_statistics;
    tl_mcap_statistics_t statistics; /* valid while the reader lives */
    uint32_t n_schemas, n_channels;  /* Schema/Channel records in the summary */
    uint32_t n_chunk_indexes, n_attachment_indexes, n_metadata_indexes;
    uint64_t chunks_start_time;  /* min/max over ChunkIndex message times */
    uint64_t chunks_end_time;    /* (0 if no chunk index) */
    const char *problem;         /* why has_footer or summary_ok is 0, or "" */
} tl_mcap_summary_t;

/* TL_MCAP_OK; TL_MCAP_ERR_TRUNCATED if there is no valid footer, or
 * TL_MCAP_ERR_CORRUPT if the summary CRC or a summary record is bad (the
 * message says which; *sum is filled with what is known). */
int tl_mcap_reader_summary(tl_mcap_reader_t *r, tl_mcap_summary_t *sum);
/* Iterate the summary section's records (e.g. to list channels): *cursor
 * starts at 0. Returns TL_MCAP_OK with a record, TL_MCAP_END after the
 * last, or a negative error. Independent of next(); the record stays
 * valid while the reader lives. */
int tl_mcap_reader_summary_next(tl_mcap_reader_t *r, uint64_t *cursor, tl_mcap_record_t *rec);

/* ------------------------------------------------------------------------ */
/* JSON (the conformance suite's format, port/mcap/mcap_json.c)             */
/* ------------------------------------------------------------------------ */
/* Print one record as {"type": "...", "fields": [[name, value], ...]}:
 * fields sorted by name, numbers as decimal strings, bytes as arrays of
 * decimal strings, maps as objects. Chunk and MessageIndex records are
 * printed too (the suite's lists leave them out: the caller skips them).
 * Returns TL_MCAP_OK or TL_MCAP_ERR_IO. */
int tl_mcap_json_record(FILE *out, const tl_mcap_record_t *rec);

#ifdef __cplusplus
}
#endif
#endif /* TRAVLEARN_MCAP_H */
