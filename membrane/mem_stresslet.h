/* Particle stresslets per cell and per mechanism (paper "Stress evaluation":
 * eq_stresslet, eq_partStresslet_tot, eq_partStresslet_el,
 * eq_partStresslet_int, eq_normstress).
 *
 * Per cell k and per force field f (one mechanism: shear, bending, area,
 * volume), the un-normalised stresslet is
 *
 *     S_ab = - sum_{i in k} f_i,a (x_i - x_c)_b       (row a, column b)
 *
 * with f_i the force the membrane exerts on the fluid at node i, i.e. the
 * node force -dE/dx_i of eq_mem_force_el.  The suspension's particle stress
 * is sigma^P = (1/V) sum_k sum_mech S (V the total fluid volume); the
 * interaction part comes from mem_pairs_compute (same sign convention).
 *
 * Centre x_c: the NODE MEAN of the cell.  Why: it needs no triangulation, is
 * cheap (one pass), and is well defined for the periodic unwrap below.  Every
 * elastic energy term is translation invariant, so each mechanism's forces
 * sum to zero per cell and the stresslet does not depend on x_c at all
 * (S(x_c + c) = S(x_c) + F_tot (x) c with F_tot = 0; tested); the paper can
 * therefore write absolute positions r_i.  mem_stresslet_about() takes any
 * explicit centre (e.g. the volume centroid from mem_shape) for forces that
 * are not balanced.
 *
 * Periodic unwrap: positions are taken relative to the cell's first node
 * with the minimum image in periodic directions, so a cell straddling the
 * box boundary (with wrapped node coordinates) gives the same tensor as the
 * unwrapped cell.  This needs each cell to be smaller than half the box in
 * the periodic directions.
 *
 * Axes (the paper's): x flow, y vorticity, z velocity gradient (walls normal
 * to z).  Shear stress sigma_xz; Pi = -tr(sigma)/3, N1 = sigma_xx -
 * sigma_zz, N2 = sigma_zz - sigma_yy (eq_normstress).  physics.md section 3
 * writes the same with y as the gradient direction. */
#ifndef MEM_STRESSLET_H
#define MEM_STRESSLET_H

#include "rc_status.h"

typedef enum {
  MEM_MECH_SHEAR = 0, /* Skalak shear + dilation (eq_shear_energy) */
  MEM_MECH_BENDING,   /* Helfrich bending (eq_bending_energy) */
  MEM_MECH_AREA,      /* global area penalty (eq_area_energy) */
  MEM_MECH_VOLUME,    /* global volume penalty (eq_volume_energy) */
  MEM_MECH_INT,       /* pair repulsion (eq_mem_force_int) */
  MEM_NMECH
} mem_mech_t;

/* Per-mechanism 3x3 tensors, row-major s[m][3a + b]. */
typedef struct {
  double s[MEM_NMECH][9];
} mem_stress_t;

/* Derived quantities of one tensor (paper axes, eq_normstress). */
typedef struct {
  double sxz; /* sigma_xz = s[0][2]: x force across z planes (shear stress) */
  double szx; /* sigma_zx = s[2][0]; equals sxz for torque-free cells */
  double pi;  /* Pi = -(s_xx + s_yy + s_zz)/3 */
  double n1;  /* N1 = s_xx - s_zz */
  double n2;  /* N2 = s_zz - s_yy */
} mem_stress_derived_t;

/* Adds cell k's stresslet of the force field f (3 * off[ncell] doubles) to
 * s + 9k, for k = 0 .. ncell-1, centre = node mean.  box/periodic may be
 * NULL (no periodic direction).  RC_EINPUT on non-finite input (names cell
 * and node) or an empty cell. */
rc_status mem_stresslet_cells(int ncell, const int *off, const double *x,
                              const double *f, const double *box,
                              const int *periodic, double *s);

/* One cell of n nodes about an explicit centre xc[3] (any image of it: it is
 * moved to the image nearest the cell's first node).  Adds to s[9]. */
rc_status mem_stresslet_about(int n, const double *x, const double *f,
                              const double *xc, const double *box,
                              const int *periodic, double *s);

/* Node mean of one cell, unwrapped as above (the centre used by
 * mem_stresslet_cells; it may lie outside the box). */
rc_status mem_stresslet_centre(int n, const double *x, const double *box,
                               const int *periodic, double xc[3]);

rc_status mem_stress_zero(mem_stress_t *st);
/* dst += src for every mechanism. */
rc_status mem_stress_add(mem_stress_t *dst, const mem_stress_t *src);
/* st[m] += t[9]. */
rc_status mem_stress_add_tensor(mem_stress_t *st, mem_mech_t m,
                                const double *t);
/* Multiplies every tensor by factor. */
rc_status mem_stress_scale(mem_stress_t *st, double factor);
/* Divides by the volume V (> 0): sigma^P = S / V. */
rc_status mem_stress_volume_average(mem_stress_t *st, double volume);
/* tot[9] = sum over all mechanisms (eq_partStresslet_tot). */
rc_status mem_stress_total(const mem_stress_t *st, double *tot);
/* sigma_xz, Pi, N1, N2 of a tensor t[9]. */
rc_status mem_stress_derived(const double *t, mem_stress_derived_t *out);
/* Per-cell accumulation for a suspension: st[k].s[m] += the stresslet of
 * cell k for the force field f of mechanism m (centre = node mean), for
 * k = 0 .. ncell-1; st holds ncell entries. */
rc_status mem_stress_add_cells(mem_stress_t *st, mem_mech_t m, int ncell,
                               const int *off, const double *x, const double *f,
                               const double *box, const int *periodic);
/* st[k].s[m] += t[9k .. 9k+8] for k = 0 .. ncell-1 (e.g. the interaction
 * stresslets from mem_pairs_compute, m = MEM_MECH_INT). */
rc_status mem_stress_add_tensors(mem_stress_t *st, mem_mech_t m, int ncell,
                                 const double *t);
/* Name of a mechanism ("shear", "bending", "area", "volume", "int"). */
const char *mem_mech_name(mem_mech_t m);

#endif
