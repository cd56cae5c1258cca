#include "rc_status.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static _Thread_local char last_msg[2048];

rc_status rc_error(rc_status code, const char *fmt, ...) {
  /* through a copy: an argument may be rc_last_error() itself, when a
   * caller wraps the message of the call that failed */
  char buf[sizeof last_msg];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  /* One line, whatever the message echoes: a --set argument or an option
   * value may hold line breaks (found by tests/fuzz), and a user or a
   * script reads the first line as the whole error.  Control characters
   * are written as \n, \r or \xHH; a tab stays. */
  size_t o = 0;
  for (const unsigned char *c = (const unsigned char *)buf; *c && o + 5 < sizeof last_msg; c++) {
    if (*c >= 0x20 && *c != 0x7f) {
      last_msg[o++] = (char)*c;
    } else if (*c == '\t') {
      last_msg[o++] = '\t';
    } else if (*c == '\n' || *c == '\r') {
      last_msg[o++] = '\\';
      last_msg[o++] = *c == '\n' ? 'n' : 'r';
    } else {
      o += (size_t)snprintf(last_msg + o, sizeof last_msg - o, "\\x%02x", *c);
    }
  }
  last_msg[o] = '\0';
  return code;
}

const char *rc_last_error(void) { return last_msg; }
void rc_error_clear(void) { last_msg[0] = '\0'; }

int rc_status_exit_code(rc_status s) {
  switch (s) {
    case RC_OK: return 0;
    case RC_EINPUT: return 2;
    case RC_EUNSTABLE: return 3;
    case RC_ESTOPPED: return 4;
    default: return 1;
  }
}

const char *rc_status_name(rc_status s) {
  switch (s) {
    case RC_OK: return "ok";
    case RC_EINPUT: return "bad input";
    case RC_EUNSTABLE: return "numerical instability";
    case RC_ENOMEM: return "out of memory";
    case RC_EIO: return "i/o error";
    case RC_ESOLVER: return "solver failure";
    case RC_EINTERNAL: return "internal error";
    case RC_ESTOPPED: return "stopped by a signal";
  }
  return "unknown";
}
