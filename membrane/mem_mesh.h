/* Closed triangulated capsule membranes: icosahedral meshes mapped to a
 * sphere, an Evans-Fung biconcave disc or an ellipsoid, or meshes given as
 * plain arrays (files); topology checks; the reference (stress-free) state.
 *
 * Storage is plain arrays so that other modules (pair repulsion, shape
 * analysis, stresslets, the IBM coupling) work on them directly:
 *   positions   double x[3*nnodes], xyz interleaved (node k at x + 3k);
 *   triangles   int tri[3*nfaces], counter-clockwise seen from outside, so
 *               (x_b - x_a) x (x_c - x_a) points out of the cell.
 * The mesh object owns its topology, its reference state (precomputed per
 * triangle and per edge) and one working copy of the positions; the force
 * routines take positions as an argument, so one mesh can serve many cells
 * that share the same reference shape. */
#ifndef MEM_MESH_H
#define MEM_MESH_H

#include "rc_status.h"

typedef struct mem_mesh_s mem_mesh_t;

typedef enum {
  MEM_SHAPE_SPHERE = 0,  /* radius r */
  MEM_SHAPE_RBC,         /* Evans-Fung biconcave disc, large radius r, axis z */
  MEM_SHAPE_ELLIPSOID    /* semi-axes a, b, c along x, y, z */
} mem_shape_kind;

typedef struct {
  mem_shape_kind shape;
  int subdivision;   /* icosahedron edge frequency n >= 1: 10n^2+2 nodes */
  double radius;     /* sphere radius / RBC large radius r */
  double axes[3];    /* ellipsoid semi-axes a, b, c */
  double center[3];  /* where the mesh is placed */
  int cell_id;       /* used in messages ("cell 3, triangle 17 ...") */
} mem_mesh_params_t;

/* n = 9 (812 nodes / 1620 faces, the paper's mesh), RBC, r = 1, centre 0. */
mem_mesh_params_t mem_mesh_params_default(void);

/* Parses "sphere", "rbc", "ellipsoid"; RC_EINPUT otherwise. */
rc_status mem_shape_from_name(const char *name, mem_shape_kind *out);
const char *mem_shape_name(mem_shape_kind k);

/* Builds the icosahedral mesh of `p`; the reference state is the mesh
 * itself (edge lengths, angles, areas and the mesh's own volume). */
rc_status mem_mesh_create(const mem_mesh_params_t *p, mem_mesh_t **out);

/* Builds a mesh from arrays (copied).  Validates: indices in range, no
 * repeated node in a triangle, finite coordinates, no zero-area triangle,
 * every edge shared by exactly two triangles traversing it in opposite
 * directions (closed, orientable 2-manifold), no unused node, Euler
 * characteristic 2.  A mesh oriented inward (negative volume) is flipped.
 * Failures are RC_EINPUT naming `cell_id` and the element; `what` names
 * the source (a file) in the message, may be NULL. */
rc_status mem_mesh_create_from_arrays(int nnodes, const double *x, int nfaces,
                                      const int *tri, int cell_id,
                                      const char *what, mem_mesh_t **out);

void mem_mesh_free(mem_mesh_t *m); /* NULL-safe */

/* A copy of m whose reference state (and working positions) is m's scaled
 * by s about the origin: edge lengths x s, areas x s^2, volume x s^3, the
 * same bending reference.  The dry packer grows cells through these. */
rc_status mem_mesh_scaled_copy(const mem_mesh_t *m, double s, mem_mesh_t **out);

/* Accessors. */
int mem_mesh_nnodes(const mem_mesh_t *m);
int mem_mesh_nfaces(const mem_mesh_t *m);
int mem_mesh_nedges(const mem_mesh_t *m);
int mem_mesh_cell_id(const mem_mesh_t *m);
/* The working positions (3n, xyz interleaved); initially the reference. */
double *mem_mesh_positions(mem_mesh_t *m);
const double *mem_mesh_positions_const(const mem_mesh_t *m);
/* The reference positions (3n). */
const double *mem_mesh_reference_positions(const mem_mesh_t *m);
/* Triangle node indices (3 per face, outward orientation). */
const int *mem_mesh_triangles(const mem_mesh_t *m);
/* Edge list: 4 ints per edge (v1, v2, a, b): the edge v1-v2, the node a
 * opposite it in the face that runs v1->v2 and b in the face running
 * v2->v1. */
const int *mem_mesh_edges(const mem_mesh_t *m);
/* Edges whose bending weight 1/(cot alpha0 + cot beta0) was clamped
 * because the reference angles opposite them sum past ~pi (non-Delaunay
 * edges); 0 for the generated sphere, RBC and ellipsoid meshes we test. */
int mem_mesh_clamped_bending_weights(const mem_mesh_t *m);
/* Reference area and volume (of the mesh itself, not of the continuum). */
double mem_mesh_area0(const mem_mesh_t *m);
double mem_mesh_volume0(const mem_mesh_t *m);

/* Zero spontaneous curvature: reference dihedral angles 0 (a flat
 * reference for bending), keeping the cotangent weights of the reference
 * mesh.  The default is the reference shape's own angles (the paper's). */
rc_status mem_mesh_set_flat_bending_reference(mem_mesh_t *m);

/* Uniform bending weights sqrt(3)/2 on every edge (the plain dihedral
 * energy (sqrt(3)/2) kB sum (theta - theta0)^2 of Krueger/HemeLB, with
 * HemeLB's kB = ours/2) instead of the cotangent weights. */
rc_status mem_mesh_set_uniform_bending_weights(mem_mesh_t *m);

typedef struct {
  double area, volume;
  double min_edge, max_edge, mean_edge;
  double centroid[3]; /* of the nodes */
} mem_geometry_t;

/* Geometry of positions `x` on the mesh's topology. */
rc_status mem_mesh_geometry(const mem_mesh_t *m, const double *x,
                            mem_geometry_t *g);

/* Sanity of a deformed state, for drivers to call during a run: finite
 * coordinates, no collapsed triangle (area < 1e-6 of its reference) and no
 * fold (the normals of two triangles sharing an edge more than
 * `max_fold_deg` degrees apart; 0 selects 150).  RC_EUNSTABLE naming the
 * cell and the node, triangle or edge.  `cell` is the index the message
 * names: the cell whose state x is, when m is a reference mesh shared by
 * many cells; < 0 names the mesh's own cell_id. */
rc_status mem_mesh_check_state(const mem_mesh_t *m, const double *x,
                               double max_fold_deg, int cell);
/* The same test as a predicate, for callers that undo a bad state rather
 * than stop: 1 when mem_mesh_check_state would return RC_OK. */
int mem_mesh_state_ok(const mem_mesh_t *m, const double *x, double max_fold_deg);

#endif
