/*
 * trace.h: the digest that compares two runs sample by sample: 64-bit FNV-1a over the bytes of
 * every y and u (their bit patterns, in the machine's byte order: every target compared is
 * little-endian). Freestanding: the bare-metal program uses it too.
 */
#ifndef STRATO_TEST_TRACE_H
#define STRATO_TEST_TRACE_H

#include <stddef.h>
#include <stdint.h>

/* The FNV-1a offset basis: the digest of nothing. */
#define TRACE_START 0xcbf29ce484222325ULL

/* h extended by the bytes of six doubles. */
static inline uint64_t digest(uint64_t h, const double v[6]) {
    const unsigned char *b = (const unsigned char *)v;
    size_t i;
    for (i = 0; i < 6 * sizeof(double); i++) {
        h ^= b[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

#endif
