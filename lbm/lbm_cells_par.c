/* The cells' replicas under MPI (see lbm_cells.h).  Every rank holds every
 * cell and advances it by the same arithmetic on the same data.  The
 * membrane forces and the repulsion of a cell are computed by one rank
 * and merged exactly (lbm_cells.c), each node's velocity comes from
 * exactly one rank (lbm_ibm_mpi.c), and the glue, the move and the node
 * guards run on every rank on the whole state.  The copies therefore stay bitwise one;
 * the check here makes a broken promise (a thread-count dependence, a
 * missed message) a loud stop instead of ranks that silently simulate
 * different cells.
 *
 * A cell's stresslet sums are its owner's alone (the rank that computes
 * its membrane forces; +0.0 on the others, which never touch them): a
 * bitwise OR of the patterns gives every rank the one-rank sums. */
#include <stdint.h>
#include <string.h>

#include "lbm_cells.h"
#include "rc_par.h"

/* FNV-1a over the bytes of the positions. */
static uint64_t positions_hash(const lbm_cells_t *c) {
  const unsigned char *b = (const unsigned char *)lbm_cells_positions(c);
  const size_t n = sizeof(double) * 3 * (size_t)lbm_cells_nodes(c);
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

rc_status lbm_cells_replicas_sync(lbm_cells_t *c, long step) {
  if (rc_par_size() == 1) return RC_OK;
  long n;
  double *sums = lbm_cells_stress_sums(c, &n);
  RC_TRY(rc_par_merge_owned(sums, n));
  const uint64_t h = positions_hash(c);
  /* the minima of h and of ~h are both ours only if every rank has h */
  long v[2], mine[2];
  memcpy(&mine[0], &h, sizeof h);
  const uint64_t nh = ~h;
  memcpy(&mine[1], &nh, sizeof nh);
  v[0] = mine[0];
  v[1] = mine[1];
  RC_TRY(rc_par_min_long(v, 2));
  int bad = v[0] != mine[0] || v[1] != mine[1];
  RC_TRY(rc_par_max_int(&bad, 1));
  if (!bad) return RC_OK;
  return rc_error(RC_EINTERNAL, "the ranks' copies of the cells differ after step %ld (a bug: "
                  "the replicated state must stay bitwise one; please report it with the scene)",
                  step);
}
