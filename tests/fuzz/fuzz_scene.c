/* Fuzz target "scene": a scene as `rheocap run SCENE.ini --set ...` reads
 * and checks it before it builds anything.
 *
 * Input: the scene file's bytes up to the first NUL, then up to 16
 * NUL-separated --set arguments ("section.key=value").  The path is the
 * command's own (scene_args_parse, scene_args_load: every key registered,
 * the file read by rc_scene_read_file, each --set applied, defaults
 * resolved), then the checks a run or a pack makes before allocating a
 * lattice: lbm_params_from_scene, lbm_derive (steps, transient, Mach),
 * lbm_cells_moduli, lbm_glue_params_from_scene, mem_scene_moduli,
 * mem_scene_squeeze and, for small meshes, mem_scene_mesh.  Left out:
 * cell placement (a packing is a simulation, not a check) and mesh_file
 * (a path the fuzzer would invent; the OFF reader has its own target).
 *
 * Properties: every failure is RC_EINPUT with one line; an accepted scene's
 * resolved INI (what run.h5 and summary.json record) reads back to the
 * same resolved INI (unless a --set value made a line longer than a scene
 * file allows); an accepted run has steps >= 1 and something to average. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "fuzz_util.h"
#include "lbm_cells.h"
#include "lbm_derive.h"
#include "lbm_glue.h"
#include "lbm_scene.h"
#include "mem_mesh.h"
#include "mem_scene.h"
#include "run.h"
#include "scene_args.h"

enum { MAX_SETS = 16, MESH_MAX_SUBDIVISION = 3 };
static const unsigned EINPUT = 1u << RC_EINPUT;

static void help(FILE *fp) { (void)fp; }

/* The reference mesh, when it is cheap: a fuzzed subdivision of 200 is
 * 400 000 nodes, a time-out and not a finding. */
static rc_status small_mesh(const rc_scene_t *s) {
  if (!rc_scene_has_section(s, "capsule") || rc_scene_has(s, "capsule", "mesh_file"))
    return RC_OK;
  long nsub;
  RC_TRY(rc_scene_get_int(s, "capsule", "subdivision", &nsub));
  if (nsub > MESH_MAX_SUBDIVISION) return RC_OK;
  mem_mesh_t *m = NULL;
  RC_TRY(mem_scene_mesh(s, 0, &m));
  if (mem_mesh_nnodes(m) < 12) fuzz_fail("a mesh of %d nodes", mem_mesh_nnodes(m));
  mem_mesh_free(m);
  return RC_OK;
}

/* What cmd_run (run_squeeze / run_fluid -> lbm_run_scene) and cmd_pack
 * check before building. */
static rc_status validate(const rc_scene_t *s) {
  if (rc_scene_has_section(s, "squeeze")) {
    mem_moduli_t k;
    mem_squeeze_params_t sp;
    RC_TRY(mem_scene_moduli(s, &k));
    RC_TRY(mem_scene_squeeze(s, &sp));
    return small_mesh(s);
  }
  if (!rc_scene_has_section(s, "fluid")) return RC_OK; /* run_fluid's one-line refusal */
  lbm_params_t p;
  double rate;
  lbm_derived_t d;
  RC_TRY(lbm_params_from_scene(s, &p, &rate));
  RC_TRY(lbm_derive(s, &p, rate, &d));
  if (d.steps < 1 || d.transient < 0 || d.transient >= d.steps || d.every < 1)
    fuzz_fail("accepted a run of %ld steps, transient %ld, every %ld", d.steps,
              d.transient, d.every);
  const int cells = rc_scene_has_section(s, "cells");
  if (cells) {
    mem_moduli_t k;
    double radius, ca;
    int stencil;
    RC_TRY(lbm_cells_moduli(s, rate, d.eta0, &k, &radius, &ca, &stencil));
  }
  lbm_glue_params_t gp;
  int glue;
  RC_TRY(lbm_glue_params_from_scene(s, &p, cells, &gp, &glue));
  return small_mesh(s);
}

/* The longest line a scene file may have (libinih's buffer, less the
 * line break and the NUL: rc_scene.c refuses longer ones). */
static int has_long_line(const char *text) {
  for (const char *p = text; *p;) {
    size_t len = strcspn(p, "\n");
    if (len > INI_MAX_LINE - 2) return 1;
    p += len + (p[len] == '\n');
  }
  return 0;
}

/* The resolved INI, read back, resolves to itself.  Except where a --set
 * value made a line longer than a file may hold: a long path is fine on
 * the command line, and the record is still whole. */
static void round_trip(const rc_scene_t *s) {
  char *ini = rc_scene_resolved_ini(s);
  if (!ini) fuzz_fail("resolved INI: out of memory");
  if (has_long_line(ini)) {
    free(ini);
    return;
  }
  rc_scene_t *again = NULL;
  rc_status st = rc_scene_create(&again);
  if (st == RC_OK) st = run_register_specs(again);
  if (st == RC_OK) st = rc_scene_read_string(again, "resolved", ini);
  if (st == RC_OK) st = rc_scene_resolve(again);
  if (st != RC_OK) fuzz_fail("the resolved scene does not read back: %s\n%s", rc_last_error(), ini);
  char *ini2 = rc_scene_resolved_ini(again);
  if (!ini2 || strcmp(ini, ini2))
    fuzz_fail("the resolved scene reads back differently:\n%s\n---\n%s", ini, ini2 ? ini2 : "");
  free(ini2);
  free(ini);
  rc_scene_free(again);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fuzz_begin();
  char *parts[1 + MAX_SETS];
  size_t last = 0;
  const int n = fuzz_split(data, size, parts, 1 + MAX_SETS, &last);
  /* the file is the first part exactly; --set arguments cannot hold a NUL */
  const char *path = fuzz_file(0, parts[0], strlen(parts[0]));
  char *argv[3 + 2 * MAX_SETS + 1];
  int argc = 0;
  argv[argc++] = "run";
  argv[argc++] = (char *)path;
  argv[argc++] = "-q";
  for (int i = 1; i < n; i++) {
    argv[argc++] = "--set";
    argv[argc++] = parts[i];
  }
  argv[argc] = NULL;
  scene_args_t a;
  if (scene_args_parse(argc, argv, 1, help, &a) >= 0) fuzz_fail("scene_args_parse refused its own argv");
  rc_scene_t *s = NULL;
  rc_status st = scene_args_load(&a, help, &s);
  fuzz_check_status("scene_args_load", st, EINPUT);
  if (st == RC_OK) {
    if (!s) fuzz_fail("scene_args_load: no scene and no error");
    round_trip(s);
    fuzz_check_status("validate", validate(s), EINPUT);
  }
  rc_scene_free(s);
  scene_args_free(&a);
  fuzz_parts_free(parts, n);
  return 0;
}
