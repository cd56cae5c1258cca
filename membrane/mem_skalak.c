/* Shear elasticity on linear triangles (eq_shear_energy), Skalak in
 * Krueger's convention or neo-Hookean (physics.md §2.1).
 *
 * With the precomputed reference shape functions B = M^-1 (mem_impl.h),
 * F = X B (3x2), C = F^T F, I1 = tr C - 2, I2 = det C - 1 and
 *   dw/dC = w1 Id + w2 adj(C),  dw/dF = 2 F dw/dC,  dw/dX = (dw/dF) B^T,
 * the forces are f_b = -A0 dw/dX[:,0], f_c = -A0 dw/dX[:,1],
 * f_a = -f_b - f_c: exactly -grad of E_S = sum A0 w. */
#include <math.h>

#include "mem_forces.h"
#include "mem_impl.h"

/* Energy only (finite differences, line searches): the same algebra
 * without the forces. */
static double shear_energy(const mem_mesh_t *m, const mem_moduli_t *k,
                           const double *x) {
  const double ks = k->kappa_s, ka = k->kappa_alpha;
  const int nh = k->law == MEM_LAW_NEOHOOKEAN;
  double e = 0;
  for (int t = 0; t < m->nf; t++) {
    const int *v = m->tri + 3 * t;
    const mem_face_ref_t *r = m->fref + t;
    double d1[3], d2[3], F0[3], F1[3];
    mem_sub3_(x + 3 * v[1], x + 3 * v[0], d1);
    mem_sub3_(x + 3 * v[2], x + 3 * v[0], d2);
    for (int d = 0; d < 3; d++) {
      F0[d] = r->b00 * d1[d];
      F1[d] = r->b01 * d1[d] + r->b11 * d2[d];
    }
    const double c11 = mem_dot3_(F0, F0), c12 = mem_dot3_(F0, F1),
                 c22 = mem_dot3_(F1, F1);
    const double i1 = c11 + c22 - 2.0, i2 = c11 * c22 - c12 * c12 - 1.0;
    e += r->a0 * (nh ? ks / 6.0 * (i1 + 1.0 / (i2 + 1.0) - 1.0)
                     : ks / 12.0 * (i1 * i1 + 2.0 * i1 - 2.0 * i2) +
                           ka / 12.0 * i2 * i2);
  }
  return e;
}

/* One block of MEM_BLOCK faces; `shear`, `nh` and `av` are compile-time
 * constants at each call site below, so that the loop has no branches
 * and vectorises. */
static inline __attribute__((always_inline)) void face_block(
    const int shear, const int nh, const int av, double ks, double ka,
    const double *ca, const double *cv, double *es,
    const double (*p1)[MEM_BLOCK],
    const double (*p2)[MEM_BLOCK], const double *a0, const double *b00,
    const double *b01, const double *b11, double (*qa)[MEM_BLOCK],
    double (*qb)[MEM_BLOCK], double (*qc)[MEM_BLOCK]) {
#pragma omp simd
  for (int j = 0; j < MEM_BLOCK; j++) {
    const double d1x = p1[0][j], d1y = p1[1][j], d1z = p1[2][j];
    const double d2x = p2[0][j], d2y = p2[1][j], d2z = p2[2][j];
    double fbx = 0, fby = 0, fbz = 0, fcx = 0, fcy = 0, fcz = 0;
    double vax = 0, vay = 0, vaz = 0;
    es[j] = 0;
    if (shear) {
      /* F = X B: columns F0 = b00 d1, F1 = b01 d1 + b11 d2. */
      const double F0x = b00[j] * d1x, F0y = b00[j] * d1y, F0z = b00[j] * d1z;
      const double F1x = b01[j] * d1x + b11[j] * d2x,
                   F1y = b01[j] * d1y + b11[j] * d2y,
                   F1z = b01[j] * d1z + b11[j] * d2z;
      const double c11 = F0x * F0x + F0y * F0y + F0z * F0z;
      const double c12 = F0x * F1x + F0y * F1y + F0z * F1z;
      const double c22 = F1x * F1x + F1y * F1y + F1z * F1z;
      const double i1 = c11 + c22 - 2.0, i2 = c11 * c22 - c12 * c12 - 1.0;
      double w1, w2, w;
      if (nh) {
        const double j2 = i2 + 1.0;
        w = ks / 6.0 * (i1 + 1.0 / j2 - 1.0);
        w1 = ks / 6.0;
        w2 = -ks / (6.0 * j2 * j2);
      } else {
        w = ks / 12.0 * (i1 * i1 + 2.0 * i1 - 2.0 * i2) + ka / 12.0 * i2 * i2;
        w1 = ks / 6.0 * (i1 + 1.0);
        w2 = (-ks + ka * i2) / 6.0;
      }
      es[j] = a0[j] * w;
      /* S = dw/dC = w1 Id + w2 adj(C); P = 2 F S; f = -A0 P B^T. */
      const double s11 = w1 + w2 * c22, s12 = -w2 * c12, s22 = w1 + w2 * c11;
      const double sc = -2.0 * a0[j];
      const double p0x = F0x * s11 + F1x * s12, p1x = F0x * s12 + F1x * s22;
      const double p0y = F0y * s11 + F1y * s12, p1y = F0y * s12 + F1y * s22;
      const double p0z = F0z * s11 + F1z * s12, p1z = F0z * s12 + F1z * s22;
      fbx = sc * (p0x * b00[j] + p1x * b01[j]);
      fby = sc * (p0y * b00[j] + p1y * b01[j]);
      fbz = sc * (p0z * b00[j] + p1z * b01[j]);
      fcx = sc * p1x * b11[j];
      fcy = sc * p1y * b11[j];
      fcz = sc * p1z * b11[j];
    }
    if (av) {
      /* N = d1 x d2; dA/dx_b = -n x d2/2, dA/dx_c = n x d1/2,
       * dA/dx_a = -(dA/dx_b + dA/dx_c); dV/dx = N/6 at each node
       * (mem_areavol.c).  Zero-weight lanes (a0 = 0) add nothing. */
      const double on = a0[j] > 0 ? 1.0 : 0.0;
      const double nx = d1y * d2z - d1z * d2y, ny = d1z * d2x - d1x * d2z,
                   nz = d1x * d2y - d1y * d2x;
      const double h = on * 0.5 * ca[j] / sqrt(nx * nx + ny * ny + nz * nz);
      const double v = -on * cv[j] / 6.0;
      fbx += h * (ny * d2z - nz * d2y) + v * nx;
      fby += h * (nz * d2x - nx * d2z) + v * ny;
      fbz += h * (nx * d2y - ny * d2x) + v * nz;
      fcx += -h * (ny * d1z - nz * d1y) + v * nx;
      fcy += -h * (nz * d1x - nx * d1z) + v * ny;
      fcz += -h * (nx * d1y - ny * d1x) + v * nz;
      /* f_a = -(f_b + f_c) + 3 v N: the volume part is the same on all
       * three nodes, everything else sums to zero. */
      vax = 3.0 * v * nx;
      vay = 3.0 * v * ny;
      vaz = 3.0 * v * nz;
    }
    qb[0][j] = fbx;
    qb[1][j] = fby;
    qb[2][j] = fbz;
    qc[0][j] = fcx;
    qc[1][j] = fcy;
    qc[2][j] = fcz;
    qa[0][j] = vax - fbx - fcx;
    qa[1][j] = vay - fby - fcy;
    qa[2][j] = vaz - fbz - fcz;
  }
}

#define MEM_FACE_BLOCK(S, N, A)                                           \
  face_block(S, N, A, ks, ka, cal, cvl, es, (const double(*)[MEM_BLOCK])p1, \
             (const double(*)[MEM_BLOCK])p2, a0, b00, b01, b11, qa, qb, qc)
/* Dispatch to the specialisation without branches in the SIMD loop. */
#define MEM_FACE_DISPATCH()                                         \
  do {                                                              \
    if (shear && !nh) {                                             \
      if (av) MEM_FACE_BLOCK(1, 0, 1); else MEM_FACE_BLOCK(1, 0, 0); \
    } else if (shear) {                                             \
      if (av) MEM_FACE_BLOCK(1, 1, 1); else MEM_FACE_BLOCK(1, 1, 0); \
    } else {                                                        \
      MEM_FACE_BLOCK(0, 0, 1);                                      \
    }                                                               \
  } while (0)

void mem_face_forces_(const mem_mesh_t *m, const mem_moduli_t *k, int shear,
                      double ca, double cv, const double *restrict x,
                      double *restrict f, double *esum) {
  const double ks = shear ? k->kappa_s : 0, ka = shear ? k->kappa_alpha : 0;
  const int nh = k->law == MEM_LAW_NEOHOOKEAN, av = ca != 0 || cv != 0;
  const int *restrict tri = m->tri;
  const mem_face_ref_t *restrict ref = m->fref;
  double etot = 0, cal[MEM_BLOCK], cvl[MEM_BLOCK];
  for (int j = 0; j < MEM_BLOCK; j++) {
    cal[j] = ca;
    cvl[j] = cv;
  }
  for (int t0 = 0; t0 < m->nf; t0 += MEM_BLOCK) {
    const int nb = m->nf - t0 < MEM_BLOCK ? m->nf - t0 : MEM_BLOCK;
    double p1[3][MEM_BLOCK], p2[3][MEM_BLOCK], qa[3][MEM_BLOCK],
        qb[3][MEM_BLOCK], qc[3][MEM_BLOCK], a0[MEM_BLOCK], b00[MEM_BLOCK],
        b01[MEM_BLOCK], b11[MEM_BLOCK], es[MEM_BLOCK];
    /* A short last block repeats its last face with zero weight. */
    for (int j = 0; j < MEM_BLOCK; j++) {
      const int q = t0 + (j < nb ? j : nb - 1);
      const int *v = tri + 3 * q;
      const double *xa = x + 3 * v[0], *xb = x + 3 * v[1], *xc = x + 3 * v[2];
      for (int d = 0; d < 3; d++) {
        p1[d][j] = xb[d] - xa[d];
        p2[d][j] = xc[d] - xa[d];
      }
      a0[j] = j < nb ? ref[q].a0 : 0.0;
      b00[j] = ref[q].b00;
      b01[j] = ref[q].b01;
      b11[j] = ref[q].b11;
    }
    MEM_FACE_DISPATCH();
    for (int j = 0; j < nb; j++) {
      const int *v = tri + 3 * (t0 + j);
      double *fa = f + 3 * v[0], *fb = f + 3 * v[1], *fc = f + 3 * v[2];
      etot += es[j];
      for (int d = 0; d < 3; d++) {
        fa[d] += qa[d][j];
        fb[d] += qb[d][j];
        fc[d] += qc[d][j];
      }
    }
  }
  *esum = etot;
}

/* MEM_BATCH cells at once, one per lane (mem_forces.h layout); ca, cv
 * and the shear energies es per cell. */
void mem_face_batch_(const mem_mesh_t *m, const mem_moduli_t *k, int shear,
                     const double *cal, const double *cvl, int av,
                     const double *restrict x, double *restrict f,
                     double *esum) {
  const double ks = shear ? k->kappa_s : 0, ka = shear ? k->kappa_alpha : 0;
  const int nh = k->law == MEM_LAW_NEOHOOKEAN;
  const int *restrict tri = m->tri;
  const mem_face_ref_t *restrict ref = m->fref;
  const int L = MEM_BLOCK;
  for (int j = 0; j < L; j++) esum[j] = 0;
  for (int t = 0; t < m->nf; t++) {
    const int *v = tri + 3 * t;
    const double *xa = x + 3 * L * v[0], *xb = x + 3 * L * v[1],
                 *xc = x + 3 * L * v[2];
    double p1[3][MEM_BLOCK], p2[3][MEM_BLOCK], qa[3][MEM_BLOCK],
        qb[3][MEM_BLOCK], qc[3][MEM_BLOCK], a0[MEM_BLOCK], b00[MEM_BLOCK],
        b01[MEM_BLOCK], b11[MEM_BLOCK], es[MEM_BLOCK];
    for (int d = 0; d < 3; d++)
#pragma omp simd
      for (int j = 0; j < L; j++) {
        p1[d][j] = xb[d * L + j] - xa[d * L + j];
        p2[d][j] = xc[d * L + j] - xa[d * L + j];
      }
    for (int j = 0; j < L; j++) {
      a0[j] = ref[t].a0;
      b00[j] = ref[t].b00;
      b01[j] = ref[t].b01;
      b11[j] = ref[t].b11;
    }
    MEM_FACE_DISPATCH();
    double *fa = f + 3 * L * v[0], *fb = f + 3 * L * v[1],
           *fc = f + 3 * L * v[2];
    for (int d = 0; d < 3; d++)
#pragma omp simd
      for (int j = 0; j < L; j++) {
        fa[d * L + j] += qa[d][j];
        fb[d * L + j] += qb[d][j];
        fc[d * L + j] += qc[d][j];
      }
    for (int j = 0; j < L; j++) esum[j] += es[j];
  }
}

rc_status mem_shear_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                           const double *restrict x, double *restrict f,
                           double *energy) {
  const int nh = k->law == MEM_LAW_NEOHOOKEAN;
  double es = 0;
  if (!(k->kappa_s == 0 && (nh || k->kappa_alpha == 0))) {
    if (f)
      mem_face_forces_(m, k, 1, 0, 0, x, f, &es);
    else
      es = shear_energy(m, k, x);
  }
  if (energy) *energy = es;
  return RC_OK;
}
