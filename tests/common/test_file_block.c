/* Blocks of a 3-d array in a file (rc_file_block_move, and rc_par_file_* of
 * this build on one process): an array at a byte offset written as the
 * blocks of two decompositions (rows cut in x, so runs are not merged; and
 * whole rows and planes, merged) and an empty block, read back whole and
 * block by block bitwise; the bytes before the offset untouched; the same
 * for 4-byte elements (field snapshots are floats) through rc_par_file_*,
 * whose blocks then land at float offsets, not double ones; a read
 * past the end of a truncated file and a missing file are RC_EIO naming
 * the path. */
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rc_file_block.h"
#include "rc_par.h"
#include "rc_test.h"

enum { NZ = 4, NY = 5, NX = 6, N = NZ * NY * NX, OFF = 100 };

/* Packs (or compares) block [s, s + c) of a: returns the mismatches. */
static int pack(const double *a, const long s[3], const long c[3], double *buf, int compare) {
  int bad = 0;
  long m = 0;
  for (long z = s[0]; z < s[0] + c[0]; z++)
    for (long y = s[1]; y < s[1] + c[1]; y++)
      for (long x = s[2]; x < s[2] + c[2]; x++, m++) {
        const double v = a[(z * NY + y) * NX + x];
        if (compare)
          bad += memcmp(&buf[m], &v, sizeof v) != 0;
        else
          buf[m] = v;
      }
  return bad;
}

int main(void) {
  char path[] = "/tmp/rheocap_block_XXXXXX";
  const int fd = mkstemp(path);
  CHECK(fd >= 0, "mkstemp");
  rc_file_block_t fb = {.fd = fd, .write = 1};
  snprintf(fb.path, sizeof fb.path, "%s", path);
  double a[N], buf[N], back[N];
  for (int i = 0; i < N; i++) a[i] = 1.0 / (i + 3) - i; /* no two alike */
  unsigned char head[OFF];
  memset(head, 0xA5, sizeof head);
  CHECK(pwrite(fd, head, OFF, 0) == OFF, "header");
  const long full[3] = {NZ, NY, NX};
  /* decomposition 1: z in 2, y in 2, x in 2 (runs of 2 and 4 doubles) */
  const long zc[3] = {0, 2, 4}, yc[3] = {0, 3, 5}, xc[3] = {0, 2, 6};
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++) {
        const long s[3] = {zc[i], yc[j], xc[k]}, c[3] = {zc[i + 1] - zc[i], yc[j + 1] - yc[j],
                                                          xc[k + 1] - xc[k]};
        pack(a, s, c, buf, 0);
        CHECK(rc_file_block_move(&fb, 1, OFF, sizeof(double), full, s, c, buf) == RC_OK, "%s", rc_last_error());
      }
  const long s0[3] = {1, 1, 1}, c0[3] = {0, 2, 2};
  CHECK(rc_file_block_move(&fb, 1, OFF, sizeof(double), full, s0, c0, NULL) == RC_OK, "an empty block");
  CHECK(pread(fd, back, sizeof back, OFF) == (ssize_t)sizeof back, "read back");
  CHECK(memcmp(back, a, sizeof a) == 0, "the array bitwise from blocks cut in x");
  unsigned char h2[OFF];
  CHECK(pread(fd, h2, OFF, 0) == OFF && memcmp(h2, head, OFF) == 0, "bytes before the offset kept");
  /* decomposition 2 read back: whole planes (one run), whole rows (one
   * run per plane), part rows */
  const long bs[3][3] = {{1, 0, 0}, {0, 2, 0}, {2, 1, 3}}, bc[3][3] = {{2, NY, NX}, {3, 2, NX}, {2, 3, 2}};
  for (int b = 0; b < 3; b++) {
    memset(buf, 0, sizeof buf);
    CHECK(rc_file_block_move(&fb, 0, OFF, sizeof(double), full, bs[b], bc[b], buf) == RC_OK, "%s", rc_last_error());
    CHECK(pack(a, bs[b], bc[b], buf, 1) == 0, "block %d read back bitwise", b);
  }
  /* the same through rc_par_file_* (one process) */
  rc_par_file_t *f = NULL;
  CHECK(rc_par_file_open(path, 0, &f) == RC_OK, "%s", rc_last_error());
  memset(buf, 0, sizeof buf);
  CHECK(rc_par_file_block(f, 0, OFF, sizeof(double), full, bs[2], bc[2], buf) == RC_OK, "%s", rc_last_error());
  CHECK(pack(a, bs[2], bc[2], buf, 1) == 0, "rc_par_file_block reads the block");
  CHECK(rc_par_file_close(f) == RC_OK, "%s", rc_last_error());
  /* floats after the doubles: written as two blocks of whole planes, read
   * back as a part-row block */
  const long long offf = OFF + (long long)sizeof a;
  float af[N], bf[N];
  for (int i = 0; i < N; i++) af[i] = (float)a[i];
  CHECK(rc_par_file_open(path, 1, &f) == RC_OK, "%s", rc_last_error());
  const long p0[3] = {0, 0, 0}, pc0[3] = {1, NY, NX}, p1[3] = {1, 0, 0}, pc1[3] = {NZ - 1, NY, NX};
  CHECK(rc_par_file_block(f, 1, offf, sizeof(float), full, p0, pc0, af) == RC_OK &&
            rc_par_file_block(f, 1, offf, sizeof(float), full, p1, pc1, af + NY * NX) == RC_OK,
        "%s", rc_last_error());
  CHECK(rc_par_file_close(f) == RC_OK, "%s", rc_last_error());
  CHECK(pread(fd, back, sizeof back, OFF) == (ssize_t)sizeof back && memcmp(back, a, sizeof a) == 0,
        "the doubles before the floats kept");
  CHECK(rc_file_block_move(&fb, 0, offf, sizeof(float), full, bs[2], bc[2], bf) == RC_OK, "%s",
        rc_last_error());
  int badf = 0;
  long m = 0;
  for (long z = bs[2][0]; z < bs[2][0] + bc[2][0]; z++)
    for (long y = bs[2][1]; y < bs[2][1] + bc[2][1]; y++)
      for (long x = bs[2][2]; x < bs[2][2] + bc[2][2]; x++, m++)
        badf += memcmp(&bf[m], &af[(z * NY + y) * NX + x], sizeof(float)) != 0;
  CHECK(badf == 0, "float block read back bitwise (%d differ)", badf);
  /* truncated: the last plane is gone */
  CHECK(ftruncate(fd, OFF + (long)sizeof(double) * (N - NY * NX)) == 0, "truncate");
  const long sl[3] = {3, 0, 0}, cl[3] = {1, 1, 1};
  CHECK(rc_file_block_move(&fb, 0, OFF, sizeof(double), full, sl, cl, buf) == RC_EIO &&
            strstr(rc_last_error(), path),
        "a read past the end: %s", rc_last_error());
  close(fd);
  remove(path);
  CHECK(rc_par_file_open(path, 1, &f) == RC_EIO && strstr(rc_last_error(), path),
        "a missing file: %s", rc_last_error());
  RC_TEST_END();
}
