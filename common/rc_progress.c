#include "rc_progress.h"

#include <stdio.h>

#include "rc_clock.h"

void rc_progress_start(rc_progress_t *p, long total, int quiet) {
  p->total = total > 0 ? total : 1;
  p->t0 = p->last = rc_wtime();
  p->quiet = quiet;
  p->active = 0;
  p->interval = 1.0;
}

static void fmt_time(double s, char *buf, size_t n) {
  long t = (long)(s + 0.5);
  snprintf(buf, n, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
}

void rc_progress_update(rc_progress_t *p, long done, const char *rate_label,
                        double rate) {
  if (p->quiet) return;
  double now = rc_wtime();
  if (now - p->last < p->interval && done < p->total) return;
  p->last = now;
  double el = now - p->t0;
  double eta = done > 0 ? el * (double)(p->total - done) / (double)done : 0;
  char se[64], sa[64];
  fmt_time(el, se, sizeof se);
  fmt_time(eta, sa, sizeof sa);
  fprintf(stderr, "\rstep %ld/%ld  %5.1f%%  %s %.1f  elapsed %s  ETA %s ",
          done, p->total, 100.0 * (double)done / (double)p->total, rate_label,
          rate, se, sa);
  fflush(stderr);
  p->active = 1;
}

void rc_progress_end(rc_progress_t *p) {
  if (p->active && !p->quiet) fputc('\n', stderr);
  p->active = 0;
}
