#include "rc_progress.h"

#include <stdio.h>

#include "rc_clock.h"

/* -q on the command line silences every progress line of the process,
 * also those of library stages that take no quiet flag (the packer). */
static int quiet_all;

void rc_progress_set_quiet(int quiet) { quiet_all = quiet; }
int rc_progress_quiet(void) { return quiet_all; }

void rc_progress_start(rc_progress_t *p, long total, int quiet) {
  p->total = total > 0 ? total : 1;
  p->t0 = p->last = rc_wtime();
  p->quiet = quiet || quiet_all;
  p->active = 0;
  p->interval = 1.0;
}

static void fmt_time(double s, char *buf, size_t n) {
  long t = (long)(s + 0.5);
  snprintf(buf, n, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
}

/* Prints `what` then %, elapsed and ETA, at most every interval. */
static void show(rc_progress_t *p, long done, const char *what) {
  double now = rc_wtime();
  p->last = now;
  double el = now - p->t0;
  double eta = done > 0 ? el * (double)(p->total - done) / (double)done : 0;
  char se[64], sa[64];
  fmt_time(el, se, sizeof se);
  fmt_time(eta, sa, sizeof sa);
  fprintf(stderr, "\r%s  %5.1f%%  elapsed %s  ETA %s ", what,
          100.0 * (double)done / (double)p->total, se, sa);
  fflush(stderr);
  p->active = 1;
}

static int due(const rc_progress_t *p, long done) {
  return !p->quiet && (rc_wtime() - p->last >= p->interval || done >= p->total);
}

void rc_progress_update(rc_progress_t *p, long done, const char *rate_label,
                        double rate) {
  if (!due(p, done)) return;
  char what[160];
  snprintf(what, sizeof what, "step %ld/%ld  %s %.1f", done, p->total, rate_label, rate);
  show(p, done, what);
}

void rc_progress_update_text(rc_progress_t *p, long done, const char *what) {
  if (due(p, done)) show(p, done, what);
}

void rc_progress_end(rc_progress_t *p) {
  if (p->active && !p->quiet) fputc('\n', stderr);
  p->active = 0;
}
