/* Bad meshes are RC_EINPUT (exit 2) and a membrane breaking down during a
 * run is RC_EUNSTABLE (exit 3), each with one message naming the cell and
 * the element. */
#include <math.h>
#include <string.h>

#include "mem.h"
#include "rc_test.h"

/* A tetrahedron, outward. */
static const double TX[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const int TT[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

static void expect(rc_status want, rc_status got, const char *frag1,
                   const char *frag2, const char *what) {
  CHECK(got == want, "%s: status %d, expected %d (%s)", what, got, want,
        rc_last_error());
  CHECK(strstr(rc_last_error(), frag1) != NULL, "%s: message '%s' lacks '%s'",
        what, rc_last_error(), frag1);
  CHECK(strstr(rc_last_error(), frag2) != NULL, "%s: message '%s' lacks '%s'",
        what, rc_last_error(), frag2);
  printf("%-26s -> %s\n", what, rc_last_error());
}

int main(void) {
  mem_mesh_t *m = NULL;
  double x[30];
  int t[60];
  CHECK(mem_mesh_create_from_arrays(4, TX, 4, TT, 3, "tet", &m) == RC_OK, "%s",
        rc_last_error());
  CHECK(m && mem_mesh_volume0(m) > 0, "tetrahedron accepted, outward");
  mem_mesh_free(m);
  /* Inward orientation is flipped, not rejected. */
  memcpy(t, TT, sizeof TT);
  for (int f = 0; f < 4; f++) {
    int s = t[3 * f + 1];
    t[3 * f + 1] = t[3 * f + 2];
    t[3 * f + 2] = s;
  }
  CHECK(mem_mesh_create_from_arrays(4, TX, 4, t, 3, "tet", &m) == RC_OK &&
            mem_mesh_volume0(m) > 0, "inward mesh flipped");
  mem_mesh_free(m);

  /* NaN coordinate. */
  memcpy(x, TX, sizeof TX);
  x[7] = NAN;
  expect(RC_EINPUT, mem_mesh_create_from_arrays(4, x, 4, TT, 3, "f.off", &m),
         "cell 3", "node 2 has a non-finite", "NaN position");
  /* Zero-area triangle: node 3 on the line of 0 and 1. */
  memcpy(x, TX, sizeof TX);
  x[9] = 0.5;
  x[10] = 0;
  x[11] = 0;
  expect(RC_EINPUT, mem_mesh_create_from_arrays(4, x, 4, TT, 3, "f.off", &m),
         "cell 3", "triangle 1 (nodes 0 1 3) has zero area", "zero-area triangle");
  /* Repeated node. */
  memcpy(t, TT, sizeof TT);
  t[5] = 0;
  expect(RC_EINPUT, mem_mesh_create_from_arrays(4, TX, 4, t, 3, "f.off", &m),
         "cell 3", "triangle 1 (0 1 0) is degenerate", "degenerate triangle");
  /* Index out of range. */
  memcpy(t, TT, sizeof TT);
  t[4] = 9;
  expect(RC_EINPUT, mem_mesh_create_from_arrays(4, TX, 4, t, 3, "f.off", &m),
         "cell 3", "triangle 1 refers to node 9", "bad index");
  /* Open surface: a face missing. */
  expect(RC_EINPUT, mem_mesh_create_from_arrays(4, TX, 3, TT, 3, "f.off", &m),
         "cell 3", "no neighbour", "open surface");
  /* Non-manifold: a fifth triangle on edge (0,1). */
  memcpy(x, TX, sizeof TX);
  x[12] = 0.3;
  x[13] = -1;
  x[14] = 0.2;
  memcpy(t, TT, sizeof TT);
  t[12] = 0;
  t[13] = 1;
  t[14] = 4;
  expect(RC_EINPUT, mem_mesh_create_from_arrays(5, x, 5, t, 3, "f.off", &m),
         "cell 3", "edge (0,1) is shared by 3 triangles", "non-manifold edge");
  /* Inconsistent orientation: one face reversed. */
  memcpy(t, TT, sizeof TT);
  t[1] = 1;
  t[2] = 2;
  expect(RC_EINPUT, mem_mesh_create_from_arrays(4, TX, 4, t, 3, "f.off", &m),
         "cell 3", "same direction", "inconsistent orientation");
  /* Unused node. */
  memcpy(x, TX, sizeof TX);
  x[12] = x[13] = x[14] = 5;
  expect(RC_EINPUT, mem_mesh_create_from_arrays(5, x, 4, TT, 3, "f.off", &m),
         "cell 3", "node 4 belongs to no triangle", "unused node");
  /* Torus (3 x 3 grid): closed manifold with Euler characteristic 0. */
  {
    double tx[27];
    int tt[54], nf = 0;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double u = 2 * M_PI * i / 3, v = 2 * M_PI * j / 3;
        tx[3 * (3 * i + j)] = (2 + cos(v)) * cos(u);
        tx[3 * (3 * i + j) + 1] = (2 + cos(v)) * sin(u);
        tx[3 * (3 * i + j) + 2] = sin(v);
      }
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        int a = 3 * i + j, b = 3 * ((i + 1) % 3) + j, c = 3 * i + (j + 1) % 3,
            d = 3 * ((i + 1) % 3) + (j + 1) % 3;
        tt[3 * nf] = a, tt[3 * nf + 1] = b, tt[3 * nf + 2] = d, nf++;
        tt[3 * nf] = a, tt[3 * nf + 1] = d, tt[3 * nf + 2] = c, nf++;
      }
    expect(RC_EINPUT, mem_mesh_create_from_arrays(9, tx, nf, tt, 3, "torus.off", &m),
           "cell 3", "Euler characteristic", "torus");
  }
  CHECK(rc_status_exit_code(RC_EINPUT) == 2, "input errors exit 2");

  /* Run-time breakdown on a sphere of cell 7. */
  mem_mesh_params_t p = mem_mesh_params_default();
  p.shape = MEM_SHAPE_SPHERE;
  p.subdivision = 4;
  p.cell_id = 7;
  CHECK(mem_mesh_create(&p, &m) == RC_OK, "%s", rc_last_error());
  double *y = mem_mesh_positions(m);
  CHECK(mem_mesh_check_state(m, y, 0, -1) == RC_OK, "reference state is sane");
  /* Move node 0 through the far edge (a, b) of one of its triangles
   * (to a + b - x0): that triangle turns over onto its neighbour. */
  const int *e = mem_mesh_edges(m);
  const int *tr = mem_mesh_triangles(m);
  int f0 = 0;
  while (tr[3 * f0] != 0 && tr[3 * f0 + 1] != 0 && tr[3 * f0 + 2] != 0) f0++;
  int a = -1, b = -1;
  for (int q = 0; q < 3; q++)
    if (tr[3 * f0 + q] != 0) {
      if (a < 0) a = tr[3 * f0 + q];
      else b = tr[3 * f0 + q];
    }
  double z0[3];
  memcpy(z0, y, sizeof z0);
  for (int d = 0; d < 3; d++) y[d] = y[3 * a + d] + y[3 * b + d] - z0[d];
  expect(RC_EUNSTABLE, mem_mesh_check_state(m, y, 0, -1), "cell 7",
         "folded onto each other", "inverted triangle");
  /* a reference mesh shared by many cells: the message names the cell given */
  expect(RC_EUNSTABLE, mem_mesh_check_state(m, y, 0, 12), "cell 12: the triangles",
         "folded onto each other", "inverted triangle of cell 12");
  mem_moduli_t k = mem_moduli_default();
  double en;
  CHECK(mem_forces(m, &k, y, NULL, NULL, NULL, &en) == RC_OK && isfinite(en),
        "forces stay finite on an inverted mesh");
  memcpy(y, z0, sizeof z0);
  /* Collapsed triangle: node 0 onto its neighbour. */
  int nb = e[0] == 0 ? e[1] : e[0];
  for (int q = 0; q < mem_mesh_nedges(m); q++)
    if (e[4 * q] == 0) {
      nb = e[4 * q + 1];
      break;
    }
  double save[3];
  memcpy(save, y, sizeof save);
  memcpy(y, y + 3 * nb, sizeof save);
  expect(RC_EUNSTABLE, mem_mesh_check_state(m, y, 0, -1), "cell 7", "collapsed",
         "collapsed triangle");
  expect(RC_EUNSTABLE, mem_bending_forces(m, &k, y, NULL, &en), "cell 7",
         "collapsed to zero area", "bending on collapsed mesh");
  memcpy(y, save, sizeof save);
  y[3 * 5 + 1] = NAN;
  expect(RC_EUNSTABLE, mem_mesh_check_state(m, y, 0, -1), "cell 7",
         "node 5 has a non-finite position", "NaN at run time");
  CHECK(rc_status_exit_code(RC_EUNSTABLE) == 3, "run-time breakdown exits 3");
  mem_mesh_free(m);
  RC_TEST_END();
}
