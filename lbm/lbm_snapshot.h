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

/* /snapshots/NNNNNNNNNN/{velocity,density} (float32, [nz][ny][nx](3)):
 * compressed from a whole lattice; from a decomposed one (collective)
 * uncompressed, each rank writing its own sites into the datasets rank 0
 * reserved, with the same values. */
rc_status lbm_snapshot_write(const lbm_t *lb, rc_h5_t *h, int velocity,
                             int density);
/* DIR/run.xmf: a temporal collection of the snapshots at `steps`. */
rc_status lbm_snapshot_xdmf(const lbm_t *lb, const char *xmf_path,
                            const char *h5_name, const long *steps, int n,
                            int velocity, int density);
/* DIR/checkpoint.h5, written whole or not at all: populations, step, the
 * lattice parameters, the time series so far, the cells (with their glue),
 * the bulk profiles (bulk may be NULL), the scene and the mass at step 0. */
rc_status lbm_checkpoint_write(const lbm_t *lb, const char *path,
                               const rc_scene_t *s, const rc_series_t *ts,
                               const lbm_cells_t *cells, const lbm_bulk_t *bulk,
                               double mass0);
/* Where a checkpoint came from. */
typedef struct {
  long step;
  double mass0;    /* the lattice mass at step 0 (for the mass drift) */
  char commit[64]; /* of the rheocap that wrote it */
} lbm_checkpoint_info_t;

/* Restores a checkpoint into a lattice built from the same box, fluid and
 * walls, written by a run of the same scene (its [run] and [output] may
 * differ) in this binary's checkpoint format.  RC_EINPUT, one line naming
 * the file, for anything else: a damaged or truncated file (its seal), a
 * packing or run.h5 given in its place, another format, the first scene
 * key or lattice parameter that differs.  `info` may be NULL. */
rc_status lbm_checkpoint_read(lbm_t *lb, const char *path, const rc_scene_t *s, rc_series_t *ts,
                              lbm_cells_t *cells, lbm_bulk_t *bulk, lbm_checkpoint_info_t *info);

#endif
