/* Bending (eq_bending_energy), discretised on the dihedral angles of the
 * edges with cotangent weights from the reference mesh:
 *
 *   E_B = 2 kB sum_e w_e [1 - cos(theta_e - theta0_e)],
 *   w_e = 1 / (cot alpha0_e + cot beta0_e),
 *
 * theta_e the signed angle between the outward normals of the two faces of
 * edge e (> 0 where the surface is convex), theta0_e its reference value
 * (spontaneous curvature from the reference shape, as in the paper), and
 * alpha0, beta0 the reference angles opposite e.
 *
 * Why this form.  For small angles 2[1 - cos u] = u^2, so E_B is the
 * dihedral energy of Krueger/HemeLB (physics.md §2.2) with a per-edge
 * constant.  On a smooth surface theta_e = |S d_e| with S the shape operator
 * and d_e the vector joining the circumcentres of the two faces,
 * |d_e| = (l_e/2)(cot alpha + cot beta); hence w_e theta_e^2 = A_e |S n_e|^2
 * with A_e the edge's share of the area, and summing over the three edge
 * directions gives kB/2 int (c1^2 + c2^2) dA = kB/2 int (c1 + c2)^2 dA
 * - kB int K dA: Helfrich with bending rigidity kB (H = c1 + c2 in
 * eq_bending_energy) less the topological constant 4 pi kB of a closed
 * genus-0 surface, which exerts no force.  On a sphere E_B -> 4 pi kB
 * (theta0 = 0) on any mesh, O(h^2), which the tests check; the unweighted
 * sum would carry the mesh's irregularity (about 1 % at n = 9).  For
 * equilateral triangles w_e = sqrt(3)/2, i.e. E_B = (sqrt(3)/2) kB sum
 * theta^2: HemeLB's sqrt(3) kB' sum theta^2 has kB' = kB/2.
 * 1 - cos avoids atan2: cos(theta - theta0) = cos theta cos theta0
 * + sin theta sin theta0 from normal products alone. */
#include <math.h>

#include "mem_forces.h"
#include "mem_impl.h"

rc_status mem_bending_forces(const mem_mesh_t *m, const mem_moduli_t *k,
                             const double *restrict x, double *restrict f,
                             double *energy) {
  if (k->kappa_b == 0) {
    if (energy) *energy = 0;
    return RC_OK;
  }
  double area, volume;
  return mem_bending_kernel_(m, k, x, f, energy, &area, &volume);
}

/* The element algebra of MEM_BLOCK edges, one per SIMD lane (the lanes
 * are consecutive edges of one cell, or one edge of MEM_BATCH cells).
 * In: ed = x2 - x1, ta = xa - x1, tb = xb - x2, r1 = x1 - o, the reference
 * cos0/sin0/w per lane and a weight `on` (0 for padding lanes).  Out: the
 * forces on the four nodes, and per lane the energy, the lane's share of
 * 6 A (|N_a| + |N_b|) and of 18 V ((x1 - o).(N_a + N_b)), and a health
 * value <= 0 (or NaN) when a neighbouring triangle has collapsed. */
static inline __attribute__((always_inline)) void edge_block(
    double kb, const double (*ed)[MEM_BLOCK], const double (*ta)[MEM_BLOCK],
    const double (*tb)[MEM_BLOCK], const double (*r1)[MEM_BLOCK],
    const double *rc, const double *rs, const double *rw, const double *on,
    double (*ua)[MEM_BLOCK], double (*ub)[MEM_BLOCK], double (*u1)[MEM_BLOCK],
    double (*u2)[MEM_BLOCK], double *en, double *ar, double *vo,
    double *health, const int harmonic) {
#pragma omp simd
  for (int j = 0; j < MEM_BLOCK; j++) {
    /* Plain scalars, so that the loop vectorises. */
    const double ex = ed[0][j], ey = ed[1][j], ez = ed[2][j];
    const double ax = ta[0][j], ay = ta[1][j], az = ta[2][j];
    const double bx = tb[0][j], by = tb[1][j], bz = tb[2][j];
    /* N_a = e x t_a (2 A_a n_a), N_b = t_b x e (2 A_b n_b). */
    const double nax = ey * az - ez * ay, nay = ez * ax - ex * az,
                 naz = ex * ay - ey * ax;
    const double nbx = by * ez - bz * ey, nby = bz * ex - bx * ez,
                 nbz = bx * ey - by * ex;
    const double na2 = nax * nax + nay * nay + naz * naz;
    const double nb2 = nbx * nbx + nby * nby + nbz * nbz;
    const double le2 = ex * ex + ey * ey + ez * ez;
    /* One division and three roots for all the reciprocals. */
    const double sa = sqrt(na2), sb = sqrt(nb2), le = sqrt(le2);
    const double w = sa * sb;
    ar[j] = on[j] * (sa + sb);
    vo[j] = on[j] * (r1[0][j] * (nax + nbx) + r1[1][j] * (nay + nby) +
                     r1[2][j] * (naz + nbz));
    const double dd = w * le * na2 * nb2;
    health[j] = dd;
    const double rd = 1.0 / dd;
    const double inv_w = rd * le * na2 * nb2; /* 1/(|N_a| |N_b|) */
    const double inv_le = rd * w * na2 * nb2; /* 1/|e| */
    const double inv_na2 = rd * w * le * nb2, inv_nb2 = rd * w * le * na2;
    /* cos theta = n_a.n_b, sin theta = (n_a x n_b).e/|e|. */
    const double cx = nay * nbz - naz * nby, cy = naz * nbx - nax * nbz,
                 cz = nax * nby - nay * nbx;
    const double cth = (nax * nbx + nay * nby + naz * nbz) * inv_w;
    const double sth = (cx * ex + cy * ey + cz * ez) * inv_w * inv_le;
    const double kw = 2.0 * kb * rw[j] * on[j];
    /* sin and cos of u = theta - theta0 */
    const double su = sth * rc[j] - cth * rs[j], cu = cth * rc[j] + sth * rs[j];
    /* harmonic: E = kB w u^2, dE/du = kw u; cosine: E = kw (1 - cos u), dE/du = kw sin u */
    const double uu = harmonic ? atan2(su, cu) : su;
    en[j] = harmonic ? 0.5 * kw * uu * uu : kw * (1.0 - cu);
    /* dE/dtheta = kw sin u or kw u (uu above); f = -dE/dtheta dtheta/dx
     * with dtheta/dx_a = -|e| n_a/(2A_a), dtheta/dx_b = -|e| n_b/(2A_b),
     * dtheta/dx_2 = -p_a u_a - p_b u_b (p the projections of x_a - x_1,
     * x_b - x_1 on e over |e|^2) and dtheta/dx_1 the rest (sum zero). */
    const double g = -kw * uu;
    const double ga = -g * le * inv_na2, gb = -g * le * inv_nb2;
    const double il2 = inv_le * inv_le;
    const double pa1 = (ax * ex + ay * ey + az * ez) * il2;
    const double pb1 = (bx * ex + by * ey + bz * ez) * il2 + 1.0;
    const double uax = ga * nax, uay = ga * nay, uaz = ga * naz;
    const double ubx = gb * nbx, uby = gb * nby, ubz = gb * nbz;
    ua[0][j] = uax;
    ua[1][j] = uay;
    ua[2][j] = uaz;
    ub[0][j] = ubx;
    ub[1][j] = uby;
    ub[2][j] = ubz;
    const double u2x = -pa1 * uax - pb1 * ubx, u2y = -pa1 * uay - pb1 * uby,
                 u2z = -pa1 * uaz - pb1 * ubz;
    u2[0][j] = u2x;
    u2[1][j] = u2y;
    u2[2][j] = u2z;
    u1[0][j] = -uax - ubx - u2x;
    u1[1][j] = -uay - uby - u2y;
    u1[2][j] = -uaz - ubz - u2z;
  }
}

/* Two copies of the inlined kernel, one per law: the cosine one stays
 * vectorised (the harmonic one calls atan2). */
static inline __attribute__((always_inline)) void edge_block_law(
    int harmonic, double kb, const double (*ed)[MEM_BLOCK], const double (*ta)[MEM_BLOCK],
    const double (*tb)[MEM_BLOCK], const double (*r1)[MEM_BLOCK], const double *rc,
    const double *rs, const double *rw, const double *on, double (*ua)[MEM_BLOCK],
    double (*ub)[MEM_BLOCK], double (*u1)[MEM_BLOCK], double (*u2)[MEM_BLOCK], double *en,
    double *ar, double *vo, double *health) {
  if (harmonic)
    edge_block(kb, ed, ta, tb, r1, rc, rs, rw, on, ua, ub, u1, u2, en, ar, vo, health, 1);
  else
    edge_block(kb, ed, ta, tb, r1, rc, rs, rw, on, ua, ub, u1, u2, en, ar, vo, health, 0);
}

#define MEM_C2(a) ((const double(*)[MEM_BLOCK])(a))

/* The edge loop.  It also returns the total area and volume, which come
 * almost free from the face normals it has anyway (each face is seen by
 * its three edges, and (x - o).N_f is the same for every node x of face
 * f): A = sum_e (|N_a| + |N_b|)/6, V = sum_e (x_1 - o).(N_a + N_b)/18.
 * mem_forces uses them to skip the totals pass of the penalties. */
rc_status mem_bending_kernel_(const mem_mesh_t *m, const mem_moduli_t *k,
                              const double *restrict x, double *restrict f,
                              double *energy, double *area, double *volume) {
  const double kb = k->kappa_b;
  const int harmonic = k->bending_law == MEM_BENDING_HARMONIC;
  const double *o = x;
  double at = 0, vt = 0, etot = 0;
  const int *restrict edge = m->edge;
  const mem_edge_ref_t *restrict ref = m->eref;
  for (int e0 = 0; e0 < m->ne; e0 += MEM_BLOCK) {
    const int nb = m->ne - e0 < MEM_BLOCK ? m->ne - e0 : MEM_BLOCK;
    double ed[3][MEM_BLOCK], ta[3][MEM_BLOCK], tb[3][MEM_BLOCK],
        r1[3][MEM_BLOCK];
    double ua[3][MEM_BLOCK], ub[3][MEM_BLOCK], u1[3][MEM_BLOCK],
        u2[3][MEM_BLOCK];
    double health[MEM_BLOCK], rc[MEM_BLOCK], rs[MEM_BLOCK], rw[MEM_BLOCK],
        on[MEM_BLOCK], en[MEM_BLOCK], ar[MEM_BLOCK], vo[MEM_BLOCK];
    /* A short last block repeats its last edge with weight 0, so that the
     * SIMD loop always has MEM_BLOCK lanes. */
    for (int j = 0; j < MEM_BLOCK; j++) {
      const int q = e0 + (j < nb ? j : nb - 1);
      const int *v = edge + 4 * q;
      const double *x1 = x + 3 * v[0], *x2 = x + 3 * v[1], *xa = x + 3 * v[2],
                   *xb = x + 3 * v[3];
      for (int d = 0; d < 3; d++) {
        ed[d][j] = x2[d] - x1[d];
        r1[d][j] = x1[d] - o[d];
        ta[d][j] = xa[d] - x1[d];
        tb[d][j] = xb[d] - x2[d];
      }
      rc[j] = ref[q].cos0;
      rs[j] = ref[q].sin0;
      rw[j] = ref[q].w;
      on[j] = j < nb;
    }
    edge_block_law(harmonic, kb, MEM_C2(ed), MEM_C2(ta), MEM_C2(tb), MEM_C2(r1), rc, rs, rw,
                   on, ua, ub, u1, u2, en, ar, vo, health);
    for (int j = 0; j < nb; j++) {
      if (!(health[j] > 0)) {
        const int *v = edge + 4 * (e0 + j);
        return rc_error(RC_EUNSTABLE, "cell %d: bending: a triangle next to "
                        "edge %d (nodes %d-%d) has collapsed to zero area",
                        m->cell_id, e0 + j, v[0], v[1]);
      }
      etot += en[j];
      at += ar[j];
      vt += vo[j];
    }
    if (!f) continue;
    for (int j = 0; j < nb; j++) {
      const int *v = edge + 4 * (e0 + j);
      double *f1 = f + 3 * v[0], *f2 = f + 3 * v[1], *fa = f + 3 * v[2],
             *fb = f + 3 * v[3];
      for (int d = 0; d < 3; d++) {
        f1[d] += u1[d][j];
        f2[d] += u2[d][j];
        fa[d] += ua[d][j];
        fb[d] += ub[d][j];
      }
    }
  }
  if (energy) *energy = etot;
  *area = at / 6.0;
  *volume = vt / 18.0;
  return RC_OK;
}

/* MEM_BATCH cells at once, one per lane; x and f interleaved by cell
 * (mem_forces.h).  Forces are added to f; per cell energy, area, volume
 * are written.  Every load and store is a contiguous vector. */
rc_status mem_bending_batch_(const mem_mesh_t *m, const mem_moduli_t *k,
                             const double *restrict x, double *restrict f,
                             double *energy, double *area, double *volume) {
  const double kb = k->kappa_b;
  const int harmonic = k->bending_law == MEM_BENDING_HARMONIC;
  const int *restrict edge = m->edge;
  const mem_edge_ref_t *restrict ref = m->eref;
  const int L = MEM_BLOCK;
  double etot[MEM_BLOCK] = {0}, at[MEM_BLOCK] = {0}, vt[MEM_BLOCK] = {0};
  double on[MEM_BLOCK];
  for (int j = 0; j < L; j++) on[j] = 1.0;
  for (int e = 0; e < m->ne; e++) {
    const int *v = edge + 4 * e;
    const double *x1 = x + 3 * L * v[0], *x2 = x + 3 * L * v[1],
                 *xa = x + 3 * L * v[2], *xb = x + 3 * L * v[3];
    double ed[3][MEM_BLOCK], ta[3][MEM_BLOCK], tb[3][MEM_BLOCK],
        r1[3][MEM_BLOCK];
    double ua[3][MEM_BLOCK], ub[3][MEM_BLOCK], u1[3][MEM_BLOCK],
        u2[3][MEM_BLOCK];
    double health[MEM_BLOCK], rc[MEM_BLOCK], rs[MEM_BLOCK], rw[MEM_BLOCK],
        en[MEM_BLOCK], ar[MEM_BLOCK], vo[MEM_BLOCK];
    for (int d = 0; d < 3; d++)
#pragma omp simd
      for (int j = 0; j < L; j++) {
        ed[d][j] = x2[d * L + j] - x1[d * L + j];
        r1[d][j] = x1[d * L + j] - x[d * L + j]; /* origin: node 0 */
        ta[d][j] = xa[d * L + j] - x1[d * L + j];
        tb[d][j] = xb[d * L + j] - x2[d * L + j];
      }
    for (int j = 0; j < L; j++) {
      rc[j] = ref[e].cos0;
      rs[j] = ref[e].sin0;
      rw[j] = ref[e].w;
    }
    edge_block_law(harmonic, kb, MEM_C2(ed), MEM_C2(ta), MEM_C2(tb), MEM_C2(r1), rc, rs, rw,
                   on, ua, ub, u1, u2, en, ar, vo, health);
    int bad = 0;
    for (int j = 0; j < L; j++) {
      bad |= !(health[j] > 0);
      etot[j] += en[j];
      at[j] += ar[j];
      vt[j] += vo[j];
    }
    if (bad)
      for (int j = 0; j < L; j++)
        if (!(health[j] > 0))
          return rc_error(RC_EUNSTABLE, "cell %d (lane %d of a batch): "
                          "bending: a triangle next to edge %d (nodes %d-%d) "
                          "has collapsed to zero area",
                          m->cell_id, j, e, v[0], v[1]);
    double *f1 = f + 3 * L * v[0], *f2 = f + 3 * L * v[1],
           *fa = f + 3 * L * v[2], *fb = f + 3 * L * v[3];
    for (int d = 0; d < 3; d++)
#pragma omp simd
      for (int j = 0; j < L; j++) {
        f1[d * L + j] += u1[d][j];
        f2[d * L + j] += u2[d][j];
        fa[d * L + j] += ua[d][j];
        fb[d * L + j] += ub[d][j];
      }
  }
  for (int j = 0; j < L; j++) {
    energy[j] = etot[j];
    area[j] = at[j] / 6.0;
    volume[j] = vt[j] / 18.0;
  }
  return RC_OK;
}
