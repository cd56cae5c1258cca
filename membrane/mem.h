/* The membrane core: meshes, energies and forces, mesh I/O and the
 * fluid-free squeeze experiment.  Include this, or the sub-headers. */
#ifndef MEM_H
#define MEM_H

#include "mem_forces.h"
#include "mem_io.h"
#include "mem_mesh.h"
#include "mem_squeeze.h"

#endif
