#include "rc_h5.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "rc_output.h"
#include "rc_par.h"

struct rc_h5_s {
  hid_t file;
  char path[4096];
  int writing;
  int null; /* MPI ranks other than 0: every write succeeds and does nothing */
};

/* HDF5 prints its error stack by default; rheocap reports one line. */
static void quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

void rc_h5_init(void) {
  /* HDF5's exit handler flushes and closes every file still open, and a
   * file whose close failed (disk full) makes it crash; rheocap closes what
   * it commits and removes what failed, so there is nothing left to do */
  H5dont_atexit();
  quiet();
}

/* The seal: the first SEAL bytes (an HDF5 user block, which the library
 * leaves alone) hold a text header with the file's size and the CRC-32 of
 * everything after the user block.  Any truncation or flipped bit of the
 * HDF5 part, data or metadata, changes one of them. */
enum { SEAL = 512 };
static const char seal_magic[] = "rheocap sealed HDF5 1\n";

/* The reason HDF5 gives for its last failure: the system's message when a
 * read or write failed (no space, file too large), else the innermost
 * description.  Must be called right after the failing call: the next
 * HDF5 call clears the stack. */
typedef struct {
  char text[256];
} reason_t;

static herr_t reason_walk(unsigned n, const H5E_error2_t *e, void *ud) {
  (void)n;
  reason_t *r = ud;
  const char *m = e->desc ? strstr(e->desc, "error message = '") : NULL;
  if (m) {
    m += strlen("error message = '");
    snprintf(r->text, sizeof r->text, "%.*s", (int)strcspn(m, "'"), m);
    return 1; /* the system's word is the one a user can act on */
  }
  if (e->desc) snprintf(r->text, sizeof r->text, "%s", e->desc);
  return 0;
}

static const char *h5_reason(reason_t *r) {
  snprintf(r->text, sizeof r->text, "HDF5 error");
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, reason_walk, r);
  return r->text;
}

/* CRC-32 of bytes [from, end) of an open file. */
static int crc_range(int fd, off_t from, off_t end, unsigned long *crc) {
  enum { BLOCK = 1 << 20 };
  unsigned char *buf = malloc(BLOCK);
  if (!buf) return ENOMEM;
  uLong c = crc32(0L, Z_NULL, 0);
  int e = 0;
  for (off_t at = from; at < end && !e;) {
    size_t want = (size_t)(end - at < BLOCK ? end - at : BLOCK);
    ssize_t got = pread(fd, buf, want, at);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      e = got < 0 ? errno : EIO;
      break;
    }
    c = crc32(c, buf, (uInt)got);
    at += got;
  }
  free(buf);
  *crc = c;
  return e;
}

/* CRC-32 of bytes [from, end) of the file at path; 0 or an errno. */
static int crc_file(const char *path, off_t from, off_t end, unsigned long *crc) {
  const int fd = open(path, O_RDONLY);
  if (fd < 0) return errno;
  const int e = crc_range(fd, from, end, crc);
  close(fd);
  return e;
}

/* The first byte of rank k's share of [from, from + len) among np. */
static off_t share_at(off_t from, off_t len, int k, int np) {
  return from + (off_t)((long long)len * k / np);
}

/* Collective: the CRC-32 of bytes [from, end) of the file at path, every
 * rank reading a 1/P share of them, combined on rank 0 in rank order
 * (zlib's crc32_combine) and broadcast, so that no rank reads the whole
 * file.  0 or an errno, the same on every rank. */
static int crc_parts(const char *path, off_t from, off_t end, unsigned long *crc) {
  const int np = rc_par_size(), r = rc_par_rank();
  const off_t len = end - from;
  unsigned long mine = 0;
  const int e = crc_file(path, share_at(from, len, r, np), share_at(from, len, r + 1, np), &mine);
  /* a CRC and an errno are exact in doubles; 2 P of them are nothing */
  const double part[2] = {(double)mine, (double)e};
  double *all = malloc(sizeof(double) * 2 * (size_t)np), out[2] = {0, 0};
  long *counts = malloc(sizeof(long) * (size_t)np);
  if (rc_par_agree(all && counts ? RC_OK : RC_ENOMEM) != RC_OK) {
    free(all);
    free(counts);
    return ENOMEM;
  }
  for (int k = 0; k < np; k++) counts[k] = 2;
  if (rc_par_gather_double(part, 2, all, counts) != RC_OK) out[1] = EIO;
  if (r == 0 && out[1] == 0) {
    uLong c = crc32(0L, Z_NULL, 0);
    for (int k = 0; k < np; k++) {
      if (all[2 * k + 1] != 0 && out[1] == 0) out[1] = all[2 * k + 1];
      const off_t n = share_at(from, len, k + 1, np) - share_at(from, len, k, np);
      c = crc32_combine(c, (uLong)all[2 * k], (z_off_t)n);
    }
    out[0] = (double)c;
  }
  free(all);
  free(counts);
  if (rc_par_bcast(out, sizeof out, 0) != RC_OK) return EIO;
  *crc = (unsigned long)out[0];
  return (int)out[1];
}

unsigned long rc_crc32(const void *data, size_t n) {
  uLong c = crc32(0L, Z_NULL, 0);
  const unsigned char *b = data;
  while (n > 0) { /* zlib takes uInt lengths */
    const uInt k = n > (1u << 30) ? (1u << 30) : (uInt)n;
    c = crc32(c, b, k);
    b += k;
    n -= k;
  }
  return (unsigned long)c;
}

/* The seal's SEAL bytes: text, then zeros. */
static void seal_header(char *hdr, long long bytes, unsigned long crc) {
  memset(hdr, 0, SEAL);
  snprintf(hdr, SEAL, "%sbytes %lld\ncrc32 %08lx\n", seal_magic, bytes, crc);
}

/* The size of a file; 0 or an errno. */
static int file_size(const char *path, long long *size) {
  struct stat sb;
  if (stat(path, &sb)) return errno;
  *size = (long long)sb.st_size;
  return 0;
}

/* Writes the header into the closed temporary file and syncs it. */
static int seal_write(const char *tmp, long long size, unsigned long crc) {
  const int fd = open(tmp, O_RDWR);
  if (fd < 0) return errno;
  char hdr[SEAL];
  seal_header(hdr, size, crc);
  int e = pwrite(fd, hdr, SEAL, 0) != SEAL ? (errno ? errno : EIO) : 0;
  if (!e && fsync(fd)) e = errno;
  if (close(fd) && !e) e = errno;
  return e;
}

/* Seals the closed temporary file (one process). */
static rc_status seal(const char *tmp, const char *path) {
  long long size = 0;
  unsigned long crc = 0;
  int e = file_size(tmp, &size);
  if (!e) e = crc_file(tmp, SEAL, size, &crc);
  if (!e) e = seal_write(tmp, size, crc);
  if (e) return rc_error(RC_EIO, "cannot write %s: %s", path, strerror(e));
  return RC_OK;
}

/* Collective seal(): the CRC in shares, one per rank (crc_parts); rank 0
 * writes the header.  tmp is rank 0's name on every rank. */
static rc_status seal_all(const char *tmp, const char *path) {
  long long v[2] = {0, 0}; /* rank 0's size and errno */
  if (rc_par_is_root()) v[1] = file_size(tmp, &v[0]);
  rc_status st = rc_par_bcast(v, sizeof v, 0);
  if (st != RC_OK) return rc_par_agree(st);
  int e = (int)v[1];
  unsigned long crc = 0;
  if (!e) e = crc_parts(tmp, SEAL, (off_t)v[0], &crc);
  if (!e && rc_par_is_root()) e = seal_write(tmp, v[0], crc);
  st = e ? rc_error(RC_EIO, "cannot write %s: %s", path, strerror(e)) : RC_OK;
  return rc_par_agree(st);
}

rc_status rc_h5_create(const char *path, rc_h5_t **out) {
  quiet();
  rc_h5_t *h = calloc(1, sizeof *h);
  if (!h) return rc_error(RC_ENOMEM, "out of memory");
  snprintf(h->path, sizeof h->path, "%s", path);
  if (!rc_par_is_root()) { /* rank 0 writes what all ranks hold or gathered */
    h->null = 1;
    *out = h;
    return RC_OK;
  }
  char tmp[4200];
  rc_tmp_path(tmp, sizeof tmp, path);
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_userblock(fcpl, SEAL);
  h->file = H5Fcreate(tmp, H5F_ACC_TRUNC, fcpl, H5P_DEFAULT);
  reason_t r;
  if (h->file < 0) h5_reason(&r);
  H5Pclose(fcpl);
  if (h->file < 0) {
    free(h);
    return rc_error(RC_EIO, "cannot create %s: %s", tmp, r.text);
  }
  h->writing = 1;
  *out = h;
  return RC_OK;
}

rc_status rc_h5_close_unsealed(rc_h5_t *h, char *tmp, size_t n) {
  rc_tmp_path(tmp, n, h->path);
  if (h->null) {
    free(h);
    return RC_OK;
  }
  const herr_t e = H5Fclose(h->file);
  reason_t r;
  if (e < 0) h5_reason(&r);
  char path[4096];
  snprintf(path, sizeof path, "%s", h->path);
  free(h);
  if (e < 0) {
    remove(tmp);
    return rc_error(RC_EIO, "cannot write %s: %s", path, r.text);
  }
  return RC_OK;
}

rc_status rc_h5_seal_commit(const char *path) {
  if (!rc_par_is_root()) return RC_OK;
  char tmp[4200];
  rc_tmp_path(tmp, sizeof tmp, path);
  const rc_status st = seal(tmp, path);
  if (st != RC_OK) {
    remove(tmp); /* a failed file never reaches the final name */
    return st;
  }
  return rc_commit_tmp(path);
}

rc_status rc_h5_seal_commit_all(const char *path, const char *tmp) {
  rc_status st = seal_all(tmp, path);
  if (rc_par_is_root()) {
    if (st != RC_OK)
      remove(tmp); /* a failed file never reaches the final name */
    else
      st = rc_commit_tmp(path);
  }
  return rc_par_agree(st);
}

void rc_h5_remove_unsealed(const char *path) {
  if (!rc_par_is_root()) return;
  char tmp[4200];
  rc_tmp_path(tmp, sizeof tmp, path);
  remove(tmp);
}

rc_status rc_h5_commit(rc_h5_t *h) {
  char path[4096], tmp[4200];
  snprintf(path, sizeof path, "%s", h->path);
  RC_TRY(rc_h5_close_unsealed(h, tmp, sizeof tmp));
  return rc_h5_seal_commit(path); /* nothing to do on ranks other than 0 */
}

void rc_h5_abort(rc_h5_t *h) {
  if (!h) return;
  if (h->null) {
    free(h);
    return;
  }
  H5Fclose(h->file);
  char tmp[4200];
  rc_tmp_path(tmp, sizeof tmp, h->path);
  if (h->writing) remove(tmp);
  free(h);
}

rc_status rc_h5_group(rc_h5_t *h, const char *path) {
  if (h->null) return RC_OK;
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1;; p++) {
    int end = *p == '\0';
    if (*p == '/' || end) {
      *p = '\0';
      if (H5Lexists(h->file, buf, H5P_DEFAULT) <= 0) {
        hid_t g = H5Gcreate2(h->file, buf, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT);
        if (g < 0) {
          reason_t r;
          return rc_error(RC_EIO, "cannot write %s (group %s): %s", h->path, buf, h5_reason(&r));
        }
        H5Gclose(g);
      }
      if (end) break;
      *p = '/';
    }
  }
  return RC_OK;
}

static rc_status attr_fail(const rc_h5_t *h, const char *obj, const char *name) {
  reason_t r;
  return rc_error(RC_EIO, "cannot write %s (attribute %s:%s): %s", h->path, obj, name,
                  h5_reason(&r));
}

rc_status rc_h5_attr_string(rc_h5_t *h, const char *obj, const char *name,
                            const char *value) {
  if (h->null) return RC_OK;
  if (H5LTset_attribute_string(h->file, obj, name, value) < 0)
    return attr_fail(h, obj, name);
  return RC_OK;
}

rc_status rc_h5_attr_double(rc_h5_t *h, const char *obj, const char *name,
                            double value) {
  if (h->null) return RC_OK;
  if (H5LTset_attribute_double(h->file, obj, name, &value, 1) < 0)
    return attr_fail(h, obj, name);
  return RC_OK;
}

rc_status rc_h5_attr_long(rc_h5_t *h, const char *obj, const char *name,
                          long value) {
  if (h->null) return RC_OK;
  if (H5LTset_attribute_long(h->file, obj, name, &value, 1) < 0)
    return attr_fail(h, obj, name);
  return RC_OK;
}

/* Creates the parent group of a dataset path. */
static rc_status parent(rc_h5_t *h, const char *path) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", path);
  char *slash = strrchr(buf, '/');
  if (!slash || slash == buf) return RC_OK;
  *slash = '\0';
  return rc_h5_group(h, buf);
}

/* A dataset with `data` written, or (offset given) reserved: contiguous
 * and allocated now, so its bytes have an address (*offset), never filled,
 * since they are all written later. */
static rc_status create_any(rc_h5_t *h, const char *path, int rank, const size_t *dims,
                            hid_t type, const void *data, int compress, long long *offset) {
  if (h->null) return RC_OK;
  RC_TRY(parent(h, path));
  hsize_t hd[8], chunk[8];
  size_t total = 1;
  if (rank < 1 || rank > 8) return rc_error(RC_EINTERNAL, "HDF5: bad rank");
  for (int i = 0; i < rank; i++) {
    hd[i] = dims[i];
    total *= dims[i];
  }
  hid_t space = H5Screate_simple(rank, hd, NULL);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (offset) {
    H5Pset_layout(dcpl, H5D_CONTIGUOUS);
    H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY);
    H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER);
  } else if (compress && total > 0) {
    /* Chunks of whole trailing dimensions, about 1 MiB at most. */
    size_t bytes = H5Tget_size(type), acc = bytes;
    for (int i = rank - 1; i >= 0; i--) {
      size_t c = dims[i];
      if (acc * c > (1u << 20)) c = (1u << 20) / acc > 0 ? (1u << 20) / acc : 1;
      chunk[i] = c > 0 ? c : 1;
      acc *= chunk[i];
    }
    H5Pset_chunk(dcpl, rank, chunk);
    H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, 4);
  }
  hid_t ds = H5Dcreate2(h->file, path, type, space, H5P_DEFAULT, dcpl,
                        H5P_DEFAULT);
  herr_t e = ds < 0 ? -1 : offset ? 0 : H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  const haddr_t at = ds < 0 || !offset ? HADDR_UNDEF : H5Dget_offset(ds);
  reason_t r;
  if (e < 0) h5_reason(&r);
  if (ds >= 0) H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  if (e < 0) return rc_error(RC_EIO, "cannot write %s (dataset %s): %s", h->path, path, r.text);
  if (offset && at == HADDR_UNDEF)
    return rc_error(RC_EIO, "cannot write %s (dataset %s): no file address", h->path, path);
  if (offset) *offset = (long long)at;
  return RC_OK;
}

rc_status rc_h5_reserve_double(rc_h5_t *h, const char *path, int rank, const size_t *dims,
                               long long *offset) {
  *offset = -1;
  return create_any(h, path, rank, dims, H5T_NATIVE_DOUBLE, NULL, 0, offset);
}

rc_status rc_h5_reserve_float(rc_h5_t *h, const char *path, int rank, const size_t *dims,
                              long long *offset) {
  *offset = -1;
  return create_any(h, path, rank, dims, H5T_NATIVE_FLOAT, NULL, 0, offset);
}

void rc_h5_tmp_name(const rc_h5_t *h, char *tmp, size_t n) { rc_tmp_path(tmp, n, h->path); }

rc_status rc_h5_write_double(rc_h5_t *h, const char *path, int rank,
                             const size_t *dims, const double *data,
                             int compress) {
  return create_any(h, path, rank, dims, H5T_NATIVE_DOUBLE, data, compress, NULL);
}

rc_status rc_h5_write_float(rc_h5_t *h, const char *path, int rank,
                            const size_t *dims, const float *data,
                            int compress) {
  return create_any(h, path, rank, dims, H5T_NATIVE_FLOAT, data, compress, NULL);
}

rc_status rc_h5_write_int(rc_h5_t *h, const char *path, int rank,
                          const size_t *dims, const int *data) {
  return create_any(h, path, rank, dims, H5T_NATIVE_INT, data, 0, NULL);
}

/* An HDF5 signature at 0, 512, 1024, ... (where the library looks). */
static int has_h5_signature(int fd, off_t size) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  for (off_t at = 0; at + 8 <= size; at = at ? 2 * at : 512) {
    unsigned char b[8];
    if (pread(fd, b, 8, at) == 8 && !memcmp(b, sig, 8)) return 1;
  }
  return 0;
}

/* Checks the seal of `path`: RC_EINPUT with one line saying what is wrong
 * (missing, empty, not HDF5, not sealed, truncated, damaged). */
/* The seal's header against the file: its size and the CRC it holds. */
static rc_status check_header(const char *path, off_t *size, unsigned long *want) {
  int fd = open(path, O_RDONLY);
  if (fd < 0)
    return rc_error(RC_EINPUT, "cannot open %s: %s", path, strerror(errno));
  struct stat sb;
  char hdr[SEAL + 1];
  memset(hdr, 0, sizeof hdr);
  rc_status st = RC_OK;
  if (fstat(fd, &sb) || !S_ISREG(sb.st_mode))
    st = rc_error(RC_EINPUT, "%s is not a regular file", path);
  else if (sb.st_size == 0)
    st = rc_error(RC_EINPUT, "%s is empty", path);
  else if (pread(fd, hdr, SEAL, 0) < (ssize_t)strlen(seal_magic) ||
           strncmp(hdr, seal_magic, strlen(seal_magic)))
    st = has_h5_signature(fd, sb.st_size)
             ? rc_error(RC_EINPUT, "%s: an HDF5 file without rheocap's checksum (written by "
                        "another program or by an older rheocap), so it cannot be verified",
                        path)
             : rc_error(RC_EINPUT, "%s: not an HDF5 file", path);
  long long bytes = -1;
  char canon[SEAL];
  /* the header must be exactly what seal() writes, padding included: then
   * no flipped bit anywhere in the file goes unnoticed */
  if (st == RC_OK &&
      (sscanf(hdr + strlen(seal_magic), "bytes %lld\ncrc32 %8lx\n", &bytes, want) != 2 ||
       (seal_header(canon, bytes, *want), memcmp(canon, hdr, SEAL))))
    st = rc_error(RC_EINPUT, "%s: damaged (its checksum header is not the one written)", path);
  if (st == RC_OK && bytes != (long long)sb.st_size)
    st = rc_error(RC_EINPUT, "%s: %s: %lld bytes, %lld were written", path,
                  (long long)sb.st_size < bytes ? "truncated" : "damaged",
                  (long long)sb.st_size, bytes);
  *size = sb.st_size;
  close(fd);
  return st;
}

static rc_status check_crc(const char *path, int e, unsigned long got, unsigned long want) {
  if (e) return rc_error(RC_EIO, "cannot read %s: %s", path, strerror(e));
  if (got != want)
    return rc_error(RC_EINPUT, "%s: damaged: the contents' CRC-32 is %08lx, %08lx was written",
                    path, got, want);
  return RC_OK;
}

static rc_status check_seal(const char *path) {
  off_t size = 0;
  unsigned long want = 0, got = 0;
  RC_TRY(check_header(path, &size, &want));
  const int e = crc_file(path, SEAL, size, &got);
  return check_crc(path, e, got, want);
}

/* Collective check_seal: every rank reads the header, the CRC in shares. */
static rc_status check_seal_all(const char *path) {
  off_t size = 0;
  unsigned long want = 0, got = 0;
  rc_status st = rc_par_agree(check_header(path, &size, &want));
  if (st != RC_OK) return st;
  const int e = crc_parts(path, SEAL, size, &got);
  return rc_par_agree(check_crc(path, e, got, want));
}

/* The HDF5 side of opening a sealed file. */
static rc_status open_sealed(const char *path, rc_h5_t **out) {
  rc_h5_t *h = calloc(1, sizeof *h);
  if (!h) return rc_error(RC_ENOMEM, "out of memory");
  snprintf(h->path, sizeof h->path, "%s", path);
  h->file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h->file < 0) {
    reason_t r;
    h5_reason(&r);
    free(h);
    return rc_error(RC_EINPUT, "%s: HDF5 cannot open it: %s", path, r.text);
  }
  *out = h;
  return RC_OK;
}

rc_status rc_h5_open_read_all(const char *path, rc_h5_t **out) {
  quiet();
  RC_TRY(check_seal_all(path));
  rc_h5_t *h = NULL;
  const rc_status st = rc_par_agree(open_sealed(path, &h));
  if (st != RC_OK) {
    rc_h5_close(h); /* opened here, failed on another rank */
    return st;
  }
  *out = h;
  return RC_OK;
}

rc_status rc_h5_open_read(const char *path, rc_h5_t **out) {
  quiet();
  RC_TRY(check_seal(path));
  return open_sealed(path, out);
}

int rc_h5_has(rc_h5_t *h, const char *obj, const char *attr) {
  if (strcmp(obj, "/") && H5Lexists(h->file, obj, H5P_DEFAULT) <= 0) return 0;
  if (!attr) return 1;
  return H5Aexists_by_name(h->file, obj, attr, H5P_DEFAULT) > 0;
}

void rc_h5_close(rc_h5_t *h) {
  if (!h) return;
  H5Fclose(h->file);
  free(h);
}

rc_status rc_h5_offset(rc_h5_t *h, const char *path, long long *offset) {
  hid_t ds = H5Dopen2(h->file, path, H5P_DEFAULT);
  if (ds < 0) return rc_error(RC_EINPUT, "%s: no dataset %s", h->path, path);
  const haddr_t at = H5Dget_offset(ds);
  H5Dclose(ds);
  if (at == HADDR_UNDEF)
    return rc_error(RC_EINPUT, "%s: dataset %s is not stored contiguously", h->path, path);
  *offset = (long long)at;
  return RC_OK;
}

rc_status rc_h5_size(rc_h5_t *h, const char *path, size_t *n) {
  hid_t ds = H5Dopen2(h->file, path, H5P_DEFAULT);
  /* the seal held: what is missing is a file of another kind */
  if (ds < 0) return rc_error(RC_EINPUT, "%s: no dataset %s", h->path, path);
  hid_t sp = H5Dget_space(ds);
  hssize_t np = H5Sget_simple_extent_npoints(sp);
  H5Sclose(sp);
  H5Dclose(ds);
  if (np < 0) return rc_error(RC_EINPUT, "%s: cannot size %s", h->path, path);
  *n = (size_t)np;
  return RC_OK;
}

rc_status rc_h5_read_double(rc_h5_t *h, const char *path, double *data,
                            size_t n) {
  size_t have = 0;
  RC_TRY(rc_h5_size(h, path, &have));
  if (have != n)
    return rc_error(RC_EINPUT, "%s: dataset %s has %zu values, expected %zu",
                    h->path, path, have, n);
  if (H5LTread_dataset_double(h->file, path, data) < 0)
    return rc_error(RC_EINPUT, "%s: cannot read %s", h->path, path);
  return RC_OK;
}

rc_status rc_h5_read_attr_string(rc_h5_t *h, const char *obj,
                                 const char *name, char **value) {
  hsize_t dims;
  H5T_class_t cls;
  size_t size;
  if (H5LTget_attribute_info(h->file, obj, name, &dims, &cls, &size) < 0)
    return rc_error(RC_EINPUT, "%s: no attribute %s:%s", h->path, obj, name);
  *value = malloc(size + 1);
  if (!*value) return rc_error(RC_ENOMEM, "out of memory");
  if (H5LTget_attribute_string(h->file, obj, name, *value) < 0) {
    free(*value);
    return rc_error(RC_EINPUT, "%s: cannot read %s:%s", h->path, obj, name);
  }
  (*value)[size] = '\0';
  return RC_OK;
}

rc_status rc_h5_read_attr_double(rc_h5_t *h, const char *obj,
                                 const char *name, double *value) {
  if (H5LTget_attribute_double(h->file, obj, name, value) < 0)
    return rc_error(RC_EINPUT, "%s: no numeric attribute %s:%s", h->path, obj, name);
  return RC_OK;
}
