/* Scratch files, per-input reset and property checks of the harnesses. */
#define _GNU_SOURCE /* memfd_create */
#include "fuzz_util.h"
#include "commands.h"

#include <gsl/gsl_errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

enum { SLOTS = 4 };
/* In-memory files (memfd) named by /proc/self/fd/N: a file on disk made
 * each input a truncate and a journal write, a third of the run time. */
static int fds[SLOTS] = {-1, -1, -1, -1};
static char paths[SLOTS][64];

void fuzz_fail(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "fuzz property violated: ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n");
  va_end(ap);
  abort();
}

const char *fuzz_file(int slot, const void *data, size_t size) {
  if (slot < 0 || slot >= SLOTS) fuzz_fail("scratch slot %d", slot);
  if (fds[slot] < 0) {
    fds[slot] = memfd_create("rheocap-fuzz", 0);
    if (fds[slot] < 0) fuzz_fail("memfd_create failed");
    snprintf(paths[slot], sizeof paths[slot], "/proc/self/fd/%d", fds[slot]);
  }
  /* rewritten whole each time: the reader sees exactly this input */
  if (ftruncate(fds[slot], 0) || (size && pwrite(fds[slot], data, size, 0) != (ssize_t)size))
    fuzz_fail("cannot write the scratch file %s", paths[slot]);
  return paths[slot];
}

void fuzz_begin(void) {
  static int once;
  if (!once) {
    once = 1;
    gsl_set_error_handler_off();
    if (!freopen("/dev/null", "w", stdout)) fuzz_fail("cannot silence stdout");
  }
  rc_error_clear();
}

void fuzz_check_status(const char *what, rc_status st, unsigned allowed) {
  if (st == RC_OK) return;
  const char *msg = rc_last_error();
  if (!(allowed & (1u << st)))
    fuzz_fail("%s: status %s is not allowed for user input (message: %s)", what,
              rc_status_name(st), msg);
  if (!msg[0]) fuzz_fail("%s: failed (%s) with an empty message", what, rc_status_name(st));
  if (strchr(msg, '\n'))
    fuzz_fail("%s: the message is more than one line: %s", what, msg);
}

unsigned fuzz_cli_allowed = 1u << RC_EINPUT;

int cli_fail(rc_status s) {
  if (s == RC_OK) fuzz_fail("cli_fail called with RC_OK");
  fuzz_check_status("command", s, fuzz_cli_allowed);
  return rc_status_exit_code(s);
}

int fuzz_split(const uint8_t *data, size_t size, char **parts, int max,
               size_t *last_len) {
  int n = 0;
  size_t start = 0;
  for (;;) {
    size_t end = start;
    if (n < max - 1)
      while (end < size && data[end]) end++;
    else
      end = size;
    char *p = malloc(end - start + 1);
    if (!p) fuzz_fail("out of memory");
    if (end > start) memcpy(p, data + start, end - start);
    p[end - start] = '\0';
    parts[n++] = p;
    if (last_len) *last_len = end - start;
    if (end >= size || n == max) break;
    start = end + 1;
  }
  return n;
}

void fuzz_parts_free(char **parts, int n) {
  for (int i = 0; i < n; i++) free(parts[i]);
}
