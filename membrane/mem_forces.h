/* Membrane energies and their exact forces f_i = -dE/dx_i
 * (eq_mem_force_el), term by term (eq_energy_tot):
 *
 *   shear    Skalak (eq_shear_energy) in Krueger's convention, or neo-Hookean,
 *            on linear triangles: E_S = sum_f A0_f w(I1, I2), with
 *            w = kS/12 (I1^2 + 2 I1 - 2 I2) + ka/12 I2^2; small-strain shear
 *            modulus Gs = kS/3, area modulus K = (kS + 2 ka)/3;
 *   bending  dihedral angles with cotangent weights (see mem_bending.c):
 *            E_B = 2 kB sum_e [1 - cos(theta_e - theta0_e)]
 *                              / (cot alpha0_e + cot beta0_e),
 *            which tends to Helfrich (eq_bending_energy) in the form
 *            kB/2 int (c1 + c2 - c0)^2 dA minus the constant 4 pi kB;
 *   area     E_A = kA (A - A0)^2 / (2 A0)     (eq_area_energy);
 *   volume   E_V = kV (V - V0)^2 / (2 V0)     (eq_volume_energy).
 *
 * A term whose modulus is 0 is skipped.  Every routine ADDS its forces to
 * `f` (3n doubles, may be NULL to get the energy only) and returns the
 * energy in *energy (may be NULL).  None allocates, none writes shared
 * state, so cells may be evaluated in parallel on one shared mesh. */
#ifndef MEM_FORCES_H
#define MEM_FORCES_H

#include <stddef.h>

#include "mem_mesh.h"

typedef enum { MEM_LAW_SKALAK = 0, MEM_LAW_NEOHOOKEAN } mem_shear_law;
/* Bending per edge (mem_bending.c): 2 kB w [1 - cos(theta - theta0)], or
 * kB w (theta - theta0)^2, the paper's (Krueger/HemeLB) dihedral form. */
typedef enum { MEM_BENDING_COSINE = 0, MEM_BENDING_HARMONIC } mem_bending_law;

typedef struct {
  double kappa_s;     /* kS, Skalak/NH shear modulus (Gs = kS/3) */
  double kappa_alpha; /* ka, Skalak area-dilation term (unused by NH) */
  double kappa_b;     /* kB, bending modulus (Helfrich kappa) */
  double kappa_a;     /* kA, global area modulus */
  double kappa_v;     /* kV, global volume modulus */
  mem_shear_law law;
  mem_bending_law bending_law;
} mem_moduli_t;

/* The paper's tab_param at kS = 0.1: kB = kS/5, ka = kA = kV = 1. */
mem_moduli_t mem_moduli_default(void);

typedef enum {
  MEM_TERM_SHEAR = 0,
  MEM_TERM_BENDING,
  MEM_TERM_AREA,
  MEM_TERM_VOLUME,
  MEM_NTERMS
} mem_term;

const char *mem_term_name(mem_term t); /* "shear", "bending", ... */

/* One term each; forces are added to f. */
rc_status mem_shear_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                           const double *x, double *f, double *energy);
rc_status mem_bending_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                             const double *x, double *f, double *energy);
rc_status mem_area_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                          const double *x, double *f, double *energy);
rc_status mem_volume_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                            const double *x, double *f, double *energy);
rc_status mem_term_forces(mem_term t, const mem_mesh_t *m,
                          const mem_moduli_t *k, const double *x, double *f,
                          double *energy);

/* All terms.  `f_total` (may be NULL) is OVERWRITTEN with the sum;
 * `f_term[t]` (the array and each entry may be NULL) is overwritten with
 * term t's forces (the stresslet per mechanism needs them); `e_term[t]`
 * (may be NULL) gets each energy and *e_total the sum (may be NULL).
 * Area and volume share one pass over the faces. */
rc_status mem_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                     const double *x, double *f_total,
                     double *const f_term[MEM_NTERMS],
                     double e_term[MEM_NTERMS], double *e_total);

/* Batched evaluation: MEM_BATCH cells sharing the reference mesh m, at
 * once, one cell per SIMD lane.  Positions and forces are interleaved by
 * cell ("array of structures of arrays"): coordinate d of node i of cell
 * c is at  x[(3 * i + d) * MEM_BATCH + c].  Every load and store of the
 * kernels is then a contiguous vector, which is what makes this form the
 * fast one (bench membrane).  f is OVERWRITTEN with the total force;
 * energy[c] (may be NULL) gets each cell's total energy.  For fewer cells
 * pad the batch with copies.  mem_batch_pack/unpack convert from/to one
 * plain 3n array per cell. */
enum { MEM_BATCH = 16 };

rc_status mem_forces_batch(const mem_mesh_t *m, const mem_moduli_t *k,
                           const double *x, double *f,
                           double energy[MEM_BATCH]);
/* The batched total force (f OVERWRITTEN, interleaved layout) and the
 * stresslet of each term for each cell of the batch: s[c][t] = -sum_i
 * f_i^t (x) (x_i - x_mean), row-major, the tensor mem_stress_add_cells
 * gives from a per-term force array (mem_batch_split.c).  work: scratch
 * of mem_forces_batch_work(m) doubles.  RC_EUNSTABLE if a tensor is not
 * finite. */
size_t mem_forces_batch_work(const mem_mesh_t *m);
rc_status mem_forces_batch_split(const mem_mesh_t *m, const mem_moduli_t *k, const double *x,
                                 double *f, double *work,
                                 double s[MEM_BATCH][MEM_NTERMS][9]);
void mem_batch_pack(const mem_mesh_t *m, const double *const x[MEM_BATCH],
                    double *xb);
void mem_batch_unpack(const mem_mesh_t *m, const double *fb,
                      double *const f[MEM_BATCH]);

#endif
