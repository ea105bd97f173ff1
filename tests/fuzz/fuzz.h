/* tests/fuzz: libFuzzer harnesses (docs/reliability.md). Each harness defines
 * LLVMFuzzerTestOneInput; built with clang -fsanitize=fuzzer it is a fuzzer, built with
 * replay.c it runs the inputs it is given (its corpus: seeds and every crash or hang found,
 * kept as regressions) in the test suite, under gcc too.
 *
 * A harness aborts (which the fuzzer and the suite report) when an input breaks a promise:
 * a crash or sanitizer report is one by itself; the harnesses add the ones of docs/reliability.md
 * (an error has a one-line message, a result is finite, a baseline round trip passes). */
#ifndef TRIKE_FUZZ_H
#define TRIKE_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* the input as a file: an anonymous memory file, named /proc/self/fd/N in path (at least 32
   bytes); returns its descriptor (close it), -1 when it cannot be made */
int fz_file(const void *data, size_t size, char *path);

/* aborts with the message when cond is false (the fuzzer keeps the input) */
#define FZ_ASSERT(cond, ...)                                                                 \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            fprintf(stderr, "fuzz: broken promise: " __VA_ARGS__);                           \
            fputc('\n', stderr);                                                             \
            abort();                                                                         \
        }                                                                                    \
    } while (0)

/* a library error's message: present, and one line */
#define FZ_ONE_LINE(msg) FZ_ASSERT((msg)[0] && !strchr((msg), '\n'), "error message '%s' is empty or not one line", (msg))

#endif
