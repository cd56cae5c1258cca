/* Monotonic wall clock in seconds, for timings and progress. */
#ifndef RC_CLOCK_H
#define RC_CLOCK_H
#include <time.h>
static inline double rc_wtime(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#endif
