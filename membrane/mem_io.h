/* Mesh files: reading OFF (the simple polygon format of Geomview/meshlab:
 * "OFF", "nv nf ne", nv lines "x y z", nf lines "3 a b c", '#' comments),
 * and writing HDF5 with an XDMF sidecar for ParaView (ecosystem.md §3.3). */
#ifndef MEM_IO_H
#define MEM_IO_H

#include "mem_mesh.h"

/* Reads and validates (mem_mesh_create_from_arrays) an OFF file; every
 * error names the file and line, or the cell and element. RC_EINPUT. */
rc_status mem_mesh_read_off(const char *path, int cell_id, mem_mesh_t **out);

/* Writes the mesh (positions x, NULL: working positions) as OFF, atomically. */
rc_status mem_mesh_write_off(const mem_mesh_t *m, const double *x,
                             const char *path);

/* Writes PREFIX.h5 (/mesh/position N x 3 double, /mesh/triangles M x 3
 * int, /mesh/cell_id per node, attributes) and PREFIX.xmf, both atomically.
 * x: positions to write (NULL: the mesh's working positions). */
rc_status mem_mesh_write_h5(const mem_mesh_t *m, const double *x,
                            const char *prefix);

#endif
