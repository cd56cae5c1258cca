/* `rheocap run` as a user meets it: malformed scenes are rejected with
 * one message naming the problem and exit status 2; a run that goes
 * unstable stops with exit status 3, names the check and keeps the last
 * checkpoint; a good run writes its outputs and honours --set. */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "rc_output.h"
#include "rc_cli.h"
#include "rc_test.h"

static char out[8192];

static int run(const char *args) { return rc_cli_run(args, out, sizeof out); }

static int exists(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0;
}

static const struct {
  const char *scene, *fragment;
} bad[] = {
    {"unknown_section", "unknown_section.ini:9: unknown section [foo]"},
    {"unknown_key", "unknown_key.ini:7: unknown key 'viscosity' in [fluid]; allowed keys: tau"},
    {"malformed_number", "[fluid] tau = '1.o': malformed number"},
    {"tau_half", "tau_half.ini:7: [fluid] tau = '0.5': out of range; allowed: a finite number > 0.5"},
    {"tau_nan", "[fluid] tau = 'nan': not finite"},
    {"velocity_and_rate", "[walls] shear_rate = '0.001' contradicts velocity = '0.01'"},
    {"bad_collision", "[fluid] collision = 'mrt': not a valid choice; allowed: one of bgk|trt"},
    {"nx_zero", "nx_zero.ini:2: [box] nx = '0': out of range"},
    {"nx_fraction", "[box] nx = '3.5': malformed integer"},
    {"steps_and_strain", "[run] strain = '1' contradicts steps = '10'"},
    {"strain_no_walls", "[run] strain = '1': needs a sheared scene"},
    {"walls_no_speed", "[walls] needs velocity or shear_rate"},
    {"magic_bgk", "[fluid] magic = '0.25': only used with collision = trt"},
    {"key_before_section", "key_before_section.ini:1: key 'nx' before any [section]"},
    {"duplicate_key", "[fluid] tau given twice (first at line 7)"},
    {"malformed_line", "malformed_line.ini:7: malformed line"},
    {"wall_too_fast", "[walls] velocity = '0.2': out of range; allowed: a finite number >= -0.1 and <= 0.1"},
    {"rate_too_high", "[walls] shear_rate = '0.05': gives a wall speed 0.2 above the limit"},
    {"no_run", "no [run] section"},
    {"transient_too_long", "[run] transient_strain = '2': leaves nothing to average"},
    {"force_too_large", "[fluid] body_force_x = '1': out of range"},
    {"nothing_to_run", "nothing to run"},
    {"inline_hash", "(inline comments start with ';')"},
    /* found by tests/fuzz (strain) and while writing its scene harness (cells) */
    {"strain_too_long", "strain_too_long.ini:13: [run] strain = '1e9': at the shear rate 1e-300 gives inf steps"},
    {"too_many_cells", "[cells] volume_fraction = '0.5': asks for"},
};

int main(void) {
  if (!getenv("RHEOCAP")) {
    printf("RHEOCAP (path of the rheocap executable) is not set\n");
    return 1;
  }
  char dir[] = "/tmp/rheocap_cli_XXXXXX";
  CHECK(mkdtemp(dir) != NULL, "mkdtemp");
  char args[4096], path[4200];

  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(args, sizeof args, "run scenes/%s.ini -q -o %s/bad", bad[i].scene, dir);
    int rc = run(args);
    CHECK(rc == 2, "%s: exit status %d, expected 2 (%s)", bad[i].scene, rc, out);
    CHECK(strstr(out, bad[i].fragment) != NULL, "%s: message '%s' lacks '%s'",
          bad[i].scene, out, bad[i].fragment);
    CHECK(strchr(out, '\n') == out + strlen(out) - 1, "%s: one line expected: %s",
          bad[i].scene, out);
  }
  snprintf(path, sizeof path, "%s/bad/summary.json", dir);
  CHECK(!exists(path), "a rejected scene must not write outputs");
  CHECK(run("run scenes/no_such_file.ini -q") == 2 && strstr(out, "cannot open scene file"),
        "missing scene file: %s", out);
  CHECK(run("run scenes/good.ini -q --set fluid.tau=0.4") == 2 &&
            strstr(out, "--set fluid.tau=0.4: [fluid] tau = '0.4': out of range"),
        "--set out of range: %s", out);
  CHECK(run("run scenes/good.ini -q --set fluid.nu=1") == 2 &&
            strstr(out, "unknown key 'nu' in [fluid]"),
        "--set unknown key: %s", out);
  /* a line break in an argument stays on the message's one line (tests/fuzz) */
  CHECK(run("run scenes/good.ini -q --set 'output.dir=a\nb'") == 2 && strstr(out, "line break") &&
            strchr(out, '\n') == out + strlen(out) - 1,
        "--set with a line break: %s", out);
  CHECK(run("run scenes/good.ini -q --set tau=1") == 2 && strstr(out, "expected section.key=value"),
        "--set malformed: %s", out);
  CHECK(run("run --bogus") == 2, "unknown option");

  /* instability: exit 3, the check named, the checkpoint kept */
  snprintf(args, sizeof args, "run scenes/unstable.ini -q -o %s/unstable", dir);
  int rc = run(args);
  CHECK(rc == 3, "unstable: exit status %d, expected 3 (%s)", rc, out);
  CHECK(strstr(out, "velocity check tripped at step") && strstr(out, "body_force_x") &&
            strstr(out, "last good checkpoint"),
        "unstable message: %s", out);
  snprintf(path, sizeof path, "%s/unstable/checkpoint.h5", dir);
  CHECK(exists(path), "checkpoint kept after the instability");
  snprintf(path, sizeof path, "%s/unstable/summary.json", dir);
  CHECK(!exists(path), "no summary after an instability");
  snprintf(path, sizeof path, "%s/unstable/run.h5", dir);
  CHECK(!exists(path), "no half-written run.h5 after an instability");
  /* restarted from it, tripping before the next checkpoint: the restart
   * file is named as the last good state */
  snprintf(args, sizeof args,
           "run scenes/unstable.ini -q -o %s/unstable2 --restart %s/unstable/checkpoint.h5 "
           "--set output.checkpoint_every=1000", dir, dir);
  rc = run(args);
  CHECK(rc == 3 && strstr(out, "velocity check tripped at step") &&
            strstr(out, "no checkpoint was written since the restart: the last good state is "
                        "the restart file") && strstr(out, "unstable/checkpoint.h5 (step "),
        "restarted, then unstable (exit %d): %s", rc, out);

  /* a good run, with an override */
  snprintf(args, sizeof args, "run scenes/good.ini -q -o %s/good --set walls.shear_rate=0.002", dir);
  rc = run(args);
  CHECK(rc == 0, "good run: exit %d (%s)", rc, out);
  CHECK(strstr(out, "eta_rel = 1.0000") != NULL, "good run prints eta_rel: %s", out);
  snprintf(path, sizeof path, "%s/good/summary.json", dir);
  cJSON *js = NULL;
  CHECK(rc_json_read_file(path, &js) == RC_OK, "%s", rc_last_error());
  if (js) {
    const char *keys[] = {"steps", "wall_seconds", "mlups", "shear_rate", "eta0",
                          "sigma_xz_wall", "eta_rel", "sigma_xz_top", "sigma_xz_bottom",
                          "sigma_xz_wall_err", "eta_rel_err"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
      CHECK(cJSON_GetObjectItem(js, keys[i]) != NULL, "summary lacks %s", keys[i]);
    const cJSON *rate = cJSON_GetObjectItem(cJSON_GetObjectItem(
                                                cJSON_GetObjectItem(js, "scene"), "walls"),
                                            "shear_rate");
    CHECK(rate && rate->valuedouble == 0.002, "resolved scene echoes the --set value");
    const cJSON *eta = cJSON_GetObjectItem(js, "eta_rel");
    CHECK(eta && fabs(eta->valuedouble - 1) < 1e-6, "eta_rel of a bare fluid is 1");
    const cJSON *tr = cJSON_GetObjectItem(
        cJSON_GetObjectItem(cJSON_GetObjectItem(js, "scene"), "fluid"), "magic");
    CHECK(tr && tr->valuedouble == 0.1875, "defaults are echoed");
    cJSON_Delete(js);
  }
  snprintf(path, sizeof path, "%s/good/run.xmf", dir);
  CHECK(exists(path), "XDMF sidecar for the velocity snapshot");
  snprintf(args, sizeof args, "rm -rf '%s'", dir);
  CHECK(system(args) == 0, "cleanup");
  RC_TEST_END();
}
