/* Site fields of the decomposed lattice for the immersed boundary (see
 * lbm_mpi.h): the force density the cells spread into own sites, and the
 * Guo velocity of own sites plus a ghost layer above them along each axis.
 *
 * A point's velocity is interpolated by the rank that owns the first site
 * of its stencil (lbm_ibm_mpi.c); a w-point stencil reaches w - 1 sites
 * beyond it, so that rank needs the velocity of a layer of w - 1 sites
 * above its own, which the neighbours at +x, +y, +z and their edges and
 * corner hold: 7 messages, each of whole sites (3 doubles).  The velocity
 * is the serial lattice's, with the same arithmetic: the whole-field sweep
 * when the stencils cover much of the lattice, the per-node moments
 * otherwise (lbm_ibm.c chooses the same way), on the rows the spreading
 * flagged (all of them in the first case). */
#include <stdlib.h>
#include <string.h>

#include "lbm_mpi.h"

rc_status lbm_mpi_field_create(lbm_t *lb) {
  lbm_dist_t *d = lb->dist;
  for (int a = 0; a < 3; a++) {
    d->force[a] = calloc((size_t)d->nloc, sizeof(double));
    if (!d->force[a]) return rc_error(RC_ENOMEM, "subdomain: cannot allocate the force field");
  }
  d->frow = calloc((size_t)d->n[1] * d->n[2], 1);
  if (!d->frow) return rc_error(RC_ENOMEM, "subdomain: cannot allocate the force field");
  return RC_OK;
}

static void velocity_halo_free(lbm_dist_t *d) {
  for (int m = 0; m < d->vmsg; m++) {
    free(d->vsend[m]);
    free(d->vrecv[m]);
    free(d->vsbuf[m]);
    free(d->vrbuf[m]);
  }
  d->vmsg = 0;
  for (int a = 0; a < 3; a++) {
    free(d->vel[a]);
    d->vel[a] = NULL;
  }
  d->vw = 0;
}

void lbm_mpi_field_free(lbm_dist_t *d) {
  velocity_halo_free(d);
  for (int a = 0; a < 3; a++) free(d->force[a]);
  free(d->frow);
}

/* Only flagged rows hold a force (spreading flags every row it writes). */
void lbm_mpi_force_clear(lbm_t *lb) {
  lbm_dist_t *d = lb->dist;
  if (!d->force[0]) return;
  const long rows = (long)d->n[1] * d->n[2];
  for (long rz = 0; rz < rows; rz++) {
    if (!d->frow[rz]) continue;
    const long row = lbm_mpi_idx(d, 0, (int)(rz % d->n[1]), (int)(rz / d->n[1]));
    for (int a = 0; a < 3; a++) memset(d->force[a] + row, 0, sizeof(double) * (size_t)d->n[0]);
  }
  memset(d->frow, 0, (size_t)rows);
}

/* The sites of the block [lo, hi) (local coordinates) into out, z, y, x
 * order; their count. */
static long block_sites(const lbm_dist_t *d, const int lo[3], const int hi[3], long *out) {
  long m = 0;
  for (int z = lo[2]; z < hi[2]; z++)
    for (int y = lo[1]; y < hi[1]; y++)
      for (int x = lo[0]; x < hi[0]; x++) {
        if (out) out[m] = lbm_mpi_vidx(d, x, y, z);
        m++;
      }
  return m;
}

/* Direction e = (ex, ey, ez) in {0, 1}^3 \ 0: our ghost block above us
 * along the axes with e_a = 1 comes from the neighbour at +e, whose own
 * block [0, vw) along those axes matches it site for site (the cuts of
 * the other axes are the same); ours goes to the neighbour at -e. */
static rc_status velocity_halo_create(lbm_t *lb, int width) {
  lbm_dist_t *d = lb->dist;
  const lbm_params_t *p = lbm_params(lb);
  const int box[3] = {p->nx, p->ny, p->nz};
  for (int a = 0; a < 3; a++) /* the same cuts on every rank: all of them say it */
    if (d->n[a] < width && (a < 2 || !p->walls || d->dims[a] > 1))
      return rc_error(RC_EINPUT,
                      "[ibm] stencil = %d reaches %d sites past a subdomain, but the %d sites "
                      "of axis %c are cut into subdomains of %d: use fewer ranks along %c",
                      width + 1, width, box[a], "xyz"[a], d->n[a], "xyz"[a]);
  d->vw = width;
  long nv = 1;
  for (int a = 0; a < 3; a++) {
    d->va[a] = d->n[a] + width;
    nv *= d->va[a];
  }
  for (int a = 0; a < 3; a++) {
    d->vel[a] = calloc((size_t)nv, sizeof(double));
    if (!d->vel[a]) return rc_error(RC_ENOMEM, "subdomain: cannot allocate the velocity field");
  }
  d->vmsg = 0;
  for (int e = 1; e < 8; e++) {
    const int ed[3] = {e & 1, (e >> 1) & 1, (e >> 2) & 1};
    const int md[3] = {-ed[0], -ed[1], -ed[2]};
    const int up = rc_cart_neighbour(d->cart, ed), down = rc_cart_neighbour(d->cart, md);
    if (up < 0 && down < 0) continue; /* between the walls of a one-rank z */
    int slo[3], shi[3], glo[3], ghi[3];
    for (int a = 0; a < 3; a++) {
      slo[a] = 0;
      shi[a] = ed[a] ? width : d->n[a];
      glo[a] = ed[a] ? d->n[a] : 0;
      ghi[a] = ed[a] ? d->n[a] + width : d->n[a];
    }
    const int m = d->vmsg++;
    const long c = block_sites(d, slo, shi, NULL);
    d->vpeer[m] = down;
    d->vrpeer[m] = up;
    d->vtag[m] = 100 + e; /* clear of the population halo's tags */
    d->vcount[m] = 3 * c;
    d->vsend[m] = malloc(sizeof(long) * (size_t)c);
    d->vrecv[m] = malloc(sizeof(long) * (size_t)c);
    d->vsbuf[m] = malloc(sizeof(double) * 3 * (size_t)c);
    d->vrbuf[m] = malloc(sizeof(double) * 3 * (size_t)c);
    if (!d->vsend[m] || !d->vrecv[m] || !d->vsbuf[m] || !d->vrbuf[m])
      return rc_error(RC_ENOMEM, "velocity halo: out of memory");
    block_sites(d, slo, shi, d->vsend[m]);
    block_sites(d, glo, ghi, d->vrecv[m]);
  }
  return RC_OK;
}

/* The whole-field sweep of one own row: lbm_velocity_field's vel_row. */
static void row_dense(const lbm_t *lb, int odd, int y, int z, const double *jbot,
                      const double *jtop) {
  const lbm_dist_t *d = lb->dist;
  double *q[Q];
  lbm_mpi_row_setup(lb, odd, y, z, q);
  const int gz = d->lo[2] + z, nz = lb->p.nz;
  const double *jc = NULL;
  if (odd && lb->p.walls) jc = gz == 0 ? jbot : (gz == nz - 1 ? jtop : NULL);
  if (nz == 1) jc = NULL;
  const long row = lbm_mpi_idx(d, 0, y, z), v = lbm_mpi_vidx(d, 0, y, z);
  const int field = d->force[0] && d->frow[(long)z * d->n[1] + y];
  const double *cq[Q];
  for (int i = 0; i < Q; i++) cq[i] = q[i];
  lbm_velocity_run(cq, d->n[0], lb->p.force, field ? d->force[0] + row : NULL,
                   field ? d->force[1] + row : NULL, field ? d->force[2] + row : NULL,
                   jc ? jc[0] : 0, jc ? jc[1] : 0, d->vel[0] + v, d->vel[1] + v, d->vel[2] + v);
}

/* The per-node moments of one own row: lbm_node_moments. */
static void row_sparse(const lbm_t *lb, int y, int z) {
  const lbm_dist_t *d = lb->dist;
  for (int x = 0; x < d->n[0]; x++) {
    double f[Q], F[3], rho, u[3];
    lbm_mpi_node_populations(lb, x, y, z, f);
    lbm_mpi_site_force(lb, lbm_mpi_idx(d, x, y, z), F);
    lbm_moments_of(f, F, &rho, u);
    const long v = lbm_mpi_vidx(d, x, y, z);
    for (int a = 0; a < 3; a++) d->vel[a][v] = u[a];
  }
}

rc_status lbm_mpi_velocity(lbm_t *lb, int width, int dense) {
  lbm_dist_t *d = lb->dist;
  if (d->vw != width) {
    velocity_halo_free(d);
    RC_TRY(rc_par_agree(velocity_halo_create(lb, width)));
  }
  const int odd = (int)(lb->t & 1);
  double jbot[3], jtop[3];
  lbm_wall_momenta(lb, jbot, jtop);
  const long rows = (long)d->n[1] * d->n[2];
  const int nt = lbm_mpi_threads(lb);
  /* a point's stencil rows are flagged where they are own sites (all rows
   * when the stencils cover the lattice), and the rank interpolating it
   * reads only those, its own or through the halo: the others are skipped */
#pragma omp parallel for schedule(static) num_threads(nt)
  for (long rz = 0; rz < rows; rz++) {
    if (d->frow && !d->frow[rz]) continue;
    const int y = (int)(rz % d->n[1]), z = (int)(rz / d->n[1]);
    if (dense) row_dense(lb, odd, y, z, jbot, jtop);
    else row_sparse(lb, y, z);
  }
  for (int m = 0; m < d->vmsg; m++) {
    if (d->vpeer[m] < 0) continue;
    const long c = d->vcount[m] / 3;
    for (long j = 0; j < c; j++)
      for (int a = 0; a < 3; a++) d->vsbuf[m][3 * j + a] = d->vel[a][d->vsend[m][j]];
  }
  const rc_exchange_t x = {d->vmsg, d->vpeer, d->vtag, d->vtag, d->vsbuf,
                           d->vrbuf, d->vcount, d->vcount, d->vrpeer};
  RC_TRY(rc_par_agree(d->vmsg > 0 ? rc_cart_exchange(d->cart, &x) : RC_OK));
  for (int m = 0; m < d->vmsg; m++) {
    if (d->vrpeer[m] < 0) continue;
    const long c = d->vcount[m] / 3;
    for (long j = 0; j < c; j++)
      for (int a = 0; a < 3; a++) d->vel[a][d->vrecv[m][j]] = d->vrbuf[m][3 * j + a];
  }
  return RC_OK;
}
