/* Population halo of the decomposed lattice (see lbm_mpi.h).
 *
 * For the neighbour across direction d (a face or an edge), the links are
 * the pairs (ghost site g in region d, direction k) with g - c_k one of our
 * own sites: slot f[k][g] is what our odd step reads from the neighbour
 * (after its even step put f_opp(k) there) and what it writes for the
 * neighbour (f_k streaming into g).  The neighbour's own sites facing us
 * carry the same pairs, in the same order: k first, then z, y, x of the
 * site, which a periodic shift of the coordinates does not change.  So one
 * list per side serves both exchanges, packed and unpacked explicitly
 * (no MPI datatypes; ready for threads or a GPU later). */
#include <stdlib.h>
#include <string.h>

#include "lbm_mpi.h"

static int dir_index(const int d[3]) { return (d[0] + 1) * 9 + (d[1] + 1) * 3 + (d[2] + 1); }

/* The ghost region of direction d (g) or our own layer facing it (own). */
static void region(const lbm_dist_t *dd, const int d[3], int own, int lo[3], int hi[3]) {
  for (int a = 0; a < 3; a++) {
    if (d[a] == 0) {
      lo[a] = 0;
      hi[a] = dd->n[a];
    } else if (d[a] > 0) {
      lo[a] = own ? dd->n[a] - 1 : dd->n[a];
      hi[a] = lo[a] + 1;
    } else {
      lo[a] = own ? 0 : -1;
      hi[a] = lo[a] + 1;
    }
  }
}

static int inside(const int p[3], const int lo[3], const int hi[3]) {
  for (int a = 0; a < 3; a++)
    if (p[a] < lo[a] || p[a] >= hi[a]) return 0;
  return 1;
}

/* The slots of the pairs of direction d on one side; count only if out is
 * NULL. */
static long links(const lbm_dist_t *dd, const int d[3], int own, long *out) {
  int lo[3], hi[3], glo[3], ghi[3];
  const int ilo[3] = {0, 0, 0}, ihi[3] = {dd->n[0], dd->n[1], dd->n[2]};
  region(dd, d, own, lo, hi);
  region(dd, d, 0, glo, ghi);
  long m = 0;
  for (int k = 1; k < Q; k++) {
    const int c[3] = {CX[k], CY[k], CZ[k]};
    for (int z = lo[2]; z < hi[2]; z++)
      for (int y = lo[1]; y < hi[1]; y++)
        for (int x = lo[0]; x < hi[0]; x++) {
          const int s[3] = {x - c[0], y - c[1], z - c[2]};
          /* a ghost's link ends on our own site; an own site's link
           * ends in the ghost region of d */
          if (own ? !inside(s, glo, ghi) : !inside(s, ilo, ihi)) continue;
          if (out) out[m] = (long)k * dd->stride + lbm_mpi_idx(dd, x, y, z);
          m++;
        }
  }
  return m;
}

rc_status lbm_mpi_halo_create(lbm_t *lb) {
  lbm_dist_t *dd = lb->dist;
  dd->nmsg = 0;
  dd->halo_doubles = 0;
  for (int i = 0; i < 27; i++) {
    const int d[3] = {i / 9 - 1, (i / 3) % 3 - 1, i % 3 - 1};
    const int nz = (d[0] != 0) + (d[1] != 0) + (d[2] != 0);
    if (nz == 0 || nz == 3) continue; /* no D3Q19 link crosses a corner */
    const int peer = rc_cart_neighbour(dd->cart, d);
    if (peer < 0) continue;           /* beyond a wall */
    const int m = dd->nmsg++;
    const int md[3] = {-d[0], -d[1], -d[2]};
    dd->dir[m] = i;
    dd->peer[m] = peer;
    dd->stag[m] = dir_index(d);
    dd->rtag[m] = dir_index(md);
    const long c = links(dd, d, 1, NULL);
    dd->count[m] = c;
    dd->inner[m] = malloc(sizeof(long) * (size_t)(c ? c : 1));
    dd->ghost[m] = malloc(sizeof(long) * (size_t)(c ? c : 1));
    dd->sbuf[m] = malloc(sizeof(double) * (size_t)(c ? c : 1));
    dd->rbuf[m] = malloc(sizeof(double) * (size_t)(c ? c : 1));
    if (!dd->inner[m] || !dd->ghost[m] || !dd->sbuf[m] || !dd->rbuf[m])
      return rc_error(RC_ENOMEM, "halo lists: out of memory");
    links(dd, d, 1, dd->inner[m]);
    if (links(dd, d, 0, dd->ghost[m]) != c)
      return rc_error(RC_EINTERNAL, "halo of direction (%d, %d, %d): %ld own links, other count "
                      "of ghost links", d[0], d[1], d[2], c);
    dd->halo_doubles += c;
  }
  dd->nmpi = 0;
  for (int m = 0; m < dd->nmsg; m++) {
    dd->self_from[m] = -1;
    if (dd->peer[m] == dd->rank) {
      for (int s = 0; s < dd->nmsg; s++)
        if (dd->peer[s] == dd->rank && dd->stag[s] == dd->rtag[m]) dd->self_from[m] = s;
      if (dd->self_from[m] < 0 || dd->count[dd->self_from[m]] != dd->count[m])
        return rc_error(RC_EINTERNAL, "halo: message to itself with tag %d has no match",
                        dd->rtag[m]);
      continue;
    }
    const int k = dd->nmpi++;
    dd->mpi_of[k] = m;
    dd->mpeer[k] = dd->peer[m];
    dd->mstag[k] = dd->stag[m];
    dd->mrtag[k] = dd->rtag[m];
    dd->mcount[k] = dd->count[m];
    dd->msbuf[k] = dd->sbuf[m];
    dd->mrbuf[k] = dd->rbuf[m];
  }
  return RC_OK;
}

void lbm_mpi_halo_free(lbm_dist_t *dd) {
  for (int m = 0; m < dd->nmsg; m++) {
    free(dd->inner[m]);
    free(dd->ghost[m]);
    free(dd->sbuf[m]);
    free(dd->rbuf[m]);
  }
  dd->nmsg = 0;
}

/* Packs `from` slots, exchanges, unpacks into `to` slots; messages to
 * this rank itself are copied slot to slot (own sites and ghosts are
 * disjoint, so the order of the copies does not matter). */
static rc_status exchange(lbm_dist_t *dd, long *const *from, long *const *to) {
  double *const m0 = dd->mem;
  for (int k = 0; k < dd->nmpi; k++) {
    const int m = dd->mpi_of[k];
    const long *s = from[m];
    double *b = dd->sbuf[m];
    for (long j = 0; j < dd->count[m]; j++) b[j] = m0[s[j]];
  }
  const rc_exchange_t x = {dd->nmpi, dd->mpeer, dd->mstag, dd->mrtag,
                           dd->msbuf, dd->mrbuf, dd->mcount, dd->mcount, NULL};
  rc_status st = dd->nmpi > 0 ? rc_cart_exchange(dd->cart, &x) : RC_OK;
  for (int m = 0; m < dd->nmsg; m++) {
    if (dd->self_from[m] < 0) continue;
    const long *t = to[m], *s = from[dd->self_from[m]];
    for (long j = 0; j < dd->count[m]; j++) m0[t[j]] = m0[s[j]];
  }
  if (st != RC_OK) return st;
  for (int k = 0; k < dd->nmpi; k++) {
    const int m = dd->mpi_of[k];
    const long *t = to[m];
    const double *b = dd->rbuf[m];
    for (long j = 0; j < dd->count[m]; j++) m0[t[j]] = b[j];
  }
  return RC_OK;
}

rc_status lbm_mpi_halo_forward(lbm_t *lb) {
  return exchange(lb->dist, lb->dist->inner, lb->dist->ghost);
}

rc_status lbm_mpi_halo_reverse(lbm_t *lb) {
  return exchange(lb->dist, lb->dist->ghost, lb->dist->inner);
}
