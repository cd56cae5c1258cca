/* Checkpoint and restart: a run stopped half way and continued with
 * --restart ends bitwise identical to an uninterrupted run (populations
 * and the averaged wall stress); a checkpoint of another lattice is
 * refused with a message naming the parameter. */
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cjson/cJSON.h>

#include "rc_h5.h"
#include "rc_output.h"
#include "rc_cli.h"
#include "rc_test.h"

static char out[8192];

static int run(const char *args) { return rc_cli_run(args, out, sizeof out); }

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  char dir[] = "/tmp/rheocap_restart_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char args[16384], a[512], b[512], da[256], db[256];
  snprintf(da, sizeof da, "%s/full", dir);
  snprintf(db, sizeof db, "%s/split", dir);
  const char *common = "--set output.checkpoint_every=100 --set output.fields=none";
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s %s", da, common);
  CHECK(run(args) == 0, "uninterrupted run: %s", out);
  snprintf(args, sizeof args,
           "run scenes/good.ini -q -o %s %s --set run.strain=9 --set run.transient_strain=4", db,
           common);
  CHECK(run(args) == 0, "first half: %s", out);
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s %s --restart %s/checkpoint.h5", db,
           common, db);
  CHECK(run(args) == 0, "restarted run: %s", out);
  snprintf(a, sizeof a, "%s/checkpoint.h5", da);
  snprintf(b, sizeof b, "%s/checkpoint.h5", db);
  size_t na = 0, nb = 0;
  double *pa = rc_cli_dataset(a, "/lattice/populations", &na),
         *pb = rc_cli_dataset(b, "/lattice/populations", &nb);
  CHECK(pa && pb && na == nb && na > 0, "final checkpoints readable (%zu, %zu)", na, nb);
  if (pa && pb && na == nb)
    CHECK(memcmp(pa, pb, na * sizeof(double)) == 0, "restart is bitwise identical");
  free(pa);
  free(pb);
  const double ea = rc_cli_summary(da, "sigma_xz_wall"), eb = rc_cli_summary(db, "sigma_xz_wall");
  CHECK(ea == eb, "averaged wall stress identical: %.17g vs %.17g", ea, eb);
  CHECK(rc_cli_summary(db, "steps_this_run") == 11000, "restart ran the remaining 11000 steps");

  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s/other --set fluid.tau=0.9 --restart %s", dir, b);
  CHECK(run(args) == 2 && strstr(out, "[fluid] tau = 0.9 (was 0.8)"),
        "mismatched restart: %s", out);
  /* a checkpoint at the last step (a run killed while writing its
   * results) gives them again; one beyond the scene's end is refused */
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s/other --restart %s", dir, b);
  CHECK(run(args) == 0, "restart at the last step: %s", out);
  snprintf(a, sizeof a, "%s/other", dir);
  CHECK(rc_cli_summary(a, "steps_this_run") == 0 && rc_cli_summary(a, "sigma_xz_wall") == eb,
        "restart at the last step: no step run, the same averaged wall stress");
  snprintf(args, sizeof args,
           "run scenes/good.ini -q -o %s/short --set run.strain=10 --set run.transient_strain=4 "
           "--restart %s", dir, b);
  CHECK(run(args) == 2 && strstr(out, "ask for more [run] steps"), "restart past the end: %s", out);
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
