/* The dry packer (mem_pack): one cell grown alone recovers its reference
 * shape; a dilute packing leaves no strain above 1 %; the same seed gives
 * the same packing bit for bit and another seed another one; a box too
 * small for one cell is RC_EINPUT with one line; a dense packing of small
 * spheres passes the acceptance test (zero triangle intersections). */
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "mem_pack.h"
#include "rc_test.h"

static mem_mesh_t *sphere(double r, int n) {
  mem_mesh_params_t mp = mem_mesh_params_default();
  mp.shape = MEM_SHAPE_SPHERE;
  mp.radius = r;
  mp.subdivision = n;
  mem_mesh_t *m = NULL;
  if (mem_mesh_create(&mp, &m) != RC_OK) return NULL;
  return m;
}

static mem_mesh_t *rbc(double r, int n) {
  mem_mesh_params_t mp = mem_mesh_params_default();
  mp.radius = r;
  mp.subdivision = n;
  mem_mesh_t *m = NULL;
  if (mem_mesh_create(&mp, &m) != RC_OK) return NULL;
  return m;
}

static mem_pack_params_t params(double L, double H, int ncell) {
  mem_pack_params_t p = mem_pack_params_default();
  p.box[0] = p.box[1] = L;
  p.box[2] = H;
  p.z_lo = -0.5;
  p.z_hi = H - 0.5;
  p.ncell = ncell;
  p.quiet = 1;
  return p;
}

/* Largest relative edge-length change of every cell against the mesh's
 * reference: 0 for a rigid motion. */
static double max_strain(const mem_mesh_t *m, int ncell, const double *x) {
  const int ne = mem_mesh_nedges(m), nper = mem_mesh_nnodes(m);
  const int *e = mem_mesh_edges(m);
  const double *x0 = mem_mesh_reference_positions(m);
  double worst = 0;
  for (int c = 0; c < ncell; c++)
    for (int j = 0; j < ne; j++) {
      const int a = e[4 * j], b = e[4 * j + 1];
      double l = 0, l0 = 0;
      for (int d = 0; d < 3; d++) {
        const double u = x[3 * ((size_t)c * nper + a) + d] - x[3 * ((size_t)c * nper + b) + d];
        const double u0 = x0[3 * a + d] - x0[3 * b + d];
        l += u * u;
        l0 += u0 * u0;
      }
      worst = fmax(worst, fabs(sqrt(l / l0) - 1));
    }
  return worst;
}

int main(void) {
  /* ctest runs two tests at once on two cores: one thread each */
  omp_set_num_threads(1);
  mem_moduli_t k = mem_moduli_default(); /* tab_param at kS = 0.1 */

  /* one RBC grown alone from s0 = 0.45 in a box far larger than it */
  {
    mem_mesh_t *m = rbc(6, 6);
    CHECK(m != NULL, "mesh");
    mem_pack_params_t p = params(40, 40, 1);
    p.polish_iter = 100000;
    p.ftol = 1e-7;
    double *x = malloc(sizeof(double) * 3 * (size_t)mem_mesh_nnodes(m));
    mem_pack_report_t r;
    rc_status st = mem_pack_run(&p, m, &k, x, &r);
    CHECK(st == RC_OK, "one cell: %s", rc_last_error());
    const double e = max_strain(m, 1, x);
    printf("one cell: max edge strain %.2e, |dV/V| %.2e, |dA/A| %.2e, %ld iterations, %.2f s\n", e,
           r.vol_err_max, r.area_err_max, r.iterations, r.seconds);
    CHECK(e < 1e-4, "one cell grown alone keeps its reference shape: edge strain %.3g", e);
    CHECK(r.vol_err_max < 1e-5 && r.area_err_max < 1e-5, "volume %.3g, area %.3g", r.vol_err_max,
          r.area_err_max);
    free(x);
    mem_mesh_free(m);
  }

  /* a dilute packing (phi_bare ~ 0.12) of small spheres; the same seed
   * twice, then another seed */
  {
    mem_mesh_t *m = sphere(3, 4);
    const int n = 12, nper = mem_mesh_nnodes(m);
    mem_pack_params_t p = params(20, 20, n);
    const size_t sz = 3 * (size_t)n * (size_t)nper;
    double *x1 = malloc(sizeof(double) * sz), *x2 = malloc(sizeof(double) * sz),
           *x3 = malloc(sizeof(double) * sz);
    mem_pack_report_t r1, r2, r3;
    CHECK(mem_pack_run(&p, m, &k, x1, &r1) == RC_OK, "dilute: %s", rc_last_error());
    CHECK(mem_pack_run(&p, m, &k, x2, &r2) == RC_OK, "dilute again: %s", rc_last_error());
    p.seed = 2;
    CHECK(mem_pack_run(&p, m, &k, x3, &r3) == RC_OK, "seed 2: %s", rc_last_error());
    const double e = max_strain(m, n, x1);
    printf("dilute: phi_bare %.3f, max strain %.2e, min gap %.3f, %.2f s\n", r1.phi_bare, e,
           r1.isect.min_gap, r1.seconds);
    CHECK(e < 0.01, "dilute packing: max edge strain %.3g (limit 1 %%)", e);
    CHECK(r1.isect.intersections == 0 && r1.accepted, "dilute packing accepted");
    CHECK(memcmp(x1, x2, sizeof(double) * sz) == 0, "same seed, same packing bit for bit");
    CHECK(memcmp(x1, x3, sizeof(double) * sz) != 0, "another seed, another packing");
    free(x1);
    free(x2);
    free(x3);
    mem_mesh_free(m);
  }

  /* a box too small for one cell */
  {
    mem_mesh_t *m = sphere(3, 3);
    mem_pack_params_t p = params(5, 20, 1);
    double *x = malloc(sizeof(double) * 3 * (size_t)mem_mesh_nnodes(m));
    mem_pack_report_t r;
    rc_status st = mem_pack_run(&p, m, &k, x, &r);
    CHECK(st == RC_EINPUT && strstr(rc_last_error(), "too small") && !strchr(rc_last_error(), '\n'),
          "box too small: status %d, '%s'", (int)st, rc_last_error());
    free(x);
    mem_mesh_free(m);
  }

  /* the fold test is on while growing: with a fold angle below the rest
   * shape's own (neighbouring normals of this coarse sphere are ~20 deg
   * apart) every check finds a "fold", each is undone, and the packer
   * gives up with one line naming the fold, not an intersection */
  {
    mem_mesh_t *m = sphere(3, 3);
    mem_pack_params_t p = params(20, 20, 1);
    p.fold_deg = 5;
    double *x = malloc(sizeof(double) * 3 * (size_t)mem_mesh_nnodes(m));
    mem_pack_report_t r;
    rc_status st = mem_pack_run(&p, m, &k, x, &r);
    printf("fold angle 5 deg: %s (refinements %d, fold undos %d)\n", rc_last_error(), r.refinements,
           r.fold_undos);
    CHECK(st == RC_EINPUT && strstr(rc_last_error(), "fold") && !strchr(rc_last_error(), '\n'),
          "a fold that persists: status %d, '%s'", (int)st, rc_last_error());
    CHECK(r.fold_undos == p.max_refine + 1 && r.refinements == p.max_refine + 1,
          "each fold undone: %d of %d refinements", r.fold_undos, r.refinements);
    p.fold_deg = 150; /* the default: the same cell packs */
    CHECK(mem_pack_run(&p, m, &k, x, &r) == RC_OK && r.fold_undos == 0 && r.polish_undos == 0,
          "default fold angle: %s", rc_last_error());
    free(x);
    mem_mesh_free(m);
  }

#ifdef __SANITIZE_ADDRESS__
  /* under the sanitizers (-O0, ~20x slower) the dense case is left to the
   * Release run of the same test: the cases above cover the same code */
  puts("dense spheres: skipped under AddressSanitizer (run in the Release build)");
  RC_TEST_END();
#endif
  /* dense: 16 spheres (r = 5, 252 nodes, edges ~1 l.u. like the RBC's)
   * to phi_bare 0.5 between walls; with the repulsion's range the cells
   * fill ~0.7 of the box, past random close packing of hard spheres */
  {
    mem_mesh_t *m = sphere(5, 5);
    mem_moduli_t ks = k; /* tab_param's softest shear modulus, the dense scene's */
    ks.kappa_s = 0.003;
    ks.kappa_b = ks.kappa_s / 5;
    const double vcell = mem_mesh_volume0(m), L = cbrt(16 * vcell / 0.5);
    const int n = 16;
    mem_pack_params_t p = params(L, L, n);
    p.face_range = 0.5; /* the node-triangle repulsion from scale 0.9 on */
    double *x = malloc(sizeof(double) * 3 * (size_t)n * (size_t)mem_mesh_nnodes(m));
    mem_pack_report_t r;
    rc_status st = mem_pack_run(&p, m, &ks, x, &r);
    printf("dense spheres: %d cells in %.2f^3, phi_bare %.3f, intersections %ld, min gap %.3f, "
           "wall gap %.3f, |dV/V| %.2e, |dA/A| %.2e, %ld iterations, %.1f s (check %.2f s, node-triangle %.2f s, "
           "%ld lists)\n",
           n, L, r.phi_bare, r.isect.intersections, r.isect.min_gap, r.isect.min_wall_gap,
           r.vol_err_max, r.area_err_max, r.iterations, r.seconds, r.seconds_check,
           r.seconds_faces, r.face_rebuilds);
    CHECK(st == RC_OK && r.accepted, "dense packing accepted: %s", rc_last_error());
    CHECK(r.isect.intersections == 0, "no intersections");
    CHECK(r.fold_undos == 0 && r.polish_undos == 0, "no fold undone: %d, %d", r.fold_undos,
          r.polish_undos);
    CHECK(fabs(r.phi_bare - 0.5) < 0.005, "phi_bare %.4f", r.phi_bare);
    double phi[8];
    CHECK(mem_pack_phi_profile(n, mem_mesh_nnodes(m), x, mem_mesh_nfaces(m), mem_mesh_triangles(m),
                               p.box, -0.5, L / 8, 8, phi) == RC_OK, "profile");
    double mean = 0;
    for (int i = 0; i < 8; i++) mean += phi[i] / 8;
    CHECK_REL(mean, r.phi_bare, 1e-9, "the slab profile integrates to phi_bare");
    free(x);
    mem_mesh_free(m);
  }
  RC_TEST_END();
}
