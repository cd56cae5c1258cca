/* Blocks of a row-major 3-d array (of doubles or floats: esize bytes per
 * element) stored contiguously in a file
 * (a contiguous HDF5 dataset at a known byte offset), read and written
 * with POSIX pread/pwrite: the one-process form of rc_par_file_* (rc_par.h),
 * used by the serial build and by the MPI build outside mpirun.  A block
 * starts at start[3] and has count[3] elements per axis; the buffer holds
 * it packed row-major.  Runs that are contiguous in the file (whole rows,
 * whole planes) are merged into one call. */
#ifndef RC_FILE_BLOCK_H
#define RC_FILE_BLOCK_H

#include <stddef.h>

#include "rc_status.h"

typedef struct {
  int fd, write;
  char path[4096];
} rc_file_block_t;

/* open(2) of an existing file for writing, or for reading; RC_EIO naming
 * the path. */
rc_status rc_file_block_open(rc_file_block_t *f, const char *path, int write);
/* One block to (write = 1) or from the file; RC_EIO naming the path, also
 * for a read past the end (a truncated file). */
rc_status rc_file_block_move(rc_file_block_t *f, int write, long long offset, size_t esize,
                             const long full[3], const long start[3], const long count[3],
                             void *buf);
/* fsync (after writing) and close; RC_EIO naming the path. */
rc_status rc_file_block_close(rc_file_block_t *f);

#endif
