#include "lbm_snapshot.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_output.h"
#include "rc_par.h"
#include "rc_provenance.h"
#include "rc_scene_diff.h"

/* Bumped whenever what a checkpoint holds, or what it means, changes: a
 * checkpoint of another format is refused rather than read wrong. */
enum { CHECKPOINT_FORMAT = 2 };

/* Where the ranks write their sites: rank 0's temporary file (its name
 * carries rank 0's process id) and the reserved datasets' first bytes. */
typedef struct {
  long long off[2];
  char tmp[4200];
} where_t;

/* Collective: every rank gets rank 0's. */
static rc_status where_from_root(where_t *w) {
  return rc_par_agree(rc_par_bcast(w, sizeof *w, 0));
}

static void snapshot_path(char *buf, size_t n, const lbm_t *lb, const char *field) {
  snprintf(buf, n, "/snapshots/%010ld/%s", lbm_time(lb), field);
}

/* A decomposed lattice: rank 0 reserves the two datasets in run.h5 (which
 * stays open) and every rank writes its own sites into them, so no rank
 * holds a whole field (the paper's box: 11.7 M sites, 187 MB a snapshot).
 * Uncompressed: each rank's block has to land at a known address. */
static rc_status snapshot_blocks(const lbm_t *lb, rc_h5_t *h, int velocity, int density) {
  const lbm_params_t *p = lbm_params(lb);
  const size_t dims[4] = {(size_t)p->nz, (size_t)p->ny, (size_t)p->nx, 3};
  where_t at = {{-1, -1}, ""}; /* velocity, density; -1: not asked */
  char path[128];
  rc_status st = RC_OK;
  if (velocity) {
    snapshot_path(path, sizeof path, lb, "velocity");
    st = rc_h5_reserve_float(h, path, 4, dims, &at.off[0]);
  }
  if (st == RC_OK && density) {
    snapshot_path(path, sizeof path, lb, "density");
    st = rc_h5_reserve_float(h, path, 3, dims, &at.off[1]);
  }
  rc_h5_tmp_name(h, at.tmp, sizeof at.tmp);
  st = rc_par_agree(st);
  if (st == RC_OK) st = where_from_root(&at);
  if (st == RC_OK) st = lbm_moments_file(lb, at.tmp, at.off[0], at.off[1]);
  return st;
}

rc_status lbm_snapshot_write(const lbm_t *lb, rc_h5_t *h, int velocity,
                             int density) {
  int grid[3];
  if (lbm_distributed(lb, grid)) return snapshot_blocks(lb, h, velocity, density);
  const lbm_params_t *p = lbm_params(lb);
  const long n = lbm_nodes(lb);
  double *rho = malloc(sizeof(double) * (size_t)n);
  double *u = malloc(sizeof(double) * 3 * (size_t)n);
  float *buf = malloc(sizeof(float) * 3 * (size_t)n);
  rc_status st = rho && u && buf ? RC_OK : rc_error(RC_ENOMEM, "snapshot: out of memory");
  if (st == RC_OK) lbm_moments(lb, rho, u);
  char path[128];
  const size_t dims[4] = {(size_t)p->nz, (size_t)p->ny, (size_t)p->nx, 3};
  if (st == RC_OK && velocity) {
    for (long k = 0; k < 3 * n; k++) buf[k] = (float)u[k];
    snapshot_path(path, sizeof path, lb, "velocity");
    st = rc_h5_write_float(h, path, 4, dims, buf, 1);
  }
  if (st == RC_OK && density) {
    for (long k = 0; k < n; k++) buf[k] = (float)rho[k];
    snapshot_path(path, sizeof path, lb, "density");
    st = rc_h5_write_float(h, path, 3, dims, buf, 1);
  }
  free(rho);
  free(u);
  free(buf);
  return st;
}

rc_status lbm_snapshot_xdmf(const lbm_t *lb, const char *xmf_path,
                            const char *h5_name, const long *steps, int n,
                            int velocity, int density) {
  const lbm_params_t *p = lbm_params(lb);
  size_t cap = 1024 + (size_t)n * 1024, len = 0;
  char *x = malloc(cap);
  if (!x) return rc_error(RC_ENOMEM, "out of memory");
#define OUT(...) len += (size_t)snprintf(x + len, cap - len, __VA_ARGS__)
  OUT("<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      "<Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (int i = 0; i < n; i++) {
    /* Cell-centred data on a mesh of nodes at the cell corners: lattice
     * node (x, y, z) is the centre of cell [x - 1/2, x + 1/2]. */
    OUT("<Grid Name=\"step%ld\" GridType=\"Uniform\">\n<Time Value=\"%ld\"/>\n"
        "<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"%d %d %d\"/>\n"
        "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
        "<DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">-0.5 -0.5 -0.5</DataItem>\n"
        "<DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">1 1 1</DataItem>\n"
        "</Geometry>\n",
        steps[i], steps[i], p->nz + 1, p->ny + 1, p->nx + 1);
    if (velocity)
      OUT("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\">\n"
          "<DataItem Dimensions=\"%d %d %d 3\" NumberType=\"Float\" Precision=\"4\" "
          "Format=\"HDF\">%s:/snapshots/%010ld/velocity</DataItem>\n</Attribute>\n",
          p->nz, p->ny, p->nx, h5_name, steps[i]);
    if (density)
      OUT("<Attribute Name=\"density\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
          "<DataItem Dimensions=\"%d %d %d\" NumberType=\"Float\" Precision=\"4\" "
          "Format=\"HDF\">%s:/snapshots/%010ld/density</DataItem>\n</Attribute>\n",
          p->nz, p->ny, p->nx, h5_name, steps[i]);
    OUT("</Grid>\n");
  }
  OUT("</Grid>\n</Domain>\n</Xdmf>\n");
#undef OUT
  rc_status st = rc_file_write_atomic(xmf_path, x);
  free(x);
  return st;
}

/* The parameters that define the lattice state; a restart must match. */
static void identity(const lbm_t *lb, double v[9]) {
  const lbm_params_t *p = lbm_params(lb);
  const double w[9] = {p->nx, p->ny, p->nz, p->tau, p->collision,
                       p->collision == LBM_TRT ? p->magic : 0, p->walls,
                       p->wall_velocity, p->force[0]};
  for (int i = 0; i < 9; i++) v[i] = w[i];
}
static const char *identity_names[9] = {"[box] nx", "[box] ny", "[box] nz", "[fluid] tau",
                                        "[fluid] collision", "[fluid] magic", "[walls]",
                                        "[walls] velocity", "[fluid] body_force_x"};

rc_status lbm_checkpoint_write(const lbm_t *lb, const char *path,
                               const rc_scene_t *s, const rc_series_t *ts,
                               const lbm_cells_t *cells, const lbm_bulk_t *bulk,
                               double mass0) {
  const long n = lbm_nodes(lb);
  /* Rank 0 writes the file with the populations' dataset reserved; then
   * every rank writes its own sites into it (MPI-IO under mpirun), and
   * rank 0 seals it.  No rank ever holds the whole lattice. */
  rc_h5_t *h = NULL;
  where_t at = {{-1, -1}, ""}; /* the populations */
  rc_status st = rc_h5_create(path, &h);
  const int created = st == RC_OK;
  if (st == RC_OK) st = rc_provenance_h5(h, s, NULL);
  if (st == RC_OK) st = rc_h5_attr_long(h, "/", "checkpoint_format", CHECKPOINT_FORMAT);
  if (st == RC_OK) st = rc_h5_attr_double(h, "/", "step", (double)lbm_time(lb));
  if (st == RC_OK) st = rc_h5_attr_double(h, "/", "mass_initial", mass0);
  double id[9];
  identity(lb, id);
  const size_t nid = 9;
  if (st == RC_OK) st = rc_h5_write_double(h, "/lattice/identity", 1, &nid, id, 0);
  const size_t dims[2] = {19, (size_t)n};
  if (st == RC_OK) st = rc_h5_reserve_double(h, "/lattice/populations", 2, dims, &at.off[0]);
  if (st == RC_OK && ts->n > 0) st = rc_series_write_h5(ts, h, "/timeseries");
  if (st == RC_OK && cells) st = lbm_cells_state_write(cells, h);
  if (st == RC_OK && bulk) st = lbm_bulk_state_write(bulk, h);
  if (st != RC_OK)
    rc_h5_abort(h); /* NULL-safe; removes the temporary file */
  else
    st = rc_h5_close_unsealed(h, at.tmp, sizeof at.tmp); /* frees h */
  st = rc_par_agree(st);
  if (st == RC_OK) st = where_from_root(&at);
  if (st == RC_OK) st = lbm_state_write_file(lb, at.tmp, at.off[0]);
  if (st == RC_OK) st = rc_h5_seal_commit_all(path, at.tmp);
  else if (created) rc_h5_remove_unsealed(path); /* a failed file never reaches its name */
  return st;
}

/* What a file given to --restart is, when it is not a checkpoint. */
static rc_status not_a_checkpoint(rc_h5_t *h, const char *path) {
  if (rc_h5_has(h, "/cells", "ncell"))
    return rc_error(RC_EINPUT, "%s is a packing (rheocap pack), not a checkpoint: start from it "
                    "with [cells] placement = file, file = %s", path, path);
  if (rc_h5_has(h, "/timeseries", NULL) || rc_h5_has(h, "/profile", NULL))
    return rc_error(RC_EINPUT, "%s is the output of a run (run.h5), not a checkpoint: restart "
                    "from the checkpoint.h5 beside it ([output] checkpoint_every)", path);
  return rc_error(RC_EINPUT, "%s is not a rheocap checkpoint (no checkpoint_format)", path);
}

/* The checkpoint's format and scene against this binary's and the run's. */
static rc_status check_origin(rc_h5_t *h, const char *path, const rc_scene_t *s,
                              lbm_checkpoint_info_t *info) {
  if (!rc_h5_has(h, "/", "checkpoint_format")) return not_a_checkpoint(h, path);
  double format = 0;
  char *commit = NULL, *was = NULL;
  rc_status st = rc_h5_read_attr_double(h, "/", "checkpoint_format", &format);
  if (st == RC_OK && rc_h5_read_attr_string(h, "/", "commit", &commit) != RC_OK) commit = NULL;
  if (st == RC_OK && format != CHECKPOINT_FORMAT)
    st = rc_error(RC_EINPUT, "%s: checkpoint format %g (rheocap %s), this rheocap reads format "
                  "%d: continue it with the binary that wrote it", path, format,
                  commit ? commit : "?", CHECKPOINT_FORMAT);
  if (st == RC_OK) st = rc_h5_read_attr_string(h, "/", "scene", &was);
  char *now = st == RC_OK ? rc_scene_resolved_ini(s) : NULL;
  if (st == RC_OK && !now) st = rc_error(RC_ENOMEM, "out of memory");
  /* [run] may ask for more steps, [output] for other files; everything
   * else defines the system the checkpoint holds */
  static const char *const free_sections[] = {"run", "output", NULL};
  char what[512];
  if (st == RC_OK && rc_scene_ini_differ(was, now, free_sections, what, sizeof what))
    st = rc_error(RC_EINPUT, "%s: written by another scene: %s; a restart continues the same "
                  "scene (only [run] and [output] may change)", path, what);
  if (info) snprintf(info->commit, sizeof info->commit, "%s", commit ? commit : "");
  free(commit);
  free(was);
  free(now);
  return st;
}

rc_status lbm_checkpoint_read(lbm_t *lb, const char *path, const rc_scene_t *s, rc_series_t *ts,
                              lbm_cells_t *cells, lbm_bulk_t *bulk, lbm_checkpoint_info_t *info) {
  rc_h5_t *h;
  RC_TRY(rc_h5_open_read_all(path, &h)); /* every rank: the seal checked in shares */
  double id[9], want[9], step = 0;
  rc_status st = RC_OK;
  /* the scene first: its message names the key the user changed; the
   * lattice parameters derived from it are checked again below */
  if (!rc_h5_has(h, "/lattice/identity", NULL)) st = not_a_checkpoint(h, path);
  if (st == RC_OK) st = check_origin(h, path, s, info);
  if (st == RC_OK) st = rc_h5_read_double(h, "/lattice/identity", id, 9);
  if (st == RC_OK) st = rc_h5_read_attr_double(h, "/", "step", &step);
  double mass0 = 0;
  if (st == RC_OK) st = rc_h5_read_attr_double(h, "/", "mass_initial", &mass0);
  if (info) info->mass0 = mass0;
  identity(lb, want);
  for (int i = 0; st == RC_OK && i < 9; i++)
    if (id[i] != want[i])
      st = rc_error(RC_EINPUT,
                    "%s: checkpoint was written with %s = %.17g, the scene has %.17g; "
                    "a restart needs the same box, fluid and walls",
                    path, identity_names[i], id[i], want[i]);
  if (info) info->step = (long)step;
  /* every rank reads its own sites from the file (MPI-IO under mpirun) */
  const long n = lbm_nodes(lb);
  size_t have = 0;
  long long offset = -1;
  if (st == RC_OK) st = rc_h5_size(h, "/lattice/populations", &have);
  if (st == RC_OK && have != 19 * (size_t)n)
    st = rc_error(RC_EINPUT, "%s: /lattice/populations holds %zu values, the lattice needs %zu",
                  path, have, 19 * (size_t)n);
  if (st == RC_OK) st = rc_h5_offset(h, "/lattice/populations", &offset);
  st = rc_par_agree(st);
  if (st == RC_OK) st = lbm_state_read_file(lb, path, offset, (long)step);
  size_t m = 0;
  if (st == RC_OK && rc_h5_size(h, "/timeseries/step", &m) == RC_OK && m > 0)
    st = rc_series_read_h5(ts, h, "/timeseries");
  else if (st == RC_OK)
    rc_error_clear(); /* a checkpoint without samples is fine */
  if (st == RC_OK && cells) st = lbm_cells_state_read(cells, h);
  if (st == RC_OK && bulk) st = lbm_bulk_state_read(bulk, h);
  rc_h5_close(h);
  /* the parts read their own datasets; name the file in what they say */
  if (st != RC_OK && !strstr(rc_last_error(), path))
    st = rc_error(st, "%s: %s", path, rc_last_error());
  return st;
}
