/* SIGINT, SIGTERM and SIGUSR1 during `rheocap run`: the handler only records the
 * request (rc_stop_t); the time loop polls it at the next sample, writes
 * a checkpoint and returns RC_ESTOPPED (exit 4).  Outside the loop, and
 * at a second signal, the signal does what it would without a handler. */
#ifndef CLI_SIGNALS_H
#define CLI_SIGNALS_H

#include "rc_stop.h"

/* Installs the handlers for SIGINT, SIGTERM and SIGUSR1; returns the request that
 * the loop polls (one per process). */
rc_stop_t *signals_install(void);
/* Puts the default handlers back. */
void signals_restore(void);

#endif
