/* Shape analysis of a closed triangulated surface: volume, centroid and the
 * inertia tensor of the enclosed volume by the divergence theorem, principal
 * axes by LAPACKE_dsyev, the equivalent ellipsoid and Taylor deformation
 * (paper: D = (a-b)/(a+b) of the equivalent inertia ellipsoid, text after
 * eq_Caeff), orientation, and marked-node phase tracking.  See mem_shape.h.
 *
 * lapacke.h pulls in <complex.h>, which defines the macro I: it is included
 * in this file only and nothing here is named I (ecosystem.md section 4). */
#include "mem_shape.h"

#include <lapacke.h>
#include <math.h>
#include <stddef.h>
#include <threads.h>

/* OpenBLAS threads the level-2 kernels inside dsyev even for a 3 x 3
 * tensor, and the split changes the last bits of the axes with its thread
 * count (OMP_NUM_THREADS, or the core mpirun binds a rank to): one thread
 * makes the shape a function of the positions alone, the same in the
 * serial build and on any number of ranks.  Weak: another LAPACK has no
 * such call and no such threads. */
extern void openblas_set_num_threads(int) __attribute__((weak));
static once_flag blas_once = ONCE_FLAG_INIT;
static void blas_one_thread(void) {
  if (openblas_set_num_threads) openblas_set_num_threads(1);
}

static inline double mimage(double d, const double *box, const int *per,
                            int a) {
  if (box != NULL && per != NULL && per[a]) d -= box[a] * nearbyint(d / box[a]);
  return d;
}

/* Integrals over the enclosed volume, positions relative to node 0
 * (unwrapped).  Each face (A, B, C) and node 0 span a tetrahedron of signed
 * volume det/6, det = A . (B x C); summing over a closed surface gives the
 * exact integrals of the polyhedron:
 *   int dV       = sum det/6
 *   int x_a dV   = sum det/24  (A + B + C)_a
 *   int x_a x_b  = sum det/120 (A_a A_b + B_a B_b + C_a C_b + S_a S_b),
 * S = A + B + C (the standard tetrahedron moments with one vertex at 0). */
typedef struct {
  double vol, m1[3], m2[9];
} vol_moments_t;

static rc_status integrate(int n, const double *x, int m, const int *tri,
                           const double *box, const int *per, int want_m2,
                           vol_moments_t *vm) {
  if (n < 4 || x == NULL)
    return rc_error(RC_EINPUT,
                    "mem_shape: a closed surface needs >= 4 nodes (got %d)", n);
  if (m < 4 || tri == NULL)
    return rc_error(RC_EINPUT,
                    "mem_shape: a closed surface needs >= 4 faces (got %d)", m);
  if (box != NULL && per != NULL)
    for (int a = 0; a < 3; a++)
      if (per[a] && !(isfinite(box[a]) && box[a] > 0.0))
        return rc_error(RC_EINPUT,
                        "mem_shape: periodic box length %d is %g, must be > 0",
                        a, box[a]);
  for (int i = 0; i < n; i++)
    for (int a = 0; a < 3; a++)
      if (!isfinite(x[3 * (size_t)i + a]))
        return rc_error(RC_EINPUT,
                        "mem_shape: node %d has a non-finite position "
                        "(%g, %g, %g)",
                        i, x[3 * (size_t)i], x[3 * (size_t)i + 1],
                        x[3 * (size_t)i + 2]);
  vm->vol = 0.0;
  for (int a = 0; a < 3; a++) vm->m1[a] = 0.0;
  for (int q = 0; q < 9; q++) vm->m2[q] = 0.0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int t = 0; t < m; t++) {
    double v[3][3];
    for (int c = 0; c < 3; c++) {
      int i = tri[3 * (size_t)t + c];
      if (i < 0 || i >= n)
        return rc_error(RC_EINPUT,
                        "mem_shape: face %d refers to node %d, outside 0..%d",
                        t, i, n - 1);
      for (int a = 0; a < 3; a++) {
        v[c][a] = mimage(x[3 * (size_t)i + a] - x[a], box, per, a);
        if (v[c][a] < lo[a]) lo[a] = v[c][a];
        if (v[c][a] > hi[a]) hi[a] = v[c][a];
      }
    }
    const double *A = v[0], *B = v[1], *C = v[2];
    double det = A[0] * (B[1] * C[2] - B[2] * C[1]) -
                 A[1] * (B[0] * C[2] - B[2] * C[0]) +
                 A[2] * (B[0] * C[1] - B[1] * C[0]);
    vm->vol += det / 6.0;
    double S[3] = {A[0] + B[0] + C[0], A[1] + B[1] + C[1], A[2] + B[2] + C[2]};
    for (int a = 0; a < 3; a++) vm->m1[a] += det / 24.0 * S[a];
    if (want_m2)
      for (int a = 0; a < 3; a++)
        for (int b = a; b < 3; b++)
          vm->m2[3 * a + b] +=
              det / 120.0 *
              (A[a] * A[b] + B[a] * B[b] + C[a] * C[b] + S[a] * S[b]);
  }
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < a; b++) vm->m2[3 * a + b] = vm->m2[3 * b + a];
  double ext = 0.0;
  for (int a = 0; a < 3; a++)
    if (hi[a] - lo[a] > ext) ext = hi[a] - lo[a];
  if (vm->vol < 0.0)
    return rc_error(RC_EINPUT,
                    "mem_shape: enclosed volume %g is negative: the faces are "
                    "oriented inward ((x_b-x_a)x(x_c-x_a) must point out)",
                    vm->vol);
  if (!(vm->vol > 1e-12 * ext * ext * ext))
    return rc_error(RC_EINPUT,
                    "mem_shape: enclosed volume %g is zero for a surface of "
                    "extent %g: degenerate (flat) or not closed",
                    vm->vol, ext);
  return RC_OK;
}

rc_status mem_shape_volume(int n, const double *x, int m, const int *tri,
                           const double *box, const int *periodic,
                           double *volume, double centroid[3]) {
  vol_moments_t vm;
  RC_TRY(integrate(n, x, m, tri, box, periodic, 0, &vm));
  if (volume) *volume = vm.vol;
  if (centroid)
    for (int a = 0; a < 3; a++) centroid[a] = x[a] + vm.m1[a] / vm.vol;
  return RC_OK;
}

/* Makes the first clearly nonzero component of v, in the order first,
 * first+1, first+2 (mod 3), positive. */
static void fix_sign(double *v, int first) {
  for (int q = 0; q < 3; q++) {
    int a = (first + q) % 3;
    if (fabs(v[a]) > 1e-12) {
      if (v[a] < 0.0)
        for (int b = 0; b < 3; b++) v[b] = -v[b];
      return;
    }
  }
}

static double fold_half_turn(double th) {
  if (th > 0.5 * M_PI) th -= M_PI;
  if (th <= -0.5 * M_PI) th += M_PI;
  return th;
}

rc_status mem_shape_compute(int n, const double *x, int m, const int *tri,
                            const double *box, const int *periodic,
                            mem_shape_t *out) {
  if (out == NULL) return rc_error(RC_EINPUT, "mem_shape_compute: out is NULL");
  vol_moments_t vm;
  RC_TRY(integrate(n, x, m, tri, box, periodic, 1, &vm));
  const double vol = vm.vol;
  double c[3];
  for (int a = 0; a < 3; a++) c[a] = vm.m1[a] / vol;
  out->volume = vol;
  for (int a = 0; a < 3; a++) out->centroid[a] = x[a] + c[a];
  /* Parallel-axis shift to the centroid. */
  double *S = out->second;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      S[3 * a + b] = vm.m2[3 * a + b] - vol * c[a] * c[b];
  double tr = S[0] + S[4] + S[8];
  double *J = out->inertia;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      J[3 * a + b] = (a == b ? tr : 0.0) - S[3 * a + b];

  double evec[9], w[3];
  for (int q = 0; q < 9; q++) evec[q] = J[q];
  call_once(&blas_once, blas_one_thread);
  lapack_int info = LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', 3, evec, 3, w);
  if (info != 0)
    return rc_error(RC_ESOLVER,
                    "mem_shape: LAPACKE_dsyev failed on the inertia tensor "
                    "(info = %d)",
                    (int)info);
  for (int k = 0; k < 3; k++) out->moments[k] = w[k];
  /* Smallest moment <-> largest axis. */
  double a2[3] = {2.5 / vol * (w[1] + w[2] - w[0]),
                  2.5 / vol * (w[0] + w[2] - w[1]),
                  2.5 / vol * (w[0] + w[1] - w[2])};
  for (int k = 0; k < 3; k++) out->semi[k] = sqrt(a2[k] > 0.0 ? a2[k] : 0.0);
  out->taylor = (out->semi[0] - out->semi[2]) / (out->semi[0] + out->semi[2]);

  /* Eigenvectors are the columns of the row-major evec. */
  double ea[3] = {evec[0], evec[3], evec[6]};
  double eb[3] = {evec[1], evec[4], evec[7]};
  fix_sign(ea, 0);
  fix_sign(eb, 1);
  double ec[3] = {ea[1] * eb[2] - ea[2] * eb[1], ea[2] * eb[0] - ea[0] * eb[2],
                  ea[0] * eb[1] - ea[1] * eb[0]};
  for (int a = 0; a < 3; a++) {
    out->rot[3 * a + 0] = ea[a];
    out->rot[3 * a + 1] = eb[a];
    out->rot[3 * a + 2] = ec[a];
  }
  out->incl = fold_half_turn(atan2(ea[2], ea[0]));

  /* x-z section of S: its principal values are V L^2/5 and V B^2/5. */
  double sxx = S[0], szz = S[8], sxz = S[2];
  double mean = 0.5 * (sxx + szz), half = 0.5 * (sxx - szz);
  double rad = sqrt(half * half + sxz * sxz);
  double lam_hi = mean + rad, lam_lo = mean - rad;
  double L = sqrt(5.0 * (lam_hi > 0 ? lam_hi : 0) / vol);
  double B = sqrt(5.0 * (lam_lo > 0 ? lam_lo : 0) / vol);
  out->taylor_xz = (L - B) / (L + B);
  out->incl_xz = fold_half_turn(0.5 * atan2(2.0 * sxz, sxx - szz));
  return RC_OK;
}

rc_status mem_shape_node_angle(const double *xn, const double *xc,
                               const double *box, const int *periodic,
                               double *psi) {
  if (!xn || !xc || !psi)
    return rc_error(RC_EINPUT, "mem_shape_node_angle: NULL argument");
  double d[3];
  for (int a = 0; a < 3; a++) {
    if (!isfinite(xn[a]) || !isfinite(xc[a]))
      return rc_error(RC_EINPUT,
                      "mem_shape_node_angle: non-finite node or centre");
    d[a] = mimage(xn[a] - xc[a], box, periodic, a);
  }
  if (d[0] == 0.0 && d[2] == 0.0)
    return rc_error(RC_EINPUT,
                    "mem_shape_node_angle: the marked node lies on the "
                    "vorticity axis through the centre; pick another node");
  *psi = atan2(d[0], d[2]);
  return RC_OK;
}

rc_status mem_phase_reset(mem_phase_t *ph) {
  if (!ph) return rc_error(RC_EINPUT, "mem_phase_reset: NULL");
  ph->phase = 0.0;
  ph->last = 0.0;
  ph->nupdate = 0;
  return RC_OK;
}

rc_status mem_phase_update(mem_phase_t *ph, double psi) {
  if (!ph) return rc_error(RC_EINPUT, "mem_phase_update: NULL");
  if (!isfinite(psi))
    return rc_error(RC_EINPUT, "mem_phase_update: angle %g is not finite", psi);
  if (ph->nupdate == 0) {
    ph->phase = psi;
  } else {
    double dpsi = psi - ph->last;
    dpsi -= 2.0 * M_PI * nearbyint(dpsi / (2.0 * M_PI));
    ph->phase += dpsi;
  }
  ph->last = psi;
  ph->nupdate++;
  return RC_OK;
}
