/* Each group's forces from the rank that computed them to the ranks that
 * spread them, and each group's interpolated velocities from the ranks
 * that interpolated them to the ranks that keep the group (see
 * lbm_ibm.h).  Both ends of a message decide it from the same positions
 * (the group is exact on both), with the test the plan's update uses to
 * leave a group out (lbm_ibm_mpi_reaches): a rank receives the forces of
 * exactly the groups it then spreads, and both ends know each message's
 * length.  The bits are copied (forces) or OR-ed (velocities: each point
 * is interpolated by one rank, +0.0 on the others), never summed. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "lbm_ibm.h"
#include "lbm_ibm_impl.h"
#include "lbm_mpi.h"

enum { ROUTE_TAG = 7101 };

struct lbm_ibm_route_s {
  int ngroup, nranks;
  unsigned char *reach; /* [group][rank] */
  unsigned char *snd, *rcv; /* [group][rank]: send group to rank, receive it from rank */
  int *glist, nlist;        /* the groups this rank keeps (only their rows are set) */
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
  free(r->snd);
  free(r->rcv);
  free(r->glist);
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
    free(r->snd);
    free(r->rcv);
    free(r->glist);
    r->reach = malloc((size_t)ngroup * (size_t)nranks);
    r->snd = malloc((size_t)ngroup * (size_t)nranks);
    r->rcv = malloc((size_t)ngroup * (size_t)nranks);
    r->glist = malloc(sizeof(int) * ((size_t)ngroup + 1));
    r->ngroup = ngroup;
    if (!r->reach || !r->snd || !r->rcv || !r->glist) return rc_error(RC_ENOMEM, "out of memory");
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

/* reach[g P + q]: group g's box, grown by the stencil, meets rank q's
 * sites (the plan update's test, on this rank's copy of the positions) */
static void reach_all(lbm_ibm_route_t *r, const lbm_t *lb, lbm_stencil s, int ngroup,
                      const int *off, const unsigned char *near, const double *x) {
  const lbm_dist_t *d = lb->dist;
  const int P = d->nranks, me = d->rank;
  /* the ranks' boxes once a call, not once a group */
  for (int q = 0; q < P; q++) lbm_mpi_rank_box(d, q, r->rbox + 6 * q, r->rbox + 6 * q + 3);
  r->nlist = 0;
  for (int g = 0; g < ngroup; g++) {
    /* a group this rank does not keep exact is stale here: no row, and
     * no message of this rank's carries it */
    if (near && !near[(size_t)g * P + me]) continue;
    r->glist[r->nlist++] = g;
    unsigned char *row = r->reach + (size_t)g * P;
    double lo[3], hi[3];
    const int ok = lbm_ibm_mpi_bbox(x + 3 * (size_t)off[g], off[g + 1] - off[g], lo, hi);
    for (int q = 0; q < P; q++) {
      const int *bq = r->rbox + 6 * q;
      row[q] = (unsigned char)lbm_ibm_mpi_box_reaches(lb, s, lo, hi, ok, bq, bq + 3);
    }
  }
}

/* Sends each listed group g's block of v to rank q where snd[g P + q],
 * receives it from q where rcv[g P + q]: copied over v, or OR-ed into it
 * (or_in). */
static rc_status exchange(lbm_ibm_route_t *r, const lbm_dist_t *d, const int *off, int or_in,
                          double *v) {
  const int P = d->nranks, me = d->rank;
  for (int q = 0; q < P; q++) r->scount[q] = r->rcount[q] = 0;
  for (int j = 0; j < r->nlist; j++) {
    const int g = r->glist[j];
    const long n3 = 3L * (off[g + 1] - off[g]);
    for (int q = 0; q < P; q++) {
      if (r->snd[(size_t)g * P + q]) r->scount[q] += n3;
      if (r->rcv[(size_t)g * P + q]) r->rcount[q] += n3;
    }
  }
  int nm = 0;
  for (int q = 0; q < P; q++) {
    if (q == me || (r->scount[q] == 0 && r->rcount[q] == 0)) continue;
    RC_TRY(room(&r->sbuf[nm], &r->scap[nm], r->scount[q] > 0 ? r->scount[q] : 1));
    RC_TRY(room(&r->rbuf[nm], &r->rcap[nm], r->rcount[q] > 0 ? r->rcount[q] : 1));
    double *sb = r->sbuf[nm];
    for (int j = 0; j < r->nlist; j++)
      if (r->snd[(size_t)r->glist[j] * P + q]) {
        const int g = r->glist[j];
        const long n3 = 3L * (off[g + 1] - off[g]);
        memcpy(sb, v + 3 * (size_t)off[g], sizeof(double) * (size_t)n3);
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
    for (int j = 0; j < r->nlist; j++)
      if (r->rcv[(size_t)r->glist[j] * P + q]) {
        const int g = r->glist[j];
        const long n3 = 3L * (off[g + 1] - off[g]);
        double *dst = v + 3 * (size_t)off[g];
        if (or_in)
          for (long i = 0; i < n3; i++) {
            uint64_t a, b;
            memcpy(&a, dst + i, sizeof a);
            memcpy(&b, rb + i, sizeof b);
            a |= b;
            memcpy(dst + i, &a, sizeof a);
          }
        else
          memcpy(dst, rb, sizeof(double) * (size_t)n3);
        rb += n3;
      }
  }
  return RC_OK;
}

#define NEAR(g, q) (!near || near[(size_t)(g) * P + (q)])

/* Forces (owner given: from each group's owner, copied) or velocities
 * (owner NULL: from every rank that interpolated some of the group,
 * OR-ed); to the ranks its stencils reach, or to those that keep it. */
static rc_status route(lbm_ibm_route_t *r, lbm_t *lb, lbm_stencil s, int ngroup, const int *off,
                       const int *owner, const unsigned char *near, const double *x, double *v) {
  lbm_dist_t *d = lb->dist;
  if (!d || d->nranks == 1) return RC_OK;
  const int P = d->nranks, me = d->rank;
  RC_TRY(size_for(r, ngroup, P));
  reach_all(r, lb, s, ngroup, off, near, x);
  for (int j = 0; j < r->nlist; j++)
    for (int q = 0, g = r->glist[j]; q < P; q++) {
      const size_t gq = (size_t)g * P + q, gm = (size_t)g * P + me;
      /* both ends keep g exact (the owner does), so both decide from the
       * same positions */
      const int both = q != me && NEAR(g, me) && NEAR(g, q);
      if (owner) {
        r->snd[gq] = (unsigned char)(both && owner[g] == me && r->reach[gq]);
        r->rcv[gq] = (unsigned char)(both && owner[g] == q && r->reach[gm]);
      } else {
        r->snd[gq] = (unsigned char)(both && r->reach[gm]); /* this rank interpolated some of g */
        r->rcv[gq] = (unsigned char)(both && r->reach[gq]); /* rank q did */
      }
    }
  return exchange(r, d, off, owner == NULL, v);
}

rc_status lbm_ibm_route_forces(lbm_ibm_route_t *r, lbm_t *lb, lbm_stencil s, int ngroup,
                               const int *off, const int *owner, const unsigned char *near,
                               const double *x, double *f) {
  return route(r, lb, s, ngroup, off, owner, near, x, f);
}

rc_status lbm_ibm_route_velocities(lbm_ibm_route_t *r, lbm_t *lb, lbm_stencil s, int ngroup,
                                   const int *off, const unsigned char *near, const double *x,
                                   double *u) {
  return route(r, lb, s, ngroup, off, NULL, near, x, u);
}

/* d - L round(d / L) along a periodic axis (the minimum image), else d */
static double image(double d, double L, int periodic) {
  return periodic ? d - L * nearbyint(d / L) : d;
}

rc_status lbm_ibm_near(const lbm_t *lb, lbm_stencil s, int ngroup, const int *off,
                       const int *owner, const double *x, double grow, double pair_grow,
                       unsigned char *near) {
  if (!lb->dist) return RC_OK;
  double *box = malloc(sizeof(double) * 6 * (size_t)ngroup + 1);
  unsigned char *fin = malloc((size_t)ngroup + 1);
  rc_status st = box && fin ? RC_OK : rc_error(RC_ENOMEM, "out of memory (near groups)");
  for (int g = 0; st == RC_OK && g < ngroup; g++)
    fin[g] = (unsigned char)lbm_ibm_mpi_bbox(x + 3 * (size_t)off[g], off[g + 1] - off[g],
                                             box + 6 * g, box + 6 * g + 3);
  if (st == RC_OK) st = lbm_ibm_near_boxes(lb, s, ngroup, owner, box, fin, grow, pair_grow, near);
  free(box);
  free(fin);
  return st;
}

rc_status lbm_ibm_near_boxes(const lbm_t *lb, lbm_stencil s, int ngroup, const int *owner,
                             const double *box, const unsigned char *fin, double grow,
                             double pair_grow, unsigned char *near) {
  const lbm_dist_t *d = lb->dist;
  if (!d) return RC_OK;
  const int P = d->nranks, nz = lb->p.nz;
  const double L[3] = {lb->p.nx, lb->p.ny, lb->p.nz};
  const int per[3] = {1, 1, !lb->p.walls};
  int *rb = malloc(sizeof(int) * 6 * (size_t)P);
  double *hull = malloc(sizeof(double) * 6 * (size_t)P);
  if (!rb || !hull) {
    free(rb);
    free(hull);
    return rc_error(RC_ENOMEM, "out of memory (near groups)");
  }
  for (int q = 0; q < P; q++) {
    lbm_mpi_rank_box(d, q, rb + 6 * q, rb + 6 * q + 3);
    for (int a = 0; a < 3; a++) {
      hull[6 * q + a] = INFINITY;
      hull[6 * q + 3 + a] = -INFINITY;
    }
  }
  for (int g = 0; g < ngroup; g++) {
    const double *b = box + 6 * g;
    /* rank q's hull: the boxes of its groups, each at the image nearest
     * q's sites */
    const int q = owner[g], *bq = rb + 6 * q;
    for (int a = 0; fin[g] && pair_grow >= 0 && a < 3; a++) {
      const double cq = bq[a] + 0.5 * bq[3 + a], cg = 0.5 * (b[a] + b[3 + a]);
      const double shift = image(cg - cq, L[a], per[a]) - (cg - cq);
      hull[6 * q + a] = fmin(hull[6 * q + a], b[a] + shift);
      hull[6 * q + 3 + a] = fmax(hull[6 * q + 3 + a], b[3 + a] + shift);
    }
  }
  for (int g = 0; g < ngroup; g++) {
    double lo[3], hi[3];
    const double *b = box + 6 * g;
    for (int a = 0; a < 3; a++) {
      lo[a] = b[a] - grow;
      hi[a] = b[3 + a] + grow;
    }
    /* the margin stops at the walls: only points past them are every rank's */
    if (lb->p.walls && fin[g] && b[2] > -1 && b[5] < nz) {
      lo[2] = fmax(lo[2], -0.5);
      hi[2] = fmin(hi[2], nz - 0.5);
    }
    for (int q = 0; q < P; q++) {
      int in = q == owner[g] || !fin[g] ||
               lbm_ibm_mpi_box_reaches(lb, s, lo, hi, fin[g], rb + 6 * q, rb + 6 * q + 3);
      /* within the repulsion's reach of one of q's groups: its box, grown
       * by pair_grow, meets q's hull */
      for (int a = 0; !in && pair_grow >= 0 && hull[6 * q] <= hull[6 * q + 3] && a < 3; a++) {
        const double *h = hull + 6 * q;
        const double dc = image(0.5 * (b[a] + b[3 + a]) - 0.5 * (h[a] + h[3 + a]), L[a], per[a]);
        const double w = 0.5 * (b[3 + a] - b[a]) + 0.5 * (h[3 + a] - h[a]) + pair_grow;
        if (fabs(dc) > w && !(per[a] && 2 * w >= L[a])) break; /* apart along a */
        if (a == 2) in = 1;
      }
      near[(size_t)g * P + q] = (unsigned char)in;
    }
  }
  free(rb);
  free(hull);
  return RC_OK;
}

rc_status lbm_ibm_route_newly_near(lbm_ibm_route_t *r, lbm_t *lb, int ngroup, const int *off,
                                   const int *owner, const unsigned char *near_old,
                                   const unsigned char *near_new, double *x) {
  lbm_dist_t *d = lb->dist;
  if (!d || d->nranks == 1) return RC_OK;
  const int P = d->nranks, me = d->rank;
  RC_TRY(size_for(r, ngroup, P));
  r->nlist = 0;
  for (int g = 0; g < ngroup; g++) {
    const size_t gm = (size_t)g * P + me;
    const int gets = near_new[gm] && !near_old[gm];
    if (owner[g] != me && !gets) continue;
    r->glist[r->nlist++] = g;
    for (int q = 0; q < P; q++) {
      const size_t gq = (size_t)g * P + q;
      r->snd[gq] = (unsigned char)(owner[g] == me && q != me && near_new[gq] && !near_old[gq]);
      r->rcv[gq] = (unsigned char)(owner[g] == q && q != me && gets);
    }
  }
  return exchange(r, d, off, 0, x);
}
