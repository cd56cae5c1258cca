/* The build identity (issue 15): `rheocap --version` prints it, `--version
 * --json` as JSON, and `rheocap run` writes the same into summary.json
 * ("build") and run.h5 (attributes build, build_commit, build_dirty,
 * build_diff_sha256, build_compiler, build_flags). */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "rc_cli.h"
#include "rc_output.h"
#include "rc_provenance.h"
#include "rc_test.h"

static char out[16384];

static const char *str(const cJSON *o, const char *k) {
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, k);
  return cJSON_IsString(it) ? it->valuestring : "";
}

static int is_hex(const char *s, size_t n) {
  if (!s || strlen(s) != n) return 0;
  for (size_t i = 0; i < n; i++)
    if (!isxdigit((unsigned char)s[i])) return 0;
  return 1;
}

int main(void) {
  const char *src = getenv("RHEOCAP_SOURCE");
  if (!src || !getenv("RHEOCAP")) {
    printf("RHEOCAP / RHEOCAP_SOURCE not set: run through ctest\n");
    return 1;
  }
  /* The identity compiled into this test (the same build as rheocap). */
  cJSON *me = rc_build_json();
  if (!me) {
    printf("FAIL rc_build_json: out of memory\n");
    return 1;
  }
  CHECK(is_hex(str(me, "commit"), 40) || !strcmp(str(me, "commit"), "unknown"),
        "commit is a full SHA (%s)", str(me, "commit"));
  const cJSON *dirty = cJSON_GetObjectItemCaseSensitive(me, "dirty");
  CHECK(cJSON_IsBool(dirty) && cJSON_IsTrue(dirty) == rc_build_dirty(), "dirty is a bool");
  const cJSON *diff = cJSON_GetObjectItemCaseSensitive(me, "diff_sha256");
  CHECK(rc_build_dirty() ? is_hex(cJSON_IsString(diff) ? diff->valuestring : NULL, 64)
                         : cJSON_IsNull(diff),
        "diff_sha256 is a SHA-256 exactly when dirty");
  CHECK(strstr(str(me, "describe"), "-dirty") ? rc_build_dirty() : !rc_build_dirty(),
        "describe says -dirty exactly when dirty (%s)", str(me, "describe"));
  CHECK(str(me, "compiler")[0], "compiler");
  CHECK(strstr(str(me, "compile_options"), "-Wall"),
        "compile options (%s)", str(me, "compile_options"));
  CHECK(strstr(str(me, "source_options"), "lbm/lbm_kernel.c"),
        "per-file options (%s)", str(me, "source_options"));
  const cJSON *libs = cJSON_GetObjectItemCaseSensitive(me, "libraries");
  const char *names[] = {"SUNDIALS", "GSL", "HDF5"};
  for (int i = 0; i < 3; i++) {
    const char *v = str(libs, names[i]);
    CHECK(isdigit((unsigned char)v[0]), "%s version (%s)", names[i], v);
  }

  /* --version: the key: value lines. */
  CHECK(rc_cli_run("--version", out, sizeof out) == 0, "--version: %s", out);
  char line[256];
  snprintf(line, sizeof line, "\ncommit: %s\n", str(me, "commit"));
  CHECK(strstr(out, line), "--version names the commit: %s", out);
  snprintf(line, sizeof line, "\ndirty: %s\n", rc_build_dirty() ? "true" : "false");
  CHECK(strstr(out, line), "--version gives the dirty flag");
  CHECK(strstr(out, "\nSUNDIALS: ") && strstr(out, "\nGSL: ") && strstr(out, "\nHDF5: ") &&
            strstr(out, "\ncompiler: ") && strstr(out, "\ncompile_options: "),
        "--version gives compiler, flags and libraries: %s", out);
  /* --version --json: the same object. */
  CHECK(rc_cli_run("--version --json 2>/dev/null", out, sizeof out) == 0, "--version --json");
  cJSON *js = cJSON_Parse(out);
  CHECK(js && cJSON_Compare(js, me, 1), "--version --json is this build's identity: %s", out);
  cJSON_Delete(js);

  /* A quick run carries it in summary.json and run.h5. */
  char dir[] = "/tmp/rheocap_build_id_XXXXXX", args[4096], path[4200];
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  snprintf(args, sizeof args,
           "run '%s/data/scenes/default.ini' -q -o '%s/run' --set box.nx=8 --set box.ny=8 "
           "--set box.nz=8 --set run.strain=0.5 --set run.transient_strain=0.25 "
           "--set output.fields=none",
           src, dir);
  CHECK(rc_cli_run(args, out, sizeof out) == 0, "run: %s", out);
  snprintf(path, sizeof path, "%s/run/summary.json", dir);
  cJSON *sum = NULL;
  CHECK(rc_json_read_file(path, &sum) == RC_OK, "read %s", path);
  CHECK(cJSON_Compare(cJSON_GetObjectItemCaseSensitive(sum, "build"), me, 1),
        "summary.json build is the build identity");
  CHECK(!strcmp(str(sum, "commit"), str(me, "describe")), "summary.json commit");
  cJSON_Delete(sum);
  snprintf(path, sizeof path, "%s/run/run.h5", dir);
  rc_h5_t *h = NULL;
  if (rc_h5_open_read(path, &h) != RC_OK) {
    printf("FAIL open %s\n", path);
    return 1;
  }
  char *text = NULL;
  CHECK(rc_h5_read_attr_string(h, "/", "build", &text) == RC_OK, "run.h5 build");
  cJSON *hb = text ? cJSON_Parse(text) : NULL;
  CHECK(hb && cJSON_Compare(hb, me, 1), "run.h5 build is the build identity: %s", text);
  cJSON_Delete(hb);
  free(text);
  text = NULL;
  CHECK(rc_h5_read_attr_string(h, "/", "build_commit", &text) == RC_OK && text &&
            !strcmp(text, str(me, "commit")),
        "run.h5 build_commit");
  free(text);
  text = NULL;
  double d = -1;
  CHECK(rc_h5_read_attr_double(h, "/", "build_dirty", &d) == RC_OK && d == rc_build_dirty(),
        "run.h5 build_dirty (%g)", d);
  CHECK(rc_h5_read_attr_string(h, "/", "build_compiler", &text) == RC_OK && text &&
            !strcmp(text, str(me, "compiler")),
        "run.h5 build_compiler");
  free(text);
  rc_h5_close(h);
  cJSON_Delete(me);
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
