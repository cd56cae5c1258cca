/* Block I/O with pread/pwrite (see rc_file_block.h). */
#include "rc_file_block.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* Moves n bytes between buf and the file at byte at, retrying short
 * transfers and EINTR; 0 or an errno. */
static int move(int fd, int write, char *buf, size_t n, long long at) {
  while (n > 0) {
    const ssize_t k = write ? pwrite(fd, buf, n, (off_t)at) : pread(fd, buf, n, (off_t)at);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return k < 0 ? errno : EIO; /* a read past the end: a truncated file */
    buf += k;
    n -= (size_t)k;
    at += k;
  }
  return 0;
}

rc_status rc_file_block_move(rc_file_block_t *f, int write, long long offset, size_t esize,
                             const long full[3], const long start[3], const long count[3],
                             void *data) {
  if (count[0] <= 0 || count[1] <= 0 || count[2] <= 0) return RC_OK;
  char *buf = (char *)data;
  /* the largest run contiguous in the file: whole rows make whole planes,
   * whole planes make the block */
  long runs0 = count[0], runs1 = count[1], len = count[2];
  if (count[2] == full[2]) {
    len *= count[1];
    runs1 = 1;
    if (count[1] == full[1]) {
      len *= count[0];
      runs0 = 1;
    }
  }
  const size_t bytes = esize * (size_t)len;
  for (long i = 0; i < runs0; i++)
    for (long j = 0; j < runs1; j++) {
      const long long at =
          offset + (long long)esize *
                       (((start[0] + i) * full[1] + start[1] + j) * (long long)full[2] + start[2]);
      const int e = move(f->fd, write, buf, bytes, at);
      if (e)
        return rc_error(RC_EIO, "cannot %s %s: %s", write ? "write" : "read", f->path, strerror(e));
      buf += bytes;
    }
  return RC_OK;
}

rc_status rc_file_block_open(rc_file_block_t *f, const char *path, int write) {
  snprintf(f->path, sizeof f->path, "%s", path);
  f->write = write;
  f->fd = open(path, write ? O_WRONLY : O_RDONLY);
  if (f->fd < 0) return rc_error(RC_EIO, "cannot open %s: %s", path, strerror(errno));
  return RC_OK;
}

rc_status rc_file_block_close(rc_file_block_t *f) {
  int e = f->write && fsync(f->fd) ? errno : 0;
  if (close(f->fd) && !e) e = errno;
  f->fd = -1;
  return e ? rc_error(RC_EIO, "cannot write %s: %s", f->path, strerror(e)) : RC_OK;
}
