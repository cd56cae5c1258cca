/* The cells' replicas under MPI (see lbm_cells.h).  Every rank holds a
 * copy of every cell and advances the cells near it by the same
 * arithmetic on the same data: the membrane forces and the repulsion of
 * a cell are computed by its owner and routed to the ranks that spread
 * it, each node's velocity comes from exactly one rank and is routed to
 * the ranks that keep its cell (lbm_cells.c, lbm_ibm_route.c).  At a
 * sample every copy is made its owner's, and the copies a rank kept
 * exact are checked against them (lbm_cells_refresh): a broken promise (a
 * thread-count dependence, a missed message) is a loud stop instead of
 * ranks that silently simulate different cells.
 *
 * A cell's stresslet sums are its owner's alone (the rank that computes
 * its membrane forces; +0.0 on the others, which never touch them): a
 * bitwise OR of the patterns gives every rank the one-rank sums. */
#include "lbm_cells.h"
#include "rc_par.h"

rc_status lbm_cells_replicas_sync(lbm_cells_t *c, long step) {
  if (rc_par_size() == 1) return RC_OK;
  long n;
  double *sums = lbm_cells_stress_sums(c, &n);
  RC_TRY(rc_par_merge_owned(sums, n));
  return lbm_cells_refresh(c, step);
}
