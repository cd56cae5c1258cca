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
                             const double *x, double *f, double *energy) {
  const double kb = k->kappa_b;
  if (kb == 0) {
    if (energy) *energy = 0;
    return RC_OK;
  }
  const int *edge = m->edge;
  const mem_edge_ref_t *ref = m->eref;
  double etot = 0;
  for (int e = 0; e < m->ne; e++) {
    const int i1 = 3 * edge[4 * e], i2 = 3 * edge[4 * e + 1],
              ia = 3 * edge[4 * e + 2], ib = 3 * edge[4 * e + 3];
    double ed[3], ta[3], tb[3], na[3], nb[3], c[3];
    mem_sub3_(x + i2, x + i1, ed);
    mem_sub3_(x + ia, x + i1, ta);
    mem_sub3_(x + ib, x + i2, tb);
    mem_cross3_(ed, ta, na); /* 2 A_a n_a, face (v1, v2, a) */
    mem_cross3_(tb, ed, nb); /* 2 A_b n_b, face (v2, v1, b) */
    const double na2 = mem_dot3_(na, na), nb2 = mem_dot3_(nb, nb);
    const double le2 = mem_dot3_(ed, ed);
    if (!(na2 > 0 && nb2 > 0 && le2 > 0))
      return rc_error(RC_EUNSTABLE, "cell %d: bending: a triangle next to "
                      "edge %d (nodes %d-%d) has collapsed to zero area",
                      m->cell_id, e, i1 / 3, i2 / 3);
    const double inv = 1.0 / sqrt(na2 * nb2), le = sqrt(le2);
    mem_cross3_(na, nb, c);
    const double cth = mem_dot3_(na, nb) * inv;
    const double sth = mem_dot3_(c, ed) * inv / le;
    const mem_edge_ref_t r = ref[e];
    const double cd = cth * r.cos0 + sth * r.sin0; /* cos(theta - theta0) */
    etot += 2.0 * kb * r.w * (1.0 - cd);
    if (!f) continue;
    /* dE/dtheta = 2 kB w sin(theta - theta0); f = -dE/dtheta dtheta/dx with
     * dtheta/dx_a = -|e| n_a/(2A_a), dtheta/dx_b = -|e| n_b/(2A_b), and the
     * edge nodes taking the rest so that the sum vanishes. */
    const double g = -2.0 * kb * r.w * (sth * r.cos0 - cth * r.sin0);
    const double ga = -le / na2, gb = -le / nb2;
    const double pa1 = mem_dot3_(ta, ed) / le2;        /* (xa - x1).e/|e|^2 */
    const double pb1 = (mem_dot3_(tb, ed) + le2) / le2; /* (xb - x1).e/|e|^2 */
    for (int d = 0; d < 3; d++) {
      const double ua = ga * na[d], ub = gb * nb[d];
      /* dtheta/dx1 = -(1 - pa1) ua - (1 - pb1) ub; dtheta/dx2 = -pa1 ua - pb1 ub */
      const double u2 = -pa1 * ua - pb1 * ub;
      const double u1 = -ua - ub - u2;
      f[ia + d] += g * ua;
      f[ib + d] += g * ub;
      f[i1 + d] += g * u1;
      f[i2 + d] += g * u2;
    }
  }
  if (energy) *energy = etot;
  return RC_OK;
}
