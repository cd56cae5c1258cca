/* Status codes and the last-error message shared by every rheocap module.
 *
 * Library functions return an rc_status; on failure they leave one line in
 * rc_last_error() that says what, where and what would be valid.  Only the
 * command-line front end turns a status into an exit code. */
#ifndef RC_STATUS_H
#define RC_STATUS_H

typedef enum {
  RC_OK = 0,
  RC_EINPUT,     /* bad user input: scene, table, option (exit 2) */
  RC_EUNSTABLE,  /* a run went numerically unstable (exit 3) */
  RC_ENOMEM,     /* allocation failed */
  RC_EIO,        /* file could not be read or written */
  RC_ESOLVER,    /* an ODE/fit/minimiser failed to converge */
  RC_EINTERNAL,  /* a bug: an invariant does not hold */
  RC_ESTOPPED    /* stopped on request (SIGINT/SIGTERM/SIGUSR1) after a checkpoint (exit 4) */
} rc_status;

/* Records the message for the current thread and returns `code`, so that
 * `return rc_error(RC_EINPUT, "...")` reads naturally.  An argument may be
 * rc_last_error() itself (wrapping the message of a failed call). */
rc_status rc_error(rc_status code, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* The message of the most recent rc_error() in this thread ("" if none). */
const char *rc_last_error(void);
void rc_error_clear(void);

/* Exit status of the command-line contract: 0 ok, 2 bad input,
 * 3 numerical instability, 4 stopped by a signal with a checkpoint
 * written, 1 anything else. */
int rc_status_exit_code(rc_status s);
const char *rc_status_name(rc_status s);

/* Propagates a non-OK status unchanged (the message is already set). */
#define RC_TRY(expr)                  \
  do {                                \
    rc_status rc_try_s_ = (expr);     \
    if (rc_try_s_ != RC_OK) return rc_try_s_; \
  } while (0)

#endif
