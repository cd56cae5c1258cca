/* Private to effmed/: the table layout and the allocation-free evaluation
 * used inside the ODE right-hand sides.  Not installed, not for callers. */
#ifndef EFFMED_INTERNAL_H
#define EFFMED_INTERNAL_H

#include "effmed.h"

struct effmed_table_s {
  int has_chi;
  int nblocks;   /* chi blocks (1 without chi) */
  int npoints;
  double *chi;   /* [nblocks] increasing */
  int *off;      /* [nblocks + 1]: block b is points off[b] .. off[b+1]-1 */
  double *lca;   /* [npoints] ln Ca, increasing within a block */
  double *leta;  /* [npoints] ln eta_in */
  double *slope; /* [npoints] d ln eta / d ln Ca on [i, i+1] (last unused) */
  double ca_min, ca_max; /* see effmed_table_info_t */
  char path[1024];
  int ncomments;
  char **comments;
};

/* ln eta_in of block b at ln Ca = l, and the log-log slope there (0 in the
 * constant continuation).  `hint` caches the last segment (per caller). */
double effmed_block_eval(const effmed_table_t *t, int b, double l,
                         double *slope, int *hint);

/* eta_in at (ln Ca = l, chi) and d eta_in / d ln Ca.  hints[nblocks]. */
double effmed_table_eval_fast(const effmed_table_t *t, double l, double chi,
                              double *deta_dl, int *hints);

/* The right-hand side shared by CVODE and GSL.  The unknown is
 * y = ln(eta/eta0): the relative error of eta is then the absolute error
 * of y, and the 1e8 range of eta near phi_m is a range of 18 in y; and
 * ln Ca_eff = ln Ca + y needs no logarithm in the hot path.
 *
 * The independent variable t is the one in which each model is smooth:
 *   dilute    t = phi                       dy/dt = eta_in(Ca_eff)
 *   krieger   t = -phi_m ln(1 - phi/phi_m)  dy/dt = eta_in(Ca_eff)
 *             (dt = dphi/(1 - phi/phi_m) is the crowding increment of
 *             eq_effmed2_visc_unconf, so the divergence at phi_m moves to
 *             t = infinity and phi -> 0.999 costs nothing special)
 *   confined  t = chi = 2c (phi/v_c)^(1/3) (eq_conf_mapping)
 *             dy/dt = (dphi/dchi) eta_in(Ca_eff, chi),
 *             dphi/dchi = 3 v_c chi^2/(2c)^3
 *             (in phi the right-hand side goes like phi^(1/3) at phi = 0,
 *             whose unbounded derivatives cost BDF accuracy; in chi it is
 *             smooth, and the table's chi nodes sit at fixed t).
 * This is the same ODE, eq_effmed_visc_unconf / eq_effmed2_visc_unconf /
 * eq_effmed_visc, written in another coordinate. */
typedef struct {
  const effmed_table_t *t;
  effmed_model model;
  double phi_m;
  double two_c, v_c;
  double dphi_dchi_pref; /* 3 v_c / (2c)^3 */
  double lnca;
  int *hints;      /* [t->nblocks] segment caches */
  long nfe;        /* counted here only for GSL; CVODE counts its own */
} effmed_rhs_t;

void effmed_rhs_init(effmed_rhs_t *m, const effmed_params_t *p,
                     const effmed_table_t *t, int *hints);
double effmed_t_of_phi(const effmed_rhs_t *m, double phi);
double effmed_phi_of_t(const effmed_rhs_t *m, double t);

/* 0 ok; 1 (recoverable: the solver retries a smaller step) if the value is
 * not finite. */
int effmed_rhs(effmed_rhs_t *m, double t, double y, double *f, double *dfdy);

#endif
