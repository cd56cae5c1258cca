/* The process layer: which rank this is, the Cartesian process grid, and
 * the few collectives the decomposed lattice needs.  This header and
 * rc_par_mpi.c are the only places that know MPI; rc_par_serial.c is the
 * one-process stand-in of the default build (no mpi.h needed), with the
 * same semantics for one rank, so the decomposed code also runs there.
 *
 * Every collective must be called by all ranks in the same order with the
 * same arguments where they describe shapes.  Results never depend on the
 * rank count: sums are exact integers (rc_fixsum.h), never MPI_SUM on
 * doubles. */
#ifndef RC_PAR_H
#define RC_PAR_H

#include <stddef.h>

#include "rc_fixsum.h"
#include "rc_status.h"

/* MPI_Init_thread (FUNNELED: OpenMP inside a rank, MPI from its master
 * thread).  Ranks other than 0 send stdout and stderr to /dev/null unless
 * RHEOCAP_ALL_RANKS_PRINT=1, so the terminal shows rank 0 alone. */
rc_status rc_par_init(int *argc, char ***argv);
void rc_par_finalize(void);
/* 1 in the MPI build (also on one rank), 0 in the serial build. */
int rc_par_available(void);
int rc_par_rank(void);
int rc_par_size(void);
static inline int rc_par_is_root(void) { return rc_par_rank() == 0; }

/* Collective: st if every rank has RC_OK, else the status and message of
 * the lowest rank that failed, on every rank (so all ranks stop together
 * with the same line). */
rc_status rc_par_agree(rc_status st);
/* Collective: each rank's status and message replaced by those of `root`. */
rc_status rc_par_bcast_status(rc_status st, int root);
rc_status rc_par_max_int(int *v, int n);
rc_status rc_par_min_long(long *v, int n);
/* Element-wise maximum: exact, in any order (for values that are not NaN). */
rc_status rc_par_max_double(double *v, int n);
/* Exact sums of fixed-point accumulators (element-wise, flags OR-ed). */
rc_status rc_par_sum_fix(rc_fixsum_t *v, int n);
rc_status rc_par_bcast(void *buf, size_t bytes, int root);
/* Collective: v[0..n) where each element was computed by one rank and
 * is +0.0 on every other: afterwards all ranks hold the computing rank's
 * bits.  A bitwise OR of the 64-bit patterns, so exact (-0.0 and NaN
 * kept), where MPI_SUM would be exact too but says less. */
rc_status rc_par_merge_owned(double *v, long n);
/* Collective: rank r
 * computed the runs q in [by_rank[r], by_rank[r + 1]) of v, run q being
 * v[runs[2q] .. runs[2q] + runs[2q + 1]) (by_rank: size + 1 ascending
 * indices into the runs, and runs, the same on every rank; runs do not
 * overlap).  work: room for the sum of all run lengths (the caller's, so
 * that a call every step allocates nothing).  Afterwards every rank holds
 * every run's bits; v outside the runs is untouched.  An allgather, about
 * half the traffic of rc_par_merge_owned on the whole array, and no
 * zeroing beforehand. */
rc_status rc_par_share_runs(double *v, const long *runs, const int *by_rank, double *work);
/* Root receives `counts[r]` doubles from each rank r, one after another,
 * into recv (counts and recv used on root only). */
rc_status rc_par_gather_double(const double *send, long n, double *recv, const long *counts);

/* A file every rank reads or writes its own blocks of, so that no rank
 * holds the whole array (checkpoints and field snapshots: each rank its
 * own sites).  The file
 * exists already (rank 0 created it and reserved the region); open and
 * close are collective.  Under mpirun: MPI-IO, one collective transfer per
 * block call (MPI_File_{write,read}_all through a subarray view); else
 * pread/pwrite (rc_file_block.h).  A block is start[3], count[3] of a
 * row-major 3-d array of shape full[3] whose elements are doubles (esize
 * 8) or floats (esize 4), stored contiguously at byte `offset`, packed
 * row-major in buf; a rank with nothing to move passes a count of 0 but
 * still calls. */
typedef struct rc_par_file_s rc_par_file_t;
rc_status rc_par_file_open(const char *path, int write, rc_par_file_t **out);
rc_status rc_par_file_block(rc_par_file_t *f, int write, long long offset, size_t esize,
                            const long full[3], const long start[3], const long count[3],
                            void *buf);
/* Collective; NULL-safe.  A write is on disk (fsync) when it returns RC_OK. */
rc_status rc_par_file_close(rc_par_file_t *f);

/* Cartesian process grid over the world: axis 0 = x, 1 = y, 2 = z; rank
 * r has coordinates with z fastest (MPI's row-major order, no reorder). */
typedef struct rc_cart_s rc_cart_t;
rc_status rc_cart_create(const int dims[3], const int periodic[3], rc_cart_t **out);
void rc_cart_free(rc_cart_t *c); /* NULL-safe, collective in the MPI build */
void rc_cart_coords(const rc_cart_t *c, int rank, int coords[3]);
/* Rank of the neighbour at offset d (-1, 0, +1 per axis), or -1 where the
 * offset leaves a non-periodic axis. */
int rc_cart_neighbour(const rc_cart_t *c, const int d[3]);

/* One neighbour exchange of n messages of doubles: message m goes to
 * peer[m] with tag stag[m] from sbuf[m] (scount[m] doubles) and is
 * received from rpeer[m] (NULL: from peer[m]) with tag rtag[m] into
 * rbuf[m] (rcount[m]).  A peer may be this rank itself (periodic axes of
 * one rank); a peer < 0 skips that send or receive (beyond a wall). */
typedef struct {
  int n;
  const int *peer, *stag, *rtag;
  double *const *sbuf, *const *rbuf;
  const long *scount, *rcount;
  const int *rpeer;
} rc_exchange_t;
rc_status rc_cart_exchange(rc_cart_t *c, const rc_exchange_t *x);

#endif
