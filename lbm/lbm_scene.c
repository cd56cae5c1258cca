#include "lbm_scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const rc_key_spec specs[] = {
    {"box", "nx", RC_KEY_INT, "32", 1, 4096, 0, NULL, "nodes",
     "lattice nodes along x (flow direction, periodic)"},
    {"box", "ny", RC_KEY_INT, "32", 1, 4096, 0, NULL, "nodes",
     "lattice nodes along y (vorticity direction, periodic)"},
    {"box", "nz", RC_KEY_INT, "32", 2, 4096, 0, NULL, "nodes",
     "lattice nodes along z (gradient direction); walls at z = -1/2 and nz - 1/2"},
    {"fluid", "tau", RC_KEY_REAL, "1", 0.5, 100, RC_KEY_MIN_OPEN, NULL, "l.u.",
     "BGK relaxation time; eta0 = (tau - 1/2)/3 at rho = 1"},
    {"fluid", "collision", RC_KEY_CHOICE, "bgk", 0, 0, 0, "bgk|trt", "",
     "collision model: bgk (the paper's) or trt"},
    {"fluid", "magic", RC_KEY_REAL, "0.1875", 0, 10, RC_KEY_MIN_OPEN, NULL, "",
     "TRT magic parameter Lambda = (tau+ - 1/2)(tau- - 1/2); 1/4 or 3/16 usual"},
    {"fluid", "body_force_x", RC_KEY_REAL, "0", -0.01, 0.01, 0, NULL,
     "l.u. force/volume", "uniform body force density along x (Poiseuille)"},
    {"walls", "velocity", RC_KEY_REAL, NULL, -0.1, 0.1, 0, NULL, "l.u./step",
     "wall speed u: top wall moves at +u, bottom at -u along x"},
    {"walls", "shear_rate", RC_KEY_REAL, NULL, -0.1, 0.1, 0, NULL, "1/step",
     "shear rate 2u/nz (alternative to velocity)"},
    /* glued wall layers: lbm_glue.c */
    {"walls", "glued_layer", RC_KEY_REAL, NULL, 0, 1e6, 0, NULL, "l.u.",
     "glue the cells with any node within this distance of a wall plane to that wall "
     "(a centroid spring to a target moving with the wall, so the wall stress is "
     "bounce-back + glue); at most half the gap; absent or 0: no glue"},
    {"walls", "glue_stiffness", RC_KEY_REAL, NULL, 0, 1e6, RC_KEY_MIN_OPEN, NULL, "l.u.",
     "K_g of the glue spring F = -K_g (C - C0 - U_w t x) on a glued cell's centroid "
     "(default 0.3 when glued_layer is given; a lag above 0.5 l.u. stops the run)"},
    /* the MPI build's process grid: lbm_mpi_decomp.c */
    {"parallel", "dims", RC_KEY_STRING, "auto", 0, 0, RC_KEY_RUNTIME, NULL, "ranks",
     "MPI process grid 'a,b,c' along x, y, z (product = mpirun -np), or auto: the grid "
     "with the least halo; results are the same for every grid"},
    {"parallel", "balance", RC_KEY_CHOICE, "cells", 0, 0, RC_KEY_RUNTIME, "cells|even", "",
     "MPI build, with cells: cut each split axis where the fluid sites plus 22 x the membrane "
     "nodes of the cells whose centroid a plane holds even out over the ranks (cells: as "
     "placed, or as a restart's checkpoint holds them), or evenly (even); results are the "
     "same either way"},
    {"parallel", "near_skin", RC_KEY_REAL, "1", 0, 1e3, RC_KEY_MIN_OPEN | RC_KEY_RUNTIME, NULL,
     "l.u.", "MPI build, with cells: each rank moves only the cells within 4 x this (plus the "
     "repulsion's reach) of its work, and takes the others' positions from their owners "
     "whenever a node may have moved this far, and at every sample; results are the same for "
     "any value (larger: fewer refreshes, more cells per rank)"},
};

const rc_key_spec *lbm_scene_specs(int *n) {
  *n = (int)(sizeof specs / sizeof specs[0]);
  return specs;
}

/* "auto" or three positive integers separated by commas, 'x' or blanks. */
static rc_status parse_dims(const rc_scene_t *s, int dims[3]) {
  const char *v;
  RC_TRY(rc_scene_get_string(s, "parallel", "dims", &v));
  dims[0] = dims[1] = dims[2] = 0;
  if (!strcmp(v, "auto")) return RC_OK;
  const char *c = v;
  for (int a = 0; a < 3; a++) {
    while (*c == ' ' || *c == '\t' || (a > 0 && (*c == ',' || *c == 'x'))) c++;
    char *end;
    const long d = strtol(c, &end, 10);
    if (end == c || d < 1 || d > 65536) {
      dims[0] = dims[1] = dims[2] = 0;
      return rc_scene_key_error(s, "parallel", "dims",
                                "must be auto or three positive integers a,b,c (ranks along "
                                "x, y, z)");
    }
    dims[a] = (int)d;
    c = end;
  }
  while (*c == ' ' || *c == '\t') c++;
  if (*c)
    return rc_scene_key_error(s, "parallel", "dims",
                              "must be auto or three positive integers a,b,c (ranks along "
                              "x, y, z)");
  return RC_OK;
}

rc_status lbm_params_from_scene(const rc_scene_t *s, lbm_params_t *p,
                                double *shear_rate) {
  lbm_params_default(p);
  long nx, ny, nz;
  RC_TRY(rc_scene_get_int(s, "box", "nx", &nx));
  RC_TRY(rc_scene_get_int(s, "box", "ny", &ny));
  RC_TRY(rc_scene_get_int(s, "box", "nz", &nz));
  p->nx = (int)nx;
  p->ny = (int)ny;
  p->nz = (int)nz;
  RC_TRY(rc_scene_get_real(s, "fluid", "tau", &p->tau));
  const char *coll;
  RC_TRY(rc_scene_get_string(s, "fluid", "collision", &coll));
  p->collision = strcmp(coll, "trt") ? LBM_BGK : LBM_TRT;
  RC_TRY(rc_scene_get_real(s, "fluid", "magic", &p->magic));
  if (p->collision == LBM_BGK && rc_scene_is_given(s, "fluid", "magic"))
    return rc_scene_key_error(s, "fluid", "magic",
                              "only used with collision = trt; remove it or set "
                              "collision = trt");
  RC_TRY(rc_scene_get_real(s, "fluid", "body_force_x", &p->force[0]));
  if (rc_scene_has(s, "parallel", "dims")) RC_TRY(parse_dims(s, p->dims));
  *shear_rate = 0;
  p->walls = rc_scene_has_section(s, "walls");
  if (p->walls) {
    RC_TRY(rc_scene_exclusive(s, "walls", "velocity", "shear_rate"));
    if (rc_scene_has(s, "walls", "velocity")) {
      RC_TRY(rc_scene_get_real(s, "walls", "velocity", &p->wall_velocity));
      *shear_rate = 2 * p->wall_velocity / (double)nz;
    } else if (rc_scene_has(s, "walls", "shear_rate")) {
      RC_TRY(rc_scene_get_real(s, "walls", "shear_rate", shear_rate));
      p->wall_velocity = *shear_rate * (double)nz / 2;
      if (fabs(p->wall_velocity) > p->max_velocity)
        return rc_scene_key_error(
            s, "walls", "shear_rate",
            "gives a wall speed %g above the limit %g (Mach); allowed: "
            "|shear_rate| <= %g for nz = %ld",
            p->wall_velocity, p->max_velocity, 2 * p->max_velocity / nz, nz);
    } else {
      return rc_error(RC_EINPUT,
                      "%s: [walls] needs velocity or shear_rate (a wall at "
                      "rest: velocity = 0)",
                      rc_scene_source(s));
    }
  }
  return RC_OK;
}
