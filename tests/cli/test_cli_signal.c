/* Signals: SIGTERM, SIGINT or SIGUSR1 during a run stops it at the next sample with
 * a checkpoint, exit status 4 and one line that names the checkpoint and
 * the command that continues the run; that command finishes it with a
 * summary bitwise that of an uninterrupted run.  A signal before the time
 * loop (while nothing can stop cleanly) ends the process as it would
 * without a handler, and leaves no final output. */
#include <string.h>

#include "rc_cli.h"
#include "rc_proc.h"
#include "rc_summary_cmp.h"
#include "rc_test.h"

#define SCENE_ARGS                                                                        \
  "scenes/good.ini", "-q", "--set", "box.nx=16", "--set", "box.ny=8", "--set",            \
      "run.strain=10", "--set", "run.transient_strain=5", "--set", "output.fields=none"

/* Runs `rheocap ARGS` through the shell (the continue command as printed). */
static int shell_run(const char *args, const char *log) {
  char cmd[8192];
  snprintf(cmd, sizeof cmd, "'%s' %s > '%s' 2>'%s.err'", getenv("RHEOCAP"), args, log, log);
  int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  setenv("OMP_NUM_THREADS", "1", 1);
  char dir[] = "/tmp/rheocap_signal_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char ref[512], log[600], what[600];
  snprintf(ref, sizeof ref, "%s/ref", dir);
  snprintf(log, sizeof log, "%s/log", dir);
  const char *full[] = {"run", SCENE_ARGS, "-o", ref, NULL};
  double t0 = rc_proc_now();
  CHECK(rc_proc_run(full, log, 0) == 0, "uninterrupted run");
  const double t_full = rc_proc_now() - t0;

  const int sigs[3] = {SIGTERM, SIGINT, SIGUSR1}; /* SIGUSR1: what mpirun forwards whole */
  const char *names[3] = {"SIGTERM", "SIGINT", "SIGUSR1"};
  for (int i = 0; i < 3; i++) {
    char d[600], ckpt[700], sum[700];
    snprintf(d, sizeof d, "%s/%s", dir, names[i]);
    snprintf(ckpt, sizeof ckpt, "%s/checkpoint.h5", d);
    snprintf(sum, sizeof sum, "%s/summary.json", d);
    const char *argv[] = {"run", SCENE_ARGS, "-o", d, NULL};
    pid_t pid = rc_proc_start(argv, log, 0);
    /* into the time loop (run.h5 is being written), then a while more */
    for (double s = rc_proc_now(); !rc_proc_has_prefix(d, "run.h5.tmp") && rc_proc_now() - s < 30;)
      usleep(1000);
    usleep((useconds_t)(0.3 * t_full * 1e6));
    const double sent = rc_proc_now();
    kill(pid, sigs[i]);
    const int rc = rc_proc_wait(pid);
    const double latency = rc_proc_now() - sent;
    char *text = rc_proc_errors(log);
    printf("%s: exit %d after %.3f s: %s", names[i], rc, latency, text);
    CHECK(rc == 4, "%s: exit status 4, got %d", names[i], rc);
    CHECK(text && rc_proc_lines(text) == 1, "%s: one line: %s", names[i], text ? text : "");
    CHECK(text && strstr(text, names[i]) && strstr(text, ckpt) && strstr(text, "continue with:"),
          "%s: the line names the signal, the checkpoint and how to continue", names[i]);
    CHECK(!rc_proc_exists(sum), "%s: no summary.json for a stopped run", names[i]);
    rc_h5_t *h = NULL;
    CHECK(rc_h5_open_read(ckpt, &h) == RC_OK, "%s: the checkpoint is whole: %s", names[i],
          rc_last_error());
    rc_h5_close(h);
    const char *cont = text ? strstr(text, "continue with: rheocap ") : NULL;
    char args[4096] = "";
    if (cont) snprintf(args, sizeof args, "%s", cont + strlen("continue with: rheocap "));
    args[strcspn(args, "\n")] = '\0';
    free(text);
    CHECK(cont && strstr(args, "--restart"), "%s: a continue command: %s", names[i], args);
    const int rc2 = cont ? shell_run(args, log) : -1;
    text = rc_proc_errors(log);
    CHECK(rc2 == 0, "%s: the printed command continues the run: %s", names[i], text);
    free(text);
    CHECK(!rc_summary_differ(ref, d, what, sizeof what),
          "%s: summary bitwise that of the uninterrupted run: %s", names[i], what);
  }

  /* at once: the handler is not polled yet (or not installed), so the
   * signal ends the process; nothing is left under a final name */
  char d[600], f1[700], f2[700];
  snprintf(d, sizeof d, "%s/early", dir);
  snprintf(f1, sizeof f1, "%s/summary.json", d);
  snprintf(f2, sizeof f2, "%s/checkpoint.h5", d);
  const char *argv[] = {"run", SCENE_ARGS, "-o", d, NULL};
  pid_t pid = rc_proc_start(argv, log, 0);
  kill(pid, SIGTERM);
  const int rc = rc_proc_wait(pid);
  CHECK(rc == -SIGTERM, "a signal before the time loop ends the process (%d)", rc);
  CHECK(!rc_proc_exists(f1) && !rc_proc_exists(f2), "and leaves no summary or checkpoint");

  char cmd[700];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  CHECK(system(cmd) == 0, "cleanup");
  RC_TEST_END();
}
