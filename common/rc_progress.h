/* One progress line on stderr for long runs: step, %, rate, ETA. */
#ifndef RC_PROGRESS_H
#define RC_PROGRESS_H

typedef struct {
  long total;
  double t0, last;
  int quiet;
  int active; /* a line is on screen (needs a newline at the end) */
  double interval; /* seconds between updates */
} rc_progress_t;

/* Silences every progress line of the process (the command line's -q). */
void rc_progress_set_quiet(int quiet);
int rc_progress_quiet(void);
void rc_progress_start(rc_progress_t *p, long total, int quiet);
/* `rate_label`/`rate`: e.g. "MLUPS", 45.1. Prints at most every interval. */
void rc_progress_update(rc_progress_t *p, long done, const char *rate_label,
                        double rate);
/* The same line with `what` (e.g. "stage 3/40  phi 0.41") in place of
 * the step and the rate; `done` out of total drives % and ETA. */
void rc_progress_update_text(rc_progress_t *p, long done, const char *what);
void rc_progress_end(rc_progress_t *p);

#endif
