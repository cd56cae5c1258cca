/* Fuzz target "off": the OFF mesh reader behind [capsule] mesh_file
 * (mem_mesh_read_off, then the checks of mem_mesh_create_from_arrays).
 *
 * Input: the file's bytes.  Properties: a refusal is RC_EINPUT (or
 * RC_ENOMEM for counts too large to hold) with one line; an accepted mesh
 * is a closed surface whose reference geometry is finite with area > 0 and
 * volume > 0 (the membrane energies divide by both). */
#include <math.h>
#include <stdio.h>

#include "fuzz_util.h"
#include "mem_io.h"
#include "mem_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fuzz_begin();
  const char *path = fuzz_file(0, data, size);
  mem_mesh_t *m = NULL;
  rc_status st = mem_mesh_read_off(path, 0, &m);
  fuzz_check_status("mem_mesh_read_off", st, 1u << RC_EINPUT | 1u << RC_ENOMEM);
  if (st != RC_OK) return 0;
  if (mem_mesh_nnodes(m) < 3 || mem_mesh_nfaces(m) < 2)
    fuzz_fail("accepted %d nodes, %d faces", mem_mesh_nnodes(m), mem_mesh_nfaces(m));
  mem_geometry_t g;
  if (mem_mesh_geometry(m, mem_mesh_positions_const(m), &g) != RC_OK) fuzz_fail("geometry");
  const double a0 = mem_mesh_area0(m), v0 = mem_mesh_volume0(m);
  if (!isfinite(g.area) || !(g.area > 0) || !isfinite(g.volume) || !isfinite(a0) ||
      !(a0 > 0) || !isfinite(v0) || !(v0 > 0) || !isfinite(g.mean_edge))
    fuzz_fail("accepted a mesh of area %g (ref %g), volume %g (ref %g), mean edge %g", g.area,
              a0, g.volume, v0, g.mean_edge);
  mem_mesh_free(m);
  return 0;
}
