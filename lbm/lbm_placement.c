/* Cell counts and starting positions (see lbm_placement.h). */
#include "lbm_placement.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mem_intersect.h"
#include "rc_h5.h"
#include "rc_output.h"
#include "rc_provenance.h"

#ifndef RHEOCAP_DATA_DIR
#define RHEOCAP_DATA_DIR "data"
#endif

static const rc_key_spec specs[] = {
    {"cells", "count", RC_KEY_INT, NULL, 1, 1e6, 0, NULL, "",
     "number of cells (alternative to volume_fraction[_effective]; default 1)"},
    {"cells", "volume_fraction", RC_KEY_REAL, NULL, 0, 0.9, RC_KEY_MIN_OPEN, NULL, "",
     "bare volume fraction N V_cell / (nx ny nz) (V_cell: the mesh's volume): sets count"},
    {"cells", "volume_fraction_effective", RC_KEY_REAL, NULL, 0, 1, RC_KEY_MIN_OPEN, NULL, "",
     "the paper's phi: bare x phi_eff/phi_bare of the immersed boundary at this radius and "
     "stencil (data/eta_in/ibm_volume_factor*.csv, or ibm_volume_factor): sets count"},
    {"cells", "ibm_volume_factor", RC_KEY_REAL, NULL, 1, 3, 0, NULL, "",
     "phi_eff/phi_bare to use with volume_fraction_effective instead of the table's"},
    {"cells", "placement", RC_KEY_CHOICE, "lattice", 0, 0, 0, "lattice|center|random|file", "",
     "center: one cell at center_x/y/z; lattice: a regular grid without overlap; random: a "
     "dense overlap-free packing made without fluid (any phi up to ~0.76 bare); file: the "
     "packing in [cells] file"},
    {"cells", "center_x", RC_KEY_REAL, NULL, -1e6, 1e6, 0, NULL, "l.u.",
     "centre of a single cell (default: box centre)"},
    {"cells", "center_y", RC_KEY_REAL, NULL, -1e6, 1e6, 0, NULL, "l.u.", "see center_x"},
    {"cells", "center_z", RC_KEY_REAL, NULL, -1e6, 1e6, 0, NULL, "l.u.", "see center_x"},
    {"cells", "axis", RC_KEY_CHOICE, "z", 0, 0, 0, "x|y|z", "",
     "direction of the shape's symmetry axis: x or z puts an RBC's major plane "
     "perpendicular to the shear plane (x-z), y puts it in the shear plane (center, lattice)"},
    {"cells", "tilt", RC_KEY_REAL, "0", -360, 360, 0, NULL, "degrees",
     "rotation about y (in the shear plane) after aligning the axis (center, lattice)"},
    {"cells", "seed", RC_KEY_INT, "1", 0, 4294967295.0, 0, NULL, "",
     "random placement: seed of the positions and orientations (same seed, same packing)"},
    {"cells", "file", RC_KEY_STRING, NULL, 0, 0, 0, NULL, "",
     "placement = file: a packing.h5 written by `rheocap pack` for the same box and mesh"},
    {"cells", "pack_scale", RC_KEY_REAL, "0.45", 0.1, 1, 0, NULL, "",
     "random placement: linear scale of the cells when seeded, before the dry growth"},
    {"cells", "pack_stages", RC_KEY_INT, "40", 1, 10000, 0, NULL, "",
     "random placement: growth stages, equal steps in phi"},
    {"cells", "pack_iterations", RC_KEY_INT, "600", 1, 1e7, 0, NULL, "",
     "random placement: FIRE iterations per growth stage, at most"},
    {"cells", "pack_polish", RC_KEY_INT, "3000", 0, 1e8, 0, NULL, "",
     "random placement: FIRE iterations at full size, at most"},
    {"cells", "pack_kappa", RC_KEY_REAL, "0.002", 0, 1e3, 0, NULL, "l.u.",
     "random placement: node-node repulsion while growing (stronger than kappa_int so that "
     "no node passes through a neighbour's triangle)"},
    {"cells", "pack_cutoff", RC_KEY_REAL, "2", 0.5, 5, 0, NULL, "l.u.",
     "random placement: repulsion range while growing"},
    {"cells", "pack_face_range", RC_KEY_REAL, "0", 0, 2, 0, NULL, "l.u.",
     "random placement: range of a node-triangle repulsion from scale 0.9 on (0: off; 0.5 "
     "stops nodes being pushed through triangles, at ~10x the cost per iteration)"},
    {"cells", "pack_stiffen", RC_KEY_REAL, "1", 1, 1e4, 0, NULL, "",
     "random placement: kappa_s, kappa_b and kappa_v multiplied by this while packing (a soft "
     "membrane squeezed past phi_bare ~0.6 folds; the run relaxes the packed shapes under the "
     "scene's moduli)"},
};

const rc_key_spec *lbm_placement_specs(int *n) {
  *n = (int)(sizeof specs / sizeof specs[0]);
  return specs;
}

/* Rotation taking the shape's symmetry axis (z) to `axis`, then a tilt
 * about y; row-major. */
static void orientation(const char *axis, double tilt_deg, double R[9]) {
  double A[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (!strcmp(axis, "x")) { /* about y by +90 deg: z -> x */
    const double B[9] = {0, 0, 1, 0, 1, 0, -1, 0, 0};
    memcpy(A, B, sizeof A);
  } else if (!strcmp(axis, "y")) { /* about x by -90 deg: z -> y */
    const double B[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0};
    memcpy(A, B, sizeof A);
  }
  const double t = tilt_deg * M_PI / 180, ct = cos(t), st = sin(t);
  const double T[9] = {ct, 0, st, 0, 1, 0, -st, 0, ct};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      R[3 * i + j] = 0;
      for (int k = 0; k < 3; k++) R[3 * i + j] += T[3 * i + k] * A[3 * k + j];
    }
}

/* phi_eff/phi_bare of `stencil` at `radius` from the shipped table. */
static rc_status table_factor(const rc_scene_t *s, double radius, int stencil, double *factor) {
  char path[1200];
  if (stencil == 2)
    snprintf(path, sizeof path, "%s/eta_in/ibm_volume_factor.csv", RHEOCAP_DATA_DIR);
  else
    snprintf(path, sizeof path, "%s/eta_in/ibm_volume_factor_s%d.csv", RHEOCAP_DATA_DIR, stencil);
  FILE *fp = fopen(path, "r");
  if (!fp)
    return rc_scene_key_error(s, "cells", "volume_fraction_effective",
                              "needs phi_eff/phi_bare of the %d-point stencil, but %s cannot be "
                              "read (%s); give [cells] ibm_volume_factor",
                              stencil, path, strerror(errno));
  char line[4096];
  int col_r = -1, col_f = -1, lineno = 0;
  double found = NAN, radii[64];
  int nradii = 0;
  while (fgets(line, sizeof line, fp)) {
    lineno++;
    if (line[0] == '#' || line[0] == '\n') continue;
    char *save = NULL, *tok = strtok_r(line, ",\n", &save);
    if (col_r < 0) { /* the header */
      for (int c = 0; tok; c++, tok = strtok_r(NULL, ",\n", &save)) {
        if (!strcmp(tok, "r")) col_r = c;
        if (!strcmp(tok, "factor")) col_f = c;
      }
      if (col_r < 0 || col_f < 0) {
        fclose(fp);
        return rc_error(RC_EINPUT, "%s:%d: the header has no 'r' and 'factor' columns", path,
                        lineno);
      }
      continue;
    }
    double r = NAN, f = NAN;
    for (int c = 0; tok; c++, tok = strtok_r(NULL, ",\n", &save)) {
      char *end;
      const double v = strtod(tok, &end);
      if (c == col_r) r = end != tok ? v : NAN;
      if (c == col_f) f = end != tok ? v : NAN;
    }
    if (!isfinite(r) || !(f >= 1 && f < 3)) {
      fclose(fp);
      return rc_error(RC_EINPUT, "%s:%d: r or factor is not a number in [1, 3)", path, lineno);
    }
    if (nradii < 64) radii[nradii++] = r;
    if (fabs(r - radius) < 1e-9 * radius) found = f;
  }
  fclose(fp);
  if (isfinite(found)) {
    *factor = found;
    return RC_OK;
  }
  char list[512] = "";
  for (int i = 0, len = 0; i < nradii && len < 480; i++)
    len += snprintf(list + len, sizeof list - (size_t)len, "%s%g", i ? ", " : "", radii[i]);
  return rc_scene_key_error(s, "cells", "volume_fraction_effective",
                            "%s has no row for radius %g (it has r = %s); give [cells] "
                            "ibm_volume_factor",
                            path, radius, list);
}

/* The number of cells the scene asks for. */
static rc_status count_cells(const rc_scene_t *s, const lbm_params_t *lp, double vcell,
                             double radius, int stencil, lbm_placement_t *info) {
  const double vbox = (double)lp->nx * lp->ny * lp->nz;
  const char *keys[3] = {"count", "volume_fraction", "volume_fraction_effective"};
  for (int a = 0; a < 3; a++)
    for (int b = a + 1; b < 3; b++) RC_TRY(rc_scene_exclusive(s, "cells", keys[a], keys[b]));
  info->ncell = 1;
  info->ibm_factor = NAN;
  if (rc_scene_is_given(s, "cells", "ibm_volume_factor") &&
      !rc_scene_has(s, "cells", "volume_fraction_effective"))
    return rc_scene_key_error(s, "cells", "ibm_volume_factor",
                              "only used with volume_fraction_effective");
  if (rc_scene_has(s, "cells", "count")) {
    long v;
    RC_TRY(rc_scene_get_int(s, "cells", "count", &v));
    info->ncell = (int)v;
  } else if (rc_scene_has(s, "cells", "volume_fraction") ||
             rc_scene_has(s, "cells", "volume_fraction_effective")) {
    const int eff = rc_scene_has(s, "cells", "volume_fraction_effective");
    const char *key = keys[eff ? 2 : 1];
    double phi;
    RC_TRY(rc_scene_get_real(s, "cells", key, &phi));
    if (eff) {
      if (rc_scene_has(s, "cells", "ibm_volume_factor"))
        RC_TRY(rc_scene_get_real(s, "cells", "ibm_volume_factor", &info->ibm_factor));
      else
        RC_TRY(table_factor(s, radius, stencil, &info->ibm_factor));
      phi /= info->ibm_factor;
    }
    /* checked before the conversion: a small cell in a big box asks for
     * more cells than an int holds (radius 0.001 in 64^3 at phi 0.5 gave
     * "cannot allocate 129772991 cells", exit 1, for a typo) */
    const double want = phi * vbox / vcell;
    if (!(want <= 1e6))
      return rc_scene_key_error(s, "cells", key,
                                "asks for %.3g cells of volume %.3g; allowed: at most 1e6 cells "
                                "(the range of count)",
                                want, vcell);
    info->ncell = (int)lround(want);
    if (info->ncell < 1)
      return rc_scene_key_error(s, "cells", key, "gives no cell in this box (one cell is phi = %.3g)",
                                vcell / vbox * (eff ? info->ibm_factor : 1));
  }
  info->phi_bare = info->ncell * vcell / vbox;
  return RC_OK;
}

/* center and lattice: copies of the shape rotated by axis and tilt. */
static rc_status place_regular(const rc_scene_t *s, const lbm_params_t *lp,
                               const mem_mesh_t *mesh, const char *placement, int ncell,
                               double *x) {
  const char *axis = "z";
  double tilt = 0, R[9];
  RC_TRY(rc_scene_get_string(s, "cells", "axis", &axis));
  RC_TRY(rc_scene_get_real(s, "cells", "tilt", &tilt));
  orientation(axis, tilt, R);
  const int nper = mem_mesh_nnodes(mesh);
  const double *ref = mem_mesh_reference_positions(mesh);
  double *shape = malloc(sizeof(double) * 3 * (size_t)nper);
  double *centres = malloc(sizeof(double) * 3 * (size_t)ncell);
  if (!shape || !centres) {
    free(shape);
    free(centres);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  double half[3] = {0, 0, 0}, mean[3] = {0, 0, 0};
  for (int i = 0; i < nper; i++)
    for (int a = 0; a < 3; a++) mean[a] += ref[3 * i + a] / nper;
  for (int i = 0; i < nper; i++)
    for (int a = 0; a < 3; a++) {
      double y = 0;
      for (int b = 0; b < 3; b++) y += R[3 * a + b] * (ref[3 * i + b] - mean[b]);
      shape[3 * i + a] = y;
      half[a] = fmax(half[a], fabs(y));
    }
  /* the node-wall repulsion's range: a cell placed closer would start
   * with a kick (the stencil itself may reach the wall: its weights
   * beyond it are dropped) */
  const double wallgap = 1.0;
  const double zlo = lp->walls ? -0.5 + wallgap : -0.5,
               zhi = lp->walls ? lp->nz - 0.5 - wallgap : lp->nz - 0.5;
  const double L[3] = {lp->nx, lp->ny, zhi - zlo};
  rc_status st = RC_OK;
  if (!strcmp(placement, "center")) {
    const char *keys[3] = {"center_x", "center_y", "center_z"};
    const double def[3] = {0.5 * (lp->nx - 1), 0.5 * (lp->ny - 1), 0.5 * (lp->nz - 1)};
    if (ncell != 1)
      st = rc_scene_key_error(s, "cells", "placement",
                              "center places one cell, the scene asks for %d; use lattice", ncell);
    for (int a = 0; st == RC_OK && a < 3; a++) {
      centres[a] = def[a];
      if (rc_scene_has(s, "cells", keys[a])) st = rc_scene_get_real(s, "cells", keys[a], &centres[a]);
    }
    if (st == RC_OK && lp->walls && (centres[2] - half[2] < zlo || centres[2] + half[2] > zhi))
      st = rc_scene_key_error(s, "cells", "center_z",
                              "the cell (half height %.3g) would come within %.3g l.u. of a "
                              "wall; allowed: %.3g .. %.3g",
                              half[2], wallgap, zlo + half[2], zhi - half[2]);
    for (int a = 0; st == RC_OK && a < 2; a++)
      if (2 * half[a] + 1 > L[a])
        st = rc_error(RC_EINPUT, "%s: the cell (extent %.3g) does not fit the box along %c (%g)",
                      rc_scene_source(s), 2 * half[a], "xy"[a], L[a]);
  } else {
    /* slots at least the cell's extent plus the repulsion cutoff */
    int nc[3];
    for (int a = 0; a < 3; a++) nc[a] = (int)floor(L[a] / (2 * half[a] + 1.0));
    const long slots = (long)nc[0] * nc[1] * nc[2];
    if (slots < ncell)
      st = rc_error(RC_EINPUT,
                    "%s: [cells] asks for %d cells but a lattice of %dx%dx%d slots fits the box "
                    "(cell extent %.3g x %.3g x %.3g); allowed: count <= %ld, a larger box, or "
                    "placement = random",
                    rc_scene_source(s), ncell, nc[0], nc[1], nc[2], 2 * half[0], 2 * half[1],
                    2 * half[2], slots);
    /* spread the cells over the slots: every (slots/ncell)-th slot */
    for (int k = 0; st == RC_OK && k < ncell; k++) {
      const long slot = (long)((double)k * slots / ncell);
      const int i = (int)(slot % nc[0]), j = (int)((slot / nc[0]) % nc[1]),
                l = (int)(slot / ((long)nc[0] * nc[1]));
      centres[3 * k] = (i + 0.5) * L[0] / nc[0] - 0.5;
      centres[3 * k + 1] = (j + 0.5) * L[1] / nc[1] - 0.5;
      centres[3 * k + 2] = zlo + (l + 0.5) * L[2] / nc[2];
    }
  }
  for (int k = 0; st == RC_OK && k < ncell; k++)
    for (int i = 0; i < nper; i++)
      for (int a = 0; a < 3; a++) x[3 * ((size_t)k * nper + i) + a] = centres[3 * k + a] + shape[3 * i + a];
  free(shape);
  free(centres);
  return st;
}

/* The packer's parameters for the lattice's box: x, y periodic, walls at
 * z = -1/2 and nz - 1/2 (or z periodic). */
static mem_pack_params_t pack_box(const lbm_params_t *lp) {
  mem_pack_params_t p = mem_pack_params_default();
  p.box[0] = lp->nx;
  p.box[1] = lp->ny;
  p.box[2] = lp->nz;
  p.walls = lp->walls;
  p.z_lo = -0.5;
  p.z_hi = lp->nz - 0.5;
  return p;
}

static rc_status place_random(const rc_scene_t *s, const lbm_params_t *lp, const mem_mesh_t *mesh,
                              const mem_moduli_t *k, double *x, lbm_placement_t *info) {
  mem_pack_params_t p = pack_box(lp);
  p.ncell = info->ncell;
  long v;
  RC_TRY(rc_scene_get_int(s, "cells", "seed", &v));
  p.seed = (unsigned long)v;
  RC_TRY(rc_scene_get_real(s, "cells", "pack_scale", &p.s0));
  RC_TRY(rc_scene_get_int(s, "cells", "pack_stages", &v));
  p.stages = (int)v;
  RC_TRY(rc_scene_get_int(s, "cells", "pack_iterations", &v));
  p.stage_iter = (int)v;
  RC_TRY(rc_scene_get_int(s, "cells", "pack_polish", &v));
  p.polish_iter = (int)v;
  RC_TRY(rc_scene_get_real(s, "cells", "pack_kappa", &p.pack_kappa));
  RC_TRY(rc_scene_get_real(s, "cells", "pack_cutoff", &p.pack_cutoff));
  RC_TRY(rc_scene_get_real(s, "cells", "pack_face_range", &p.face_range));
  double kw;
  RC_TRY(rc_scene_get_real(s, "cells", "kappa_wall", &kw));
  p.kappa_wall = fmax(kw, p.pack_kappa);
  /* only the cells' shapes leave the packer, so its moduli may be stiffer
   * than the run's: the shear and bending stiffness keep a squeezed
   * membrane from creasing (packing.md sec. 5).  The volume modulus too:
   * the contact pressure that stiffer shapes need squashes the volume
   * otherwise (kappa_s, kappa_b x 10 alone: r = 6 at phi_bare 0.696 ended
   * 1.08 % below it, docs/dense.md); a global penalty, it costs FIRE no
   * stability.  Not the local dilation and area moduli: x 10 on them made
   * stages stall and a membrane fold in the same packing. */
  RC_TRY(rc_scene_get_real(s, "cells", "pack_stiffen", &info->pack_stiffen));
  mem_moduli_t kp = *k;
  kp.kappa_s *= info->pack_stiffen;
  kp.kappa_b *= info->pack_stiffen;
  kp.kappa_v *= info->pack_stiffen;
  info->packed = 1;
  rc_status st = mem_pack_run(&p, mesh, &kp, x, &info->pack);
  if (st != RC_OK) return rc_error(st, "%s: %s", rc_scene_source(s), rc_last_error());
  return RC_OK;
}

/* 52-bit FNV-1a hash of a mesh's faces (exact in a double attribute). */
static double faces_hash(const mem_mesh_t *mesh) {
  const int *tri = mem_mesh_triangles(mesh);
  unsigned long long h = 1469598103934665603ULL;
  for (long i = 0; i < 3L * mem_mesh_nfaces(mesh); i++) {
    h ^= (unsigned long long)(unsigned)tri[i];
    h *= 1099511628211ULL;
  }
  return (double)(h & ((1ULL << 52) - 1));
}

static rc_status file_attr(rc_h5_t *h, const char *path, const char *name, double *v) {
  rc_status st = rc_h5_read_attr_double(h, "/cells", name, v);
  if (st != RC_OK) return rc_error(RC_EINPUT, "%s: not a packing (no attribute %s)", path, name);
  return RC_OK;
}

/* A string attribute of the file's root into buf ("" if absent). */
static void root_attr(rc_h5_t *h, const char *name, char *buf, size_t n) {
  char *v = NULL;
  buf[0] = '\0';
  if (rc_h5_has(h, "/", name) && rc_h5_read_attr_string(h, "/", name, &v) == RC_OK)
    snprintf(buf, n, "%s", v);
  free(v);
}

static rc_status place_file(const rc_scene_t *s, const lbm_params_t *lp, const mem_mesh_t *mesh,
                            double **x, lbm_placement_t *info) {
  const char *path;
  if (!rc_scene_has(s, "cells", "file"))
    return rc_scene_key_error(s, "cells", "placement", "file needs [cells] file = DIR/packing.h5");
  RC_TRY(rc_scene_get_string(s, "cells", "file", &path));
  snprintf(info->file, sizeof info->file, "%s", path);
  rc_h5_t *h = NULL;
  if (rc_h5_open_read(path, &h) != RC_OK)
    return rc_scene_key_error(s, "cells", "file", "cannot be read as HDF5 (%s)", rc_last_error());
  double ncell = 0, nper = 0, nx = 0, ny = 0, nz = 0, walls = 0, hash = 0;
  rc_status st = RC_OK;
  if (rc_h5_has(h, "/", "checkpoint_format"))
    st = rc_error(RC_EINPUT, "%s is a checkpoint, not a packing: continue its run with "
                  "--restart %s", path, path);
  if (st == RC_OK) st = file_attr(h, path, "ncell", &ncell);
  if (st == RC_OK) st = file_attr(h, path, "nper", &nper);
  if (st == RC_OK) st = file_attr(h, path, "nx", &nx);
  if (st == RC_OK) st = file_attr(h, path, "ny", &ny);
  if (st == RC_OK) st = file_attr(h, path, "nz", &nz);
  if (st == RC_OK) st = file_attr(h, path, "walls", &walls);
  if (st == RC_OK) st = file_attr(h, path, "template_hash", &hash);
  if (st == RC_OK && (nx != lp->nx || ny != lp->ny || nz != lp->nz || (int)walls != lp->walls))
    st = rc_error(RC_EINPUT, "%s: packed for a %gx%gx%g box %s walls, the scene has %dx%dx%d %s",
                  path, nx, ny, nz, walls ? "with" : "without", lp->nx, lp->ny, lp->nz,
                  lp->walls ? "with walls" : "without walls");
  if (st == RC_OK && ((int)nper != mem_mesh_nnodes(mesh) || hash != faces_hash(mesh)))
    st = rc_error(RC_EINPUT, "%s: its cells have %g nodes on another mesh; the scene's [capsule] "
                  "mesh has %d nodes", path, nper, mem_mesh_nnodes(mesh));
  if (st == RC_OK && !(ncell >= 1 && ncell <= 1e6))
    st = rc_error(RC_EINPUT, "%s: bad cell count %g", path, ncell);
  if (st == RC_OK && (rc_scene_is_given(s, "cells", "count") ||
                      rc_scene_is_given(s, "cells", "volume_fraction") ||
                      rc_scene_is_given(s, "cells", "volume_fraction_effective")) &&
      (int)ncell != info->ncell)
    st = rc_error(RC_EINPUT, "%s holds %g cells, the scene asks for %d; remove the count from the "
                  "scene or pack again", path, ncell, info->ncell);
  size_t n = 0;
  if (st == RC_OK) st = rc_h5_size(h, "/cells/positions", &n);
  if (st == RC_OK && n != 3 * (size_t)ncell * (size_t)nper)
    st = rc_error(RC_EINPUT, "%s: /cells/positions has %zu values, %g cells of %g nodes need %zu",
                  path, n, ncell, nper, 3 * (size_t)ncell * (size_t)nper);
  if (st == RC_OK) {
    free(*x);
    *x = malloc(sizeof(double) * n);
    if (!*x) st = rc_error(RC_ENOMEM, "out of memory");
  }
  if (st == RC_OK) st = rc_h5_read_double(h, "/cells/positions", *x, n);
  /* where the packing came from, for the run's summary: a row of a
   * campaign names its packing by the command and commit that remake it
   * and the CRC that checks the remade one */
  if (st == RC_OK) {
    root_attr(h, "commit", info->file_commit, sizeof info->file_commit);
    root_attr(h, "command", info->file_command, sizeof info->file_command);
    info->file_crc32 = rc_crc32(*x, sizeof(double) * n);
  }
  rc_h5_close(h);
  for (size_t i = 0; st == RC_OK && i < n; i++)
    if (!isfinite((*x)[i]))
      st = rc_error(RC_EINPUT, "%s: cell %zu node %zu has a non-finite coordinate", path,
                    i / 3 / (size_t)nper, (i / 3) % (size_t)nper);
  if (st != RC_OK) return st;
  info->ncell = (int)ncell;
  info->phi_bare = ncell * mem_mesh_volume0(mesh) / ((double)lp->nx * lp->ny * lp->nz);
  /* a packing from elsewhere is trusted no more than a fresh one */
  mem_pack_params_t pb = pack_box(lp);
  pb.wall_gap = 1e-9; /* only nodes past a wall: the run's own guards judge the rest */
  const mem_intersect_params_t ip = mem_pack_intersect_params(&pb);
  int *off = malloc(sizeof(int) * ((size_t)ncell + 1));
  if (!off) return rc_error(RC_ENOMEM, "out of memory");
  for (int c = 0; c <= info->ncell; c++) off[c] = c * (int)nper;
  mem_intersect_report_t q;
  st = mem_intersect_cells(&ip, info->ncell, off, *x, mem_mesh_nfaces(mesh),
                           mem_mesh_triangles(mesh), &q);
  free(off);
  info->file_min_gap = q.min_gap;
  if (st == RC_OK && (q.intersections > 0 || q.wall_violations > 0))
    st = rc_error(RC_EINPUT, "%s: the packing has %ld intersecting triangle pairs and %ld nodes "
                  "past a wall", path, q.intersections, q.wall_violations);
  return st;
}

rc_status lbm_placement_run(const rc_scene_t *s, const lbm_params_t *lp, const mem_mesh_t *mesh,
                            const mem_moduli_t *k, double radius, int stencil, double **x,
                            lbm_placement_t *info) {
  memset(info, 0, sizeof *info);
  *x = NULL;
  const char *placement;
  RC_TRY(rc_scene_get_string(s, "cells", "placement", &placement));
  RC_TRY(count_cells(s, lp, mem_mesh_volume0(mesh), radius, stencil, info));
  const int given_regular = rc_scene_is_given(s, "cells", "axis") || rc_scene_is_given(s, "cells", "tilt");
  const int random = !strcmp(placement, "random"), file = !strcmp(placement, "file");
  if ((random || file) && given_regular)
    return rc_scene_key_error(s, "cells", rc_scene_is_given(s, "cells", "axis") ? "axis" : "tilt",
                              "only used by placement = center or lattice (random and file "
                              "placements orient every cell on their own)");
  if (file) return place_file(s, lp, mesh, x, info);
  *x = malloc(sizeof(double) * 3 * (size_t)info->ncell * (size_t)mem_mesh_nnodes(mesh));
  if (!*x) return rc_error(RC_ENOMEM, "cells: cannot allocate %d cells", info->ncell);
  rc_status st = random ? place_random(s, lp, mesh, k, *x, info)
                        : place_regular(s, lp, mesh, placement, info->ncell, *x);
  if (st != RC_OK) {
    free(*x);
    *x = NULL;
  }
  return st;
}

rc_status lbm_placement_write(const char *dir, const rc_scene_t *s, const char *command_line,
                              const lbm_params_t *lp, const mem_mesh_t *mesh, int ncell,
                              const double *x) {
  char h5[2100], xmf[2100];
  RC_TRY(rc_mkdir_p(dir));
  RC_TRY(rc_path_join(h5, sizeof h5, dir, "packing.h5"));
  RC_TRY(rc_path_join(xmf, sizeof xmf, dir, "packing.xmf"));
  const int nper = mem_mesh_nnodes(mesh), nface = mem_mesh_nfaces(mesh);
  const int *tri = mem_mesh_triangles(mesh);
  int *all = malloc(sizeof(int) * 3 * (size_t)nface * (size_t)ncell);
  if (!all) return rc_error(RC_ENOMEM, "out of memory");
  for (int c = 0; c < ncell; c++)
    for (int j = 0; j < 3 * nface; j++) all[3 * (size_t)nface * c + j] = tri[j] + c * nper;
  rc_h5_t *h = NULL;
  rc_status st = rc_h5_create(h5, &h);
  if (st == RC_OK) st = rc_provenance_h5(h, s, command_line);
  if (st == RC_OK) st = rc_h5_group(h, "/cells");
  const size_t pd[2] = {(size_t)ncell * (size_t)nper, 3}, td[2] = {(size_t)ncell * (size_t)nface, 3};
  if (st == RC_OK) st = rc_h5_write_double(h, "/cells/positions", 2, pd, x, 1);
  if (st == RC_OK) st = rc_h5_write_int(h, "/cells/triangles", 2, td, all);
  const char *names[7] = {"ncell", "nper", "nx", "ny", "nz", "walls", "template_hash"};
  const double vals[7] = {ncell, nper, lp->nx, lp->ny, lp->nz, lp->walls, faces_hash(mesh)};
  for (int i = 0; st == RC_OK && i < 7; i++) st = rc_h5_attr_double(h, "/cells", names[i], vals[i]);
  free(all);
  if (st == RC_OK) st = rc_h5_commit(h);
  else rc_h5_abort(h);
  if (st != RC_OK) return st;
  char *doc = malloc(4096);
  if (!doc) return rc_error(RC_ENOMEM, "out of memory");
  snprintf(doc, 4096,
           "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
           "<Grid Name=\"packing\" GridType=\"Uniform\">\n"
           "<Topology TopologyType=\"Triangle\" NumberOfElements=\"%zu\">\n"
           "<DataItem Dimensions=\"%zu 3\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">"
           "packing.h5:/cells/triangles</DataItem>\n</Topology>\n<Geometry GeometryType=\"XYZ\">\n"
           "<DataItem Dimensions=\"%zu 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
           "packing.h5:/cells/positions</DataItem>\n</Geometry>\n</Grid>\n</Domain>\n</Xdmf>\n",
           td[0], td[0], pd[0]);
  st = rc_file_write_atomic(xmf, doc);
  free(doc);
  return st;
}

rc_status lbm_placement_stats_json(const lbm_placement_t *info, const lbm_params_t *lp,
                                   const mem_mesh_t *mesh, double radius, const double *x,
                                   cJSON *obj) {
  const int n = info->ncell, nper = mem_mesh_nnodes(mesh), nface = mem_mesh_nfaces(mesh);
  const mem_pack_report_t *r = &info->pack;
  const double box[3] = {lp->nx, lp->ny, lp->nz};
  cJSON_AddNumberToObject(obj, "cells", n);
  cJSON_AddNumberToObject(obj, "nodes_per_cell", nper);
  cJSON_AddNumberToObject(obj, "phi_bare", r->phi_bare);
  rc_json_number_or_null(obj, "ibm_volume_factor", info->ibm_factor);
  rc_json_number_or_null(obj, "phi_eff", r->phi_bare * info->ibm_factor);
  cJSON_AddNumberToObject(obj, "intersections", (double)r->isect.intersections);
  rc_json_number_or_null(obj, "min_gap", r->isect.min_gap);
  rc_json_number_or_null(obj, "min_wall_gap", r->isect.min_wall_gap);
  cJSON_AddNumberToObject(obj, "volume_error_max", r->vol_err_max);
  cJSON_AddNumberToObject(obj, "area_error_max", r->area_err_max);
  cJSON_AddNumberToObject(obj, "max_force", r->max_force);
  cJSON_AddNumberToObject(obj, "iterations", (double)r->iterations);
  cJSON_AddNumberToObject(obj, "stages", r->stages_done);
  cJSON_AddNumberToObject(obj, "refinements", r->refinements);
  cJSON_AddNumberToObject(obj, "fold_undos", r->fold_undos);
  cJSON_AddNumberToObject(obj, "moduli_factor", info->pack_stiffen);
  cJSON_AddNumberToObject(obj, "polish_undos", r->polish_undos);
  cJSON_AddNumberToObject(obj, "wall_seconds", r->seconds);
  cJSON_AddNumberToObject(obj, "seconds_seed", r->seconds_seed);
  cJSON_AddNumberToObject(obj, "seconds_grow", r->seconds_grow);
  cJSON_AddNumberToObject(obj, "seconds_polish", r->seconds_polish);
  cJSON_AddNumberToObject(obj, "seconds_check", r->seconds_check);
  cJSON_AddNumberToObject(obj, "seconds_faces", r->seconds_faces);
  cJSON_AddNumberToObject(obj, "face_list_builds", r->face_rebuilds);
  /* phi(z) in slabs of r/2 over the gap (whole slabs; the last may be thinner) */
  const double dz = 0.5 * radius;
  const int nslab = (int)ceil(lp->nz / dz);
  double *phi = malloc(sizeof(double) * (size_t)nslab);
  if (!phi) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = mem_pack_phi_profile(n, nper, x, nface, mem_mesh_triangles(mesh), box, -0.5, dz,
                                      nslab, phi);
  cJSON *prof = st == RC_OK ? cJSON_AddObjectToObject(obj, "phi_z") : NULL;
  if (prof) {
    cJSON_AddNumberToObject(prof, "slab_width", dz);
    cJSON *zc = cJSON_AddArrayToObject(prof, "z_center"), *pv = cJSON_AddArrayToObject(prof, "phi_bare");
    for (int i = 0; i < nslab; i++) {
      const double z0 = -0.5 + i * dz, z1 = fmin(z0 + dz, lp->nz - 0.5);
      /* the last slab is cut by the wall: scale to its true width */
      cJSON_AddItemToArray(zc, cJSON_CreateNumber(0.5 * (z0 + z1)));
      cJSON_AddItemToArray(pv, cJSON_CreateNumber(phi[i] * dz / (z1 - z0)));
    }
  }
  free(phi);
  double S[3];
  if (st == RC_OK) st = mem_pack_order(n, nper, x, nface, mem_mesh_triangles(mesh), S);
  if (st == RC_OK) {
    cJSON *o = cJSON_AddObjectToObject(obj, "orientation_order");
    cJSON_AddNumberToObject(o, "S_x", S[0]);
    cJSON_AddNumberToObject(o, "S_y", S[1]);
    cJSON_AddNumberToObject(o, "S_z", S[2]);
    cJSON_AddStringToObject(o, "definition",
                            "<P2(n.e)> over cells, n the axis of the largest moment of inertia "
                            "(an RBC's symmetry axis); 0 random, 1 all along e");
  }
  return st;
}
