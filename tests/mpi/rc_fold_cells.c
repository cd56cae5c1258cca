/* rc_fold_cells IN/packing.h5 OUT_DIR CELL[,CELL...] EPS: writes OUT_DIR/packing.h5,
 * the packing IN with one node of each CELL moved across the opposite edge
 * of the cell's first triangle (to the edge's midpoint plus EPS times the
 * node's distance from it, on the far side): that triangle is inverted
 * while the packing stays free of intersections between cells, which is
 * all a run checks of a packing file.  For the `mpi` tests: the triangle
 * check (every [cells] check_every steps, over each rank's own cells) must
 * stop every rank count with the one-rank line, and no other input folds
 * a triangle before the fluid's or the shape's guards trip. */
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_h5.h"
#include "rc_output.h"

static const char *const attrs[] = {"ncell", "nper", "nx", "ny", "nz", "walls", "template_hash"};
enum { NATTR = sizeof attrs / sizeof attrs[0] };

/* The whole integer dataset `name` of a (sealed) packing: HDF5 skips the
 * seal's user block by itself. */
static int *read_ints(const char *path, const char *name, size_t n) {
  int *v = malloc(sizeof(int) * n);
  const hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = f < 0 ? -1 : H5Dopen2(f, name, H5P_DEFAULT);
  const herr_t e = d < 0 || !v ? -1 : H5Dread(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
  if (d >= 0) H5Dclose(d);
  if (f >= 0) H5Fclose(f);
  if (e < 0) {
    free(v);
    return NULL;
  }
  return v;
}

int main(int argc, char **argv) {
  if (argc != 5) {
    fprintf(stderr, "usage: rc_fold_cells IN/packing.h5 OUT_DIR CELL[,CELL...] EPS\n");
    return 2;
  }
  rc_h5_init();
  rc_h5_t *h = NULL;
  double a[NATTR];
  size_t n = 0;
  rc_status st = rc_h5_open_read(argv[1], &h);
  for (int i = 0; st == RC_OK && i < NATTR; i++) st = rc_h5_read_attr_double(h, "/cells", attrs[i], &a[i]);
  size_t nt = 0;
  if (st == RC_OK) st = rc_h5_size(h, "/cells/positions", &n);
  if (st == RC_OK) st = rc_h5_size(h, "/cells/triangles", &nt);
  double *x = st == RC_OK ? malloc(sizeof(double) * n) : NULL;
  if (st == RC_OK && !x) st = rc_error(RC_ENOMEM, "out of memory");
  if (st == RC_OK) st = rc_h5_read_double(h, "/cells/positions", x, n);
  rc_h5_close(h);
  const int ncell = (int)a[0];
  int *tri = st == RC_OK ? read_ints(argv[1], "/cells/triangles", nt) : NULL;
  if (st != RC_OK || !tri) {
    fprintf(stderr, "rc_fold_cells: %s: %s\n", argv[1], st != RC_OK ? rc_last_error() : "no triangles");
    return 2;
  }
  const size_t nface = nt / 3 / (size_t)ncell;
  const double eps = atof(argv[4]);
  for (char *s = argv[3]; *s;) {
    char *end;
    const long k = strtol(s, &end, 10);
    if (end == s || k < 0 || k >= ncell) {
      fprintf(stderr, "rc_fold_cells: cell '%s': allowed 0..%d\n", s, ncell - 1);
      return 2;
    }
    const int *t = tri + 3 * nface * (size_t)k; /* the cell's first triangle, global nodes */
    double *p = x + 3 * (size_t)t[0];
    for (int d = 0; d < 3; d++) {
      const double mid = 0.5 * (x[3 * (size_t)t[1] + d] + x[3 * (size_t)t[2] + d]);
      p[d] = mid + eps * (mid - p[d]);
    }
    s = *end == ',' ? end + 1 : end;
  }
  char out[2100];
  st = rc_mkdir_p(argv[2]);
  if (st == RC_OK) st = rc_path_join(out, sizeof out, argv[2], "packing.h5");
  if (st == RC_OK) st = rc_h5_create(out, &h);
  if (st == RC_OK) st = rc_h5_group(h, "/cells");
  const size_t pd[2] = {n / 3, 3}, td[2] = {nt / 3, 3};
  if (st == RC_OK) st = rc_h5_write_double(h, "/cells/positions", 2, pd, x, 1);
  if (st == RC_OK) st = rc_h5_write_int(h, "/cells/triangles", 2, td, tri);
  for (int i = 0; st == RC_OK && i < NATTR; i++) st = rc_h5_attr_double(h, "/cells", attrs[i], a[i]);
  if (st == RC_OK) st = rc_h5_commit(h);
  else rc_h5_abort(h);
  free(x);
  free(tri);
  if (st != RC_OK) {
    fprintf(stderr, "rc_fold_cells: %s\n", rc_last_error());
    return 2;
  }
  return 0;
}
