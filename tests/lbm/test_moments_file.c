/* Field snapshots written by offset (lbm_moments_file, the MPI build's
 * snapshot path): datasets reserved with rc_h5_reserve_float in a file
 * that stays open, filled behind HDF5's back through the temporary name,
 * then other datasets written and the file committed.  Read back, the
 * velocity [nz][ny][nx][3] and density [nz][ny][nx] are the floats of
 * lbm_moments bitwise, and a dataset written after the fill is intact.  An
 * offset of -1 leaves its field out (the bytes stay as reserved). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "lbm_test_util.h"
#include "rc_h5.h"
#include "rc_test.h"

int main(void) {
  lbm_params_t p;
  lbm_params_default(&p);
  p.nx = 7;
  p.ny = 5;
  p.nz = 6;
  p.walls = 1;
  p.wall_velocity = 0.03;
  p.force[1] = 2e-6;
  lbm_t *lb;
  CHECK(lbm_create(&p, &lb) == RC_OK, "%s", rc_last_error());
  CHECK(lbm_step(lb, 37) == RC_OK, "%s", rc_last_error());
  const long n = lbm_nodes(lb);
  double *rho = malloc(sizeof(double) * (size_t)n), *u = malloc(sizeof(double) * 3 * (size_t)n);
  double *back = malloc(sizeof(double) * 3 * (size_t)n);
  lbm_moments(lb, rho, u);

  char path[] = "/tmp/rheocap_moments_XXXXXX";
  const int fd = mkstemp(path);
  CHECK(fd >= 0, "mkstemp");
  close(fd);
  rc_h5_t *h = NULL;
  CHECK(rc_h5_create(path, &h) == RC_OK, "%s", rc_last_error());
  const size_t dims[4] = {6, 5, 7, 3};
  long long off_u = -1, off_r = -1;
  CHECK(rc_h5_reserve_float(h, "/s/velocity", 4, dims, &off_u) == RC_OK && off_u > 0,
        "reserve velocity: %s", rc_last_error());
  CHECK(rc_h5_reserve_float(h, "/s/density", 3, dims, &off_r) == RC_OK && off_r > off_u,
        "reserve density: %s", rc_last_error());
  char tmp[4200];
  rc_h5_tmp_name(h, tmp, sizeof tmp);
  CHECK(lbm_moments_file(lb, tmp, off_u, off_r) == RC_OK, "%s", rc_last_error());
  /* a field left out: its offset -1 */
  CHECK(lbm_moments_file(lb, tmp, -1, -1) == RC_OK, "%s", rc_last_error());
  const size_t three = 3;
  const double after[3] = {1.5, -2.25, 1e-300};
  CHECK(rc_h5_write_double(h, "/after", 1, &three, after, 0) == RC_OK, "%s", rc_last_error());
  CHECK(rc_h5_commit(h) == RC_OK, "%s", rc_last_error());

  CHECK(rc_h5_open_read(path, &h) == RC_OK, "%s", rc_last_error());
  int bad = 0;
  CHECK(rc_h5_read_double(h, "/s/velocity", back, 3 * (size_t)n) == RC_OK, "%s", rc_last_error());
  for (long k = 0; k < 3 * n; k++) bad += back[k] != (double)(float)u[k];
  CHECK(bad == 0, "velocity: %d of %ld floats differ from lbm_moments'", bad, 3 * n);
  bad = 0;
  CHECK(rc_h5_read_double(h, "/s/density", back, (size_t)n) == RC_OK, "%s", rc_last_error());
  for (long k = 0; k < n; k++) bad += back[k] != (double)(float)rho[k];
  CHECK(bad == 0, "density: %d of %ld floats differ", bad, n);
  double a[3];
  CHECK(rc_h5_read_double(h, "/after", a, 3) == RC_OK && !memcmp(a, after, sizeof a),
        "a dataset written after the fill is intact");
  rc_h5_close(h);
  /* the walls make u vary: the test would see a shifted or misplaced block */
  CHECK(u[0] != u[3 * (n - 1)], "a field that varies");
  remove(path);
  free(rho);
  free(u);
  free(back);
  lbm_free(lb);
  RC_TEST_END();
}
