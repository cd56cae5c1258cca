/* Killed runs: a run killed with SIGKILL at random moments, and on purpose
 * while a checkpoint is being written, and restarted each time from what is
 * on disk, finishes with a summary.json whose results are bitwise those of
 * an uninterrupted run (and the same final populations).  After every kill
 * checkpoint.h5, run.h5 and summary.json are each absent or whole (a kill
 * while the results are written leaves some of them: the restart from the
 * last checkpoint writes them again), and the restarted run clears the
 * temporary files the killed one left. */
#include <string.h>

#include "rc_cli.h"
#include "rc_proc.h"
#include "rc_summary_cmp.h"
#include "rc_test.h"

/* 16 x 8 x 16, 10000 steps, a checkpoint every 500: about 1.5 s */
#define SCENE_ARGS                                                                        \
  "scenes/good.ini", "-q", "--set", "box.nx=16", "--set", "box.ny=8", "--set",            \
      "run.strain=10", "--set", "run.transient_strain=5", "--set",                         \
      "output.checkpoint_every=500", "--set", "output.fields=none"

static unsigned long long rng = 88172645463325252ULL;
static double uniform(void) { /* xorshift64: the kill times, reproducible */
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) / 9007199254740992.0;
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  setenv("OMP_NUM_THREADS", "1", 1);
  char dir[] = "/tmp/rheocap_kill_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char ref[512], kd[512], log[600], ckpt[600], sum[600], runh5[600], what[600];
  snprintf(ref, sizeof ref, "%s/ref", dir);
  snprintf(kd, sizeof kd, "%s/killed", dir);
  snprintf(log, sizeof log, "%s/log", dir);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint.h5", kd);
  snprintf(sum, sizeof sum, "%s/summary.json", kd);
  snprintf(runh5, sizeof runh5, "%s/run.h5", kd);

  const char *full[] = {"run", SCENE_ARGS, "-o", ref, NULL};
  double t0 = rc_proc_now();
  int rc = rc_proc_run(full, log, 0);
  const double t_full = rc_proc_now() - t0;
  CHECK(rc == 0, "uninterrupted run: exit %d", rc);
  printf("uninterrupted run: %.2f s\n", t_full);

  const char *fresh[] = {"run", SCENE_ARGS, "-o", kd, NULL};
  const char *again[] = {"run", SCENE_ARGS, "-o", kd, "--restart", ckpt, NULL};
  int kills = 0, during_write = 0, restarts = 0, finished = 0;
  for (int k = 0; k < 20 && !finished; k++) {
    const int restart = rc_proc_exists(ckpt);
    if (rc_proc_exists(sum)) { /* killed after its last write: nothing to redo */
      finished = 1;
      break;
    }
    restarts += restart;
    pid_t pid = rc_proc_start(restart ? again : fresh, log, 0);
    CHECK(pid > 0, "start");
    if (pid <= 0) break;
    /* even tries: at a random moment; odd ones: once a checkpoint is being
     * written (its temporary file exists); the last tries run to the end */
    const int aim_write = k % 2 == 1, last = k >= 12;
    /* a moment within what is left to run (from the checkpoint's step) */
    double step = 0;
    rc_h5_t *hc = NULL;
    if (restart && rc_h5_open_read(ckpt, &hc) == RC_OK) {
      rc_h5_read_attr_double(hc, "/", "step", &step);
      rc_h5_close(hc);
    }
    const double left = t_full * (1 - step / 10000) + 0.02;
    const double start = rc_proc_now(), at = start + (0.1 + 0.6 * uniform()) * left;
    int killed = 0, in_write = 0;
    while (!last) {
      int st;
      if (waitpid(pid, &st, WNOHANG) == pid) { /* finished before the kill */
        pid = -st - 1;
        break;
      }
      if (aim_write ? rc_proc_has_prefix(kd, "checkpoint.h5.tmp") : rc_proc_now() >= at) {
        kill(pid, SIGKILL);
        killed = 1;
        in_write = rc_proc_has_prefix(kd, "checkpoint.h5.tmp");
        break;
      }
      if (rc_proc_now() - start > 20 * t_full + 10) break; /* never: the run would be hung */
      usleep(aim_write ? 100 : 1000);
    }
    if (pid > 0) {
      rc = rc_proc_wait(pid);
    } else {
      int st = -(pid + 1);
      rc = WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
    }
    printf("try %2d from step %5.0f: %s%s\n", k, step,
           killed && rc == -SIGKILL ? "killed" : rc == 0 ? "finished" : "ended otherwise",
           in_write ? " during a checkpoint write" : "");
    if (killed && rc == -SIGKILL) {
      kills++;
      during_write += in_write;
      /* what has a final name is whole: a kill while the results are
       * written may leave run.h5 without summary.json, never half of one */
      cJSON *js = NULL;
      CHECK(!rc_proc_exists(sum) || rc_json_read_file(sum, &js) == RC_OK,
            "kill %d: summary.json absent or whole", kills);
      cJSON_Delete(js);
      rc_h5_t *hr = NULL;
      CHECK(!rc_proc_exists(runh5) || rc_h5_open_read(runh5, &hr) == RC_OK,
            "kill %d: run.h5 absent or whole: %s", kills, rc_last_error());
      rc_h5_close(hr);
      if (rc_proc_exists(ckpt)) {
        rc_h5_t *h = NULL;
        CHECK(rc_h5_open_read(ckpt, &h) == RC_OK, "kill %d%s: checkpoint.h5 is whole: %s",
              kills, in_write ? " (during a checkpoint write)" : "", rc_last_error());
        rc_h5_close(h);
      }
    } else {
      char *text = rc_proc_errors(log);
      CHECK(rc == 0, "try %d ended with %d: %s", k, rc, text);
      free(text);
      finished = rc == 0;
    }
  }
  printf("%d kills (%d during a checkpoint write), %d restarts from disk\n", kills, during_write,
         restarts);
  CHECK(finished, "the run finished");
  CHECK(kills >= 6, "killed %d times", kills);
  CHECK(during_write >= 3, "%d kills during a checkpoint write", during_write);
  CHECK(!rc_summary_differ(ref, kd, what, sizeof what),
        "summary bitwise that of the uninterrupted run: %s", what);
  char a[600];
  snprintf(a, sizeof a, "%s/checkpoint.h5", ref);
  size_t na = 0, nb = 0;
  double *pa = rc_cli_dataset(a, "/lattice/populations", &na),
         *pb = rc_cli_dataset(ckpt, "/lattice/populations", &nb);
  CHECK(pa && pb && na == nb && !memcmp(pa, pb, na * sizeof(double)),
        "final populations bitwise identical");
  free(pa);
  free(pb);
  CHECK(!rc_proc_has_prefix(kd, "checkpoint.h5.tmp") && !rc_proc_has_prefix(kd, "run.h5.tmp"),
        "the killed runs' temporary files were cleared");
  char cmd[700];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  CHECK(system(cmd) == 0, "cleanup");
  RC_TEST_END();
}
