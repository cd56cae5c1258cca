/* Quasi-static squeeze of a capsule between two plates (sec_yieldstress).
 * See mem_squeeze.h for the model and the convergence criterion. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multimin.h>

#include "mem_squeeze.h"
#include "rc_clock.h"

mem_squeeze_params_t mem_squeeze_params_default(void) {
  mem_squeeze_params_t p;
  p.delta_min = 0.005;
  p.delta_max = 0.3;
  p.points = 16;
  p.log_spacing = 1;
  p.wall_stiffness = 100.0;
  p.gtol = 1e-5;
  p.max_iter = 20000;
  p.minimizer = MEM_MIN_BFGS2;
  p.fit_max = 0.05;
  return p;
}

void mem_squeeze_result_free(mem_squeeze_result_t *r) {
  if (!r) return;
  free(r->pt);
  r->pt = NULL;
  r->npoints = 0;
}

typedef struct {
  const mem_mesh_t *m;
  const mem_moduli_t *k;
  double ztop, zbot, kw;
  rc_status st;    /* first failure inside a callback */
} sq_ctx_t;

/* Membrane + wall energy and forces at x. */
static double sq_eval(sq_ctx_t *c, const double *x, double *f, double *e_mem,
                      double *e_wall) {
  double em = 0;
  rc_status st = mem_forces(c->m, c->k, x, f, NULL, NULL, &em);
  if (st != RC_OK && c->st == RC_OK) c->st = st;
  double ew = 0;
  const int n = mem_mesh_nnodes(c->m);
  for (int i = 0; i < n; i++) {
    double z = x[3 * i + 2], pen = 0;
    if (z > c->ztop) pen = z - c->ztop;
    else if (z < c->zbot) pen = z - c->zbot;
    if (pen != 0) {
      ew += 0.5 * c->kw * pen * pen;
      if (f) f[3 * i + 2] -= c->kw * pen;
    }
  }
  if (e_mem) *e_mem = em;
  if (e_wall) *e_wall = ew;
  return em + ew;
}

static double gsl_f(const gsl_vector *v, void *ud) {
  sq_ctx_t *c = ud;
  double e = sq_eval(c, v->data, NULL, NULL, NULL);
  return isfinite(e) ? e : GSL_POSINF;
}
static void gsl_df(const gsl_vector *v, void *ud, gsl_vector *g) {
  sq_ctx_t *c = ud;
  sq_eval(c, v->data, g->data, NULL, NULL);
  for (size_t i = 0; i < g->size; i++) g->data[i] = -g->data[i];
}
static void gsl_fdf(const gsl_vector *v, void *ud, double *e, gsl_vector *g) {
  sq_ctx_t *c = ud;
  *e = sq_eval(c, v->data, g->data, NULL, NULL);
  for (size_t i = 0; i < g->size; i++) g->data[i] = -g->data[i];
  if (!isfinite(*e)) *e = GSL_POSINF;
}

static double max_nodal(const double *g, int n) {
  double mx = 0;
  for (int i = 0; i < n; i++) {
    double s = g[3 * i] * g[3 * i] + g[3 * i + 1] * g[3 * i + 1] +
               g[3 * i + 2] * g[3 * i + 2];
    if (s > mx) mx = s;
  }
  return sqrt(mx);
}

/* Minimises at one separation from x (in/out). */
static rc_status minimise(sq_ctx_t *c, const mem_squeeze_params_t *p,
                          double ftol, double step, double *x,
                          mem_squeeze_point_t *pt) {
  const int n = mem_mesh_nnodes(c->m);
  const size_t dim = 3 * (size_t)n;
  const gsl_multimin_fdfminimizer_type *T =
      p->minimizer == MEM_MIN_CG ? gsl_multimin_fdfminimizer_conjugate_fr
                                 : gsl_multimin_fdfminimizer_vector_bfgs2;
  gsl_multimin_fdfminimizer *s = gsl_multimin_fdfminimizer_alloc(T, dim);
  gsl_vector *v = gsl_vector_alloc(dim);
  if (!s || !v) {
    if (s) gsl_multimin_fdfminimizer_free(s);
    if (v) gsl_vector_free(v);
    return rc_error(RC_ENOMEM, "out of memory for the minimiser");
  }
  memcpy(v->data, x, sizeof(double) * dim);
  gsl_multimin_function_fdf fn = {gsl_f, gsl_df, gsl_fdf, dim, c};
  gsl_multimin_fdfminimizer_set(s, &fn, v, step, 0.1);
  int it = 0, restarts = 0, converged = 0;
  double gmax = max_nodal(s->gradient->data, n);
  while (it < p->max_iter) {
    if (gmax <= ftol) {
      converged = 1;
      break;
    }
    int status = gsl_multimin_fdfminimizer_iterate(s);
    it++;
    gmax = max_nodal(s->gradient->data, n);
    if (!isfinite(s->f) || c->st != RC_OK) break;
    if (status == GSL_ENOPROG || status == GSL_FAILURE) {
      /* Stalled line search: restart from the current point with a
       * smaller trial step (loses the curvature memory, not the point). */
      if (gmax <= ftol) {
        converged = 1;
        break;
      }
      if (++restarts > 50) break;
      memcpy(v->data, s->x->data, sizeof(double) * dim);
      step *= 0.5;
      gsl_multimin_fdfminimizer_set(s, &fn, v, step, 0.1);
    }
  }
  memcpy(x, s->x->data, sizeof(double) * dim);
  double fin = s->f;
  gsl_multimin_fdfminimizer_free(s);
  gsl_vector_free(v);
  if (c->st != RC_OK) return c->st;
  if (!isfinite(fin))
    return rc_error(RC_EUNSTABLE, "cell %d: squeeze at H = %g: the energy "
                    "became non-finite", mem_mesh_cell_id(c->m), pt->H);
  pt->iterations = it;
  pt->converged = converged;
  pt->grad_max = gmax;
  return RC_OK;
}

rc_status mem_squeeze_run(mem_mesh_t *m, const mem_moduli_t *k,
                          const mem_squeeze_params_t *p,
                          mem_squeeze_progress_fn progress, void *ud,
                          mem_squeeze_result_t *res) {
  memset(res, 0, sizeof *res);
  if (!(p->points >= 2 && p->delta_min > 0 && p->delta_max > p->delta_min &&
        p->delta_max < 1))
    return rc_error(RC_EINPUT, "squeeze: need points >= 2 and 0 < delta_min "
                    "< delta_max < 1 (got %d, %g, %g)",
                    p->points, p->delta_min, p->delta_max);
  const double t0 = rc_wtime();
  const int n = mem_mesh_nnodes(m);
  double *x = mem_mesh_positions(m);
  memcpy(x, mem_mesh_reference_positions(m), sizeof(double) * 3 * (size_t)n);
  double zmin = INFINITY, zmax = -INFINITY;
  for (int i = 0; i < n; i++) {
    zmin = fmin(zmin, x[3 * i + 2]);
    zmax = fmax(zmax, x[3 * i + 2]);
  }
  const double r = 0.5 * (zmax - zmin), zc = 0.5 * (zmax + zmin);
  mem_geometry_t g;
  RC_TRY(mem_mesh_geometry(m, x, &g));
  double kref = k->kappa_s > 0 ? k->kappa_s : k->kappa_b / (g.mean_edge * g.mean_edge);
  if (!(kref > 0)) kref = fmax(k->kappa_a, k->kappa_v);
  if (!(kref > 0))
    return rc_error(RC_EINPUT, "squeeze: every membrane modulus is zero");
  const double ftol = p->gtol * kref * g.mean_edge;
  res->radius = r;
  res->npoints = p->points;
  res->pt = calloc((size_t)p->points, sizeof *res->pt);
  if (!res->pt) {
    return rc_error(RC_ENOMEM, "out of memory");
  }
  sq_ctx_t c = {.m = m, .k = k, .kw = p->wall_stiffness, .st = RC_OK};
  rc_status st = RC_OK;
  for (int q = 0; q < p->points && st == RC_OK; q++) {
    double u = (double)q / (p->points - 1), d;
    if (p->log_spacing)
      d = p->delta_min * pow(p->delta_max / p->delta_min, u);
    else
      d = p->delta_min + u * (p->delta_max - p->delta_min);
    mem_squeeze_point_t *pt = res->pt + q;
    pt->delta_r_nominal = d;
    pt->H = 2 * r * (1 - d);
    c.ztop = zc + 0.5 * pt->H;
    c.zbot = zc - 0.5 * pt->H;
    st = minimise(&c, p, ftol, 0.1 * g.mean_edge, x, pt);
    if (st == RC_OK) st = mem_mesh_check_state(m, x, 0, -1);
    if (st != RC_OK) break;
    double em, ew;
    sq_eval(&c, x, NULL, &em, &ew);
    mem_forces(m, k, x, NULL, NULL, pt->e_term, &pt->dE);
    pt->wall_energy = ew;
    double lo = INFINITY, hi = -INFINITY, fp = 0;
    for (int i = 0; i < n; i++) {
      double z = x[3 * i + 2];
      lo = fmin(lo, z);
      hi = fmax(hi, z);
      if (z > c.ztop) fp += p->wall_stiffness * (z - c.ztop);
    }
    pt->delta_r = 1 - 0.5 * (hi - lo) / r;
    pt->plate_force = fp;
    if (progress) progress(q + 1, p->points, ud);
  }
  if (st != RC_OK) {
    mem_squeeze_result_free(res);
    return st;
  }
  /* Small-delta exponent: least squares of ln dE on ln(delta/r). */
  double *lx = malloc(sizeof(double) * (size_t)p->points);
  double *ly = malloc(sizeof(double) * (size_t)p->points);
  int nfit = 0;
  for (int q = 0; lx && ly && q < p->points; q++) {
    const mem_squeeze_point_t *pt = res->pt + q;
    if (pt->delta_r_nominal <= p->fit_max * (1 + 1e-12) && pt->dE > 0 &&
        pt->delta_r > 0) {
      lx[nfit] = log(pt->delta_r);
      ly[nfit] = log(pt->dE);
      nfit++;
    }
  }
  res->fit_points = nfit;
  res->exponent = res->exponent_err = res->prefactor = NAN;
  if (nfit >= 3) {
    double c0, c1, cov00, cov01, cov11, sumsq;
    gsl_fit_linear(lx, 1, ly, 1, (size_t)nfit, &c0, &c1, &cov00, &cov01,
                   &cov11, &sumsq);
    res->exponent = c1;
    res->exponent_err = sqrt(cov11);
    res->prefactor = exp(c0);
  }
  free(lx);
  free(ly);
  res->seconds = rc_wtime() - t0;
  return RC_OK;
}
