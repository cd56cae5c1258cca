#include "signals.h"

#include <string.h>

static rc_stop_t stop;

static void on_signal(int sig) {
  /* async-signal-safe only: flag writes, signal(), raise() */
  if (!stop.polled || stop.requested) {
    /* nothing can stop cleanly now, or asked twice: stop at once (the
     * previous checkpoint is whole; temporary files are not final names) */
    signal(sig, SIG_DFL);
    raise(sig);
    return;
  }
  stop.requested = sig;
}

rc_stop_t *signals_install(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART; /* a write interrupted by the signal goes on */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  /* OpenMPI's mpirun forwards SIGUSR1 to every rank and leaves them
   * running; SIGINT and SIGTERM it forwards as SIGTERM and then kills the
   * ranks before they reach a sample (docs/scaling.md) */
  sigaction(SIGUSR1, &sa, NULL);
  return &stop;
}

void signals_restore(void) {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  signal(SIGUSR1, SIG_DFL);
}
