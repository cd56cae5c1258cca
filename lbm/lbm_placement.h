/* Where the cells of [cells] start, and how many there are.
 *
 *   placement = center   one cell at center_x/y/z
 *             = lattice  a regular grid of non-overlapping slots
 *             = random   a dense, overlap-free packing made without fluid
 *                        (membrane/mem_pack: seed, grow, polish, accept)
 *             = file     the nodes of a packing.h5 written by `rheocap pack`
 *
 * The count comes from count, volume_fraction (bare, N V_mesh / box) or
 * volume_fraction_effective (the paper's phi: bare x phi_eff/phi_bare of
 * the immersed boundary at the cell radius and stencil, read from
 * data/eta_in/ibm_volume_factor*.csv unless [cells] ibm_volume_factor is
 * given).  Nothing here builds or touches a lattice: `rheocap pack` uses
 * it with no fluid at all. */
#ifndef LBM_PLACEMENT_H
#define LBM_PLACEMENT_H

#include <cjson/cJSON.h>

#include "lbm.h"
#include "mem_forces.h"
#include "mem_mesh.h"
#include "mem_pack.h"
#include "rc_scene.h"

const rc_key_spec *lbm_placement_specs(int *n);

typedef struct {
  int ncell;
  double phi_bare;       /* N V_mesh / box volume (the request) */
  double ibm_factor;     /* phi_eff / phi_bare used (NAN when not needed) */
  int packed;            /* 1: placement = random ran the packer */
  double pack_stiffen;   /* ... with kappa_s, kappa_b, kappa_v multiplied by this */
  mem_pack_report_t pack;
  char file[1024];       /* placement = file: the packing read, */
  char file_commit[64];  /* ... the commit of the binary that wrote it ("" if not recorded), */
  char file_command[2048]; /* ... the command that made it, */
  unsigned long file_crc32; /* ... the CRC-32 of its positions (the same packing, the same value), */
  double file_min_gap;   /* ... and its smallest node-node gap */
} lbm_placement_t;

/* Count and nodes of the cells: *x (malloc'd, 3 ncell nnodes doubles,
 * caller frees) gets every cell's nodes; `stencil` is the IBM stencil
 * (2, 3, 4) that selects the phi_eff table. */
rc_status lbm_placement_run(const rc_scene_t *s, const lbm_params_t *lp, const mem_mesh_t *mesh,
                            const mem_moduli_t *k, double radius, int stencil, double **x,
                            lbm_placement_t *info);

/* DIR/packing.h5 (+ packing.xmf for ParaView): /cells/positions
 * (N nnodes x 3), /cells/triangles (global node indices), /cells/template
 * (the cell's own faces, to check a reader's mesh), attributes ncell,
 * nper, nx, ny, nz, walls, seed; provenance (scene, commit, command). */
rc_status lbm_placement_write(const char *dir, const rc_scene_t *s, const char *command_line,
                              const lbm_params_t *lp, const mem_mesh_t *mesh, int ncell,
                              const double *x);

/* The statistics of a packing into obj: N, phi_bare from the mesh
 * volumes, phi_eff, min gap, intersections, wall gap, phi(z) in slabs of
 * r/2, the orientation order S_x, S_y, S_z, and the packer's report. */
rc_status lbm_placement_stats_json(const lbm_placement_t *info, const lbm_params_t *lp,
                                   const mem_mesh_t *mesh, double radius, const double *x,
                                   cJSON *obj);

#endif
