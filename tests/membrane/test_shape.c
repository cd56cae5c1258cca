/* Shape analysis on closed meshes: volume and inertia tensor of sphere and
 * ellipsoid meshes against the continuum with O(h^2) convergence, the
 * equivalent-ellipsoid semi-axes and Taylor D (a-c)/(a+c) with O(h^2)
 * convergence, orientation recovered from rotated meshes, periodic
 * unwrapping, marked-node phase (2 pi per revolution) and bad input.
 *
 * The mesh is test-local: a latitude-longitude triangulation of the unit
 * sphere (poles + rings, outward faces) mapped onto the ellipsoid.  After the
 * merge it should be swapped for the icosahedral mesh of the mesh module. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mem_shape.h"
#include "rc_test.h"

typedef struct {
  int n, m;
  double *x;
  int *tri;
} mesh_t;

/* nlat bands, nlon = 2 nlat meridians: h ~ pi / nlat. */
static mesh_t latlon_ellipsoid(int nlat, double a, double b, double c) {
  mesh_t M;
  int nlon = 2 * nlat;
  M.n = 2 + (nlat - 1) * nlon;
  M.m = 2 * nlon * (nlat - 1);
  M.x = malloc(sizeof(double) * 3 * M.n);
  M.tri = malloc(sizeof(int) * 3 * M.m);
  const int north = 0, south = M.n - 1;
  M.x[0] = 0.0;
  M.x[1] = 0.0;
  M.x[2] = c;
  for (int i = 1; i < nlat; i++)
    for (int j = 0; j < nlon; j++) {
      double th = M_PI * i / nlat, ph = 2.0 * M_PI * j / nlon;
      double *p = M.x + 3 * (1 + (i - 1) * nlon + j);
      p[0] = a * sin(th) * cos(ph);
      p[1] = b * sin(th) * sin(ph);
      p[2] = c * cos(th);
    }
  M.x[3 * south] = 0.0;
  M.x[3 * south + 1] = 0.0;
  M.x[3 * south + 2] = -c;
#define RING(i, j) (1 + ((i)-1) * nlon + ((j) % nlon))
  int t = 0;
  /* (theta_i, phi_j), (theta_i+1, phi_j), (theta_i+1, phi_j+1) is outward:
   * d/dtheta x d/dphi points out. */
  for (int j = 0; j < nlon; j++) {
    int *f = M.tri + 3 * t++;
    f[0] = north;
    f[1] = RING(1, j);
    f[2] = RING(1, j + 1);
  }
  for (int i = 1; i < nlat - 1; i++)
    for (int j = 0; j < nlon; j++) {
      int A = RING(i, j), B = RING(i + 1, j), C = RING(i + 1, j + 1),
          D = RING(i, j + 1);
      int *f = M.tri + 3 * t++;
      f[0] = A, f[1] = B, f[2] = C;
      f = M.tri + 3 * t++;
      f[0] = A, f[1] = C, f[2] = D;
    }
  for (int j = 0; j < nlon; j++) {
    int *f = M.tri + 3 * t++;
    f[0] = RING(nlat - 1, j);
    f[1] = south;
    f[2] = RING(nlat - 1, j + 1);
  }
#undef RING
  M.m = t;
  return M;
}

static void mesh_free(mesh_t *M) {
  free(M->x);
  free(M->tri);
}

/* x <- R x + t for all nodes (R row-major). */
static void transform(mesh_t *M, const double *R, const double *t) {
  for (int i = 0; i < M->n; i++) {
    double *p = M->x + 3 * i, q[3];
    for (int a = 0; a < 3; a++)
      q[a] = R[3 * a] * p[0] + R[3 * a + 1] * p[1] + R[3 * a + 2] * p[2] + t[a];
    for (int a = 0; a < 3; a++) p[a] = q[a];
  }
}

/* Rotation by angle al about +y: z -> x (a point on +z moves to +x). */
static void rot_y(double al, double *R) {
  double c = cos(al), s = sin(al);
  double r[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
  memcpy(R, r, sizeof r);
}

/* Slope of log(err) vs log(h) from the last two points. */
static double order(double e1, double e2) { return log(e1 / e2) / log(2.0); }

static void test_sphere(void) {
  const double r = 2.0, V = 4.0 / 3.0 * M_PI * r * r * r;
  const double Jc = 0.4 * V * r * r;
  double ev[4], ej[4];
  int ns[4] = {8, 16, 32, 64};
  for (int q = 0; q < 4; q++) {
    mesh_t M = latlon_ellipsoid(ns[q], r, r, r);
    mem_shape_t s;
    CHECK(mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s) == RC_OK,
          "sphere: %s", rc_last_error());
    ev[q] = fabs(s.volume - V) / V;
    ej[q] = 0.0;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        ej[q] =
            fmax(ej[q], fabs(s.inertia[3 * a + b] - (a == b ? Jc : 0)) / Jc);
    printf(
        "  sphere n %2d: %5d nodes  volume err %.3e  inertia err %.3e  D "
        "%.2e\n",
        ns[q], M.n, ev[q], ej[q], s.taylor);
    mesh_free(&M);
  }
  CHECK(ev[3] < 2e-3 && ej[3] < 4e-3, "sphere n=64: volume %.3g, inertia %.3g",
        ev[3], ej[3]);
  CHECK(fabs(order(ev[2], ev[3]) - 2.0) < 0.2, "volume O(h^2): order %.3f",
        order(ev[2], ev[3]));
  CHECK(fabs(order(ej[2], ej[3]) - 2.0) < 0.2, "inertia O(h^2): order %.3f",
        order(ej[2], ej[3]));
}

static void test_ellipsoid(void) {
  /* Largest axis along z, smallest along x, so the axis order is not the
   * coordinate order. */
  const double ax = 0.8, ay = 1.2, az = 2.0;
  const double V = 4.0 / 3.0 * M_PI * ax * ay * az;
  const double J[3] = {V * (ay * ay + az * az) / 5, V * (ax * ax + az * az) / 5,
                       V * (ax * ax + ay * ay) / 5};
  const double D = (az - ax) / (az + ax);
  const double Dxz = D; /* x and z carry the extreme axes here */
  int ns[5] = {8, 16, 32, 64, 128};
  double eD[5], eJ[5], eA[5];
  for (int q = 0; q < 5; q++) {
    mesh_t M = latlon_ellipsoid(ns[q], ax, ay, az);
    mem_shape_t s;
    CHECK(mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s) == RC_OK,
          "ellipsoid: %s", rc_last_error());
    eD[q] = fabs(s.taylor - D) / D;
    eJ[q] = 0.0;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        eJ[q] = fmax(eJ[q],
                     fabs(s.inertia[3 * a + b] - (a == b ? J[a] : 0)) / J[0]);
    eA[q] = fmax(fabs(s.semi[0] - az) / az,
                 fmax(fabs(s.semi[1] - ay) / ay, fabs(s.semi[2] - ax) / ax));
    printf(
        "  ellipsoid n %3d: D %.10f (exact %.10f) err %.3e  inertia err "
        "%.3e  axes err %.3e\n",
        ns[q], s.taylor, D, eD[q], eJ[q], eA[q]);
    if (q == 4) {
      CHECK(fabs(s.rot[6]) > 1.0 - 1e-12 && fabs(s.rot[2]) > 1.0 - 1e-12,
            "major axis along z, minor along x");
      CHECK_REL(s.taylor_xz, Dxz, 1e-4, "D_xz of the x-z section");
      CHECK(s.semi[0] >= s.semi[1] && s.semi[1] >= s.semi[2], "a >= b >= c");
    }
    mesh_free(&M);
  }
  CHECK(eD[4] < 1e-4, "Taylor D at n=128: rel err %.3g", eD[4]);
  CHECK(eJ[4] < 1e-3, "inertia at n=128: rel err %.3g", eJ[4]);
  for (int q = 2; q < 5; q++) {
    CHECK(fabs(order(eD[q - 1], eD[q]) - 2.0) < 0.25,
          "Taylor D O(h^2): order %.3f between n=%d and %d",
          order(eD[q - 1], eD[q]), ns[q - 1], ns[q]);
    CHECK(fabs(order(eA[q - 1], eA[q]) - 2.0) < 0.25,
          "semi-axes O(h^2): order %.3f", order(eA[q - 1], eA[q]));
  }
}

/* Orientation: an ellipsoid with its major axis along x, turned by theta in
 * the x-z plane (x -> x cos + z sin), has inclination theta; a general
 * rotation R is recovered as the principal frame (up to the signs fixed by
 * the documented convention), with det = +1. */
static void test_orientation(void) {
  const double th[] = {0.3, -0.7, 1.2, M_PI / 4, -1.5};
  for (size_t q = 0; q < sizeof th / sizeof th[0]; q++) {
    mesh_t M = latlon_ellipsoid(24, 2.0, 1.0, 0.6);
    double R[9], t[3] = {3.0, -2.0, 5.0};
    rot_y(-th[q], R); /* rotation about -y by th: x -> (cos, 0, sin) */
    transform(&M, R, t);
    mem_shape_t s;
    mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s);
    CHECK_ABS(s.incl, th[q], 1e-12, "inclination of the major axis");
    CHECK_ABS(s.incl_xz, th[q], 1e-12, "inclination of the x-z section");
    CHECK_ABS(s.centroid[0], 3.0, 1e-12, "centroid x");
    CHECK_ABS(s.centroid[2], 5.0, 1e-12, "centroid z");
    mesh_free(&M);
  }
  /* Oblate spheroid (a discocyte stand-in): the two large axes are equal,
   * so e_a is arbitrary within the disc plane, but the x-z section still
   * has a well-defined major direction: incl_xz = theta. */
  for (size_t q = 0; q < sizeof th / sizeof th[0]; q++) {
    mesh_t M = latlon_ellipsoid(24, 1.0, 1.0, 0.35);
    double R[9], t[3] = {0.0, 0.0, 0.0};
    rot_y(-th[q], R);
    transform(&M, R, t);
    mem_shape_t s;
    mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s);
    CHECK_ABS(s.incl_xz, th[q], 1e-12, "oblate: inclination of x-z section");
    CHECK_REL(s.semi[0], s.semi[1], 1e-12, "oblate: a = b");
    CHECK_REL(s.taylor, s.taylor_xz, 1e-12, "oblate: D = D_xz");
    /* the disc normal is the minor axis, tilted by theta from z */
    double nz =
        fabs(s.rot[3 * 0 + 2] * -sin(th[q]) + s.rot[3 * 2 + 2] * cos(th[q]));
    CHECK_ABS(nz, 1.0, 1e-12, "oblate: minor axis = rotated disc normal");
    mesh_free(&M);
  }
  /* General rotation: R = Rz(0.4) Rx(0.9) Ry(-0.5). */
  double c1 = cos(0.4), s1 = sin(0.4), c2 = cos(0.9), s2 = sin(0.9),
         c3 = cos(-0.5), s3 = sin(-0.5);
  double Rz[9] = {c1, -s1, 0, s1, c1, 0, 0, 0, 1};
  double Rx[9] = {1, 0, 0, 0, c2, -s2, 0, s2, c2};
  double Ry[9] = {c3, 0, s3, 0, 1, 0, -s3, 0, c3};
  double T[9], R[9];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      T[3 * a + b] = 0;
      for (int k = 0; k < 3; k++) T[3 * a + b] += Rx[3 * a + k] * Ry[3 * k + b];
    }
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      R[3 * a + b] = 0;
      for (int k = 0; k < 3; k++) R[3 * a + b] += Rz[3 * a + k] * T[3 * k + b];
    }
  mesh_t M0 = latlon_ellipsoid(24, 2.0, 1.0, 0.6);
  mem_shape_t s0, s;
  mem_shape_compute(M0.n, M0.x, M0.m, M0.tri, NULL, NULL, &s0);
  mesh_t M = latlon_ellipsoid(24, 2.0, 1.0, 0.6);
  double zero[3] = {0, 0, 0};
  transform(&M, R, zero);
  mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s);
  for (int k = 0; k < 3; k++) {
    CHECK_REL(s.moments[k], s0.moments[k], 1e-12, "moments invariant");
    CHECK_REL(s.semi[k], s0.semi[k], 1e-12, "semi-axes invariant");
    /* column k of s.rot = +-(column k of R) */
    double dot = 0;
    for (int a = 0; a < 3; a++) dot += s.rot[3 * a + k] * R[3 * a + k];
    CHECK_ABS(fabs(dot), 1.0, 1e-12, "principal direction = rotated axis");
  }
  const double *Q = s.rot;
  double det = Q[0] * (Q[4] * Q[8] - Q[5] * Q[7]) -
               Q[1] * (Q[3] * Q[8] - Q[5] * Q[6]) +
               Q[2] * (Q[3] * Q[7] - Q[4] * Q[6]);
  CHECK_ABS(det, 1.0, 1e-12, "rotation is proper");
  CHECK(Q[0] >= 0.0 && Q[4] >= 0.0, "sign convention e_a.x >= 0, e_b.y >= 0");
  mesh_free(&M0);
  mesh_free(&M);
}

/* A cell straddling the corner of an x-y periodic box, coordinates wrapped:
 * same volume, axes and D; centroid equal modulo L. */
static void test_periodic(void) {
  const double box[3] = {10.0, 8.0, 20.0};
  const int per[3] = {1, 1, 0};
  mesh_t M = latlon_ellipsoid(16, 2.0, 1.0, 0.6);
  double R[9], t[3] = {9.5, 0.3, 4.0};
  rot_y(-0.4, R);
  transform(&M, R, t);
  mem_shape_t su, sw;
  mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &su);
  int wrapped = 0;
  for (int i = 0; i < M.n; i++)
    for (int a = 0; a < 2; a++) {
      double v = M.x[3 * i + a], w = v - box[a] * floor(v / box[a]);
      wrapped += (v != w);
      M.x[3 * i + a] = w;
    }
  CHECK(wrapped > 50, "mesh straddles the boundary: %d", wrapped);
  CHECK(mem_shape_compute(M.n, M.x, M.m, M.tri, box, per, &sw) == RC_OK, "%s",
        rc_last_error());
  CHECK_REL(sw.volume, su.volume, 1e-12, "volume, wrapped");
  CHECK_REL(sw.taylor, su.taylor, 1e-12, "D, wrapped");
  CHECK_ABS(sw.incl, su.incl, 1e-12, "inclination, wrapped");
  for (int a = 0; a < 3; a++) {
    double d = sw.centroid[a] - su.centroid[a];
    if (per[a]) d -= box[a] * nearbyint(d / box[a]);
    CHECK_ABS(d, 0.0, 1e-12, "centroid modulo L");
  }
  mesh_free(&M);
}

/* Marked node on a mesh rotating about y while it drifts and is wrapped into
 * a periodic box: the unwrapped phase gains exactly 2 pi per revolution
 * (and loses it for the opposite sense). */
static void test_phase(void) {
  const double box[3] = {12.0, 12.0, 40.0};
  const int per[3] = {1, 1, 0};
  const int K = 24, nrev = 3, marked = 37;
  for (int sense = -1; sense <= 1; sense += 2) {
    mem_phase_t ph;
    mem_phase_reset(&ph);
    double psi0 = 0.0;
    for (int k = 0; k <= K * nrev; k++) {
      mesh_t M = latlon_ellipsoid(12, 2.0, 1.0, 0.7);
      double al = sense * 2.0 * M_PI * k / K, R[9];
      double t[3] = {11.0 + 0.37 * k, 5.0 - 0.11 * k, 20.0};
      rot_y(al, R);
      transform(&M, R, t);
      for (int i = 0; i < M.n; i++)
        for (int a = 0; a < 2; a++)
          M.x[3 * i + a] -= box[a] * floor(M.x[3 * i + a] / box[a]);
      mem_shape_t s;
      CHECK(mem_shape_compute(M.n, M.x, M.m, M.tri, box, per, &s) == RC_OK,
            "%s", rc_last_error());
      double psi;
      CHECK(mem_shape_node_angle(M.x + 3 * marked, s.centroid, box, per,
                                 &psi) == RC_OK,
            "%s", rc_last_error());
      mem_phase_update(&ph, psi);
      if (k == 0) psi0 = psi;
      mesh_free(&M);
    }
    CHECK_ABS(ph.phase - psi0, sense * 2.0 * M_PI * nrev, 1e-10,
              "phase advances 2 pi per revolution");
  }
  double on_axis[3] = {1.0, 5.0, 2.0}, ctr[3] = {1.0, 0.0, 2.0}, psi;
  CHECK(mem_shape_node_angle(on_axis, ctr, NULL, NULL, &psi) == RC_EINPUT,
        "node on the vorticity axis");
  double xn[3] = {1.0, 0.0, 3.0};
  mem_shape_node_angle(xn, ctr, NULL, NULL, &psi);
  CHECK_ABS(psi, 0.0, 0.0, "psi = 0 on +z");
  xn[0] = 2.0, xn[2] = 2.0;
  mem_shape_node_angle(xn, ctr, NULL, NULL, &psi);
  CHECK_ABS(psi, M_PI / 2, 1e-15, "psi = pi/2 on +x");
}

static void test_bad_input(void) {
  mesh_t M = latlon_ellipsoid(6, 1.0, 1.0, 1.0);
  mem_shape_t s;
  rc_status r;
  double keep = M.x[3 * 7 + 2];
  M.x[3 * 7 + 2] = NAN;
  r = mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s);
  CHECK(r == RC_EINPUT && strstr(rc_last_error(), "node 7"), "NaN: %s",
        rc_last_error());
  M.x[3 * 7 + 2] = keep;
  /* inward faces */
  for (int t = 0; t < M.m; t++) {
    int tmp = M.tri[3 * t + 1];
    M.tri[3 * t + 1] = M.tri[3 * t + 2];
    M.tri[3 * t + 2] = tmp;
  }
  r = mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s);
  CHECK(r == RC_EINPUT && strstr(rc_last_error(), "inward"), "inward: %s",
        rc_last_error());
  for (int t = 0; t < M.m; t++) {
    int tmp = M.tri[3 * t + 1];
    M.tri[3 * t + 1] = M.tri[3 * t + 2];
    M.tri[3 * t + 2] = tmp;
  }
  CHECK(mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s) == RC_OK,
        "restored");
  /* face index out of range */
  int old = M.tri[3 * 5 + 1];
  M.tri[3 * 5 + 1] = M.n;
  r = mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s);
  CHECK(r == RC_EINPUT && strstr(rc_last_error(), "face 5"), "bad face: %s",
        rc_last_error());
  M.tri[3 * 5 + 1] = old;
  /* flattened: zero volume */
  for (int i = 0; i < M.n; i++) M.x[3 * i + 2] = 0.0;
  r = mem_shape_compute(M.n, M.x, M.m, M.tri, NULL, NULL, &s);
  CHECK(r == RC_EINPUT && strstr(rc_last_error(), "zero"), "flat: %s",
        rc_last_error());
  CHECK(mem_shape_compute(M.n, M.x, 2, M.tri, NULL, NULL, &s) == RC_EINPUT,
        "too few faces");
  mem_phase_t ph;
  mem_phase_reset(&ph);
  CHECK(mem_phase_update(&ph, NAN) == RC_EINPUT, "NaN angle");
  mesh_free(&M);
}

int main(void) {
  test_sphere();
  test_ellipsoid();
  test_orientation();
  test_periodic();
  test_phase();
  test_bad_input();
  RC_TEST_END();
}
