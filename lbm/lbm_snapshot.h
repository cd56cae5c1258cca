/* Lattice fields into an open HDF5 file, the XDMF sidecar that lets
 * ParaView read them, and checkpoints (internal to lbm/). */
#ifndef LBM_SNAPSHOT_H
#define LBM_SNAPSHOT_H

#include "lbm.h"
#include "lbm_bulk.h"
#include "lbm_cells.h"
#include "rc_series.h"
#include "rc_h5.h"
#include "rc_scene.h"

/* /snapshots/NNNNNNNNNN/{velocity,density} (float32, [nz][ny][nx](3)). */
rc_status lbm_snapshot_write(const lbm_t *lb, rc_h5_t *h, int velocity,
                             int density);
/* DIR/run.xmf: a temporal collection of the snapshots at `steps`. */
rc_status lbm_snapshot_xdmf(const lbm_t *lb, const char *xmf_path,
                            const char *h5_name, const long *steps, int n,
                            int velocity, int density);
/* DIR/checkpoint.h5, written whole or not at all: populations, step, the
 * lattice parameters, the time series so far, the cells (with their glue),
 * the bulk profiles (bulk may be NULL) and the scene. */
rc_status lbm_checkpoint_write(const lbm_t *lb, const char *path,
                               const rc_scene_t *s, const rc_series_t *ts,
                               const lbm_cells_t *cells, const lbm_bulk_t *bulk);
/* Restores a checkpoint into a lattice built from the same box, fluid and
 * walls (RC_EINPUT naming the first parameter that differs). */
rc_status lbm_checkpoint_read(lbm_t *lb, const char *path, rc_series_t *ts,
                              lbm_cells_t *cells, lbm_bulk_t *bulk);

#endif
