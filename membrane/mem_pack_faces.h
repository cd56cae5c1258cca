/* Node-triangle repulsion between different cells, for the dry packer
 * (see mem_pack_faces.c). */
#ifndef MEM_PACK_FACES_H
#define MEM_PACK_FACES_H

#include "rc_status.h"

typedef struct mem_pack_faces_s mem_pack_faces_t;

/* ncell cells of nper nodes sharing the nface triangles `tri` (kept, not
 * copied); box/origin/periodic as in mem_pairs. */
rc_status mem_pack_faces_create(int ncell, int nper, int nface, const int *tri,
                                const double box[3], const double origin[3],
                                const int periodic[3], double range, double kappa,
                                mem_pack_faces_t **out);
void mem_pack_faces_free(mem_pack_faces_t *F);
/* Adds the forces to f; *npairs (may be NULL): node-triangle pairs within
 * range.  The same forces for any thread count. */
rc_status mem_pack_faces_compute(mem_pack_faces_t *F, const double *x, double *f, long *npairs);
/* How often the candidate list was rebuilt (for the cost report). */
long mem_pack_faces_rebuilds(const mem_pack_faces_t *F);

#endif
