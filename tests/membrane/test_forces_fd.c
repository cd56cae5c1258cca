/* Every membrane term: analytic forces = -grad E against central finite
 * differences on randomly perturbed meshes (max error <= 1e-6 of the
 * largest nodal force), net force and torque <= 1e-12 of the largest nodal
 * force (torque per unit length: divided by the cell's radius), zero force
 * in the reference state and in a rigidly moved reference, and mem_forces
 * equal to the sum of its terms. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_forces.h"
#include "rc_test.h"

static unsigned long long rng = 88172645463325252ULL;
static double urand(void) { /* xorshift64, uniform in [-1, 1) */
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return (double)(rng >> 11) / 4503599627370496.0 - 1.0;
}

static double energy_of(mem_term t, const mem_mesh_t *m, const mem_moduli_t *k,
                        const double *x) {
  double e = 0;
  mem_term_forces(t, m, k, x, NULL, &e);
  return e;
}

/* Largest |f_i|, net force and torque relative to it. */
static void balance(const mem_mesh_t *m, const double *x, const double *f,
                    double *fmax, double *fnet, double *tnet) {
  int n = mem_mesh_nnodes(m);
  double c[3] = {0, 0, 0}, F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, R = 0;
  *fmax = 0;
  for (int i = 0; i < n; i++)
    for (int d = 0; d < 3; d++) c[d] += x[3 * i + d] / n;
  for (int i = 0; i < n; i++) {
    const double *p = x + 3 * i, *q = f + 3 * i;
    double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    double fm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    double rm = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (fm > *fmax) *fmax = fm;
    if (rm > R) R = rm;
    for (int d = 0; d < 3; d++) F[d] += q[d];
    T[0] += r[1] * q[2] - r[2] * q[1];
    T[1] += r[2] * q[0] - r[0] * q[2];
    T[2] += r[0] * q[1] - r[1] * q[0];
  }
  *fnet = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) / *fmax;
  *tnet = sqrt(T[0] * T[0] + T[1] * T[1] + T[2] * T[2]) / (*fmax * R);
}

static void check_term(const char *label, mem_term t, mem_mesh_t *m,
                       const mem_moduli_t *k, const double *x) {
  int n = mem_mesh_nnodes(m);
  double *f = calloc(3 * (size_t)n, sizeof *f);
  double *xp = malloc(sizeof(double) * 3 * (size_t)n);
  memcpy(xp, x, sizeof(double) * 3 * (size_t)n);
  double e;
  CHECK(mem_term_forces(t, m, k, x, f, &e) == RC_OK, "%s", rc_last_error());
  CHECK(e > 0, "%s %s: energy %g of a perturbed mesh", label, mem_term_name(t), e);
  mem_geometry_t g;
  mem_mesh_geometry(m, x, &g);
  const double h = 1e-6 * g.mean_edge;
  double fmax, fnet, tnet, err = 0;
  balance(m, x, f, &fmax, &fnet, &tnet);
  for (int i = 0; i < 3 * n; i++) {
    xp[i] = x[i] + h;
    double ep = energy_of(t, m, k, xp);
    xp[i] = x[i] - h;
    double em = energy_of(t, m, k, xp);
    xp[i] = x[i];
    double fd = -(ep - em) / (2 * h);
    if (fabs(fd - f[i]) > err) err = fabs(fd - f[i]);
  }
  err /= fmax;
  printf("%-22s %-8s E=%.6e |f|max=%.3e fd err %.2e net F %.1e T %.1e\n",
         label, mem_term_name(t), e, fmax, err, fnet, tnet);
  CHECK(err <= 1e-6, "%s %s: finite-difference error %.3g", label,
        mem_term_name(t), err);
  CHECK(fnet <= 1e-12, "%s %s: net force %.3g", label, mem_term_name(t), fnet);
  CHECK(tnet <= 1e-12, "%s %s: net torque %.3g", label, mem_term_name(t), tnet);
  free(f);
  free(xp);
}

static void run_mesh(const char *label, mem_shape_kind shape, int nsub,
                     double r, double cx, mem_shear_law law, mem_bending_law blaw) {
  mem_mesh_params_t p = mem_mesh_params_default();
  p.shape = shape;
  p.subdivision = nsub;
  p.radius = r;
  p.axes[0] = r;
  p.axes[1] = 0.8 * r;
  p.axes[2] = 0.6 * r;
  p.center[0] = cx;
  p.center[1] = -0.5 * cx;
  p.center[2] = 0.25 * cx;
  mem_mesh_t *m;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  int n = mem_mesh_nnodes(m);
  mem_moduli_t k = {.kappa_s = 0.7, .kappa_alpha = 1.3, .kappa_b = 0.11,
                    .kappa_a = 0.9, .kappa_v = 1.7, .law = law, .bending_law = blaw};
  double *x = mem_mesh_positions(m);
  mem_geometry_t g;
  mem_mesh_geometry(m, x, &g);

  /* Reference state, and the reference moved rigidly: no force. */
  double *f = calloc(3 * (size_t)n, sizeof *f), e;
  double *xr = malloc(sizeof(double) * 3 * (size_t)n);
  const double ang = 0.7, ca = cos(ang), sa = sin(ang);
  for (int i = 0; i < n; i++) {
    const double *q = x + 3 * i;
    xr[3 * i] = ca * q[0] - sa * q[1] + 3.0;
    xr[3 * i + 1] = sa * q[0] + ca * q[1] - 1.0;
    xr[3 * i + 2] = q[2] + 0.5;
  }
  for (int t = 0; t < MEM_NTERMS; t++) {
    double fm = 0;
    for (int s = 0; s < 2; s++) {
      memset(f, 0, sizeof(double) * 3 * (size_t)n);
      mem_term_forces((mem_term)t, m, &k, s ? xr : x, f, &e);
      for (int i = 0; i < 3 * n; i++) fm = fmax(fm, fabs(f[i]));
      CHECK(fabs(e) < 1e-12 * (k.kappa_s + k.kappa_b) * g.area, "%s %s "
            "reference energy %g", label, mem_term_name((mem_term)t), e);
    }
    CHECK(fm < 1e-10 * k.kappa_s * g.mean_edge, "%s %s: reference force %g",
          label, mem_term_name((mem_term)t), fm);
  }
  free(xr);

  /* Random perturbation of 10 % of the mean edge. */
  for (int i = 0; i < 3 * n; i++) x[i] += 0.1 * g.mean_edge * urand();
  for (int t = 0; t < MEM_NTERMS; t++) {
    if (law == MEM_LAW_NEOHOOKEAN && t != MEM_TERM_SHEAR) continue;
    check_term(label, (mem_term)t, m, &k, x);
  }

  /* mem_forces: the total equals the sum of the terms, per-term arrays
   * equal the single-term routines. */
  double *ft[MEM_NTERMS], et[MEM_NTERMS], etot, *fsum = calloc(3 * (size_t)n, sizeof *fsum);
  for (int t = 0; t < MEM_NTERMS; t++) ft[t] = calloc(3 * (size_t)n, sizeof **ft);
  double *ftot = calloc(3 * (size_t)n, sizeof *ftot);
  CHECK(mem_forces(m, &k, x, f, NULL, NULL, &etot) == RC_OK, "total");
  CHECK(mem_forces(m, &k, x, ftot, ft, et, NULL) == RC_OK, "split");
  double esum = 0, dmax = 0, dterm = 0, fm = 0;
  for (int t = 0; t < MEM_NTERMS; t++) {
    double e1;
    memset(fsum, 0, sizeof(double) * 3 * (size_t)n);
    mem_term_forces((mem_term)t, m, &k, x, fsum, &e1);
    CHECK_REL(et[t], e1, 1e-14, "per-term energy");
    esum += e1;
    for (int i = 0; i < 3 * n; i++) dterm = fmax(dterm, fabs(fsum[i] - ft[t][i]));
  }
  for (int i = 0; i < 3 * n; i++) {
    double s = 0;
    for (int t = 0; t < MEM_NTERMS; t++) s += ft[t][i];
    dmax = fmax(dmax, fmax(fabs(s - f[i]), fabs(ftot[i] - f[i])));
    fm = fmax(fm, fabs(f[i]));
  }
  CHECK_REL(etot, esum, 1e-13, "total energy = sum of terms");
  CHECK(dmax <= 1e-13 * fm, "total force = sum of terms (%g)", dmax / fm);
  CHECK(dterm <= 1e-13 * fm, "per-term arrays = single-term forces (%g)", dterm / fm);
  /* A partial split: only the shear array, the rest straight into the total. */
  double *only[MEM_NTERMS] = {ft[0], NULL, NULL, NULL};
  CHECK(mem_forces(m, &k, x, ftot, only, NULL, NULL) == RC_OK, "partial");
  dmax = 0;
  for (int i = 0; i < 3 * n; i++) dmax = fmax(dmax, fabs(ftot[i] - f[i]));
  CHECK(dmax <= 1e-13 * fm, "partial split total (%g)", dmax / fm);
  /* A zero modulus skips its term. */
  mem_moduli_t k0 = k;
  k0.kappa_b = 0;
  CHECK(mem_bending_forces(m, &k0, x, NULL, &e) == RC_OK && e == 0, "kB = 0");
  for (int t = 0; t < MEM_NTERMS; t++) free(ft[t]);
  free(ftot);
  free(fsum);
  free(f);
  mem_mesh_free(m);
}

/* The two bending laws: the same energy to O(u^4) for small dihedral
 * deviations u, and past 90 degrees the harmonic one keeps growing where
 * the cosine one saturates (1 - cos u <= 2): one node of a sphere pushed
 * in through its neighbours' plane makes its edges' u large. */
static void bending_laws(void) {
  mem_mesh_params_t p = mem_mesh_params_default();
  p.shape = MEM_SHAPE_SPHERE;
  p.subdivision = 4;
  p.radius = 4;
  mem_mesh_t *m;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  const int n = mem_mesh_nnodes(m);
  double *x = malloc(sizeof(double) * 3 * (size_t)n);
  memcpy(x, mem_mesh_positions(m), sizeof(double) * 3 * (size_t)n);
  mem_moduli_t kc = {.kappa_b = 0.1, .bending_law = MEM_BENDING_COSINE}, kh = kc;
  kh.bending_law = MEM_BENDING_HARMONIC;
  double ec, eh;
  for (int i = 0; i < 3 * n; i++) x[i] *= 1 + 0.002 * urand(); /* small: u ~ 1e-2 */
  CHECK(mem_bending_forces(m, &kc, x, NULL, &ec) == RC_OK &&
            mem_bending_forces(m, &kh, x, NULL, &eh) == RC_OK, "energies");
  printf("small deviations: E cosine %.6e, harmonic %.6e\n", ec, eh);
  CHECK(ec > 0 && fabs(eh / ec - 1) < 1e-3, "small angles: the laws agree (%.2e)", eh / ec - 1);
  /* node 0 pushed to 1.6 of the way through the centre-ward side: its
   * edges' dihedral deviations pass 90 degrees */
  for (int a = 0; a < 3; a++) x[a] *= -0.2;
  double *fc = calloc(3 * (size_t)n, sizeof *fc), *fh = calloc(3 * (size_t)n, sizeof *fh);
  CHECK(mem_bending_forces(m, &kc, x, fc, &ec) == RC_OK &&
            mem_bending_forces(m, &kh, x, fh, &eh) == RC_OK, "energies");
  /* the restoring force on the pushed node, outward (along -x0 now) */
  const double out_c = -(fc[0] * x[0] + fc[1] * x[1] + fc[2] * x[2]),
               out_h = -(fh[0] * x[0] + fh[1] * x[1] + fh[2] * x[2]);
  printf("node pushed through: E cosine %.6e, harmonic %.6e; outward force %.4g, %.4g\n", ec, eh,
         out_c, out_h);
  CHECK(eh > ec, "a fold: the harmonic energy exceeds the cosine's (%.3g vs %.3g)", eh, ec);
  /* u / sin(u) is 1.3 at u = 70 degrees and 2.4 at 120; measured: 1.54 */
  CHECK(out_h > 1.3 * out_c && out_c > 0, "a fold: the harmonic law pushes the node back harder "
        "(%.3g vs %.3g)", out_h, out_c);
  free(fc);
  free(fh);
  free(x);
  mem_mesh_free(m);
}

int main(void) {
  const mem_bending_law C = MEM_BENDING_COSINE, H = MEM_BENDING_HARMONIC;
  run_mesh("rbc n=4 r=1", MEM_SHAPE_RBC, 4, 1.0, 0.0, MEM_LAW_SKALAK, C);
  run_mesh("rbc n=5 r=9 far", MEM_SHAPE_RBC, 5, 9.0, 60.0, MEM_LAW_SKALAK, C);
  run_mesh("sphere n=3 r=2", MEM_SHAPE_SPHERE, 3, 2.0, 1.0, MEM_LAW_SKALAK, C);
  run_mesh("ellipsoid n=3", MEM_SHAPE_ELLIPSOID, 3, 1.5, -2.0, MEM_LAW_SKALAK, C);
  run_mesh("rbc n=4 neo-Hookean", MEM_SHAPE_RBC, 4, 1.0, 0.0, MEM_LAW_NEOHOOKEAN, C);
  run_mesh("rbc n=4 harmonic bend", MEM_SHAPE_RBC, 4, 1.0, 0.0, MEM_LAW_SKALAK, H);
  run_mesh("rbc n=5 r=9 harmonic", MEM_SHAPE_RBC, 5, 9.0, 60.0, MEM_LAW_SKALAK, H);
  bending_laws();
  RC_TEST_END();
}
