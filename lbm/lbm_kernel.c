/* The fused collide-and-stream update in the AA pattern.
 *
 * Populations live in one array per direction (structure of arrays).  At
 * even time the layout is the natural one, f_i(x) in f[i][x]; an even step
 * reads f[i][x] and writes the post-collision f_i into f[opp(i)][x] (no
 * neighbour is touched).  An odd step reads f_i(x) from f[opp(i)][x - c_i]
 * and writes the post-collision f_i to f[i][x + c_i], which restores the
 * natural layout.  Both are "read f_i through pointer q_i, write f_i into
 * q_opp(i)", so one kernel serves both parities; each memory location is
 * read and written by exactly one node, so the update is in place and the
 * x loop vectorises.  Traffic: 19 loads and 19 stores of the same lines per
 * node, 304 bytes, with no write-allocate of a second lattice. */
#include <math.h>
#include <omp.h>

#include "lbm_impl.h"
#include "lbm_mpi.h"

typedef lbm_kparams_t kparams_t;

enum { FORCE_NONE = 0, FORCE_UNIFORM = 1, FORCE_FIELD = 2 };

/* TRT collision with Guo forcing; BGK is the case omm == omp. */
static inline __attribute__((always_inline)) void run(
    double *const *restrict q, long n, const kparams_t *kp, const int fmode,
    const double *restrict fx, const double *restrict fy,
    const double *restrict fz, lbm_reduce_t *r) {
  double *restrict q0 = q[0], *restrict q1 = q[1], *restrict q2 = q[2],
                   *restrict q3 = q[3], *restrict q4 = q[4],
                   *restrict q5 = q[5], *restrict q6 = q[6],
                   *restrict q7 = q[7], *restrict q8 = q[8],
                   *restrict q9 = q[9], *restrict q10 = q[10],
                   *restrict q11 = q[11], *restrict q12 = q[12],
                   *restrict q13 = q[13], *restrict q14 = q[14],
                   *restrict q15 = q[15], *restrict q16 = q[16],
                   *restrict q17 = q[17], *restrict q18 = q[18];
  const double omp = kp->omp, omm = kp->omm, sp = kp->sp, sm = kp->sm;
  double mass = 0, umax2 = r->umax2, dmax = r->drhomax;
#pragma omp simd reduction(+ : mass) reduction(max : umax2, dmax)
  for (long k = 0; k < n; k++) {
    const double f0 = q0[k], f1 = q1[k], f2 = q2[k], f3 = q3[k], f4 = q4[k],
                 f5 = q5[k], f6 = q6[k], f7 = q7[k], f8 = q8[k], f9 = q9[k],
                 f10 = q10[k], f11 = q11[k], f12 = q12[k], f13 = q13[k],
                 f14 = q14[k], f15 = q15[k], f16 = q16[k], f17 = q17[k],
                 f18 = q18[k];
    const double rho = f0 + f1 + f2 + f3 + f4 + f5 + f6 + f7 + f8 + f9 + f10 +
                       f11 + f12 + f13 + f14 + f15 + f16 + f17 + f18;
    double jx = f1 + f4 + f5 + f6 + f7 - f10 - f13 - f14 - f15 - f16;
    double jy = f2 + f4 - f5 + f8 + f9 - f11 - f13 + f14 - f17 - f18;
    double jz = f3 + f6 - f7 + f8 - f9 - f12 - f15 + f16 - f17 + f18;
    double Fx = 0, Fy = 0, Fz = 0;
    if (fmode == FORCE_UNIFORM) {
      Fx = kp->F[0];
      Fy = kp->F[1];
      Fz = kp->F[2];
    } else if (fmode == FORCE_FIELD) {
      Fx = kp->F[0] + fx[k];
      Fy = kp->F[1] + fy[k];
      Fz = kp->F[2] + fz[k];
    }
    if (fmode != FORCE_NONE) {
      jx += 0.5 * Fx;
      jy += 0.5 * Fy;
      jz += 0.5 * Fz;
    }
    const double ir = 1.0 / rho;
    const double ux = jx * ir, uy = jy * ir, uz = jz * ir;
    const double usq = ux * ux + uy * uy + uz * uz;
    mass += rho;
    umax2 = usq > umax2 ? usq : umax2;
    const double dr = fabs(rho - 1.0);
    dmax = dr > dmax ? dr : dmax;
    const double base = 1.0 - 1.5 * usq;
    const double uF = ux * Fx + uy * Fy + uz * Fz;

    /* rest population: even moments only */
    {
      const double feq = (1. / 3) * rho * base;
      double out = f0 - omp * (f0 - feq);
      if (fmode != FORCE_NONE) out += sp * (1. / 3) * (-3.0 * uF);
      q0[k] = out;
    }
    /* One opposite pair (a, b = opp(a)) with c_a = (cx, cy, cz). */
#define PAIR(fa, fb, qa, qb, w, cu_expr, cF_expr)                          \
  {                                                                        \
    const double cu = (cu_expr);                                           \
    const double ep = (w) * rho * (base + 4.5 * cu * cu);                  \
    const double em = (w) * rho * 3.0 * cu;                                \
    const double pp = 0.5 * ((fa) + (fb)), pm = 0.5 * ((fa) - (fb));       \
    const double cp = omp * (pp - ep), cm = omm * (pm - em);               \
    double oa = (fa)-cp - cm, ob = (fb)-cp + cm;                           \
    if (fmode != FORCE_NONE) {                                             \
      const double cF = (cF_expr);                                         \
      const double Sp = (w) * (9.0 * cu * cF - 3.0 * uF), Sm = (w)*3.0 * cF; \
      oa += sp * Sp + sm * Sm;                                             \
      ob += sp * Sp - sm * Sm;                                             \
    }                                                                      \
    qb[k] = oa; /* post-collision f_a goes to the slot of opp(a) */        \
    qa[k] = ob;                                                            \
  }
    PAIR(f1, f10, q1, q10, 1. / 18, ux, Fx)
    PAIR(f2, f11, q2, q11, 1. / 18, uy, Fy)
    PAIR(f3, f12, q3, q12, 1. / 18, uz, Fz)
    PAIR(f4, f13, q4, q13, 1. / 36, ux + uy, Fx + Fy)
    PAIR(f5, f14, q5, q14, 1. / 36, ux - uy, Fx - Fy)
    PAIR(f6, f15, q6, q15, 1. / 36, ux + uz, Fx + Fz)
    PAIR(f7, f16, q7, q16, 1. / 36, ux - uz, Fx - Fz)
    PAIR(f8, f17, q8, q17, 1. / 36, uy + uz, Fy + Fz)
    PAIR(f9, f18, q9, q18, 1. / 36, uy - uz, Fy - Fz)
#undef PAIR
  }
  r->mass += mass;
  r->umax2 = umax2;
  r->drhomax = dmax;
}

static kparams_t kernel_params(const lbm_t *lb);
static int kernel_fmode(const lbm_t *lb);

static void run_mode(double *const *q, long n, const kparams_t *kp, int fmode,
                     const double *fx, const double *fy, const double *fz,
                     lbm_reduce_t *r) {
  switch (fmode) {
    case FORCE_NONE: run(q, n, kp, FORCE_NONE, fx, fy, fz, r); break;
    case FORCE_UNIFORM: run(q, n, kp, FORCE_UNIFORM, fx, fy, fz, r); break;
    default: run(q, n, kp, FORCE_FIELD, fx, fy, fz, r); break;
  }
}

void lbm_kernel_setup(const lbm_t *lb, lbm_kparams_t *kp, int *fmode) {
  *kp = kernel_params(lb);
  *fmode = kernel_fmode(lb);
}

void lbm_kernel_run(double *const *q, long n, const lbm_kparams_t *kp, int fmode,
                    lbm_reduce_t *r) {
  run_mode(q, n, kp, fmode, NULL, NULL, NULL, r);
}

void lbm_kernel_run_field(double *const *q, long n, const lbm_kparams_t *kp, const double *fx,
                          const double *fy, const double *fz, lbm_reduce_t *r) {
  run_mode(q, n, kp, FORCE_FIELD, fx, fy, fz, r);
}

static inline int wrap(int a, int n) { return a < 0 ? a + n : (a >= n ? a - n : a); }

/* Row pointers and x shifts of the 19 read pointers for row (y, z). */
static void row_setup(const lbm_t *lb, int odd, int y, int z, double *p[Q],
                      int shift[Q]) {
  const int ny = lb->p.ny, nz = lb->p.nz;
  const long row = lbm_idx(lb, 0, y, z);
  for (int i = 0; i < Q; i++) {
    if (!odd) {
      p[i] = lb->f[i] + row;
      shift[i] = 0;
      continue;
    }
    int zz = z - CZ[i];
    if (lb->p.walls && (zz < 0 || zz >= nz)) {
      /* Halfway bounce-back: the population arrives from this very node,
       * where the previous step left it in slot i. */
      p[i] = lb->f[i] + row;
      shift[i] = 0;
      continue;
    }
    int yy = wrap(y - CY[i], ny);
    zz = wrap(zz, nz);
    p[i] = lb->f[lbm_opp(i)] + lbm_idx(lb, 0, yy, zz);
    shift[i] = -CX[i];
  }
}

int lbm_threads(const lbm_t *lb) {
  /* Small lattices run on one thread: below ~16k nodes the fork/join of a
   * parallel region per step costs more than the update itself. */
  if (lb->dist) return lbm_mpi_threads(lb);
  return lb->p.nthreads > 0 ? lb->p.nthreads : (lb->n < 16384 ? 1 : omp_get_max_threads());
}

static kparams_t kernel_params(const lbm_t *lb) {
  kparams_t kp = {.omp = lb->omega_p, .omm = lb->omega_m,
                  .sp = 1.0 - 0.5 * lb->omega_p, .sm = 1.0 - 0.5 * lb->omega_m,
                  .F = {lb->p.force[0], lb->p.force[1], lb->p.force[2]}};
  return kp;
}

static int kernel_fmode(const lbm_t *lb) {
  return lb->force[0] ? FORCE_FIELD : (lb->has_force ? FORCE_UNIFORM : FORCE_NONE);
}

/* The force field of row (y, z), or NULL where it is zero all along: the
 * row then takes the kernel without the field's loads and arithmetic,
 * which gives the same numbers (F = F0 + 0 and every forcing term is an
 * exact zero). */
static int field_row(const lbm_t *lb, int y, int z, const double **fx, const double **fy,
                     const double **fz) {
  const long row = lbm_idx(lb, 0, y, z);
  if (!lb->force[0] || !lb->frow[(long)z * lb->p.ny + y]) {
    *fx = *fy = *fz = NULL;
    return 0;
  }
  *fx = lb->force[0] + row;
  *fy = lb->force[1] + row;
  *fz = lb->force[2] + row;
  return 1;
}

/* The nodes [lo, hi) of a row that take the vectorised run; the others
 * (odd steps: the two x ends, whose neighbours wrap) go one by one. */
static void row_interior(int nx, int odd, int *lo, int *hi) {
  *lo = 0;
  *hi = nx;
  if (odd) {
    *lo = nx > 2 ? 1 : 0;
    *hi = nx > 2 ? nx - 1 : 0;
  }
}

/* The kernel's reductions merged into the three totals. */
static void reduce_merge(const lbm_reduce_t *r, double *mass, double *umax2, double *dmax) {
  *mass += r->mass;
  *umax2 = r->umax2 > *umax2 ? r->umax2 : *umax2;
  *dmax = r->drhomax > *dmax ? r->drhomax : *dmax;
}

/* One row (y, z) of the update, its reductions added to *r. */
static void kernel_row(const lbm_t *lb, int odd, int y, int z, const kparams_t *kp, int fmode,
                       lbm_reduce_t *r) {
  const int nx = lb->p.nx;
  double *p[Q], *q[Q];
  int shift[Q];
  row_setup(lb, odd, y, z, p, shift);
  const double *fx, *fy, *fz;
  if (!field_row(lb, y, z, &fx, &fy, &fz) && fmode == FORCE_FIELD)
    fmode = lb->has_force ? FORCE_UNIFORM : FORCE_NONE;
  int lo, hi;
  row_interior(nx, odd, &lo, &hi);
  if (hi > lo) {
    for (int i = 0; i < Q; i++) q[i] = p[i] + shift[i] + lo;
    run_mode(q, hi - lo, kp, fmode, fx ? fx + lo : NULL, fy ? fy + lo : NULL,
             fz ? fz + lo : NULL, r);
  }
  /* x edges of odd steps (all nodes when nx <= 2): wrapped neighbours. */
  for (int x = 0; x < nx; x++) {
    if (x >= lo && x < hi) continue;
    for (int i = 0; i < Q; i++) q[i] = p[i] + wrap(x + shift[i], nx);
    run_mode(q, 1, kp, fmode, fx ? fx + x : NULL, fy ? fy + x : NULL, fz ? fz + x : NULL, r);
  }
}

void lbm_kernel_step(lbm_t *lb, lbm_reduce_t *out) {
  const int ny = lb->p.ny, nz = lb->p.nz;
  const int odd = (int)(lb->t & 1);
  const kparams_t kp = kernel_params(lb);
  const int fmode = kernel_fmode(lb);
  double mass = 0, umax2 = 0, dmax = 0;
  const long rows = (long)ny * nz;
  const int nt = lbm_threads(lb);
#pragma omp parallel for schedule(static) reduction(+ : mass) \
    reduction(max : umax2, dmax) num_threads(nt)
  for (long rz = 0; rz < rows; rz++) {
    lbm_reduce_t r = {0, 0, 0};
    kernel_row(lb, odd, (int)(rz % ny), (int)(rz / ny), &kp, fmode, &r);
    reduce_merge(&r, &mass, &umax2, &dmax);
  }
  out->mass = mass;
  out->umax2 = umax2;
  out->drhomax = dmax;
}

/* Guo velocity along a run of n nodes read through q (kernel addressing);
 * jx0, jy0: a moving-wall correction of the momentum. */
static inline __attribute__((always_inline)) void vel_run_mode(
    const int field, const double *const *q, long n, const double *F0,
    const double *restrict fx, const double *restrict fy, const double *restrict fz,
    double jx0, double jy0, double *restrict ux, double *restrict uy, double *restrict uz) {
  const double *restrict q0 = q[0], *restrict q1 = q[1], *restrict q2 = q[2],
                         *restrict q3 = q[3], *restrict q4 = q[4], *restrict q5 = q[5],
                         *restrict q6 = q[6], *restrict q7 = q[7], *restrict q8 = q[8],
                         *restrict q9 = q[9], *restrict q10 = q[10], *restrict q11 = q[11],
                         *restrict q12 = q[12], *restrict q13 = q[13], *restrict q14 = q[14],
                         *restrict q15 = q[15], *restrict q16 = q[16], *restrict q17 = q[17],
                         *restrict q18 = q[18];
  const double F0x = F0[0], F0y = F0[1], F0z = F0[2];
#pragma omp simd
  for (long k = 0; k < n; k++) {
    const double f0 = q0[k], f1 = q1[k], f2 = q2[k], f3 = q3[k], f4 = q4[k], f5 = q5[k],
                 f6 = q6[k], f7 = q7[k], f8 = q8[k], f9 = q9[k], f10 = q10[k], f11 = q11[k],
                 f12 = q12[k], f13 = q13[k], f14 = q14[k], f15 = q15[k], f16 = q16[k],
                 f17 = q17[k], f18 = q18[k];
    /* scalars, not an array: an array in the loop kept it scalar */
    const double rho = f0 + f1 + f2 + f3 + f4 + f5 + f6 + f7 + f8 + f9 + f10 + f11 + f12 + f13 +
                       f14 + f15 + f16 + f17 + f18;
    const double jx = f1 + f4 + f5 + f6 + f7 - f10 - f13 - f14 - f15 - f16;
    const double jy = f2 + f4 - f5 + f8 + f9 - f11 - f13 + f14 - f17 - f18;
    const double jz = f3 + f6 - f7 + f8 - f9 - f12 - f15 + f16 - f17 + f18;
    const double Fx = F0x + (field ? fx[k] : 0), Fy = F0y + (field ? fy[k] : 0),
                 Fz = F0z + (field ? fz[k] : 0);
    const double ir = 1.0 / rho;
    ux[k] = (jx + jx0 + 0.5 * Fx) * ir;
    uy[k] = (jy + jy0 + 0.5 * Fy) * ir;
    uz[k] = (jz + 0.5 * Fz) * ir;
  }
}

/* the force field's presence a compile-time constant: a conditional load
 * in the loop kept it from vectorising */
static void vel_run(const double *const *q, long n, const double *F0, const double *fx,
                    const double *fy, const double *fz, double jx0, double jy0, double *ux,
                    double *uy, double *uz) {
  if (fx && fy && fz)
    vel_run_mode(1, q, n, F0, fx, fy, fz, jx0, jy0, ux, uy, uz);
  else
    vel_run_mode(0, q, n, F0, fx, fy, fz, jx0, jy0, ux, uy, uz);
}

void lbm_velocity_run(const double *const *q, long n, const double *F0, const double *fx,
                      const double *fy, const double *fz, double jx0, double jy0, double *ux,
                      double *uy, double *uz) {
  vel_run(q, n, F0, fx, fy, fz, jx0, jy0, ux, uy, uz);
}

/* At odd time a population that crossed a wall still lacks its moving-wall
 * term (added by the next step): the same momentum for every node of a
 * wall row, jbot for z = 0 and jtop for z = nz - 1. */
void lbm_wall_momenta(const lbm_t *lb, double jbot[3], double jtop[3]) {
  for (int a = 0; a < 3; a++) jbot[a] = jtop[a] = 0;
  for (int i = 1; i < Q; i++) {
    const int o = lbm_opp(i);
    if (CZ[i] == 1) {
      jbot[0] += CX[i] * lb->delta_bot[o];
      jbot[1] += CY[i] * lb->delta_bot[o];
    } else if (CZ[i] == -1) {
      jtop[0] += CX[i] * lb->delta_top[o];
      jtop[1] += CY[i] * lb->delta_top[o];
    }
  }
}

/* The Guo velocity of row (y, z) of the state at parity `odd`. */
static void vel_row(const lbm_t *lb, int odd, int y, int z, const double *jbot,
                    const double *jtop, double *ux, double *uy, double *uz) {
  const int nx = lb->p.nx, nz = lb->p.nz;
  double *p[Q];
  int shift[Q];
  row_setup(lb, odd, y, z, p, shift);
  const long row = lbm_idx(lb, 0, y, z);
  const double *jc = NULL;
  if (odd && lb->p.walls) jc = z == 0 ? jbot : (z == nz - 1 ? jtop : NULL);
  if (nz == 1) jc = NULL;
  const double *fx, *fy, *fz;
  field_row(lb, y, z, &fx, &fy, &fz);
  const double jx0 = jc ? jc[0] : 0, jy0 = jc ? jc[1] : 0;
  const double *q[Q];
  int lo, hi; /* the same split as the kernel */
  row_interior(nx, odd, &lo, &hi);
  if (hi > lo) {
    for (int i = 0; i < Q; i++) q[i] = p[i] + shift[i] + lo;
    vel_run(q, hi - lo, lb->p.force, fx ? fx + lo : NULL, fy ? fy + lo : NULL,
            fz ? fz + lo : NULL, jx0, jy0, ux + row + lo, uy + row + lo, uz + row + lo);
  }
  for (int x = 0; x < nx; x++) {
    if (x >= lo && x < hi) continue;
    for (int i = 0; i < Q; i++) q[i] = p[i] + wrap(x + shift[i], nx);
    vel_run(q, 1, lb->p.force, fx ? fx + x : NULL, fy ? fy + x : NULL, fz ? fz + x : NULL,
            jx0, jy0, ux + row + x, uy + row + x, uz + row + x);
  }
}

/* With walls, planes 0 and nz - 1 get their velocity after the wall pass. */
static int wall_plane(const lbm_t *lb, int z) {
  return lb->p.walls && (z == 0 || z == lb->p.nz - 1);
}

static void vel_plane(const lbm_t *lb, int odd, int z, const double *jbot, const double *jtop,
                      double *ux, double *uy, double *uz) {
  for (int y = 0; y < lb->p.ny; y++) vel_row(lb, odd, y, z, jbot, jtop, ux, uy, uz);
}

/* Guo velocity of every node at the current time, one pass with the
 * kernel's addressing (for interpolating many immersed-boundary points). */
void lbm_velocity_field(const lbm_t *lb, double *restrict ux, double *restrict uy,
                        double *restrict uz) {
  const int ny = lb->p.ny, nz = lb->p.nz;
  const int odd = (int)(lb->t & 1);
  double jbot[3], jtop[3];
  lbm_wall_momenta(lb, jbot, jtop);
  const long rows = (long)ny * nz;
  const int nt = lbm_threads(lb);
#pragma omp parallel for schedule(static) num_threads(nt)
  for (long rz = 0; rz < rows; rz++)
    vel_row(lb, odd, (int)(rz % ny), (int)(rz / ny), jbot, jtop, ux, uy, uz);
}

/* The update with the velocity field of the new state computed in the
 * same sweep, while the planes are in cache: each thread takes a block of
 * z planes, and once it has updated plane z, plane z - 1 has received all
 * its populations (they come from planes z - 2 ... z).  The first and last
 * plane of each block wait for the neighbouring blocks (after a barrier),
 * and with walls the two wall planes wait for the wall pass
 * (lbm_velocity_walls).  The same arithmetic as lbm_velocity_field on the
 * finished step, so the same numbers. */
void lbm_kernel_step_velocity(lbm_t *lb, lbm_reduce_t *out, double *ux, double *uy,
                              double *uz) {
  const int ny = lb->p.ny, nz = lb->p.nz;
  const int odd = (int)(lb->t & 1), next = !odd;
  const kparams_t kp = kernel_params(lb);
  const int fmode = kernel_fmode(lb);
  double jbot[3], jtop[3];
  lbm_wall_momenta(lb, jbot, jtop);
  double mass = 0, umax2 = 0, dmax = 0;
  const int nt = lbm_threads(lb);
#pragma omp parallel num_threads(nt) reduction(+ : mass) reduction(max : umax2, dmax)
  {
    const int t = omp_get_thread_num(), n = omp_get_num_threads();
    const int z0 = (int)((long)nz * t / n), z1 = (int)((long)nz * (t + 1) / n);
    lbm_reduce_t r = {0, 0, 0};
    for (int z = z0; z < z1; z++) {
      for (int y = 0; y < ny; y++) kernel_row(lb, odd, y, z, &kp, fmode, &r);
      const int done = z - 1; /* planes done - 1 ... z are updated */
      if (done > z0 && !wall_plane(lb, done))
        vel_plane(lb, next, done, jbot, jtop, ux, uy, uz);
    }
    reduce_merge(&r, &mass, &umax2, &dmax);
#pragma omp barrier
    for (int z = z0; z < z1; z += (z1 - 1 > z0 ? z1 - 1 - z0 : 1))
      if (!wall_plane(lb, z)) vel_plane(lb, next, z, jbot, jtop, ux, uy, uz);
  }
  out->mass = mass;
  out->umax2 = umax2;
  out->drhomax = dmax;
}

/* The wall planes' velocities, after the wall pass of the step. */
void lbm_velocity_walls(const lbm_t *lb, double *ux, double *uy, double *uz) {
  if (!lb->p.walls) return;
  double jbot[3], jtop[3];
  lbm_wall_momenta(lb, jbot, jtop);
  const int odd = (int)(lb->t & 1);
  vel_plane(lb, odd, 0, jbot, jtop, ux, uy, uz);
  if (lb->p.nz > 1) vel_plane(lb, odd, lb->p.nz - 1, jbot, jtop, ux, uy, uz);
}
