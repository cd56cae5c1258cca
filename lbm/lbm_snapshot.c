#include "lbm_snapshot.h"

#include <stdio.h>
#include <stdlib.h>

#include "rc_output.h"
#include "rc_provenance.h"

rc_status lbm_snapshot_write(const lbm_t *lb, rc_h5_t *h, int velocity,
                             int density) {
  const lbm_params_t *p = lbm_params(lb);
  const long n = lbm_nodes(lb);
  double *rho = malloc(sizeof(double) * (size_t)n);
  double *u = malloc(sizeof(double) * 3 * (size_t)n);
  float *buf = malloc(sizeof(float) * 3 * (size_t)n);
  if (!rho || !u || !buf) {
    free(rho);
    free(u);
    free(buf);
    return rc_error(RC_ENOMEM, "snapshot: out of memory");
  }
  lbm_moments(lb, rho, u);
  char path[128];
  rc_status st = RC_OK;
  const size_t dims[4] = {(size_t)p->nz, (size_t)p->ny, (size_t)p->nx, 3};
  if (velocity) {
    for (long k = 0; k < 3 * n; k++) buf[k] = (float)u[k];
    snprintf(path, sizeof path, "/snapshots/%010ld/velocity", lbm_time(lb));
    st = rc_h5_write_float(h, path, 4, dims, buf, 1);
  }
  if (st == RC_OK && density) {
    for (long k = 0; k < n; k++) buf[k] = (float)rho[k];
    snprintf(path, sizeof path, "/snapshots/%010ld/density", lbm_time(lb));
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
                               const lbm_cells_t *cells, const lbm_bulk_t *bulk) {
  const long n = lbm_nodes(lb);
  double *buf = malloc(sizeof(double) * 19 * (size_t)n);
  if (!buf) return rc_error(RC_ENOMEM, "checkpoint: out of memory");
  rc_h5_t *h = NULL;
  rc_status st = lbm_state_get(lb, buf);
  if (st == RC_OK) st = rc_h5_create(path, &h);
  if (st == RC_OK) st = rc_provenance_h5(h, s, NULL);
  if (st == RC_OK) st = rc_h5_attr_double(h, "/", "step", (double)lbm_time(lb));
  double id[9];
  identity(lb, id);
  const size_t nid = 9;
  if (st == RC_OK) st = rc_h5_write_double(h, "/lattice/identity", 1, &nid, id, 0);
  const size_t dims[2] = {19, (size_t)n};
  if (st == RC_OK) st = rc_h5_write_double(h, "/lattice/populations", 2, dims, buf, 0);
  free(buf);
  if (st == RC_OK && ts->n > 0) st = rc_series_write_h5(ts, h, "/timeseries");
  if (st == RC_OK && cells) st = lbm_cells_state_write(cells, h);
  if (st == RC_OK && bulk) st = lbm_bulk_state_write(bulk, h);
  if (st != RC_OK) {
    rc_h5_abort(h);
    return st;
  }
  return rc_h5_commit(h);
}

rc_status lbm_checkpoint_read(lbm_t *lb, const char *path, rc_series_t *ts,
                              lbm_cells_t *cells, lbm_bulk_t *bulk) {
  rc_h5_t *h;
  RC_TRY(rc_h5_open_read(path, &h));
  double id[9], want[9], step = 0;
  rc_status st = rc_h5_read_double(h, "/lattice/identity", id, 9);
  if (st == RC_OK) st = rc_h5_read_attr_double(h, "/", "step", &step);
  identity(lb, want);
  for (int i = 0; st == RC_OK && i < 9; i++)
    if (id[i] != want[i])
      st = rc_error(RC_EINPUT,
                    "%s: checkpoint was written with %s = %.17g, the scene has %.17g; "
                    "a restart needs the same box, fluid and walls",
                    path, identity_names[i], id[i], want[i]);
  const long n = lbm_nodes(lb);
  double *buf = st == RC_OK ? malloc(sizeof(double) * 19 * (size_t)n) : NULL;
  if (st == RC_OK && !buf) st = rc_error(RC_ENOMEM, "out of memory");
  if (st == RC_OK) st = rc_h5_read_double(h, "/lattice/populations", buf, 19 * (size_t)n);
  if (st == RC_OK) st = lbm_state_set(lb, buf, (long)step);
  free(buf);
  size_t m = 0;
  if (st == RC_OK && rc_h5_size(h, "/timeseries/step", &m) == RC_OK && m > 0)
    st = rc_series_read_h5(ts, h, "/timeseries");
  else if (st == RC_OK)
    rc_error_clear(); /* a checkpoint without samples is fine */
  if (st == RC_OK && cells) st = lbm_cells_state_read(cells, h);
  if (st == RC_OK && bulk) st = lbm_bulk_state_read(bulk, h);
  rc_h5_close(h);
  return st;
}
