/* The coupled LB-IBM-membrane driver through `rheocap run`:
 *  - the shear stress measured on the walls and from the stresslets
 *    (eq_wallstress vs eq_stresslet) agree within 2 % for one cell and for
 *    four (which also exercises the pair search);
 *  - a scene builds only what it needs (one cell: no pair search; no
 *    bending when kappa_b = 0);
 *  - a restart with cells ends bitwise identical to an uninterrupted run;
 *  - a membrane too stiff for the explicit coupling trips a guard with
 *    exit status 3, naming the check and the cell. */
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include <cjson/cJSON.h>

#include "rc_h5.h"
#include "rc_output.h"
#include "rc_test.h"

static const char *exe;
static char out[16384];

static int run(const char *args) {
  char cmd[8192];
  snprintf(cmd, sizeof cmd, "'%s' %s 2>&1", exe, args);
  FILE *p = popen(cmd, "r");
  if (!p) return -1;
  size_t n = fread(out, 1, sizeof out - 1, p);
  out[n] = '\0';
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static double value(const char *dir, const char *key) {
  char path[512];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  cJSON *js = NULL;
  double v = NAN;
  if (rc_json_read_file(path, &js) == RC_OK) {
    const cJSON *it = cJSON_GetObjectItem(js, key);
    if (cJSON_IsNumber(it)) v = it->valuedouble;
    cJSON_Delete(js);
  }
  return v;
}

static double *dataset(const char *path, const char *name, size_t *n) {
  rc_h5_t *h;
  if (rc_h5_open_read(path, &h) != RC_OK) return NULL;
  double *buf = NULL;
  if (rc_h5_size(h, name, n) == RC_OK && (buf = malloc(sizeof(double) * *n)))
    if (rc_h5_read_double(h, name, buf, *n) != RC_OK) {
      free(buf);
      buf = NULL;
    }
  rc_h5_close(h);
  return buf;
}

static int same(const char *a, const char *b, const char *name) {
  size_t na = 0, nb = 0;
  double *x = dataset(a, name, &na), *y = dataset(b, name, &nb);
  int ok = x && y && na == nb && na > 0 && !memcmp(x, y, na * sizeof(double));
  free(x);
  free(y);
  return ok;
}

int main(void) {
  exe = getenv("RHEOCAP");
  if (!exe) return 1;
  char dir[] = "/tmp/rheocap_coupled_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char args[4096], d1[256], d4[256];

  snprintf(d1, sizeof d1, "%s/one", dir);
  snprintf(args, sizeof args, "run scenes_sphere.ini -q -o %s", d1);
  CHECK(run(args) == 0, "one cell: %s", out);
  CHECK(strstr(out, "one cell: no pair search") && strstr(out, "kappa_b") && strstr(out, "(off)"),
        "one cell builds no pair search and no bending: %s", out);
  double ew = value(d1, "eta_rel"), es = value(d1, "eta_rel_stresslet");
  printf("one cell: eta_rel wall %.5f stresslet %.5f\n", ew, es);
  CHECK(ew > 1.01, "a capsule raises the viscosity (eta_rel = %g)", ew);
  CHECK(fabs((ew - 1) - (es - 1)) <= 0.02 * ew, "wall %.6f vs stresslet %.6f within 2 %%", ew, es);
  const double D = value(d1, "taylor_D"), incl = value(d1, "inclination_xz");
  CHECK(D > 0.01 && D < 0.3, "Taylor D %g of a sheared capsule", D);
  CHECK(incl > 0.3 && incl < 1.2, "inclination %g rad towards +45 deg", incl);
  CHECK(value(d1, "N1") > 0 && value(d1, "particle_pressure") < 0,
        "a single tank-treading capsule: N1 > 0, tensile particle pressure");

  snprintf(d4, sizeof d4, "%s/four", dir);
  snprintf(args, sizeof args,
           "run scenes_sphere.ini -q -o %s --set cells.count=4 --set cells.placement=lattice "
           "--set box.nx=28 --set box.ny=28 --set cells.kappa_int=0.01",
           d4);
  CHECK(run(args) == 0, "four cells: %s", out);
  CHECK(strstr(out, "pair repulsion") && strstr(out, " on"), "four cells search pairs: %s", out);
  ew = value(d4, "eta_rel");
  es = value(d4, "eta_rel_stresslet");
  printf("four cells: eta_rel wall %.5f stresslet %.5f\n", ew, es);
  CHECK(fabs((ew - 1) - (es - 1)) <= 0.02 * ew, "4 cells: wall %.6f vs stresslet %.6f", ew, es);

  /* restart with cells */
  char full[256], split[256], a[512], b[512];
  snprintf(full, sizeof full, "%s/full", dir);
  snprintf(split, sizeof split, "%s/split", dir);
  const char *ck = "--set output.checkpoint_every=100 --set run.strain=0.6 --set run.transient_strain=0.2";
  snprintf(args, sizeof args, "run scenes_sphere.ini -q -o %s %s", full, ck);
  CHECK(run(args) == 0, "full: %s", out);
  snprintf(args, sizeof args, "run scenes_sphere.ini -q -o %s %s --set run.strain=0.3", split,
           "--set output.checkpoint_every=100 --set run.transient_strain=0.2");
  CHECK(run(args) == 0, "first part: %s", out);
  snprintf(args, sizeof args, "run scenes_sphere.ini -q -o %s %s --restart %s/checkpoint.h5",
           split, ck, split);
  CHECK(run(args) == 0, "restart: %s", out);
  snprintf(a, sizeof a, "%s/checkpoint.h5", full);
  snprintf(b, sizeof b, "%s/checkpoint.h5", split);
  CHECK(same(a, b, "/lattice/populations"), "restart with cells: populations bitwise identical");
  CHECK(same(a, b, "/cells/positions"), "restart with cells: node positions bitwise identical");
  CHECK(value(full, "eta_rel_stresslet") == value(split, "eta_rel_stresslet"),
        "restart with cells: identical averaged stresslet");

  /* explicit-coupling limit: a very stiff membrane oscillates and trips */
  snprintf(args, sizeof args,
           "run scenes_sphere.ini -q -o %s/stiff --set membrane.capillary_number=1e-6 "
           "--set membrane.kappa_alpha=1000 --set run.strain=0.5 --set run.transient_strain=0.1",
           dir);
  int rc = run(args);
  CHECK(rc == 3, "a stiff membrane stops with exit 3 (got %d): %s", rc, out);
  CHECK(strstr(out, "check tripped at step") && strstr(out, "[membrane]"),
        "the guard names the check, the step and the membrane keys: %s", out);

  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
