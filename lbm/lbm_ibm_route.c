/* Each group's forces from the rank that computed them to the ranks that
 * spread them (see lbm_ibm.h).  Every rank decides the same routes from
 * the replicated positions, with the test the plan's update uses to leave
 * a group out (lbm_ibm_mpi_reaches), so a rank receives the forces of
 * exactly the groups it then spreads, and both ends of a message know its
 * length.  The bits are copied, not summed. */
#include <stdlib.h>
#include <string.h>

#include "lbm_ibm.h"
#include "lbm_ibm_impl.h"
#include "lbm_mpi.h"

enum { ROUTE_TAG = 7101 };

struct lbm_ibm_route_s {
  int ngroup, nranks;
  unsigned char *reach; /* [group][rank] */
  int *rbox;            /* lo[3], n[3] of each rank's sites */
  long *scount, *rcount; /* per rank */
  long *msc, *mrc;       /* per message */
  double **sbuf, **rbuf; /* per message, with their capacities */
  long *scap, *rcap;
  int *peer, *rpeer, *tag;
  long sent;
};

rc_status lbm_ibm_route_create(lbm_ibm_route_t **out) {
  *out = calloc(1, sizeof **out);
  return *out ? RC_OK : rc_error(RC_ENOMEM, "out of memory");
}

void lbm_ibm_route_free(lbm_ibm_route_t *r) {
  if (!r) return;
  for (int q = 0; q < r->nranks; q++) {
    free(r->sbuf[q]);
    free(r->rbuf[q]);
  }
  free(r->reach);
  free(r->rbox);
  free(r->scount);
  free(r->rcount);
  free(r->msc);
  free(r->mrc);
  free(r->sbuf);
  free(r->rbuf);
  free(r->scap);
  free(r->rcap);
  free(r->peer);
  free(r->rpeer);
  free(r->tag);
  free(r);
}

long lbm_ibm_route_sent(const lbm_ibm_route_t *r) { return r ? r->sent : 0; }

static rc_status size_for(lbm_ibm_route_t *r, int ngroup, int nranks) {
  if (r->ngroup != ngroup || r->nranks != nranks) {
    free(r->reach);
    r->reach = malloc((size_t)ngroup * (size_t)nranks);
    r->ngroup = ngroup;
    if (!r->reach) return rc_error(RC_ENOMEM, "out of memory");
  }
  if (r->nranks != nranks) {
    r->rbox = malloc(sizeof(int) * 6 * (size_t)nranks);
    r->scount = calloc((size_t)nranks, sizeof(long));
    r->rcount = calloc((size_t)nranks, sizeof(long));
    r->msc = calloc((size_t)nranks, sizeof(long));
    r->mrc = calloc((size_t)nranks, sizeof(long));
    r->scap = calloc((size_t)nranks, sizeof(long));
    r->rcap = calloc((size_t)nranks, sizeof(long));
    r->sbuf = calloc((size_t)nranks, sizeof(double *));
    r->rbuf = calloc((size_t)nranks, sizeof(double *));
    r->peer = calloc((size_t)nranks, sizeof(int));
    r->rpeer = calloc((size_t)nranks, sizeof(int));
    r->tag = calloc((size_t)nranks, sizeof(int));
    r->nranks = nranks;
    if (!r->rbox || !r->scount || !r->rcount || !r->msc || !r->mrc || !r->scap || !r->rcap ||
        !r->sbuf || !r->rbuf || !r->peer || !r->rpeer || !r->tag)
      return rc_error(RC_ENOMEM, "out of memory");
  }
  return RC_OK;
}

static rc_status room(double **buf, long *cap, long n) {
  if (n <= *cap) return RC_OK;
  double *b = realloc(*buf, sizeof(double) * (size_t)n);
  if (!b) return rc_error(RC_ENOMEM, "out of memory (force routes)");
  *buf = b;
  *cap = n;
  return RC_OK;
}

rc_status lbm_ibm_route_forces(lbm_ibm_route_t *r, lbm_t *lb, lbm_stencil s, int ngroup,
                               const int *off, const int *owner, const double *x, double *f) {
  lbm_dist_t *d = lb->dist;
  if (!d || d->nranks == 1) return RC_OK;
  const int P = d->nranks, me = d->rank;
  RC_TRY(size_for(r, ngroup, P));
  /* the ranks' boxes once a call, not once a group */
  for (int q = 0; q < P; q++) lbm_mpi_rank_box(d, q, r->rbox + 6 * q, r->rbox + 6 * q + 3);
  for (int g = 0; g < ngroup; g++) {
    double lo[3], hi[3];
    const int ok = lbm_ibm_mpi_bbox(x + 3 * (size_t)off[g], off[g + 1] - off[g], lo, hi);
    for (int q = 0; q < P; q++) {
      const int *bq = r->rbox + 6 * q;
      r->reach[(size_t)g * P + q] =
          (unsigned char)(q != owner[g] && lbm_ibm_mpi_box_reaches(lb, s, lo, hi, ok, bq, bq + 3));
    }
  }
  for (int q = 0; q < P; q++) r->scount[q] = r->rcount[q] = 0;
  for (int g = 0; g < ngroup; g++) {
    const long n3 = 3L * (off[g + 1] - off[g]);
    for (int q = 0; q < P; q++) {
      if (!r->reach[(size_t)g * P + q]) continue;
      if (owner[g] == me) r->scount[q] += n3;
      else if (q == me) r->rcount[owner[g]] += n3;
    }
  }
  int nm = 0;
  for (int q = 0; q < P; q++) {
    if (q == me || (r->scount[q] == 0 && r->rcount[q] == 0)) continue;
    RC_TRY(room(&r->sbuf[nm], &r->scap[nm], r->scount[q] > 0 ? r->scount[q] : 1));
    RC_TRY(room(&r->rbuf[nm], &r->rcap[nm], r->rcount[q] > 0 ? r->rcount[q] : 1));
    double *sb = r->sbuf[nm];
    for (int g = 0; g < ngroup; g++)
      if (owner[g] == me && r->reach[(size_t)g * P + q]) {
        const long n3 = 3L * (off[g + 1] - off[g]);
        memcpy(sb, f + 3 * (size_t)off[g], sizeof(double) * (size_t)n3);
        sb += n3;
      }
    r->peer[nm] = r->scount[q] > 0 ? q : -1;
    r->rpeer[nm] = r->rcount[q] > 0 ? q : -1;
    r->tag[nm] = ROUTE_TAG;
    r->msc[nm] = r->scount[q];
    r->mrc[nm] = r->rcount[q];
    r->sent += r->scount[q];
    nm++;
  }
  const rc_exchange_t ex = {nm, r->peer, r->tag, r->tag, r->sbuf, r->rbuf, r->msc, r->mrc,
                            r->rpeer};
  rc_status st = nm > 0 ? rc_cart_exchange(d->cart, &ex) : RC_OK;
  if (st != RC_OK) return st;
  for (int m = 0, q = 0; q < P; q++) {
    if (q == me || (r->scount[q] == 0 && r->rcount[q] == 0)) continue;
    const double *rb = r->rbuf[m++];
    for (int g = 0; g < ngroup; g++)
      if (owner[g] == q && r->reach[(size_t)g * P + me]) {
        const long n3 = 3L * (off[g + 1] - off[g]);
        memcpy(f + 3 * (size_t)off[g], rb, sizeof(double) * (size_t)n3);
        rb += n3;
      }
  }
  return RC_OK;
}
