/* Monotonic wall clock in seconds, for timings and progress; and the
 * process's CPU seconds (all its threads), which a loaded machine does not
 * inflate by the time other jobs hold the cores. */
#ifndef RC_CLOCK_H
#define RC_CLOCK_H
#include <time.h>
static inline double rc_wtime(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static inline double rc_cputime(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#endif
