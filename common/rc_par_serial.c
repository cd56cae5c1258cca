/* rc_par.h for the serial build: one rank, no MPI. */
#include <stdlib.h>
#include <string.h>

#include "rc_file_block.h"
#include "rc_par.h"

struct rc_cart_s {
  int dims[3], periodic[3];
};

rc_status rc_par_init(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  return RC_OK;
}
void rc_par_finalize(void) {}
int rc_par_available(void) { return 0; }
int rc_par_rank(void) { return 0; }
int rc_par_size(void) { return 1; }
rc_status rc_par_agree(rc_status st) { return st; }
rc_status rc_par_bcast_status(rc_status st, int root) {
  (void)root;
  return st;
}
rc_status rc_par_max_int(int *v, int n) {
  (void)v;
  (void)n;
  return RC_OK;
}
rc_status rc_par_max_double(double *v, int n) {
  (void)v;
  (void)n;
  return RC_OK;
}
rc_status rc_par_min_long(long *v, int n) {
  (void)v;
  (void)n;
  return RC_OK;
}
rc_status rc_par_sum_fix(rc_fixsum_t *v, int n) {
  (void)v;
  (void)n;
  return RC_OK;
}
rc_status rc_par_share_runs(double *v, const long *runs, const int *by_rank, double *work) {
  (void)v;
  (void)runs;
  (void)by_rank;
  (void)work;
  return RC_OK;
}
rc_status rc_par_merge_owned(double *v, long n) {
  (void)v;
  (void)n;
  return RC_OK;
}
rc_status rc_par_bcast(void *buf, size_t bytes, int root) {
  (void)buf;
  (void)bytes;
  (void)root;
  return RC_OK;
}
rc_status rc_par_gather_double(const double *send, long n, double *recv, const long *counts) {
  (void)counts;
  if (n > 0 && recv != send) memmove(recv, send, sizeof(double) * (size_t)n);
  return RC_OK;
}

rc_status rc_cart_create(const int dims[3], const int periodic[3], rc_cart_t **out) {
  *out = NULL;
  if (dims[0] * dims[1] * dims[2] != 1)
    return rc_error(RC_EINPUT, "process grid %d x %d x %d needs %d MPI ranks; this build has "
                    "no MPI (build it with scripts/build.sh --mpi)",
                    dims[0], dims[1], dims[2], dims[0] * dims[1] * dims[2]);
  static rc_cart_t one;
  for (int a = 0; a < 3; a++) {
    one.dims[a] = 1;
    one.periodic[a] = periodic[a];
  }
  *out = &one;
  return RC_OK;
}
void rc_cart_free(rc_cart_t *c) { (void)c; }
void rc_cart_coords(const rc_cart_t *c, int rank, int coords[3]) {
  (void)c;
  (void)rank;
  coords[0] = coords[1] = coords[2] = 0;
}
int rc_cart_neighbour(const rc_cart_t *c, const int d[3]) {
  for (int a = 0; a < 3; a++)
    if (d[a] != 0 && !c->periodic[a]) return -1;
  return 0;
}

/* Every message is to this rank itself: each goes to the receive with the
 * matching tag. */
rc_status rc_cart_exchange(rc_cart_t *c, const rc_exchange_t *x) {
  (void)c;
  for (int m = 0; m < x->n; m++) {
    if (x->peer[m] < 0) continue;
    const int *rpeer = x->rpeer ? x->rpeer : x->peer;
    int r = 0;
    while (r < x->n && !(rpeer[r] >= 0 && x->rtag[r] == x->stag[m])) r++;
    if (r == x->n || x->rcount[r] != x->scount[m])
      return rc_error(RC_EINTERNAL, "self exchange: message with tag %d has no matching receive",
                      x->stag[m]);
    memcpy(x->rbuf[r], x->sbuf[m], sizeof(double) * (size_t)x->scount[m]);
  }
  return RC_OK;
}

struct rc_par_file_s {
  rc_file_block_t b;
};

rc_status rc_par_file_open(const char *path, int write, rc_par_file_t **out) {
  *out = calloc(1, sizeof **out);
  if (!*out) return rc_error(RC_ENOMEM, "out of memory");
  const rc_status st = rc_file_block_open(&(*out)->b, path, write);
  if (st != RC_OK) {
    free(*out);
    *out = NULL;
  }
  return st;
}

rc_status rc_par_file_block(rc_par_file_t *f, int write, long long offset, size_t esize,
                            const long full[3], const long start[3], const long count[3],
                            void *buf) {
  return rc_file_block_move(&f->b, write, offset, esize, full, start, count, buf);
}

rc_status rc_par_file_close(rc_par_file_t *f) {
  if (!f) return RC_OK;
  const rc_status st = rc_file_block_close(&f->b);
  free(f);
  return st;
}
