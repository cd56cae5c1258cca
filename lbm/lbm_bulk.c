/* Bulk rheometry (see lbm_bulk.h). */
#include "lbm_bulk.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_output.h"
#include "rc_par.h"
#include "rc_provenance.h"
#include "rc_stats.h"

struct lbm_bulk_s {
  int nx, ny, nz;
  double uw; /* wall speed: -uw at z = -1/2, +uw at nz - 1/2 */
  long n, cap;   /* profiles stored, capacity */
  double *prof;  /* n x nz */
};

rc_status lbm_bulk_create(const lbm_params_t *p, lbm_bulk_t **out) {
  *out = NULL;
  if (!p->walls) return RC_OK;
  lbm_bulk_t *b = calloc(1, sizeof *b);
  if (!b) return rc_error(RC_ENOMEM, "out of memory");
  b->nx = p->nx;
  b->ny = p->ny;
  b->nz = p->nz;
  b->uw = p->wall_velocity;
  *out = b;
  return RC_OK;
}

void lbm_bulk_free(lbm_bulk_t *b) {
  if (!b) return;
  free(b->prof);
  free(b);
}

static rc_status reserve(lbm_bulk_t *b, long n) {
  if (n <= b->cap) return RC_OK;
  long cap = b->cap ? b->cap : 64;
  while (cap < n) cap *= 2;
  double *p = realloc(b->prof, sizeof(double) * (size_t)cap * (size_t)b->nz);
  if (!p) return rc_error(RC_ENOMEM, "bulk profile: out of memory");
  b->prof = p;
  b->cap = cap;
  return RC_OK;
}

rc_status lbm_bulk_sample(lbm_bulk_t *b, const lbm_t *lb) {
  /* agreed: the profile below is collective on a decomposed lattice */
  RC_TRY(rc_par_agree(reserve(b, b->n + 1)));
  double *row = b->prof + (size_t)b->n * (size_t)b->nz;
  RC_TRY(lbm_profile_ux(lb, row));
  b->n++;
  return RC_OK;
}

long lbm_bulk_samples(const lbm_bulk_t *b) { return b->n; }

static const double *profile(const lbm_bulk_t *b, long r) {
  return b->prof + (size_t)r * (size_t)b->nz;
}

/* The first profile to average: profile i is of time-series row
 * i + (rows - b->n) (a restart from a checkpoint without profiles holds
 * only the later ones). */
static long first_profile(const lbm_bulk_t *b, long rows, long first) {
  const long off = rows - b->n;
  return first - off > 0 ? first - off : 0;
}

/* Mean profile of profiles >= first and its 10-block error per node. */
static rc_status mean_profile(const lbm_bulk_t *b, long first, double *mean, double *err) {
  const long len = b->n - first;
  double *v = malloc(sizeof(double) * (size_t)(len > 0 ? len : 1));
  if (!v) return rc_error(RC_ENOMEM, "out of memory");
  for (int z = 0; z < b->nz; z++) {
    for (long r = 0; r < len; r++) v[r] = profile(b, first + r)[z];
    if (len > 0) {
      rc_block_average(v, len, 10, &mean[z], &err[z]);
    } else {
      mean[z] = err[z] = NAN;
    }
  }
  free(v);
  return RC_OK;
}

/* Least-squares slope of u over the nodes z0..z1; intercept and R^2. */
static double fit(const double *u, int z0, int z1, double *icpt, double *r2) {
  const int n = z1 - z0 + 1;
  double zm = 0, um = 0;
  for (int z = z0; z <= z1; z++) {
    zm += z;
    um += u[z];
  }
  zm /= n;
  um /= n;
  double szz = 0, szu = 0, suu = 0;
  for (int z = z0; z <= z1; z++) {
    szz += (z - zm) * (z - zm);
    szu += (z - zm) * (u[z] - um);
    suu += (u[z] - um) * (u[z] - um);
  }
  const double a = szu / szz;
  if (icpt) *icpt = um - a * zm;
  if (r2) *r2 = suu > 0 ? szu * szu / (szz * suu) : 1;
  return a;
}

/* u at height z: linear between the nodes, and between the end nodes and
 * the walls (-uw at z = -1/2, +uw at nz - 1/2). */
static double at(const double *u, int nz, double uw, double z) {
  if (z <= 0) return z <= -0.5 ? -uw : u[0] + (z / -0.5) * (-uw - u[0]);
  if (z >= nz - 1) return z >= nz - 0.5 ? uw : u[nz - 1] + (z - (nz - 1)) / 0.5 * (uw - u[nz - 1]);
  const int i = (int)floor(z);
  const double w = z - i;
  return (1 - w) * u[i] + w * u[i + 1];
}

static void put(cJSON *o, const char *name, double mean, double err) {
  char buf[96];
  rc_json_number_or_null(o, name, mean);
  snprintf(buf, sizeof buf, "%s_err", name);
  rc_json_number_or_null(o, buf, err);
}

/* Block average of a time-series column from row `first` (NaN if absent). */
static void column_mean(const rc_series_t *ts, const char *name, long first, double *mean,
                        double *err) {
  *mean = *err = NAN;
  const int col = rc_series_col(ts, name);
  const long len = ts->n - first;
  if (col < 0 || len <= 0) return;
  double *v = malloc(sizeof(double) * (size_t)len);
  if (!v) return;
  rc_series_column(ts, col, first, v);
  rc_block_average(v, len, 10, mean, err);
  free(v);
}

rc_status lbm_bulk_summary(const lbm_bulk_t *b, const rc_series_t *ts, long first,
                           const lbm_bulk_input_t *in, cJSON *root, lbm_bulk_result_t *res) {
  res->rate = res->rate_err = res->eta_rel = res->eta_rel_err = NAN;
  const int nz = b->nz, glue = in->glued[0] + in->glued[1] > 0;
  if (b->n > ts->n)
    return rc_error(RC_EINTERNAL, "bulk: %ld profiles for %ld time-series rows", b->n, ts->n);
  const long p0 = first_profile(b, ts->n, first), r0 = p0 + (ts->n - b->n), len = b->n - p0;
  if (len <= 0) return RC_OK;
  double *mean = malloc(sizeof(double) * (size_t)nz), *err = malloc(sizeof(double) * (size_t)nz);
  double *v = malloc(sizeof(double) * (size_t)len);
  if (!mean || !err || !v) {
    free(mean);
    free(err);
    free(v);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  rc_status st = mean_profile(b, p0, mean, err);
  /* the slab between the glued layers (the gap without glue) */
  double zlo = -0.5, zhi = nz - 0.5, e;
  if (glue) {
    if (in->glued[0]) column_mean(ts, "glue_zlo", r0, &zlo, &e);
    if (in->glued[1]) column_mean(ts, "glue_zhi", r0, &zhi, &e);
  }
  const double flo = zlo + 0.5 * in->radius, fhi = zhi - 0.5 * in->radius;
  const int z0 = (int)ceil(flo), z1 = (int)floor(fhi);
  cJSON *o = cJSON_AddObjectToObject(root, "bulk");
  cJSON_AddNumberToObject(o, "slab_z_lo", zlo);
  cJSON_AddNumberToObject(o, "slab_z_hi", zhi);
  cJSON_AddNumberToObject(o, "fit_z_lo", z0);
  cJSON_AddNumberToObject(o, "fit_z_hi", z1);
  cJSON_AddNumberToObject(o, "fit_nodes", z1 >= z0 ? z1 - z0 + 1 : 0);
  cJSON_AddNumberToObject(root, "shear_rate_nominal", in->shear_rate);
  if (st == RC_OK && z1 - z0 + 1 >= 3 && z0 >= 0 && z1 < nz) {
    double icpt, r2;
    const double a = fit(mean, z0, z1, &icpt, &r2);
    for (long r = 0; r < len; r++) v[r] = fit(profile(b, p0 + r), z0, z1, NULL, NULL);
    double am, ae;
    rc_block_average(v, len, 10, &am, &ae);
    res->rate = a;
    res->rate_err = ae;
    double resid = 0;
    for (int z = z0; z <= z1; z++) resid = fmax(resid, fabs(mean[z] - (a * z + icpt)));
    resid /= fabs(a * (z1 - z0));
    cJSON_AddNumberToObject(o, "profile_r2", r2);
    rc_json_number_or_null(o, "profile_residual_max", resid);
    /* slopes of 4 consecutive sub-slabs: a shear band shows as a spread */
    const int nn = z1 - z0 + 1;
    if (nn >= 8) {
      double smin = INFINITY, smax = -INFINITY;
      for (int j = 0; j < 4; j++) {
        const int s0 = z0 + j * nn / 4, s1 = z0 + (j + 1) * nn / 4 - 1;
        const double sj = fit(mean, s0, s1, NULL, NULL);
        smin = fmin(smin, sj);
        smax = fmax(smax, sj);
      }
      rc_json_number_or_null(o, "slope_spread", (smax - smin) / fabs(a));
    }
    cJSON_AddNumberToObject(o, "effective_gap", fabs(in->shear_rate) * nz / fabs(a));
  } else if (st == RC_OK) {
    printf("warning: the bulk slab z %.3g .. %.3g holds fewer than 3 nodes; no bulk shear rate\n",
           flo, fhi);
  }
  put(root, "shear_rate_bulk", res->rate, res->rate_err);
  const double ref = in->eta0 * res->rate;
  if (isfinite(ref) && ref != 0) {
    res->eta_rel = in->sigma_wall / ref;
    res->eta_rel_err = fabs(res->eta_rel) * hypot(in->sigma_wall_err / in->sigma_wall,
                                                  res->rate_err / res->rate);
  }
  put(root, "eta_rel_bulk", res->eta_rel, res->eta_rel_err);
  /* bulk stress between the glued layers: sigma = 2 eta0 E + sigma^P over
   * the slab (eq_stresslet), E_xz from the mean gradient across it, the
   * stresslets of the cells that are not glued */
  if (st == RC_OK && glue && zhi > zlo) {
    const double vol = in->area * (zhi - zlo);
    const char *cols[5] = {"P_bulk_xz", "S_bulk_xx", "S_bulk_yy", "S_bulk_zz", "S_bulk_xz"};
    int ci[5];
    for (int j = 0; j < 5; j++) ci[j] = rc_series_col(ts, cols[j]);
    if (ci[0] >= 0 && ci[1] >= 0 && ci[2] >= 0 && ci[3] >= 0 && ci[4] >= 0) {
      double m, me;
      for (long r = 0; r < len; r++) {
        const double *u = profile(b, p0 + r);
        v[r] = in->eta0 * (at(u, nz, b->uw, zhi) - at(u, nz, b->uw, zlo)) / (zhi - zlo) +
               rc_series_get(ts, r0 + r, ci[0]) / vol;
      }
      rc_block_average(v, len, 10, &m, &me);
      put(root, "sigma_xz_bulk", m, me);
      put(root, "eta_rel_stresslet_bulk", ref != 0 ? m / ref : NAN,
          ref != 0 ? fabs(m / ref) * hypot(me / m, res->rate_err / res->rate) : NAN);
      for (long r = 0; r < len; r++) v[r] = rc_series_get(ts, r0 + r, ci[0]) / vol;
      rc_block_average(v, len, 10, &m, &me);
      put(root, "particle_stress_xz_bulk", m, me);
      /* the free cells' stresslets counted whole: biased where cells
       * straddle the slab's edges, kept to show by how much */
      for (long r = 0; r < len; r++) v[r] = rc_series_get(ts, r0 + r, ci[4]) / vol;
      rc_block_average(v, len, 10, &m, &me);
      put(root, "particle_stress_xz_bulk_whole_cells", m, me);
      /* N1, N2 (eq_normstress) and the particle pressure of the slab */
      const double w[3][3] = {{1, 0, -1}, {0, -1, 1}, {-1.0 / 3, -1.0 / 3, -1.0 / 3}};
      const char *names[3] = {"N1_bulk", "N2_bulk", "particle_pressure_bulk"};
      for (int q = 0; q < 3; q++) {
        for (long r = 0; r < len; r++) {
          double sum = 0;
          for (int j = 0; j < 3; j++) sum += w[q][j] * rc_series_get(ts, r0 + r, ci[1 + j]);
          v[r] = sum / vol;
        }
        rc_block_average(v, len, 10, &m, &me);
        put(root, names[q], m, me);
      }
    }
  }
  cJSON *u = cJSON_GetObjectItem(root, "units");
  if (u) {
    cJSON_AddStringToObject(u, "shear_rate_bulk",
                            "slope of <u_x>(z) (mean over x, y and the samples after the "
                            "transient, all fluid nodes) fitted over the nodes of "
                            "[slab_z_lo + r/2, slab_z_hi - r/2]; the slab lies between the "
                            "glued layers (largest node z of the bottom glued cells, smallest "
                            "of the top ones, time means), without glue it is the gap; _err: "
                            "10-block standard error of the per-sample slopes");
    cJSON_AddStringToObject(u, "eta_rel_bulk", "sigma_xz_wall / (eta0 shear_rate_bulk)");
    if (glue)
      cJSON_AddStringToObject(u, "sigma_xz_bulk",
                              "eta0 (U(slab_z_hi) - U(slab_z_lo)) / (slab_z_hi - slab_z_lo) + "
                              "P_bulk_xz / (nx ny (slab_z_hi - slab_z_lo)): fluid + the shear "
                              "force the cells carry across the planes of the slab, averaged "
                              "over it (-sum_i f_i,x clamp(z_i - slab_z_lo, 0, H) / H, every "
                              "node, forces before the glue's); "
                              "particle_stress_xz_bulk_whole_cells: the stresslets of the "
                              "cells that are not glued, counted whole, over the slab volume "
                              "(biased by the cells straddling the slab's edges)");
    cJSON_AddStringToObject(u, "bulk", "profile_residual_max: largest |U - fit| over the fit "
                            "nodes / the fitted velocity difference across them; slope_spread: "
                            "(max - min) of the slopes of 4 sub-slabs / the slope; "
                            "effective_gap: 2u / shear_rate_bulk");
  }
  free(mean);
  free(err);
  free(v);
  return st;
}

rc_status lbm_bulk_write(const lbm_bulk_t *b, long rows, long first, rc_h5_t *h,
                         const char *csv_path) {
  const int nz = b->nz;
  double *z = malloc(sizeof(double) * (size_t)nz), *mean = malloc(sizeof(double) * (size_t)nz),
         *err = malloc(sizeof(double) * (size_t)nz);
  char *csv = malloc(64 + 72 * (size_t)nz);
  rc_status st = (!z || !mean || !err || !csv) ? rc_error(RC_ENOMEM, "out of memory") : RC_OK;
  if (st == RC_OK) st = mean_profile(b, first_profile(b, rows, first), mean, err);
  if (st == RC_OK) {
    size_t len = (size_t)sprintf(csv, "z,ux_mean,ux_err\n");
    for (int k = 0; k < nz; k++) {
      z[k] = k;
      len += (size_t)sprintf(csv + len, "%d,%.17g,%.17g\n", k, mean[k], err[k]);
    }
    const size_t n = (size_t)nz;
    st = rc_h5_write_double(h, "/profile/z", 1, &n, z, 0);
    if (st == RC_OK) st = rc_h5_write_double(h, "/profile/ux_mean", 1, &n, mean, 0);
    if (st == RC_OK) st = rc_h5_write_double(h, "/profile/ux_mean_err", 1, &n, err, 0);
    if (st == RC_OK)
      st = rc_h5_attr_string(h, "/profile", "description",
                             "ux: the final x-velocity profile; ux_mean: <u_x>(z) over x, y and "
                             "the samples after the transient, ux_mean_err its 10-block error");
    if (st == RC_OK) st = rc_file_write_atomic(csv_path, csv);
  }
  free(z);
  free(mean);
  free(err);
  free(csv);
  return st;
}

rc_status lbm_bulk_state_write(const lbm_bulk_t *b, rc_h5_t *h) {
  if (b->n == 0) return RC_OK;
  const size_t d[2] = {(size_t)b->n, (size_t)b->nz};
  return rc_h5_write_double(h, "/bulk/profiles", 2, d, b->prof, 0);
}

rc_status lbm_bulk_state_read(lbm_bulk_t *b, rc_h5_t *h) {
  size_t n = 0;
  b->n = 0;
  if (rc_h5_size(h, "/bulk/profiles", &n) != RC_OK) {
    rc_error_clear(); /* a checkpoint without samples (or from before profiles) */
    return RC_OK;
  }
  if (n % (size_t)b->nz != 0)
    return rc_error(RC_EINPUT, "checkpoint: /bulk/profiles has %zu values, not a multiple of nz = %d",
                    n, b->nz);
  RC_TRY(reserve(b, (long)(n / (size_t)b->nz)));
  RC_TRY(rc_h5_read_double(h, "/bulk/profiles", b->prof, n));
  b->n = (long)(n / (size_t)b->nz);
  return RC_OK;
}
