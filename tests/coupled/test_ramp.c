/* The moduli ramp ([membrane] ramp_strain, ramp_start; lbm_cells.c).
 * One neo-Hookean-like sphere (r = 4 in 20^3, kappa_alpha = kappa_a = kappa_v = 0)
 * in Couette flow at Ca 0.01, where the Taylor deformation is linear in Ca
 * (D = 25/4 Ca in the small-deformation limit):
 *  (a) halfway through a ramp from 10x, the moduli are 10^0.5 = 3.16x the
 *      scene's, so D is 1/3.16 = 0.316 of the unramped run's at the same
 *      strain; allowed 0.27 .. 0.36 (the shape lags the moduli by its
 *      relaxation time, about Ca strain units, and D is not exactly linear);
 *  (b) after the ramp and the rest of the transient, the averaged D equals
 *      the unramped run's within 1 % (the ramp leaves no trace);
 *  (c) a run stopped by SIGUSR1 during the ramp and continued from its
 *      checkpoint gives the uninterrupted run's summary bitwise (the ramp
 *      is a function of the step alone);
 *  (d) bad input: a ramp longer than the transient, ramp_start without
 *      ramp_strain, ramp_start <= 0: exit 2 with one line naming the key. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rc_cli.h"
#include "rc_proc.h"
#include "rc_summary_cmp.h"
#include "rc_test.h"

static char out[16384];
static int run(const char *args) { return rc_cli_run(args, out, sizeof out); }

static const char *scene_text =
    "[box]\nnx = 20\nny = 20\nnz = 20\n"
    "[fluid]\ntau = 1\n"
    "[walls]\nshear_rate = 0.001\n"
    "[capsule]\nshape = sphere\nradius = 4\nsubdivision = 4\n"
    "[membrane]\ncapillary_number = 0.01\nkappa_b = 0\nkappa_alpha = 0\nkappa_a = 0\nkappa_v = 0\n"
    "[cells]\nplacement = center\n"
    "[run]\nstrain = 4\ntransient_strain = 2.5\n"
    "[output]\nevery = 50\nfields = none\n";

/* D of the time series at the sample nearest `strain`. */
static double d_at(const char *dir, double strain) {
  char path[700];
  snprintf(path, sizeof path, "%s/run.h5", dir);
  size_t n = 0, m = 0;
  double *g = rc_cli_dataset(path, "/timeseries/strain", &n);
  double *d = rc_cli_dataset(path, "/timeseries/taylor_mean", &m);
  double v = NAN, best = INFINITY;
  for (size_t i = 0; g && d && i < n && i < m; i++)
    if (fabs(g[i] - strain) < best) {
      best = fabs(g[i] - strain);
      v = d[i];
    }
  free(g);
  free(d);
  return v;
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  setenv("OMP_NUM_THREADS", "1", 1);
  char dir[] = "/tmp/rheocap_ramp_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char scene[600], plain[600], ramp[600], stopped[600], args[4096], log[600], what[600];
  snprintf(scene, sizeof scene, "%s/ramp.ini", dir);
  snprintf(plain, sizeof plain, "%s/plain", dir);
  snprintf(ramp, sizeof ramp, "%s/ramp", dir);
  snprintf(stopped, sizeof stopped, "%s/stopped", dir);
  snprintf(log, sizeof log, "%s/log", dir);
  FILE *f = fopen(scene, "w");
  CHECK(f != NULL, "scene");
  if (!f) return 1;
  fputs(scene_text, f);
  fclose(f);

  snprintf(args, sizeof args, "run %s -q -o %s", scene, plain);
  CHECK(run(args) == 0, "unramped run: %s", out);
  const char *ramp_set = "--set membrane.ramp_strain=2 --set membrane.ramp_start=10";
  snprintf(args, sizeof args, "run %s -o %s %s", scene, ramp, ramp_set);
  CHECK(run(args) == 0, "ramped run: %s", out);
  CHECK(strstr(out, "moduli ramp") != NULL, "the table shows the ramp");

  /* (a) halfway: moduli 10^0.5 x */
  const double d0 = d_at(plain, 1.0), d1 = d_at(ramp, 1.0);
  printf("(a) strain 1.0: D %.5f unramped, %.5f ramped, ratio %.4f (moduli ratio %.4f)\n", d0, d1,
         d1 / d0, 1 / sqrt(10));
  CHECK(d0 > 0.03 && d0 < 0.09, "unramped D %.4f near 25/4 Ca = 0.0625", d0);
  CHECK(d1 / d0 > 0.27 && d1 / d0 < 0.36, "ramped D / unramped %.4f in 0.27 .. 0.36", d1 / d0);

  /* (b) after the ramp */
  const double a0 = rc_cli_summary(plain, "taylor_D"), a1 = rc_cli_summary(ramp, "taylor_D");
  printf("(b) averaged D: %.6f unramped, %.6f ramped\n", a0, a1);
  CHECK(fabs(a1 / a0 - 1) < 0.01, "averaged D within 1 %%: %.6f vs %.6f", a1, a0);
  CHECK(rc_cli_summary(ramp, "kappa_s") == rc_cli_summary(plain, "kappa_s"),
        "the summary names the scene's kappa_s");

  /* (c) stopped during the ramp, continued: bitwise */
  char sarg[6][64];
  snprintf(sarg[0], 64, "membrane.ramp_strain=2");
  snprintf(sarg[1], 64, "membrane.ramp_start=10");
  const char *argv[] = {"run", scene, "-q", "-o", stopped, "--set", sarg[0], "--set", sarg[1], NULL};
  pid_t pid = rc_proc_start(argv, log, 0);
  for (double s = rc_proc_now(); !rc_proc_has_prefix(stopped, "run.h5.tmp") && rc_proc_now() - s < 30;)
    usleep(1000);
  usleep(100000);
  kill(pid, SIGUSR1);
  const int rc = rc_proc_wait(pid);
  char *text = rc_proc_errors(log);
  long at = -1, of = -1;
  const char *p = text ? strstr(text, "at step ") : NULL;
  if (p) sscanf(p, "at step %ld of %ld", &at, &of);
  printf("(c) exit %d: %s", rc, text ? text : "");
  CHECK(rc == 4 && at > 0 && at < of / 2, "stopped during the ramp (step %ld of %ld, ramp to %ld)",
        at, of, of / 2);
  free(text);
  snprintf(args, sizeof args, "run %s -q -o %s %s --restart %s/checkpoint.h5", scene, stopped,
           ramp_set, stopped);
  CHECK(run(args) == 0, "continued: %s", out);
  CHECK(!rc_summary_differ(ramp, stopped, what, sizeof what),
        "continued run bitwise the uninterrupted one: %s", what);

  /* (d) bad input */
  struct {
    const char *set, *key;
  } bad[] = {{"--set membrane.ramp_strain=3", "ramp_strain"},
             {"--set membrane.ramp_start=10", "ramp_start"},
             {"--set membrane.ramp_strain=1 --set membrane.ramp_start=0", "ramp_start"},
             {"--set membrane.ramp_strain=1 --set membrane.ramp_start=nan", "ramp_start"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char d[700];
    snprintf(d, sizeof d, "%s/bad%zu", dir, i);
    snprintf(args, sizeof args, "run %s -q -o %s %s", scene, d, bad[i].set);
    const int r = run(args);
    CHECK(r == 2 && strstr(out, bad[i].key) && rc_proc_lines(out) == 1,
          "%s: exit 2 (got %d), one line naming %s: %s", bad[i].set, r, bad[i].key, out);
    char sum[800];
    snprintf(sum, sizeof sum, "%s/summary.json", d);
    CHECK(!rc_proc_exists(sum), "%s: nothing written", bad[i].set);
  }
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
