/* The process grid of the decomposed lattice: which factorisation of the
 * rank count, and where the cuts go. */
#include <stdio.h>

#include "lbm_balance.h"
#include "lbm_mpi.h"

/* Thinnest subdomain of an axis of n sites cut d times. */
static int thinnest(int n, int d) { return n / d; }

rc_status lbm_mpi_axis_cuts(const int box[3], int a, const int dims[3], const double *work,
                            int *cut) {
  const int n = box[a], d = dims[a];
  if (!work || d == 1) {
    lbm_balance_even_cuts(n, d, cut);
    return RC_OK;
  }
  /* never thinner than the even cuts' thinnest (what lbm_mpi_choose_dims
   * accepted), nor than the widest stencil's halo needs where that fits */
  const int even = thinnest(n, d);
  const int m = even < LBM_BALANCE_MIN_EXTENT ? even : LBM_BALANCE_MIN_EXTENT;
  return lbm_balance_cuts(n, d, work, (double)box[(a + 1) % 3] * box[(a + 2) % 3], m, cut);
}

/* Sites of the faces one rank exchanges, for the widest subdomain: the
 * halo a rank waits for. */
static double halo_cost(const int box[3], const int dims[3]) {
  double w[3], c = 0;
  for (int a = 0; a < 3; a++) w[a] = (double)(box[a] + dims[a] - 1) / dims[a];
  for (int a = 0; a < 3; a++)
    if (dims[a] > 1) c += 2 * w[(a + 1) % 3] * w[(a + 2) % 3];
  return c;
}

static int fits(const int box[3], const int dims[3]) {
  for (int a = 0; a < 3; a++)
    if (dims[a] > 1 && thinnest(box[a], dims[a]) < LBM_MPI_MIN_EXTENT) return 0;
  return 1;
}

rc_status lbm_mpi_choose_dims(const int box[3], int nranks, const int want[3], int dims[3]) {
  if (want[0] > 0 || want[1] > 0 || want[2] > 0) {
    if (want[0] * want[1] * want[2] != nranks)
      return rc_error(RC_EINPUT,
                      "[parallel] dims = %d,%d,%d makes %d subdomains, but mpirun started %d "
                      "ranks; give dims whose product is %d, or dims = auto",
                      want[0], want[1], want[2], want[0] * want[1] * want[2], nranks, nranks);
    for (int a = 0; a < 3; a++) dims[a] = want[a];
    for (int a = 0; a < 3; a++)
      if (dims[a] > 1 && thinnest(box[a], dims[a]) < LBM_MPI_MIN_EXTENT)
        return rc_error(RC_EINPUT,
                        "[parallel] dims = %d,%d,%d cuts the %d sites of axis %c into "
                        "subdomains of %d; the smallest allowed subdomain is %d sites along "
                        "every cut axis: use fewer ranks along %c",
                        dims[0], dims[1], dims[2], box[a], "xyz"[a], thinnest(box[a], dims[a]),
                        LBM_MPI_MIN_EXTENT, "xyz"[a]);
    return RC_OK;
  }
  int best = 0;
  double best_cost = 0;
  /* z first, then y, then x on ties: z is the long axis of the paper's
   * box (360) and the walls' planes stay whole */
  for (int dz = nranks; dz >= 1; dz--) {
    if (nranks % dz) continue;
    for (int dy = nranks / dz; dy >= 1; dy--) {
      if ((nranks / dz) % dy) continue;
      const int d[3] = {nranks / dz / dy, dy, dz};
      if (!fits(box, d)) continue;
      const double c = halo_cost(box, d);
      if (!best || c < best_cost) {
        best = 1;
        best_cost = c;
        for (int a = 0; a < 3; a++) dims[a] = d[a];
      }
    }
  }
  if (!best)
    return rc_error(RC_EINPUT,
                    "box %d x %d x %d cannot be cut into %d subdomains: every process grid "
                    "leaves a subdomain thinner than the smallest allowed, %d sites along "
                    "every cut axis; run on fewer ranks (or a larger box)",
                    box[0], box[1], box[2], nranks, LBM_MPI_MIN_EXTENT);
  return RC_OK;
}
