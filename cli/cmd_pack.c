/* rheocap pack SCENE.ini [-o DIR] [--set section.key=value]... [-q]
 *
 * The dry packer alone: the scene's [box], [walls], [cells] (placement =
 * random), [capsule] and [membrane], and no lattice. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "lbm_cells.h"
#include "lbm_placement.h"
#include "lbm_scene.h"
#include "mem_scene.h"
#include "out_guard.h"
#include "rc_output.h"
#include "rc_provenance.h"
#include "scene_args.h"

static void help(FILE *fp) {
  fprintf(fp,
          "usage: rheocap pack SCENE.ini [-o DIR] [--set section.key=value]... [-q]\n"
          "                    [--overwrite]\n\n"
          "Packs the scene's cells without fluid (no lattice is built): random\n"
          "seeding at a reduced scale, growth to full size under the membrane\n"
          "forces plus repulsion (FIRE), a polish, and the acceptance test (no\n"
          "triangle of one cell intersects another's, every node >= 0.5 l.u. from\n"
          "the walls, volumes within 0.5 %% and areas within 1 %% of the reference).\n"
          "Writes DIR/packing.h5 (+ packing.xmf for ParaView) and DIR/summary.json\n"
          "(N, phi_bare from the mesh volumes, phi_eff, minimum gap, intersections,\n"
          "phi(z) in slabs of r/2, orientation order S = <P2(n.e)>, iterations,\n"
          "wall seconds).  A run starts from it with [cells] placement = file,\n"
          "file = DIR/packing.h5.\n\n"
          "The scene needs [cells] placement = random and a count, volume_fraction\n"
          "or volume_fraction_effective; `rheocap run --keys` lists the pack_* keys.\n\n"
          "  -o DIR            output directory (default: [output] dir, else out)\n"
          "  --set SEC.KEY=V   override one scene key (repeatable)\n"
          "  -q                no progress line on stderr\n"
          "  --overwrite       replace an earlier packing or run in DIR (without it a\n"
          "                    DIR holding packing.h5, summary.json, run.h5 or a\n"
          "                    checkpoint.h5 is refused with exit 2)\n\n"
          "exit status: 0 packed and accepted, 2 bad input or a volume fraction that\n"
          "cannot be reached (one line says which test failed), 1 anything else\n");
}

static rc_status pack(const rc_scene_t *s, const scene_args_t *a) {
  if (!rc_scene_has_section(s, "cells"))
    return rc_error(RC_EINPUT, "%s: pack needs a [cells] section", rc_scene_source(s));
  const char *placement;
  RC_TRY(rc_scene_get_string(s, "cells", "placement", &placement));
  if (strcmp(placement, "random"))
    return rc_scene_key_error(s, "cells", "placement",
                              "pack makes random packings; set placement = random");
  lbm_params_t lp;
  double rate = 0;
  RC_TRY(lbm_params_from_scene(s, &lp, &rate));
  const double eta0 = (lp.tau - 0.5) / 3;
  mem_moduli_t k;
  double radius, ca;
  int stencil;
  RC_TRY(lbm_cells_moduli(s, rate, eta0, &k, &radius, &ca, &stencil));
  mem_mesh_t *mesh = NULL;
  RC_TRY(mem_scene_mesh(s, 0, &mesh));
  const char *dir = NULL;
  /* before minutes of packing, not after */
  rc_status sd = out_guard_dir(s, a->outdir, &dir);
  if (sd == RC_OK) sd = out_guard_check(dir, NULL, a->overwrite, "run");
  if (sd != RC_OK) {
    mem_mesh_free(mesh);
    return sd;
  }
  double *x = NULL;
  lbm_placement_t info;
  if (!a->quiet)
    printf("pack: %s, box %d x %d x %d%s, r %g, kappa_s %g, seed from [cells] seed\n",
         rc_scene_source(s), lp.nx, lp.ny, lp.nz, lp.walls ? " with walls" : "", radius,
         k.kappa_s);
  fflush(stdout);
  rc_status st = lbm_placement_run(s, &lp, mesh, &k, radius, stencil, &x, &info);
  cJSON *root = st == RC_OK ? cJSON_CreateObject() : NULL;
  if (st == RC_OK && !root) st = rc_error(RC_ENOMEM, "out of memory");
  if (st == RC_OK) st = rc_provenance_json(root, s, a->command_line);
  if (st == RC_OK) {
    cJSON *p = cJSON_AddObjectToObject(root, "packing");
    st = p ? lbm_placement_stats_json(&info, &lp, mesh, radius, x, p)
           : rc_error(RC_ENOMEM, "out of memory");
  }
  if (st == RC_OK) st = lbm_placement_write(dir, s, a->command_line, &lp, mesh, info.ncell, x);
  char path[2100];
  if (st == RC_OK) st = rc_path_join(path, sizeof path, dir, "summary.json");
  if (st == RC_OK) st = rc_json_write_file(path, root);
  if (st == RC_OK) {
    const mem_pack_report_t *r = &info.pack;
    printf("  %-28s %12d\n", "cells", info.ncell);
    printf("  %-28s %12.4f  %s\n", "phi_bare (mesh volumes)", r->phi_bare, "");
    if (isfinite(info.ibm_factor))
      printf("  %-28s %12.4f  %s %.4g\n", "phi_eff", r->phi_bare * info.ibm_factor,
             "x phi_eff/phi_bare", info.ibm_factor);
    printf("  %-28s %12ld  %s\n", "intersections", r->isect.intersections, "triangle pairs");
    printf("  %-28s %12.4f  %s\n", "minimum node-node gap", r->isect.min_gap, "l.u.");
    if (lp.walls) printf("  %-28s %12.4f  %s\n", "minimum wall gap", r->isect.min_wall_gap, "l.u.");
    printf("  %-28s %12.2e  %s\n", "max |V/V0 - 1|", r->vol_err_max, "");
    printf("  %-28s %12.2e  %s\n", "max |A/A0 - 1|", r->area_err_max, "");
    printf("  %-28s %12ld  %s\n", "FIRE iterations", r->iterations, "");
    printf("  %-28s %12.1f  %s\n", "wall time", r->seconds, "s");
    printf("outputs: %s/packing.h5, %s/packing.xmf, %s\n", dir, dir, path);
  }
  cJSON_Delete(root);
  free(x);
  mem_mesh_free(mesh);
  return st;
}

int cmd_pack(int argc, char **argv) {
  scene_args_t a;
  int rc = scene_args_parse(argc, argv, 0, help, &a);
  rc_scene_t *scene = NULL;
  rc_status st = rc < 0 ? scene_args_load(&a, help, &scene) : RC_OK;
  if (rc >= 0 || st != RC_OK || !scene) {
    scene_args_free(&a);
    return rc >= 0 ? rc : (st != RC_OK ? cli_fail(st) : 0);
  }
  st = pack(scene, &a);
  rc_scene_free(scene);
  scene_args_free(&a);
  return st == RC_OK ? 0 : cli_fail(st);
}
