/* A request from outside to stop a long loop cleanly (a signal caught by
 * the front end).  The library never installs handlers: it is handed one
 * of these, raises `polled` while it is at a point where it can stop with
 * a checkpoint, and polls `requested` there.  The handler sets `requested`
 * to the signal's number and, while `polled` is 0 (setup, final output),
 * lets the signal do what it would have done. */
#ifndef RC_STOP_H
#define RC_STOP_H

#include <signal.h>

typedef struct {
  volatile sig_atomic_t requested; /* 0, or the signal that asked */
  volatile sig_atomic_t polled;    /* 1 while a loop polls `requested` */
} rc_stop_t;

static inline const char *rc_stop_signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGUSR1 ? "SIGUSR1" : "a signal";
}

#endif
