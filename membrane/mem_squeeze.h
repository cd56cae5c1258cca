/* The fluid-free squeeze experiment behind the yield-stress model (paper,
 * sec_yieldstress and the inset of fig_yieldstress): a capsule between two
 * flat plates z = zc +- H/2; at each separation the membrane energy
 * (eq_energy_tot) plus a stiff wall penalty is minimised, giving the
 * contact energy dE(delta/r), delta = r - H/2, and the small-delta exponent
 * x of dE ~ (delta/r)^x (the paper finds 1.4, not Hertz's 2.5).
 *
 * Walls: E_w = kw/2 sum_i [max(0, z_i - zc - H/2)^2 + max(0, zc - H/2 -
 * z_i)^2].  Because a penalty lets nodes sink in slightly, delta is also
 * measured from the minimised shape (r minus its half height) and the fit
 * uses the measured value.
 *
 * Convergence: GSL multimin (vector_bfgs2 or Fletcher-Reeves conjugate
 * gradients), stopped when the largest nodal force of membrane + walls is
 * below gtol * kS * l (l the mean reference edge; kB/l^2 stands in for kS
 * when kS = 0), restarting the minimiser when it stalls. */
#ifndef MEM_SQUEEZE_H
#define MEM_SQUEEZE_H

#include "mem_forces.h"

typedef enum { MEM_MIN_BFGS2 = 0, MEM_MIN_CG } mem_minimizer_kind;

typedef struct {
  double delta_min, delta_max; /* range of delta/r */
  int points;
  int log_spacing;             /* 1: logarithmic in delta/r, 0: linear */
  double wall_stiffness;       /* kw, force per length per node */
  double gtol;                 /* relative force tolerance */
  int max_iter;                /* per separation */
  mem_minimizer_kind minimizer;
  double fit_max;              /* small-delta fit uses delta/r <= fit_max */
} mem_squeeze_params_t;

mem_squeeze_params_t mem_squeeze_params_default(void);

typedef struct {
  double delta_r_nominal;   /* 1 - H/(2r) */
  double delta_r;           /* measured: 1 - (z_max - z_min)/(2r) */
  double H;
  double dE;                /* membrane energy over the reference state */
  double e_term[MEM_NTERMS];
  double wall_energy;       /* penalty energy (small when converged) */
  double plate_force;       /* force on the top plate */
  double grad_max;          /* largest nodal force at the end */
  int iterations, converged;
} mem_squeeze_point_t;

typedef struct {
  double radius;            /* reference half-height along z */
  int npoints;
  mem_squeeze_point_t *pt;
  double exponent, exponent_err; /* x and its standard error */
  double prefactor;         /* c in dE = c (delta/r)^x */
  int fit_points;
  double seconds;
} mem_squeeze_result_t;

typedef void (*mem_squeeze_progress_fn)(int done, int total, void *ud);

/* Runs the sequence of separations on `m` (its working positions are
 * moved; they start from the reference).  RC_ESOLVER if a minimisation
 * produces non-finite energies, RC_EUNSTABLE if the mesh breaks down
 * (mem_mesh_check_state). */
rc_status mem_squeeze_run(mem_mesh_t *m, const mem_moduli_t *k,
                          const mem_squeeze_params_t *p,
                          mem_squeeze_progress_fn progress, void *ud,
                          mem_squeeze_result_t *res);

void mem_squeeze_result_free(mem_squeeze_result_t *r); /* NULL-safe */

#endif
