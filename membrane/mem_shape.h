/* Shape analysis of one closed, outward-oriented triangulated cell surface:
 * enclosed volume, centroid and inertia tensor of the ENCLOSED VOLUME (unit
 * density, divergence theorem over the faces), principal axes
 * (LAPACKE_dsyev), the equivalent inertia ellipsoid, the Taylor deformation,
 * orientation, and marked-node tracking for tank-treading.
 *
 * Axes are the paper's: x flow, y vorticity, z velocity gradient.
 *
 * Equivalent ellipsoid: the solid ellipsoid of the same volume m = V with the
 * same principal moments J1 <= J2 <= J3 has semi-axes
 *     a^2 = 5/(2m) (J2 + J3 - J1) >= b^2 = 5/(2m) (J1 + J3 - J2)
 *                                 >= c^2 = 5/(2m) (J1 + J2 - J3).
 * Taylor deformation (paper, after eq_Caeff: "a and b are the large and small
 * axes of the equivalent inertia ellipsoid"): D = (a - c)/(a + c) with the
 * LARGEST and SMALLEST semi-axes.  For a capsule in shear both lie in the
 * shear (x-z) plane; for a tumbling discocyte they need not, so the value
 * D_xz = (L - B)/(L + B) of the x-z section of the second-moment tensor is
 * given as well (physics.md section 4a).
 *
 * Faces tri[3m] index the cell's own nodes 0..n-1 (pass x + 3*off[k] for
 * cell k of a suspension); orientation: (x_b - x_a) x (x_c - x_a) points
 * out.  Periodic images are unwrapped relative to node 0 (minimum image), so
 * a cell straddling the box boundary is analysed correctly; box/periodic may
 * be NULL. */
#ifndef MEM_SHAPE_H
#define MEM_SHAPE_H

#include "rc_status.h"

typedef struct {
  double volume;      /* enclosed volume (> 0 for outward faces) */
  double centroid[3]; /* volume centroid (the image nearest node 0) */
  double second[9];   /* second moment S_ab = int (x-c)_a (x-c)_b dV */
  double inertia[9];  /* J = tr(S) 1 - S about the centroid, unit density */
  double moments[3];  /* principal moments J1 <= J2 <= J3 */
  double semi[3];     /* equivalent-ellipsoid semi-axes a >= b >= c */
  double rot[9];      /* rotation matrix, row-major; COLUMN k is the unit
                         direction of semi-axis k (a, b, c); det = +1,
                         sign fixed so that e_a.x >= 0 and e_b.y >= 0 (ties
                         broken by the next component) */
  double taylor;      /* D = (a - c)/(a + c) */
  double incl;        /* inclination of the major axis e_a in the x-z plane,
                         atan2(e_a.z, e_a.x) folded into (-pi/2, pi/2]: the
                         angle from the flow direction towards the gradient
                         direction (+pi/4 at small Ca in u = gd z x);
                         arbitrary if a == b (discocyte at rest): use
                         incl_xz or the disc normal, column 2 of rot */
  double taylor_xz;   /* (L - B)/(L + B) from the x-z block of S */
  double incl_xz;     /* inclination of L in the x-z plane, (-pi/2, pi/2] */
} mem_shape_t;

/* Full analysis of one cell.  RC_EINPUT for a non-finite position (names the
 * node), a face index out of range (names the face), zero or negative
 * enclosed volume (inward or degenerate faces), or no faces. */
rc_status mem_shape_compute(int n, const double *x, int m, const int *tri,
                            const double *box, const int *periodic,
                            mem_shape_t *out);

/* Only the volume and centroid (cheaper: no second moments, no eigen). */
rc_status mem_shape_volume(int n, const double *x, int m, const int *tri,
                           const double *box, const int *periodic,
                           double *volume, double centroid[3]);

/* Angle of node position xn about the vorticity axis (y) through the centre
 * xc, psi = atan2(dx, dz) in (-pi, pi], with d = xn - xc (minimum image).  It
 * increases in the sense of rotation of the shear flow u = gd z x (angular
 * velocity +gd/2 about +y): a point on +z moves towards +x.  RC_EINPUT if
 * the node lies on the axis (|d_x| + |d_z| == 0). */
rc_status mem_shape_node_angle(const double *xn, const double *xc,
                               const double *box, const int *periodic,
                               double *psi);

/* Unwrapped phase of a marked node: each update adds the increment of psi
 * folded into (-pi, pi], so the phase advances by 2 pi per revolution.  It
 * needs samples closer than half a revolution apart.  The tank-treading
 * frequency is (phase(t2) - phase(t1)) / (2 pi (t2 - t1)). */
typedef struct {
  double phase; /* accumulated phase (starts at the first angle) */
  double last;  /* last angle seen */
  long nupdate; /* number of updates so far */
} mem_phase_t;

rc_status mem_phase_reset(mem_phase_t *ph);
rc_status mem_phase_update(mem_phase_t *ph, double psi);

#endif
