/*
 * Port-internal MCAP helpers shared by mcap_parse.c and mcap_read.c
 * (not installed).
 */
#ifndef TRAVLEARN_PORT_MCAP_INTERNAL_H
#define TRAVLEARN_PORT_MCAP_INTERNAL_H

#include <stdint.h>

#include "travlearn/mcap.h"

/* Little-endian loads, byte by byte: no alignment or byte-order needs. */
static inline uint16_t le16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (unsigned)p[1] << 8);
}

static inline uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline uint64_t le64(const uint8_t *p)
{
    return (uint64_t)le32(p) | (uint64_t)le32(p + 4) << 32;
}

/* Parse the content of a record with opcode `op`. Fields are read in spec
 * order; bytes after the last field are padding (fields of a later
 * version) and ignored. Fills rec->opcode, length, content and the union
 * member. Returns 1 parsed (*used = bytes the fields took, if used is not
 * NULL), 0 a record to skip (unknown opcode, or a Schema with id 0, which
 * the spec says to ignore), -1 malformed (*bad = the first field that does
 * not fit). Maps are validated entirely, so their iterators need no checks. */
int tl_mcap_parse_record(uint8_t op, const uint8_t *content, uint64_t len,
                         tl_mcap_record_t *rec, const char **bad, uint64_t *used);

#endif /* TRAVLEARN_PORT_MCAP_INTERNAL_H */
