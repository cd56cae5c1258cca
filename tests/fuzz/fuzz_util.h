/* Shared by the fuzz harnesses (fuzz_*.c) and their replay driver.
 *
 * The readers under test take file paths, so each input is written to a
 * scratch file of this process (an in-memory file, rewritten per input)
 * and the reader is given its path: the fuzzed path is the one a user's
 * file takes, fopen and all.
 *
 * A harness checks more than "no crash": a failure must be an rc_status the
 * contract allows for user input with one non-empty line in rc_last_error()
 * (fuzz_check_status), and what a reader accepts must be usable (each
 * harness says what it evaluates).  A violated property is reported on
 * stderr and abort()s: that is a finding, and libFuzzer keeps the input. */
#ifndef FUZZ_UTIL_H
#define FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>

#include "rc_status.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Path of scratch file `slot` (0..3) holding `size` bytes of `data`. */
const char *fuzz_file(int slot, const void *data, size_t size);

/* Per-input reset of the process-wide state the library keeps (the
 * last-error message) and one-time setup (GSL's aborting handler off,
 * stdout to /dev/null so printing commands do not flood the log). */
void fuzz_begin(void);

/* Aborts unless st is RC_OK or one of the `allowed` failure codes (a
 * bit mask of 1u << code) with a one-line, non-empty message. */
void fuzz_check_status(const char *what, rc_status st, unsigned allowed);

/* The harnesses link the commands (cli/) without cli/rheocap.c, whose
 * cli_fail prints a failure's message: fuzz_util.c's checks it instead,
 * against this mask of allowed codes (set by the harness; default
 * RC_EINPUT). */
extern unsigned fuzz_cli_allowed;

/* Reports a violated property and aborts. */
void fuzz_fail(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));

/* Splits data at NUL bytes: part k (0-based) as a malloc'd NUL-terminated
 * string in parts[k]; returns the number of parts (at least 1, at most
 * max).  Bytes after part max-1 stay in the last part, NULs included
 * (the last part's length in *last_len).  Free with fuzz_parts_free. */
int fuzz_split(const uint8_t *data, size_t size, char **parts, int max,
               size_t *last_len);
void fuzz_parts_free(char **parts, int n);

#endif
