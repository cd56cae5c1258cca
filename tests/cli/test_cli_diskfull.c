/* Full disk and unwritable output: a run whose output cannot be written
 * stops with exit 1 and one line naming the file and the reason, keeps the
 * previous checkpoint byte for byte, and leaves no half-written file under
 * a final name (nor a temporary one).
 *
 * The failing writes come from a file-size limit (RLIMIT_FSIZE, as
 * `ulimit -f`; with SIGXFSZ ignored a write past it fails with EFBIG), which
 * needs no privileges; where a tmpfs can be mounted (root), a 1 MiB one
 * also shows a real ENOSPC. */
#include <string.h>
#include <sys/mount.h>

#include "rc_cli.h"
#include "rc_proc.h"
#include "rc_test.h"

#define SCENE_ARGS                                                                        \
  "scenes/good.ini", "-q", "--set", "box.nx=16", "--set", "box.ny=8", "--set",            \
      "output.fields=none", "--set", "output.checkpoint_every=1000"

/* No final output and no temporary file of a failed run in DIR. */
static int nothing_left(const char *d, int allow_ckpt) {
  char p[700];
  int left = rc_proc_has_prefix(d, "summary.json") || rc_proc_has_prefix(d, "run.h5") ||
             rc_proc_has_prefix(d, "profile.csv") || rc_proc_has_prefix(d, "checkpoint.h5.tmp");
  snprintf(p, sizeof p, "%s/checkpoint.h5", d);
  return !left && (allow_ckpt || !rc_proc_exists(p));
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  setenv("OMP_NUM_THREADS", "1", 1);
  char dir[] = "/tmp/rheocap_diskfull_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char d[512], log[600], ckpt[600], keep[600], args[4096];
  snprintf(d, sizeof d, "%s/run", dir);
  snprintf(log, sizeof log, "%s/log", dir);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint.h5", d);
  snprintf(keep, sizeof keep, "%s/checkpoint.kept", dir);

  /* 1. a run stopped half way (a checkpoint at step 3000 and no results),
   *    restarted under a limit below the checkpoint's size: the first
   *    checkpoint it writes fails */
  const char *first[] = {"run", SCENE_ARGS, "--set", "run.strain=3", "--set",
                         "run.transient_strain=1", "-o", d, NULL};
  CHECK(rc_proc_run(first, log, 0) == 0, "first part");
  snprintf(args, sizeof args, "rm -f '%s/summary.json' '%s/run.h5' '%s/profile.csv' && cp '%s' '%s'",
           d, d, d, ckpt, keep);
  CHECK(system(args) == 0, "keep the checkpoint");
  size_t size = 0;
  free(rc_proc_slurp(ckpt, &size));
  const char *more[] = {"run", SCENE_ARGS, "--set", "run.strain=6", "--set",
                        "run.transient_strain=1", "-o", d, "--restart", ckpt, NULL};
  int rc = rc_proc_run(more, log, (long)size / 2);
  char *text = rc_proc_errors(log);
  printf("limit %zu bytes: exit %d: %s", size / 2, rc, text);
  CHECK(rc == 1, "a checkpoint that cannot be written: exit 1, got %d", rc);
  CHECK(rc_proc_lines(text) == 1 && strstr(text, "checkpoint.h5") && strstr(text, "File too large"),
        "one line naming the file and the reason: %s", text);
  CHECK(strstr(text, "last good checkpoint") != NULL, "it says what is left to restart from");
  CHECK(rc_proc_same_bytes(ckpt, keep), "the previous checkpoint is intact, byte for byte");
  CHECK(nothing_left(d, 1), "no summary.json, run.h5, profile.csv or temporary file left");
  free(text);
  /* and it restarts from that checkpoint once there is room */
  rc = rc_proc_run(more, log, 0);
  CHECK(rc == 0 && rc_cli_summary(d, "steps") == 6000, "the intact checkpoint restarts (exit %d)", rc);

  /* 2. a fresh run under a 4 KiB limit: its first checkpoint fails */
  char d2[600];
  snprintf(d2, sizeof d2, "%s/tiny", dir);
  const char *tiny[] = {"run", SCENE_ARGS, "--set", "run.strain=3", "--set",
                        "run.transient_strain=1", "-o", d2, NULL};
  rc = rc_proc_run(tiny, log, 4096);
  text = rc_proc_errors(log);
  printf("limit 4096 bytes: exit %d: %s", rc, text);
  CHECK(rc == 1 && rc_proc_lines(text) == 1 && strstr(text, "File too large") &&
            strstr(text, "no checkpoint was written"),
        "nothing can be written: exit 1, one line: %s", text);
  CHECK(nothing_left(d2, 0), "nothing left");
  free(text);

  /* 3. a full file system: a 1 MiB tmpfs (root only; skipped elsewhere) */
  char mnt[600];
  snprintf(mnt, sizeof mnt, "%s/full", dir);
  mkdir(mnt, 0755);
  if (mount("tmpfs", mnt, "tmpfs", 0, "size=1m") == 0) {
    char d3[700];
    snprintf(d3, sizeof d3, "%s/run", mnt);
    /* 64 x 16 x 16: a 2.5 MB checkpoint does not fit in 1 MiB */
    const char *big[] = {"run", SCENE_ARGS, "--set", "box.nx=64", "--set", "box.ny=16",
                         "--set", "run.strain=2", "--set", "run.transient_strain=1",
                         "-o", d3, NULL};
    rc = rc_proc_run(big, log, 0);
    text = rc_proc_errors(log);
    printf("1 MiB tmpfs: exit %d: %s", rc, text);
    CHECK(rc == 1 && rc_proc_lines(text) == 1 && strstr(text, "No space left on device"),
          "a full disk: exit 1, one line: %s", text);
    CHECK(nothing_left(d3, 0), "nothing left on the full disk");
    free(text);
    CHECK(umount(mnt) == 0, "umount");
  } else {
    printf("tmpfs case skipped (mount: %s)\n", strerror(errno));
  }

  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
