/* The command-line contract of the membrane core: `rheocap mesh` JSON and
 * HDF5/XDMF output, bad mesh files exit 2 naming the element, and a
 * reduced squeeze scene writes summary.json and contact.csv in the format
 * `rheocap fit contact` reads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "rc_h5.h"
#include "rc_test.h"

static char tmpdir[256];

static int sh(const char *cmd, char *out, size_t n) {
  char full[4096];
  snprintf(full, sizeof full, "%s 2>&1", cmd);
  FILE *p = popen(full, "r");
  if (!p) return -1;
  size_t len = fread(out, 1, n - 1, p);
  out[len] = '\0';
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, fp) != (size_t)n) n = 0;
  if (b) b[n] = '\0';
  fclose(fp);
  return b;
}

static void write_file(const char *name, const char *text) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", tmpdir, name);
  FILE *fp = fopen(path, "w");
  fputs(text, fp);
  fclose(fp);
}

int main(void) {
  const char *exe = getenv("RHEOCAP"), *src = getenv("RHEOCAP_SOURCE");
  if (!exe || !src) {
    printf("RHEOCAP / RHEOCAP_SOURCE not set: run through ctest\n");
    return 1;
  }
  snprintf(tmpdir, sizeof tmpdir, "/tmp/rheocap_memcli_%d", (int)getpid());
  char cmd[2048], out[65536];
  snprintf(cmd, sizeof cmd, "mkdir -p %s", tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 0, "mkdir");

  /* The paper's mesh: 812 nodes, 1620 faces, and the Evans-Fung numbers. */
  snprintf(cmd, sizeof cmd, "%s mesh --shape rbc --subdivision 9 --radius 1 "
           "--h5 %s/rbc --off %s/rbc.off", exe, tmpdir, tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 0, "rheocap mesh: %s", out);
  cJSON *j = cJSON_Parse(out);
  CHECK(j != NULL, "mesh prints JSON: %s", out);
  if (j) {
    const char *keys[] = {"nodes", "faces", "area", "volume", "min_edge", "max_edge"};
    for (int k = 0; k < 6; k++)
      CHECK(cJSON_IsNumber(cJSON_GetObjectItem(j, keys[k])), "key %s", keys[k]);
    CHECK(cJSON_GetObjectItem(j, "nodes")->valuedouble == 812, "812 nodes");
    CHECK(cJSON_GetObjectItem(j, "faces")->valuedouble == 1620, "1620 faces");
    CHECK_REL(cJSON_GetObjectItem(j, "volume")->valuedouble, 1.574, 0.01, "volume");
    CHECK_REL(cJSON_GetObjectItem(j, "area")->valuedouble, 8.771, 0.01, "area");
    cJSON_Delete(j);
  }
  snprintf(cmd, sizeof cmd, "%s/rbc.xmf", tmpdir);
  char *xmf = slurp(cmd);
  CHECK(xmf && strstr(xmf, "rbc.h5:/mesh/triangles") &&
            strstr(xmf, "TopologyType=\"Triangle\" NumberOfElements=\"1620\""),
        "XDMF sidecar");
  free(xmf);
  snprintf(cmd, sizeof cmd, "%s/rbc.h5", tmpdir);
  CHECK(access(cmd, R_OK) == 0, "HDF5 written");
  rc_h5_t *h = NULL;
  size_t np = 0, nt = 0;
  CHECK(rc_h5_open_read(cmd, &h) == RC_OK, "%s", rc_last_error());
  if (h) {
    CHECK(rc_h5_size(h, "/mesh/position", &np) == RC_OK && np == 3 * 812,
          "position dataset 812 x 3 (%zu)", np);
    CHECK(rc_h5_size(h, "/mesh/triangles", &nt) == RC_OK && nt == 3 * 1620,
          "triangles dataset 1620 x 3 (%zu)", nt);
    double *pos = malloc(sizeof(double) * 3 * 812);
    CHECK(rc_h5_read_double(h, "/mesh/position", pos, 3 * 812) == RC_OK,
          "read positions");
    /* Node 0 is the north pole of the RBC: (0, 0, C0/2). */
    CHECK(fabs(pos[0]) < 1e-15 && fabs(pos[2] - 0.5 * 0.207161) < 1e-12,
          "node 0 at the dimple: %g %g %g", pos[0], pos[1], pos[2]);
    free(pos);
    rc_h5_close(h);
  }
  /* The OFF written reads back to the same mesh. */
  snprintf(cmd, sizeof cmd, "%s mesh --input %s/rbc.off", exe, tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 0 && strstr(out, "\"nodes\":\t812"),
        "OFF round trip: %s", out);

  /* Bad input: exit 2, message names the file, cell and element. */
  write_file("open.off", "OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                         "3 0 2 1\n3 0 1 3\n3 0 3 2\n");
  snprintf(cmd, sizeof cmd, "%s mesh --input %s/open.off", exe, tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 2 && strstr(out, "open.off: cell 0: edge"),
        "open mesh file: %s", out);
  write_file("flat.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0.5 0 0\n"
                         "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  snprintf(cmd, sizeof cmd, "%s mesh --input %s/flat.off", exe, tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 2 && strstr(out, "triangle 1") &&
            strstr(out, "zero area"), "zero-area triangle: %s", out);
  write_file("nan.off", "OFF\n4 4 0\n0 0 0\n1 0 nan\n0 1 0\n0 0 1\n"
                        "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  snprintf(cmd, sizeof cmd, "%s mesh --input %s/nan.off", exe, tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 2 && strstr(out, "node 1"), "NaN: %s", out);
  write_file("junk.off", "OFF\n4 4 0\n0 0 0\n1 0\n");
  snprintf(cmd, sizeof cmd, "%s mesh --input %s/junk.off", exe, tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 2 && strstr(out, "junk.off:4"),
        "malformed file names the line: %s", out);
  snprintf(cmd, sizeof cmd, "%s mesh --subdivision 0", exe);
  CHECK(sh(cmd, out, sizeof out) == 2, "bad option exits 2: %s", out);
  /* The same file through a scene: exit 2 as well. */
  snprintf(cmd, sizeof cmd, "%s run %s/data/scenes/squeeze.ini -q -o %s/sq "
           "--set capsule.mesh_file=%s/open.off", exe, src, tmpdir, tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 2 && strstr(out, "not closed"),
        "bad mesh in a scene: %s", out);

  /* Reduced squeeze: n = 5, 5 separations. */
  snprintf(cmd, sizeof cmd, "%s run %s/data/scenes/squeeze.ini -q -o %s/sq "
           "--set capsule.subdivision=5 --set squeeze.points=5 "
           "--set squeeze.delta_min=0.02 --set squeeze.delta_max=0.1 "
           "--set squeeze.fit_max=0.1", exe, src, tmpdir);
  CHECK(sh(cmd, out, sizeof out) == 0, "squeeze run: %s", out);
  snprintf(cmd, sizeof cmd, "%s/sq/contact.csv", tmpdir);
  char *csv = slurp(cmd);
  CHECK(csv && strstr(csv, "\n# radius = 9\n") && strstr(csv, "\n# kappa_s = ") &&
            strstr(csv, "\ndelta_r,dE\n"), "contact.csv format: %s", csv ? csv : "");
  free(csv);
  snprintf(cmd, sizeof cmd, "%s/sq/summary.json", tmpdir);
  char *sum = slurp(cmd);
  j = sum ? cJSON_Parse(sum) : NULL;
  CHECK(j != NULL, "summary.json parses");
  if (j) {
    cJSON *tab = cJSON_GetObjectItem(j, "table");
    CHECK(cJSON_GetArraySize(tab) == 5, "5 rows");
    double prev = 0;
    for (int q = 0; q < cJSON_GetArraySize(tab); q++) {
      cJSON *r = cJSON_GetArrayItem(tab, q);
      double de = cJSON_GetObjectItem(r, "dE")->valuedouble;
      CHECK(de > prev, "dE increases with delta (%g after %g)", de, prev);
      CHECK(cJSON_IsTrue(cJSON_GetObjectItem(r, "converged")), "row %d converged", q);
      prev = de;
    }
    double x = cJSON_GetObjectItem(j, "exponent")->valuedouble;
    CHECK(x > 1.5 && x < 3.0, "exponent %g in (1.5, 3)", x);
    CHECK(cJSON_IsNumber(cJSON_GetObjectItem(j, "exponent_err")), "exponent_err");
    CHECK(cJSON_IsString(cJSON_GetObjectItem(j, "version")), "version");
    cJSON *scene = cJSON_GetObjectItem(j, "scene");
    CHECK(cJSON_IsString(scene) && strstr(scene->valuestring, "subdivision = 5"),
          "resolved scene echoed");
    cJSON_Delete(j);
  }
  free(sum);
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  sh(cmd, out, sizeof out);
  RC_TEST_END();
}
