/* The immersed-boundary plan's stencils (internal to lbm/): shared by the
 * serial spreading and interpolation (lbm_ibm.c) and their decomposed
 * forms (lbm_ibm_mpi.c), which walk the same stencils in the same order. */
#ifndef LBM_IBM_IMPL_H
#define LBM_IBM_IMPL_H

#include "lbm_ibm.h"
#include "lbm_impl.h"

typedef struct {
  int ix[4], iy[4], iz[4];
  double wx[4], wy[4], wz[4];
  int width;
} stencil_t;

/* The 2-point stencil (the paper's, and the common case) in a compact
 * form: the four (y, z) row offsets with their weights, the two x nodes.
 * 88 bytes against 152 for the general stencil, and no index arithmetic
 * in the scatter and gather loops; the same products in the same order,
 * so the results are those of the general form bit for bit. */
typedef struct {
  long row[4];   /* lbm_idx(0, iy[b], iz[c]), q = 2c + b */
  double wyz[4]; /* wy[b] wz[c] */
  double wx[2];
  int ix[2];
} stencil2_t;

struct lbm_ibm_plan_s {
  lbm_stencil s;
  long n, cap;
  long first_bad; /* lowest point whose stencil failed in the last update, or -1 */
  stencil_t *st;  /* general stencils (3 and 4 points) */
  stencil2_t *s2; /* 2 points */
  unsigned char *part; /* per point: PART_LOW, PART_HIGH, PART_SPLIT (z halves) or PART_AWAY */
  int ngroup;          /* lbm_ibm_plan_groups: 0 for none */
  const int *goff;
  long skipped, skipped_points; /* groups the last update left out, their points */
  int local;                    /* lbm_ibm_plan_set_local: no merge after interpolation */
  const unsigned char *keep;    /* lbm_ibm_plan_keep: the groups this rank keeps (NULL: all) */
};

/* The scatter runs the points whose stencil lies in the lower z half and
 * those in the upper half at once (they touch disjoint nodes), then the
 * few that straddle the middle (or the periodic wrap) one by one: every
 * node sums its contributions in the same order whatever the thread
 * count. */
enum { PART_LOW = 0, PART_HIGH = 1, PART_SPLIT = 2 };
/* A point of a group the update left out (lbm_ibm_plan_groups): no
 * stencil, no spreading, no interpolation on this rank. */
enum { PART_AWAY = 3 };

/* The stencils touch a good part of the lattice: whole-field passes (one
 * memset, one velocity-field sweep) beat point-by-point work. */
static inline int lbm_ibm_plan_covers(const lbm_ibm_plan_t *p, const lbm_t *lb) {
  const double width = (double)p->s;
  return (double)p->n * width * width * width > 0.25 * (double)lb->n;
}

/* The decomposed lattice's forms of the plan's passes (lbm_ibm_mpi.c):
 * each site's force is summed by the rank that owns it, over the points in
 * the serial order; each point's velocity is interpolated by the rank that
 * owns the first site of its stencil and then handed to every rank. */
rc_status lbm_ibm_mpi_clear(lbm_t *lb);
rc_status lbm_ibm_mpi_spread(lbm_t *lb, const lbm_ibm_plan_t *p, const double *f);
rc_status lbm_ibm_mpi_interpolate(lbm_t *lb, const lbm_ibm_plan_t *p, double *u);
/* 1 if a stencil s of any of the n points at x could touch one of this
 * rank's sites (conservative: the points' bounding box grown by the
 * stencil's reach), or if a position is not finite or past the
 * walls (so that every rank meets the same failure); 0 if none can. */
int lbm_ibm_mpi_reaches(const lbm_t *lb, lbm_stencil s, const double *x, long n);
/* Its two halves: the bounding box of n points (0 when a coordinate is
 * not finite), and whether a box can reach the sites [blo, blo + bn) of a
 * rank (lbm_mpi_rank_box). */
int lbm_ibm_mpi_bbox(const double *x, long n, double lo[3], double hi[3]);
int lbm_ibm_mpi_box_reaches(const lbm_t *lb, lbm_stencil s, const double lo[3],
                            const double hi[3], int finite, const int blo[3], const int bn[3]);

#endif
