/* rc_par.h over MPI (OpenMPI 4.1 on Debian 12). */
#include <errno.h>
#include <limits.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rc_file_block.h"
#include "rc_par.h"

static int g_rank = 0, g_size = 1, g_init = 0;

struct rc_cart_s {
  MPI_Comm comm;
  int dims[3], periodic[3];
  MPI_Request *req;
  int nreq;
};

static rc_status mpi_fail(int err, const char *what) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(err, text, &len);
  return rc_error(RC_EINTERNAL, "MPI: %s failed: %.*s", what, len, text);
}

/* Started by mpirun (OpenMPI, or another launcher's PMI)?  Without one the
 * process stays a plain process: no singleton MPI_Init, whose PMIx
 * server and orted would change signal delivery and need /tmp space
 * (a run under a file-size limit could not even start), and every
 * function below acts as for one rank. */
static int launched(void) {
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK");
}

rc_status rc_par_init(int *argc, char ***argv) {
  if (!launched()) return RC_OK;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    return rc_error(RC_EINTERNAL, "MPI_Init_thread failed");
  g_init = 1;
  /* errors come back as codes: a failing call reports one line instead of
   * MPI's abort */
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  const char *all = getenv("RHEOCAP_ALL_RANKS_PRINT");
  if (g_rank != 0 && !(all && !strcmp(all, "1"))) {
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) {
      /* nothing to report to: keep going with the streams as they are */
    }
  }
  if (provided < MPI_THREAD_FUNNELED)
    return rc_error(RC_EINTERNAL, "MPI gives thread level %d, rheocap needs FUNNELED", provided);
  return RC_OK;
}

void rc_par_finalize(void) {
  if (g_init) MPI_Finalize();
  g_init = 0;
}
int rc_par_available(void) { return 1; }
int rc_par_rank(void) { return g_rank; }
int rc_par_size(void) { return g_size; }

enum { MSG = 1024 };

rc_status rc_par_bcast_status(rc_status st, int root) {
  if (!g_init) return st;
  char msg[MSG];
  int code = (int)st;
  snprintf(msg, sizeof msg, "%s", rc_last_error());
  if (MPI_Bcast(&code, 1, MPI_INT, root, MPI_COMM_WORLD) != MPI_SUCCESS ||
      MPI_Bcast(msg, MSG, MPI_CHAR, root, MPI_COMM_WORLD) != MPI_SUCCESS)
    return rc_error(RC_EINTERNAL, "MPI: broadcast of a status failed");
  msg[MSG - 1] = '\0';
  if (code == RC_OK) return RC_OK;
  return rc_error((rc_status)code, "%s", msg);
}

rc_status rc_par_agree(rc_status st) {
  if (g_size == 1) return st;
  /* the lowest failing rank speaks for all */
  int who = st != RC_OK ? g_rank : g_size;
  if (MPI_Allreduce(MPI_IN_PLACE, &who, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD) != MPI_SUCCESS)
    return rc_error(RC_EINTERNAL, "MPI: agreement on a status failed");
  if (who == g_size) return RC_OK;
  return rc_par_bcast_status(st, who);
}

rc_status rc_par_max_int(int *v, int n) {
  if (!g_init) return RC_OK;
  int e = MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return e == MPI_SUCCESS ? RC_OK : mpi_fail(e, "MPI_Allreduce(MAX)");
}

rc_status rc_par_max_double(double *v, int n) {
  if (!g_init) return RC_OK;
  int e = MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return e == MPI_SUCCESS ? RC_OK : mpi_fail(e, "MPI_Allreduce(MAX)");
}

rc_status rc_par_min_long(long *v, int n) {
  if (!g_init) return RC_OK;
  int e = MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_LONG, MPI_MIN, MPI_COMM_WORLD);
  return e == MPI_SUCCESS ? RC_OK : mpi_fail(e, "MPI_Allreduce(MIN)");
}

/* rc_fixsum_t travels as bytes; the user operation adds the integers.
 * Integer addition is associative, so MPI's reduction tree cannot change
 * the result. */
static void fix_add_op(void *in, void *inout, int *len, MPI_Datatype *type) {
  (void)type;
  for (int i = 0; i < *len; i++) {
    rc_fixsum_t a, b;
    memcpy(&a, (char *)in + i * sizeof(rc_fixsum_t), sizeof a);
    memcpy(&b, (char *)inout + i * sizeof(rc_fixsum_t), sizeof b);
    rc_fixsum_merge(&b, &a);
    memcpy((char *)inout + i * sizeof(rc_fixsum_t), &b, sizeof b);
  }
}

rc_status rc_par_sum_fix(rc_fixsum_t *v, int n) {
  if (g_size == 1 || n == 0) return RC_OK;
  static MPI_Datatype type = MPI_DATATYPE_NULL;
  static MPI_Op op = MPI_OP_NULL;
  if (type == MPI_DATATYPE_NULL) {
    MPI_Type_contiguous((int)sizeof(rc_fixsum_t), MPI_BYTE, &type);
    MPI_Type_commit(&type);
    MPI_Op_create(fix_add_op, 1, &op);
  }
  int e = MPI_Allreduce(MPI_IN_PLACE, v, n, type, op, MPI_COMM_WORLD);
  return e == MPI_SUCCESS ? RC_OK : mpi_fail(e, "MPI_Allreduce of exact sums");
}

rc_status rc_par_merge_owned(double *v, long n) {
  if (g_size == 1) return RC_OK; /* one rank computed all of it */
  /* in pieces: a count is an int */
  const long piece = 1L << 28;
  for (long at = 0; at < n; at += piece) {
    const int m = (int)(n - at < piece ? n - at : piece);
    int e = MPI_Allreduce(MPI_IN_PLACE, v + at, m, MPI_UINT64_T, MPI_BOR, MPI_COMM_WORLD);
    if (e != MPI_SUCCESS) return mpi_fail(e, "MPI_Allreduce(BOR) of the owned values");
  }
  return RC_OK;
}

rc_status rc_par_share_runs(double *v, const long *runs, const int *by_rank, double *work) {
  if (g_size == 1) return RC_OK;
  int *cnt = malloc(sizeof(int) * 2 * (size_t)g_size);
  if (!cnt) return rc_error(RC_ENOMEM, "out of memory");
  int *dis = cnt + g_size;
  long at = 0;
  for (int r = 0; r < g_size; r++) {
    const long a0 = at;
    for (int q = by_rank[r]; q < by_rank[r + 1]; q++) at += runs[2 * q + 1];
    if (at > INT_MAX) {
      free(cnt);
      return rc_error(RC_ENOMEM, "%ld values to share between the ranks: more than one exchange "
                      "takes (2^31 - 1)", at);
    }
    cnt[r] = (int)(at - a0);
    dis[r] = (int)a0;
  }
  /* this rank's runs, packed where the allgather expects them */
  double *w = work + dis[g_rank];
  for (int q = by_rank[g_rank]; q < by_rank[g_rank + 1]; q++) {
    memcpy(w, v + runs[2 * q], sizeof(double) * (size_t)runs[2 * q + 1]);
    w += runs[2 * q + 1];
  }
  const int e = MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, work, cnt, dis, MPI_UINT64_T,
                               MPI_COMM_WORLD);
  if (e == MPI_SUCCESS)
    for (int r = 0; r < g_size; r++) {
      if (r == g_rank) continue;
      const double *src = work + dis[r];
      for (int q = by_rank[r]; q < by_rank[r + 1]; q++) {
        memcpy(v + runs[2 * q], src, sizeof(double) * (size_t)runs[2 * q + 1]);
        src += runs[2 * q + 1];
      }
    }
  free(cnt);
  return e == MPI_SUCCESS ? RC_OK : mpi_fail(e, "MPI_Allgatherv of the ranks' runs");
}

rc_status rc_par_bcast(void *buf, size_t bytes, int root) {
  if (!g_init) return RC_OK;
  const size_t piece = (size_t)1 << 30; /* a count is an int */
  for (size_t at = 0; at < bytes; at += piece) {
    const int m = (int)(bytes - at < piece ? bytes - at : piece);
    int e = MPI_Bcast((char *)buf + at, m, MPI_BYTE, root, MPI_COMM_WORLD);
    if (e != MPI_SUCCESS) return mpi_fail(e, "MPI_Bcast");
  }
  return RC_OK;
}

rc_status rc_par_gather_double(const double *send, long n, double *recv, const long *counts) {
  if (!g_init) {
    if (n > 0 && recv != send) memmove(recv, send, sizeof(double) * (size_t)n);
    return RC_OK;
  }
  int *rc = NULL, *displ = NULL;
  if (g_rank == 0) {
    rc = malloc(sizeof(int) * (size_t)g_size);
    displ = malloc(sizeof(int) * (size_t)g_size);
    long at = 0;
    for (int r = 0; rc && displ && r < g_size; r++) {
      if (counts[r] > 0x7fffffffL || at > 0x7fffffffL) {
        free(rc);
        free(displ);
        rc = displ = NULL;
        break;
      }
      rc[r] = (int)counts[r];
      displ[r] = (int)at;
      at += counts[r];
    }
  }
  int ok = g_rank != 0 || (rc && displ);
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) return rc_error(RC_ENOMEM, "gather to rank 0: out of memory or over 2^31 values");
  int e = MPI_Gatherv(send, (int)n, MPI_DOUBLE, recv, rc, displ, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  free(rc);
  free(displ);
  return e == MPI_SUCCESS ? RC_OK : mpi_fail(e, "MPI_Gatherv");
}

rc_status rc_cart_create(const int dims[3], const int periodic[3], rc_cart_t **out) {
  *out = NULL;
  if (dims[0] * dims[1] * dims[2] != g_size)
    return rc_error(RC_EINPUT, "process grid %d x %d x %d needs %d ranks, mpirun started %d",
                    dims[0], dims[1], dims[2], dims[0] * dims[1] * dims[2], g_size);
  rc_cart_t *c = calloc(1, sizeof *c);
  if (!c) return rc_error(RC_ENOMEM, "out of memory");
  for (int a = 0; a < 3; a++) {
    c->dims[a] = dims[a];
    c->periodic[a] = periodic[a];
  }
  if (!g_init) { /* one plain process: a grid of 1 x 1 x 1, no communicator */
    c->comm = MPI_COMM_NULL;
    *out = c;
    return RC_OK;
  }
  int e = MPI_Cart_create(MPI_COMM_WORLD, 3, c->dims, c->periodic, 0, &c->comm);
  if (e != MPI_SUCCESS) {
    free(c);
    return mpi_fail(e, "MPI_Cart_create");
  }
  MPI_Comm_set_errhandler(c->comm, MPI_ERRORS_RETURN);
  *out = c;
  return RC_OK;
}

void rc_cart_free(rc_cart_t *c) {
  if (!c) return;
  if (c->comm != MPI_COMM_NULL) MPI_Comm_free(&c->comm);
  free(c->req);
  free(c);
}

void rc_cart_coords(const rc_cart_t *c, int rank, int coords[3]) {
  if (c->comm == MPI_COMM_NULL) {
    coords[0] = coords[1] = coords[2] = 0;
    return;
  }
  MPI_Cart_coords(c->comm, rank, 3, coords);
}

int rc_cart_neighbour(const rc_cart_t *c, const int d[3]) {
  int me[3], at[3];
  rc_cart_coords(c, g_rank, me);
  for (int a = 0; a < 3; a++) {
    at[a] = me[a] + d[a];
    if (at[a] < 0 || at[a] >= c->dims[a]) {
      if (!c->periodic[a]) return -1;
      at[a] = (at[a] + c->dims[a]) % c->dims[a];
    }
  }
  int r = 0;
  if (c->comm != MPI_COMM_NULL) MPI_Cart_rank(c->comm, at, &r);
  return r;
}

rc_status rc_cart_exchange(rc_cart_t *c, const rc_exchange_t *x) {
  const int *rpeer = x->rpeer ? x->rpeer : x->peer;
  if (c->comm == MPI_COMM_NULL) { /* one process: every message is to itself */
    for (int m = 0; m < x->n; m++) {
      if (x->peer[m] < 0) continue;
      int r = 0;
      while (r < x->n && !(rpeer[r] >= 0 && x->rtag[r] == x->stag[m])) r++;
      if (r == x->n || x->rcount[r] != x->scount[m])
        return rc_error(RC_EINTERNAL, "self exchange: message with tag %d has no matching "
                        "receive", x->stag[m]);
      memcpy(x->rbuf[r], x->sbuf[m], sizeof(double) * (size_t)x->scount[m]);
    }
    return RC_OK;
  }
  if (c->nreq < 2 * x->n) {
    MPI_Request *r = realloc(c->req, sizeof(MPI_Request) * 2 * (size_t)x->n);
    if (!r) return rc_error(RC_ENOMEM, "out of memory");
    c->req = r;
    c->nreq = 2 * x->n;
  }
  int k = 0, e = MPI_SUCCESS;
  /* receives first, so no message waits in an unexpected queue */
  for (int m = 0; m < x->n && e == MPI_SUCCESS; m++)
    if (rpeer[m] >= 0)
      e = MPI_Irecv(x->rbuf[m], (int)x->rcount[m], MPI_DOUBLE, rpeer[m], x->rtag[m], c->comm,
                    &c->req[k++]);
  for (int m = 0; m < x->n && e == MPI_SUCCESS; m++)
    if (x->peer[m] >= 0)
      e = MPI_Isend(x->sbuf[m], (int)x->scount[m], MPI_DOUBLE, x->peer[m], x->stag[m], c->comm,
                    &c->req[k++]);
  if (e != MPI_SUCCESS) return mpi_fail(e, "posting the halo exchange");
  e = MPI_Waitall(k, c->req, MPI_STATUSES_IGNORE);
  return e == MPI_SUCCESS ? RC_OK : mpi_fail(e, "MPI_Waitall of the halo exchange");
}

static rc_status io_fail(int err, const char *what, const char *path) {
  char text[MPI_MAX_ERROR_STRING];
  int len = 0;
  MPI_Error_string(err, text, &len);
  return rc_error(RC_EIO, "cannot %s %s: %.*s", what, path, len, text);
}

/* Outside mpirun the POSIX form (rc_file_block.h) serves the one process. */
struct rc_par_file_s {
  MPI_File fh;
  rc_file_block_t b; /* b.path and b.write also under MPI */
};

rc_status rc_par_file_open(const char *path, int write, rc_par_file_t **out) {
  *out = NULL;
  rc_par_file_t *f = calloc(1, sizeof *f);
  if (!f) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = RC_OK;
  if (!g_init) {
    st = rc_file_block_open(&f->b, path, write);
  } else {
    snprintf(f->b.path, sizeof f->b.path, "%s", path);
    f->b.write = write;
    /* a rank that cannot open the file would leave the others waiting in
     * the collective open: agree first */
    const int mine = access(path, write ? W_OK : R_OK) == 0, se = mine ? 0 : errno;
    int ok = mine;
    if (MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD) != MPI_SUCCESS || !ok)
      st = mine ? rc_error(RC_EIO, "cannot open %s: another rank cannot open it", path)
                : rc_error(RC_EIO, "cannot open %s: %s", path, strerror(se));
    if (st == RC_OK) {
      const int e = MPI_File_open(MPI_COMM_WORLD, path, write ? MPI_MODE_WRONLY : MPI_MODE_RDONLY,
                                  MPI_INFO_NULL, &f->fh);
      if (e != MPI_SUCCESS) st = io_fail(e, "open", path);
    }
  }
  if (st != RC_OK) {
    free(f);
    return st;
  }
  *out = f;
  return RC_OK;
}

rc_status rc_par_file_block(rc_par_file_t *f, int write, long long offset, size_t esize,
                            const long full[3], const long start[3], const long count[3],
                            void *buf) {
  if (!g_init) return rc_file_block_move(&f->b, write, offset, esize, full, start, count, buf);
  const char *path = f->b.path;
  const long n = count[0] * count[1] * count[2];
  if (esize != sizeof(double) && esize != sizeof(float))
    return rc_error(RC_EINTERNAL, "%s: blocks of %zu-byte elements", path, esize);
  if (n > 2147483647L) return rc_error(RC_EINTERNAL, "%s: a block over 2^31 elements", path);
  const MPI_Datatype elem = esize == sizeof(double) ? MPI_DOUBLE : MPI_FLOAT;
  /* a rank with an empty block views the file as plain elements and moves
   * none: MPI subarrays must not be empty, the collective still needs it */
  MPI_Datatype view = elem;
  int e = MPI_SUCCESS;
  if (n > 0) {
    int sz[3], sub[3], at[3];
    for (int a = 0; a < 3; a++) {
      sz[a] = (int)full[a];
      sub[a] = (int)count[a];
      at[a] = (int)start[a];
    }
    e = MPI_Type_create_subarray(3, sz, sub, at, MPI_ORDER_C, elem, &view);
    if (e == MPI_SUCCESS) e = MPI_Type_commit(&view);
  }
  int ok = e == MPI_SUCCESS;
  if (MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD) != MPI_SUCCESS || !ok) {
    if (view != elem) MPI_Type_free(&view);
    return rc_error(RC_EINTERNAL, "%s: MPI subarray type failed on a rank", path);
  }
  e = MPI_File_set_view(f->fh, (MPI_Offset)offset, elem, view, "native", MPI_INFO_NULL);
  MPI_Status status;
  if (e == MPI_SUCCESS)
    e = write ? MPI_File_write_all(f->fh, buf, (int)n, elem, &status)
              : MPI_File_read_all(f->fh, buf, (int)n, elem, &status);
  int got = (int)n;
  if (e == MPI_SUCCESS && !write) MPI_Get_count(&status, elem, &got);
  if (view != elem) MPI_Type_free(&view);
  if (e != MPI_SUCCESS) return io_fail(e, write ? "write" : "read", path);
  if (got != (int)n)
    return rc_error(RC_EIO, "cannot read %s: the file is shorter than its dataset", path);
  return RC_OK;
}

rc_status rc_par_file_close(rc_par_file_t *f) {
  if (!f) return RC_OK;
  rc_status st = RC_OK;
  if (!g_init) {
    st = rc_file_block_close(&f->b);
  } else {
    int e = f->b.write ? MPI_File_sync(f->fh) : MPI_SUCCESS;
    const int c = MPI_File_close(&f->fh);
    if (e == MPI_SUCCESS) e = c;
    if (e != MPI_SUCCESS) st = io_fail(e, "write", f->b.path);
  }
  free(f);
  return st;
}
