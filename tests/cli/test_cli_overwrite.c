/* Nothing overwritten by surprise: `run -o DIR` into a DIR that holds a
 * finished run, or the checkpoint of an unfinished one, is refused with
 * exit 2 and one line, and the files are left as they were; --overwrite
 * replaces them; a restart from DIR/checkpoint.h5 into DIR goes on in
 * place.  `pack -o DIR` refuses a DIR holding a packing or a run the same
 * way, and a run refuses a DIR holding a packing. */
#include <string.h>

#include "rc_cli.h"
#include "rc_proc.h"
#include "rc_test.h"

static char out[16384];
static int run(const char *args) { return rc_cli_run(args, out, sizeof out); }

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  setenv("OMP_NUM_THREADS", "1", 1);
  char dir[] = "/tmp/rheocap_overwrite_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char d[512], sum[600], keep[600], ckpt[600], args[4096];
  snprintf(d, sizeof d, "%s/run", dir);
  snprintf(sum, sizeof sum, "%s/summary.json", d);
  snprintf(keep, sizeof keep, "%s/summary.kept", dir);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint.h5", d);
  const char *common = "--set run.strain=2 --set run.transient_strain=1 --set output.fields=none";

  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s %s --set output.checkpoint_every=500",
           d, common);
  CHECK(run(args) == 0, "first run: %s", out);
  snprintf(args, sizeof args, "cp '%s' '%s'", sum, keep);
  CHECK(system(args) == 0, "keep a copy of summary.json");

  /* again into the same DIR: refused, one line, nothing touched */
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s %s --set fluid.tau=0.9", d, common);
  int rc = run(args);
  CHECK(rc == 2 && rc_proc_lines(out) == 1 && strstr(out, sum) && strstr(out, "--overwrite"),
        "a finished run is not overwritten (exit %d): %s", rc, out);
  CHECK(rc_proc_same_bytes(sum, keep), "summary.json untouched");

  /* --overwrite replaces it */
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s %s --set fluid.tau=0.9 --overwrite", d,
           common);
  CHECK(run(args) == 0, "--overwrite: %s", out);
  CHECK(fabs(rc_cli_summary(d, "eta0") - 0.4 / 3) < 1e-12, "--overwrite wrote the new run's summary");

  /* the checkpoint of an unfinished run (what SIGINT or a kill leaves) */
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s %s --overwrite "
           "--set output.checkpoint_every=500", d, common);
  CHECK(run(args) == 0, "a run with checkpoints: %s", out);
  snprintf(args, sizeof args, "rm '%s' '%s/run.h5'", sum, d);
  CHECK(system(args) == 0, "leave only its checkpoint");
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s %s", d, common);
  rc = run(args);
  CHECK(rc == 2 && rc_proc_lines(out) == 1 && strstr(out, "unfinished") && strstr(out, "--restart"),
        "an unfinished run's checkpoint is not overwritten (exit %d): %s", rc, out);
  /* continuing it in place needs no --overwrite; from elsewhere it does */
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s --set run.strain=3 "
           "--set run.transient_strain=1 --set output.fields=none --restart %s", d, ckpt);
  CHECK(run(args) == 0, "restart in place: %s", out);
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s/other %s", dir, common);
  CHECK(run(args) == 0, "another DIR: %s", out);
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s/other --set run.strain=3 "
           "--set run.transient_strain=1 --set output.fields=none --restart %s", dir, ckpt);
  rc = run(args);
  CHECK(rc == 2 && strstr(out, "--overwrite"), "a restart from elsewhere over a finished run (exit %d): %s",
        rc, out);

  /* pack */
  char ini[600], pd[600], ph5[700], pkeep[700];
  snprintf(ini, sizeof ini, "%s/pack.ini", dir);
  FILE *fp = fopen(ini, "w");
  fputs(pack_scene, fp);
  fclose(fp);
  snprintf(pd, sizeof pd, "%s/pack", dir);
  snprintf(ph5, sizeof ph5, "%s/packing.h5", pd);
  snprintf(pkeep, sizeof pkeep, "%s/packing.kept", dir);
  snprintf(args, sizeof args, "pack %s -q -o %s", ini, pd);
  CHECK(run(args) == 0, "pack: %s", out);
  snprintf(args, sizeof args, "cp '%s' '%s'", ph5, pkeep);
  CHECK(system(args) == 0, "keep a copy of packing.h5");
  snprintf(args, sizeof args, "pack %s -q -o %s --set cells.seed=8", ini, pd);
  rc = run(args);
  CHECK(rc == 2 && rc_proc_lines(out) == 1 && strstr(out, ph5) && strstr(out, "--overwrite"),
        "a packing is not overwritten (exit %d): %s", rc, out);
  CHECK(rc_proc_same_bytes(ph5, pkeep), "packing.h5 untouched");
  snprintf(args, sizeof args, "pack %s -q -o %s", ini, d);
  rc = run(args);
  CHECK(rc == 2 && strstr(out, "earlier run"), "pack over a run (exit %d): %s", rc, out);
  snprintf(args, sizeof args, "run %s -q -o %s --set cells.placement=file --set cells.file=%s", ini,
           pd, ph5);
  rc = run(args);
  CHECK(rc == 2 && strstr(out, "earlier pack"), "a run over a packing (exit %d): %s", rc, out);
  snprintf(args, sizeof args, "pack %s -q -o %s --set cells.seed=8 --overwrite", ini, pd);
  CHECK(run(args) == 0 && !rc_proc_same_bytes(ph5, pkeep), "pack --overwrite: %s", out);

  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
