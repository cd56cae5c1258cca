/* Icosahedral meshes: counts, Euler characteristic, outward orientation,
 * O(h^2) convergence of the sphere's area and volume, and the n = 9 RBC
 * mesh against the Evans-Fung continuum (physics.md §1.1-1.2). */
#include <math.h>
#include <stdlib.h>

#include "mem_mesh.h"
#include "rc_test.h"

static mem_mesh_t *make(mem_shape_kind s, int n, double r) {
  mem_mesh_params_t p = mem_mesh_params_default();
  p.shape = s;
  p.subdivision = n;
  p.radius = r;
  mem_mesh_t *m = NULL;
  rc_status st = mem_mesh_create(&p, &m);
  CHECK(st == RC_OK, "mesh n=%d: %s", n, rc_last_error());
  return m;
}

int main(void) {
  /* Counts and Euler for a few frequencies. */
  for (int n = 1; n <= 12; n++) {
    mem_mesh_t *m = make(MEM_SHAPE_SPHERE, n, 1.0);
    if (!m) continue;
    CHECK(mem_mesh_nnodes(m) == 10 * n * n + 2, "n=%d nodes %d", n,
          mem_mesh_nnodes(m));
    CHECK(mem_mesh_nfaces(m) == 20 * n * n, "n=%d faces", n);
    CHECK(mem_mesh_nedges(m) == 30 * n * n, "n=%d edges", n);
    CHECK(mem_mesh_nnodes(m) - mem_mesh_nedges(m) + mem_mesh_nfaces(m) == 2,
          "Euler n=%d", n);
    /* Every face outward on the sphere: normal . centroid > 0. */
    const double *x = mem_mesh_positions(m);
    const int *t = mem_mesh_triangles(m);
    int bad = 0;
    for (int f = 0; f < mem_mesh_nfaces(m); f++) {
      const double *a = x + 3 * t[3 * f], *b = x + 3 * t[3 * f + 1],
                   *c = x + 3 * t[3 * f + 2];
      double d1[3], d2[3], nn[3], cc[3];
      for (int d = 0; d < 3; d++) {
        d1[d] = b[d] - a[d];
        d2[d] = c[d] - a[d];
        cc[d] = a[d] + b[d] + c[d];
      }
      nn[0] = d1[1] * d2[2] - d1[2] * d2[1];
      nn[1] = d1[2] * d2[0] - d1[0] * d2[2];
      nn[2] = d1[0] * d2[1] - d1[1] * d2[0];
      if (nn[0] * cc[0] + nn[1] * cc[1] + nn[2] * cc[2] <= 0) bad++;
    }
    CHECK(bad == 0, "n=%d: %d faces point inward", n, bad);
    CHECK(mem_mesh_volume0(m) > 0, "positive volume");
    mem_mesh_free(m);
  }

  /* Sphere: area and volume errors fall as h^2 (h ~ 1/n). */
  double ea[3], ev[3];
  int ns[3] = {8, 16, 32};
  for (int q = 0; q < 3; q++) {
    mem_mesh_t *m = make(MEM_SHAPE_SPHERE, ns[q], 2.0);
    mem_geometry_t g;
    mem_mesh_geometry(m, mem_mesh_positions(m), &g);
    ea[q] = fabs(g.area - 4 * M_PI * 4.0) / (16 * M_PI);
    ev[q] = fabs(g.volume - 4.0 / 3.0 * M_PI * 8.0) / (32.0 / 3.0 * M_PI);
    CHECK_REL(g.area, mem_mesh_area0(m), 1e-12, "geometry area = area0");
    CHECK_REL(g.volume, mem_mesh_volume0(m), 1e-12, "geometry vol = volume0");
    mem_mesh_free(m);
  }
  for (int q = 0; q < 2; q++) {
    double pa = log(ea[q] / ea[q + 1]) / log(2.0);
    double pv = log(ev[q] / ev[q + 1]) / log(2.0);
    printf("sphere n=%d->%d: area err %.3e order %.3f, volume err %.3e order %.3f\n",
           ns[q], ns[q + 1], ea[q + 1], pa, ev[q + 1], pv);
    CHECK(fabs(pa - 2.0) < 0.1, "area convergence order %.3f", pa);
    CHECK(fabs(pv - 2.0) < 0.1, "volume convergence order %.3f", pv);
  }

  /* The paper's RBC mesh: n = 9 -> 812/1620; volume 1.574 r^3, area
   * 8.771 r^2 (continuum) within 1 %. */
  mem_mesh_t *m = make(MEM_SHAPE_RBC, 9, 1.0);
  mem_geometry_t g;
  mem_mesh_geometry(m, mem_mesh_positions(m), &g);
  printf("rbc n=9: nodes %d faces %d area %.5f volume %.5f edges %.4f..%.4f\n",
         mem_mesh_nnodes(m), mem_mesh_nfaces(m), g.area, g.volume, g.min_edge,
         g.max_edge);
  CHECK(mem_mesh_nnodes(m) == 812 && mem_mesh_nfaces(m) == 1620, "812/1620");
  CHECK_REL(g.volume, 1.574, 0.01, "RBC volume");
  CHECK_REL(g.area, 8.771, 0.01, "RBC area");
  mem_mesh_free(m);
  /* Scaling: r = 4 multiplies area by 16, volume by 64. */
  mem_mesh_t *m4 = make(MEM_SHAPE_RBC, 9, 4.0);
  CHECK_REL(mem_mesh_area0(m4), 16 * g.area, 1e-12, "area scales as r^2");
  CHECK_REL(mem_mesh_volume0(m4), 64 * g.volume, 1e-12, "volume scales as r^3");
  mem_mesh_free(m4);

  /* Ellipsoid: volume converges to 4/3 pi abc. */
  mem_mesh_params_t p = mem_mesh_params_default();
  p.shape = MEM_SHAPE_ELLIPSOID;
  p.axes[0] = 2;
  p.axes[1] = 1;
  p.axes[2] = 0.5;
  p.subdivision = 32;
  p.center[0] = 100;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  CHECK_REL(mem_mesh_volume0(m), 4.0 / 3.0 * M_PI, 2e-3, "ellipsoid volume");
  mem_mesh_free(m);
  mem_mesh_free(NULL);
  RC_TEST_END();
}
