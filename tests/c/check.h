/*
 * check.h: the counting checks of the C test programs. CHECK(cond, what) counts a passed check,
 * or counts a failed one and prints it with its file and line to stderr; the program prints
 * `passed` and `failed` at the end and exits nonzero when a check failed.
 */
#ifndef STRATO_TEST_CHECK_H
#define STRATO_TEST_CHECK_H

#include <stdio.h>

static int passed = 0, failed = 0;

#define CHECK(cond, what)                                                   \
    do {                                                                    \
        if (cond) {                                                         \
            passed++;                                                       \
        } else {                                                            \
            failed++;                                                       \
            fprintf(stderr, "FAILED %s:%d: %s\n", __FILE__, __LINE__, what); \
        }                                                                   \
    } while (0)

#endif
