/* Exact overlap test between closed triangulated capsules: the acceptance
 * test of a dense packing (no two membranes may cross before a run starts;
 * node-node distances alone cannot show that, since a node can pass through
 * the middle of a foreign triangle while staying far from its nodes).
 *
 * The predicate (mem_tri_tri_intersect) is Guigue & Devillers, "Fast and
 * robust triangle-triangle overlap test using orientation predicates",
 * J. Graphics Tools 8 (2003): Moeller's interval scheme written with signs
 * of 4x4 orientation determinants only, no constructed points.  Tolerance
 * policy: there is none.  Every orientation sign is exact for the double
 * coordinates as given (a floating-point filter with Shewchuk's error bound,
 * and exact expansion arithmetic where the filter cannot decide), so the
 * answer is the exact answer for the input triangles: touching (a shared
 * vertex, an edge on an edge, a vertex on a face) counts as an
 * intersection, and coplanar triangles are decided by an exact 2-D test in
 * the coordinate plane where their projection is largest.  Exact as long as
 * no product of three coordinate differences (or of their rounding errors)
 * overflows or underflows: every nonzero coordinate between about 1e-90 and
 * 1e90 in magnitude, which holds for any mesh in lattice units.
 * Triangles must have positive area (mem_mesh checks this); for a zero-area
 * triangle the answer is 0 or 1 without further guarantee.
 *
 * The cell scan (mem_intersect_cells) bins every triangle by the centre of
 * its axis-aligned bounding box, wrapped into the box in periodic
 * directions (cells are whole meshes that may straddle a periodic face: node
 * coordinates are continuous per cell, any image), on a grid whose bins are
 * at least the largest triangle extent wide, and tests the pairs of
 * DIFFERENT cells in the 27 neighbouring bins (deduplicated where a periodic
 * direction has fewer than three bins) whose boxes overlap.  The second
 * triangle of a pair (the one of the higher cell) is shifted by whole
 * periods to the image nearest the first; for pairs in the same image no
 * coordinate is modified, so the count is exact for the input, otherwise
 * for the shifted coordinates fl(x + m L) (rounding <= 1 ulp).  Periodic
 * box lengths must be at least twice the largest triangle extent, so that a
 * pair can meet in only one image.  In bounded directions a triangle or node
 * outside the box goes to the edge layer of bins (still exact, only slower).
 *
 * min_gap: the smallest node-node distance between different cells, minimum
 * image, from a node grid of bin width max(1.5 l.u., largest triangle
 * extent).  It is exact when it is below that bin width (gap_cell and
 * gap_node then name the pair); when no pair of different cells is that
 * close it is only known to be >= the bin width, and min_gap holds the bin
 * width as a LOWER BOUND with gap_cell = gap_node = -1.  (If the grid has
 * too few bins for the width to matter, every pair is visited and min_gap is
 * exact whatever its value.)
 *
 * Threads: the bins are split over OpenMP threads with a static schedule;
 * counts are sums and the reported pairs are minima in a fixed order, so
 * the report is identical for every thread count.
 *
 * Memory: about 64 bytes per triangle and 44 per node, allocated per call
 * and freed before returning; no state between calls. */
#ifndef MEM_INTERSECT_H
#define MEM_INTERSECT_H

#include "rc_status.h"

typedef struct {
  double box[3];     /* L_x, L_y, L_z (l.u.), finite and > 0 (default 0: must be set) */
  double origin[3];  /* lower corner (default 0, 0, 0) */
  int periodic[3];   /* 1: periodic (minimum image); default x, y periodic, z bounded */
  int walls;         /* 1: wall planes at z = origin[2] and origin[2] + box[2] (default 0);
                        needs periodic[2] = 0 */
  double wall_gap;   /* a node closer than this to a wall plane (or beyond it) is a wall
                        violation (default 0.5) */
  int nthreads;      /* 0: OpenMP default, 1: serial */
} mem_intersect_params_t;

typedef struct {
  long intersections;            /* intersecting triangle pairs of DIFFERENT cells */
  int tri_cell[2], tri_face[2];  /* the first such pair in a deterministic order (lowest
                                    cell, then face; tri_cell[0] < tri_cell[1]), -1 if none */
  double min_gap;                /* smallest node-node distance between different cells
                                    (INFINITY if one cell; a lower bound, see above, when
                                    gap_cell[0] = -1 with two or more cells) */
  int gap_cell[2], gap_node[2];  /* its cells (gap_cell[0] < gap_cell[1]) and local node
                                    indices, -1 if none */
  double min_wall_gap;           /* smallest node distance to a wall plane, negative if beyond
                                    (INFINITY without walls) */
  int wall_cell, wall_node;      /* that node (lowest cell, then node, on ties), -1 if none */
  long wall_violations;          /* nodes with distance < wall_gap */
} mem_intersect_report_t;

/* box 0 (must be set), origin 0, periodic x and y, bounded z, no walls,
 * wall_gap 0.5, nthreads 0. */
mem_intersect_params_t mem_intersect_params_default(void);

/* ncell cells, cell k owning nodes [off[k], off[k+1]) of x (3 doubles per node, xyz interleaved, any periodic image);
 * every cell has the same nface triangles `tri` (3 local node indices each, 0..nper-1).
 *
 * Errors, all RC_EINPUT with a message (r is then reset to "nothing found"):
 * NULL arguments, ncell < 1, nface < 1, a bad off[] (off[0] < 0, decreasing,
 * a cell with fewer nodes than tri refers to), a triangle index < 0, a
 * non-finite coordinate (names cell and local node), bad parameters, a
 * periodic box length below twice the largest triangle extent.  RC_ENOMEM if
 * the work arrays cannot be allocated. */
rc_status mem_intersect_cells(const mem_intersect_params_t *p, int ncell, const int *off,
                              const double *x, int nface, const int *tri,
                              mem_intersect_report_t *r);

/* The predicate: 1 if the closed triangles (p0,p1,p2) and (q0,q1,q2) share at least one point, else 0. */
int mem_tri_tri_intersect(const double p0[3], const double p1[3], const double p2[3],
                          const double q0[3], const double q1[3], const double q2[3]);

#endif
