/* rheocap pack and placement = random | file, driven through the
 * executable: a small packing is written and accepted, a run starts from
 * it; bad requests (phi_eff > 1, a box too small for one cell, a radius
 * missing from the phi_eff table, a phi that cannot be reached) are exit 2
 * with one line and leave nothing behind. */
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rc_cli.h"
#include "rc_h5.h"
#include "rc_test.h"

static const char *scene =
    "[box]\nnx = 16\nny = 16\nnz = 16\n"
    "[fluid]\ntau = 1\n"
    "[walls]\nshear_rate = 1e-3\n"
    "[capsule]\nshape = sphere\nradius = 3\nsubdivision = 3\n"
    "[membrane]\nkappa_s = 0.05\nkappa_b = 0.01\n"
    "[cells]\nplacement = random\nvolume_fraction = 0.3\nseed = 7\n"
    "[run]\nsteps = 20\n"
    "[output]\ncells = none\n";

static int lines(const char *s) {
  int n = 0;
  for (; *s; s++) n += *s == '\n';
  return n;
}

static int exists(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0;
}

int main(void) {
  setenv("OMP_NUM_THREADS", "1", 1); /* ctest runs two tests at once on two cores */
  char dir[] = "/tmp/rc_test_pack_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "temporary directory");
  char ini[600], out[20000], args[4000], pdir[700], h5[800], sum[800];
  snprintf(ini, sizeof ini, "%s/scene.ini", dir);
  FILE *fp = fopen(ini, "w");
  fputs(scene, fp);
  fclose(fp);
  snprintf(pdir, sizeof pdir, "%s/p", dir);
  snprintf(h5, sizeof h5, "%s/packing.h5", pdir);
  snprintf(sum, sizeof sum, "%s/summary.json", pdir);

  /* a packing, accepted, with its statistics */
  snprintf(args, sizeof args, "pack %s -o %s -q", ini, pdir);
  int rc = rc_cli_run(args, out, sizeof out);
  CHECK(rc == 0, "pack: exit %d\n%s", rc, out);
  CHECK(exists(h5) && exists(sum), "packing.h5 and summary.json written");
  cJSON *js = NULL;
  CHECK(rc_json_read_file(sum, &js) == RC_OK, "summary.json reads");
  const cJSON *p = cJSON_GetObjectItem(js, "packing");
  CHECK(cJSON_IsObject(p), "summary has a packing object");
  if (cJSON_IsObject(p)) {
    const double n = cJSON_GetObjectItem(p, "cells")->valuedouble;
    const double phi = cJSON_GetObjectItem(p, "phi_bare")->valuedouble;
    CHECK(cJSON_GetObjectItem(p, "intersections")->valuedouble == 0, "no intersections");
    CHECK(fabs(phi - 0.3) < 0.02, "phi_bare %g near the 0.3 asked for", phi);
    CHECK(n >= 10, "%g cells", n);
    CHECK(cJSON_GetObjectItem(p, "min_gap")->valuedouble >= 0.3, "min gap");
    CHECK(cJSON_GetObjectItem(p, "min_wall_gap")->valuedouble >= 0.5, "wall gap");
    const cJSON *prof = cJSON_GetObjectItem(cJSON_GetObjectItem(p, "phi_z"), "phi_bare");
    CHECK(cJSON_GetArraySize(prof) == 11, "phi(z) in 11 slabs of r/2 = 1.5 over nz = 16");
    double mean = 0;
    for (int i = 0; i < cJSON_GetArraySize(prof); i++)
      mean += cJSON_GetArrayItem(prof, i)->valuedouble * (i < 10 ? 1.5 : 1.0) / 16;
    CHECK_REL(mean, phi, 1e-6, "phi(z) averages to phi_bare");
    CHECK(cJSON_IsObject(cJSON_GetObjectItem(p, "orientation_order")), "orientation order");
  }
  cJSON_Delete(js);

  /* a run from the packing: the same nodes at step 0 */
  char rdir[700];
  snprintf(rdir, sizeof rdir, "%s/r", dir);
  snprintf(args, sizeof args,
           "run %s -o %s -q --set cells.placement=file --set cells.file=%s --set cells.volume_fraction=0.3",
           ini, rdir, h5);
  rc = rc_cli_run(args, out, sizeof out);
  CHECK(rc == 0, "run from the packing: exit %d\n%s", rc, out);
  /* the run's summary names the packing: the command and commit that
   * remake it and the CRC of its positions that checks the remade one */
  char rsum[800];
  snprintf(rsum, sizeof rsum, "%s/summary.json", rdir);
  js = NULL;
  CHECK(rc_json_read_file(rsum, &js) == RC_OK, "run summary");
  const cJSON *pl = js ? cJSON_GetObjectItem(js, "placement") : NULL;
  const cJSON *fc = cJSON_GetObjectItem(pl, "file_command"), *fk = cJSON_GetObjectItem(pl, "file_commit"),
              *fx = cJSON_GetObjectItem(pl, "file_positions_crc32");
  CHECK(cJSON_IsString(fc) && strstr(fc->valuestring, "rheocap pack "), "placement.file_command: %s",
        cJSON_IsString(fc) ? fc->valuestring : "missing");
  const cJSON *own = js ? cJSON_GetObjectItem(js, "commit") : NULL; /* one binary made both */
  CHECK(cJSON_IsString(fk) && cJSON_IsString(own) && fk->valuestring[0] &&
            !strncmp(fk->valuestring, own->valuestring, strlen(fk->valuestring)),
        "placement.file_commit is the packing binary's: %s", cJSON_IsString(fk) ? fk->valuestring : "missing");
  size_t npos = 0;
  double *pos = rc_cli_dataset(h5, "/cells/positions", &npos);
  char want[16] = "";
  if (pos) snprintf(want, sizeof want, "%08lx", rc_crc32(pos, sizeof(double) * npos));
  free(pos);
  CHECK(cJSON_IsString(fx) && !strcmp(fx->valuestring, want), "placement.file_positions_crc32 %s, the "
        "file's positions %s", cJSON_IsString(fx) ? fx->valuestring : "missing", want);
  cJSON_Delete(js);

  /* bad requests: exit 2, one line, nothing written */
  struct {
    const char *set, *what;
  } bad[] = {
      {"--set cells.volume_fraction_effective=1.1 --set cells.volume_fraction=0", "phi_eff 1.1"},
      {"--set box.nx=5", "box too small for one cell"},
      {"--set cells.volume_fraction_effective=0.3", "radius 3 missing from the phi_eff table"},
      {"--set cells.volume_fraction=0.85 --set cells.pack_stages=10 --set cells.pack_iterations=100 "
       "--set cells.pack_polish=200",
       "phi_bare 0.85, out of reach"},
      {"--set cells.placement=file --set cells.file=/nonexistent.h5", "missing packing file"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char bdir[700];
    snprintf(bdir, sizeof bdir, "%s/bad%zu", dir, i);
    /* volume_fraction_effective excludes volume_fraction: drop it from the scene */
    snprintf(args, sizeof args, "pack %s -o %s -q %s", ini, bdir, bad[i].set);
    if (strstr(bad[i].set, "volume_fraction_effective") || strstr(bad[i].set, "placement=file")) {
      char ini2[700];
      snprintf(ini2, sizeof ini2, "%s/scene%zu.ini", dir, i);
      FILE *f2 = fopen(ini2, "w");
      const char *cut = strstr(scene, "volume_fraction = 0.3\n");
      fwrite(scene, 1, (size_t)(cut - scene), f2);
      fputs(cut + strlen("volume_fraction = 0.3\n"), f2);
      fclose(f2);
      const char *set = bad[i].set;
      char fixed[300];
      snprintf(fixed, sizeof fixed, "%s", set);
      char *drop = strstr(fixed, " --set cells.volume_fraction=0");
      if (drop) *drop = '\0';
      snprintf(args, sizeof args, "%s %s -o %s -q %s", strstr(set, "placement=file") ? "run" : "pack",
               ini2, bdir, fixed);
    }
    rc = rc_cli_run(args, out, sizeof out);
    CHECK(rc == 2, "%s: exit %d (want 2)\n%s", bad[i].what, rc, out);
    CHECK(lines(out) == 1, "%s: one line, got:\n%s", bad[i].what, out);
    char f[800];
    snprintf(f, sizeof f, "%s/packing.h5", bdir);
    CHECK(!exists(f), "%s: nothing written", bad[i].what);
    printf("%s: %s", bad[i].what, out);
  }
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
