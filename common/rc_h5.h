/* Minimal HDF5 writer/reader: groups, string/number attributes, and double
 * or int datasets, written under a temporary name and renamed on commit.
 *
 * Every file is sealed: its first 512 bytes (an HDF5 user block) hold its
 * size and the CRC-32 of the rest, and a reader opens only a file whose
 * seal holds, so a truncated or bit-flipped file is refused with one line
 * rather than read wrong. */
#ifndef RC_H5_H
#define RC_H5_H

#include <stddef.h>

#include "rc_status.h"

typedef struct rc_h5_s rc_h5_t;

/* Call first in main(), before anything touches HDF5: no error stacks on
 * stderr, and no exit handler (which would crash on a file whose close
 * failed, e.g. on a full disk). */
void rc_h5_init(void);

/* Opens PATH's temporary file for writing. */
rc_status rc_h5_create(const char *path, rc_h5_t **out);
/* Closes, seals, syncs and renames into place (then syncs the directory).
 * The handle is freed either way; on failure the temporary file is
 * removed and whatever had the final name before is untouched. */
rc_status rc_h5_commit(rc_h5_t *h);
/* Closes and removes the temporary file (NULL-safe). */
void rc_h5_abort(rc_h5_t *h);

/* Datasets too large for one process: a contiguous dataset of doubles,
 * allocated but not filled, whose bytes are written later by offset (every
 * MPI rank its own part: rc_par_file_block) between the two halves of
 * rc_h5_commit below.  *offset: its first byte in the file (-1 on a rank
 * whose handle writes nothing). */
rc_status rc_h5_reserve_double(rc_h5_t *h, const char *path, int rank, const size_t *dims,
                               long long *offset);
rc_status rc_h5_reserve_float(rc_h5_t *h, const char *path, int rank, const size_t *dims,
                              long long *offset);
/* The temporary file a writing handle fills until rc_h5_commit (rank 0's
 * name carries its process id: other ranks need it broadcast).  A
 * dataset reserved in a file still open here may be filled by offset
 * while the handle stays open: HDF5 never touches the bytes it reserved. */
void rc_h5_tmp_name(const rc_h5_t *h, char *tmp, size_t n);
/* rc_h5_commit in two halves: close the HDF5 file, leaving it unsealed
 * under its temporary name (every rank gets that name in tmp; the handle
 * is freed either way) ... */
rc_status rc_h5_close_unsealed(rc_h5_t *h, char *tmp, size_t n);
/* ... then seal it, sync it and rename it into place (rank 0; RC_OK
 * elsewhere), or remove it (rank 0). */
rc_status rc_h5_seal_commit(const char *path);
void rc_h5_remove_unsealed(const char *path);
/* Collective rc_h5_seal_commit for a file every rank can read, under rank
 * 0's temporary name tmp (broadcast): each rank computes the CRC-32 of a
 * 1/P share of the file, rank 0 combines them (zlib crc32_combine), seals
 * and renames.  The same status on every rank. */
rc_status rc_h5_seal_commit_all(const char *path, const char *tmp);

/* Creates the group (parents included) if missing. */
rc_status rc_h5_group(rc_h5_t *h, const char *path);
/* Attributes on an existing object ("/" for the file). */
rc_status rc_h5_attr_string(rc_h5_t *h, const char *obj, const char *name,
                            const char *value);
rc_status rc_h5_attr_double(rc_h5_t *h, const char *obj, const char *name,
                            double value);
rc_status rc_h5_attr_long(rc_h5_t *h, const char *obj, const char *name,
                          long value);
/* Dataset of `rank` dims (C order).  `compress` enables shuffle+deflate
 * chunked storage (for large fields). */
rc_status rc_h5_write_double(rc_h5_t *h, const char *path, int rank,
                             const size_t *dims, const double *data,
                             int compress);
rc_status rc_h5_write_float(rc_h5_t *h, const char *path, int rank,
                            const size_t *dims, const float *data,
                            int compress);
rc_status rc_h5_write_int(rc_h5_t *h, const char *path, int rank,
                          const size_t *dims, const int *data);

/* Reading (for checkpoints and tests): RC_EINPUT, one line naming the
 * file and what is wrong, for a file that is missing, empty, not HDF5,
 * not sealed by rheocap, truncated or damaged. */
rc_status rc_h5_open_read(const char *path, rc_h5_t **out);
/* Collective rc_h5_open_read, every rank opening the same file: the seal's
 * CRC is checked in shares, 1/P of the file read by each rank, instead of
 * the whole file by every rank.  The same status on every rank. */
rc_status rc_h5_open_read_all(const char *path, rc_h5_t **out);
/* 1 if the object exists (and has the attribute, when attr is not NULL). */
int rc_h5_has(rc_h5_t *h, const char *obj, const char *attr);
void rc_h5_close(rc_h5_t *h); /* NULL-safe, read handles */
/* First byte in the file of a contiguous, allocated dataset (what
 * rc_h5_write_* writes uncompressed, and rc_h5_reserve_double). */
rc_status rc_h5_offset(rc_h5_t *h, const char *path, long long *offset);
/* Number of elements of a dataset. */
rc_status rc_h5_size(rc_h5_t *h, const char *path, size_t *n);
rc_status rc_h5_read_double(rc_h5_t *h, const char *path, double *data,
                            size_t n);
rc_status rc_h5_read_attr_double(rc_h5_t *h, const char *obj,
                                 const char *name, double *value);
/* CRC-32 (zlib's) of n bytes: the checksum the seal uses, for data. */
unsigned long rc_crc32(const void *data, size_t n);

rc_status rc_h5_read_attr_string(rc_h5_t *h, const char *obj,
                                 const char *name, char **value /* malloc */);

#endif
