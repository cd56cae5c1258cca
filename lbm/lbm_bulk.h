/* Bulk rheometry of a wall-driven scene (internal to lbm/): the mean
 * velocity profile <u_x>(z) over x, y and the time samples, its linear fit
 * in the bulk slab (the shear rate the suspension sees, which differs from
 * the nominal 2u/nz when cells glued to the walls or a depletion layer take
 * part of the velocity jump), and the bulk stress between glued layers.
 *
 * One profile per time-series row (every sample of the driver), so the
 * fit's time-block error uses the same blocks as every other _err. */
#ifndef LBM_BULK_H
#define LBM_BULK_H

#include <cjson/cJSON.h>

#include "lbm.h"
#include "rc_h5.h"
#include "rc_series.h"

typedef struct lbm_bulk_s lbm_bulk_t;

/* Profiles of a lattice with walls (*out = NULL without walls). */
rc_status lbm_bulk_create(const lbm_params_t *p, lbm_bulk_t **out);
void lbm_bulk_free(lbm_bulk_t *b); /* NULL-safe */

/* Appends <u_x>(z) at the lattice's current time (Guo velocity of every
 * fluid node, averaged over x and y): one per time-series row. */
rc_status lbm_bulk_sample(lbm_bulk_t *b, const lbm_t *lb);
long lbm_bulk_samples(const lbm_bulk_t *b);

typedef struct {
  double eta0;
  double shear_rate;   /* nominal 2u/nz */
  double radius;       /* cell radius r: margins r/2 of the fit slab; 0 without cells */
  int glued[2];        /* glued cells, bottom and top (0, 0: no glue) */
  double sigma_wall, sigma_wall_err; /* wall stress (bounce-back + glue), averaged */
  double area;         /* nx ny */
} lbm_bulk_input_t;

typedef struct {
  double rate, rate_err; /* fitted slope, its 10-block standard error */
  double eta_rel, eta_rel_err;
} lbm_bulk_result_t;

/* Fits the mean profile of rows >= first and adds shear_rate_bulk(_err),
 * eta_rel_bulk(_err), the slab and fit ranges, R^2, the largest relative
 * residual, the slope spread over 4 sub-slabs and, with glue (the columns
 * glue_zlo, glue_zhi, S_bulk_* of ts), the bulk stress (fluid + stresslets
 * of the cells that are not glued, over the slab) to root. */
rc_status lbm_bulk_summary(const lbm_bulk_t *b, const rc_series_t *ts, long first,
                           const lbm_bulk_input_t *in, cJSON *root, lbm_bulk_result_t *res);

/* /profile/z, /profile/ux_mean, /profile/ux_mean_err into h, and
 * `csv_path` (z,ux_mean,ux_err), for time-series rows >= first of `rows`. */
rc_status lbm_bulk_write(const lbm_bulk_t *b, long rows, long first, rc_h5_t *h,
                         const char *csv_path);

/* Checkpoint state: the profiles so far (/bulk/profiles). */
rc_status lbm_bulk_state_write(const lbm_bulk_t *b, rc_h5_t *h);
rc_status lbm_bulk_state_read(lbm_bulk_t *b, rc_h5_t *h);

#endif
