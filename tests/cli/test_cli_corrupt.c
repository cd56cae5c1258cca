/* Corrupted inputs: a checkpoint given to --restart, or a packing given to
 * [cells] placement = file, that is truncated, bit-flipped, of another
 * program, of another kind (a packing for a checkpoint, a run.h5, a
 * checkpoint for a packing), of another scene or checkpoint format, is
 * refused with exit 2 and one line naming the file and what is wrong, and
 * nothing is written: every one of 40 single-bit flips (over the data,
 * the HDF5 metadata and the seal itself) is caught.  A flip that were
 * accepted would have to give a run bitwise that of the intact file:
 * never a crash, never a silently different run. */
#include <string.h>

#include <hdf5.h>

#include "rc_cli.h"
#include "rc_proc.h"
#include "rc_summary_cmp.h"
#include "rc_test.h"

static char top[] = "/tmp/rheocap_corrupt_XXXXXX";
static char log_[600];
static int refused, harmless;


/* Writes `n` bytes of `data`, with bit `bit` of byte `flip` inverted
 * (flip < 0: none). */
static void write_copy(const char *path, const char *data, size_t n, long flip, int bit) {
  FILE *fp = fopen(path, "wb");
  for (size_t i = 0; i < n; i++) fputc(data[i] ^ ((long)i == flip ? 1 << bit : 0), fp);
  fclose(fp);
}

/* Refused: exit 2, one line on stderr that names `file` (and holds `why`
 * when given), no summary in `od`. */
static int is_refused(int rc, const char *file, const char *why, const char *od, char **text) {
  char sum[700];
  snprintf(sum, sizeof sum, "%s/summary.json", od);
  *text = rc_proc_errors(log_);
  return rc == 2 && rc_proc_lines(*text) == 1 && strstr(*text, file) &&
         (!why || strstr(*text, why)) && !rc_proc_exists(sum);
}

static int restart(const char *file, const char *od, const char *set) {
  const char *argv[] = {"run", "scenes/good.ini", "-q", "--set", "output.fields=none",
                        "--set", set ? set : "run.strain=20", "-o", od, "--restart", file, NULL};
  return rc_proc_run(argv, log_, 0);
}

static void expect_refused(const char *file, const char *why, const char *what, const char *set) {
  char od[700];
  snprintf(od, sizeof od, "%s/out_refused", top);
  char *text;
  int rc = restart(file, od, set);
  CHECK(is_refused(rc, file, why, od, &text), "%s: exit %d: %s", what, rc, text);
  printf("  %-34s exit %d: %s", what, rc, text);
  free(text);
}

static void expect_placement_refused(const char *ini, const char *file, const char *why,
                                     const char *what) {
  char od[700], set[800];
  snprintf(od, sizeof od, "%s/out_placement", top);
  snprintf(set, sizeof set, "cells.file=%s", file);
  const char *argv[] = {"run", ini, "-q", "--set", "cells.placement=file", "--set", set,
                        "-o", od, NULL};
  int rc = rc_proc_run(argv, log_, 0);
  char *text;
  CHECK(is_refused(rc, file, why, od, &text), "placement: %s: exit %d: %s", what, rc, text);
  printf("  placement: %-23s exit %d: %s", what, rc, text);
  free(text);
}

int main(void) {
  if (!getenv("RHEOCAP")) return 1;
  setenv("OMP_NUM_THREADS", "1", 1);
  CHECK(mkdtemp(top) != NULL, "mkdtemp");
  snprintf(log_, sizeof log_, "%s/log", top);
  char src[600], ckpt[700], ref[600], path[700], what[700], cmd[4096];
  snprintf(src, sizeof src, "%s/src", top);
  snprintf(ckpt, sizeof ckpt, "%s/checkpoint.h5", src);
  snprintf(ref, sizeof ref, "%s/ref", top);
  const char *first[] = {"run", "scenes/good.ini", "-q", "--set", "output.fields=none", "--set",
                         "run.strain=9", "--set", "run.transient_strain=4", "--set",
                         "output.checkpoint_every=1000", "-o", src, NULL};
  CHECK(rc_proc_run(first, log_, 0) == 0, "a checkpoint at step 9000");
  CHECK(restart(ckpt, ref, NULL) == 0, "the intact checkpoint restarts");
  size_t size = 0;
  char *data = rc_proc_slurp(ckpt, &size);
  CHECK(data && size > 4096, "checkpoint read (%zu bytes)", size);
  if (!data) RC_TEST_END();

  /* bit flips: 32 bytes spread over the file, and the seal's own lines */
  long at[40];
  int n = 0;
  const long seal_bytes[] = {0, 8, 22, 30, 40, 100, 300, 511};
  for (int i = 0; i < 8; i++) at[n++] = seal_bytes[i];
  for (int i = 0; i < 32; i++) at[n++] = 512 + (long)((double)(size - 513) * i / 31);
  for (int i = 0; i < n; i++) {
    snprintf(path, sizeof path, "%s/flip.h5", top);
    write_copy(path, data, size, at[i], i % 8);
    char od[700];
    snprintf(od, sizeof od, "%s/flip_out", top);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", od);
    if (system(cmd)) break;
    int rc = restart(path, od, NULL);
    char *text;
    if (rc == 0) { /* then the run must be the intact file's, bitwise */
      harmless++;
      CHECK(!rc_summary_differ(ref, od, what, sizeof what),
            "flip at byte %ld restarted into another run: %s", at[i], what);
      CHECK(0, "flip at byte %ld accepted (a bitwise-identical run, but the seal should catch it)",
            at[i]);
      text = strdup("");
    } else {
      refused++;
      CHECK(is_refused(rc, path, NULL, od, &text), "flip at byte %ld: exit %d: %s", at[i], rc,
            text);
    }
    if (i == 10) printf("  a flip in the data: %s", text);
    free(text);
  }
  printf("%d bit flips: %d refused with exit 2, %d accepted\n", n, refused, harmless);
  CHECK(refused == n, "every flip refused (%d of %d)", refused, n);

  /* truncated, and grown */
  const size_t cut[] = {0, 1, 8, 100, 511, 512, 1000, size / 2, size - 1};
  for (int i = 0; i < 9; i++) {
    snprintf(path, sizeof path, "%s/cut%zu.h5", top, cut[i]);
    write_copy(path, data, cut[i], -1, 0);
    char w[64];
    snprintf(w, sizeof w, "truncated to %zu bytes", cut[i]);
    expect_refused(path, NULL, w, NULL);
  }
  snprintf(path, sizeof path, "%s/grown.h5", top);
  write_copy(path, data, size, -1, 0);
  FILE *fp = fopen(path, "ab");
  fputs("junk", fp);
  fclose(fp);
  expect_refused(path, "damaged", "4 bytes appended", NULL);

  /* not a checkpoint */
  snprintf(path, sizeof path, "%s/foreign.h5", top);
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  hsize_t dim = 19;
  double zeros[19] = {0};
  hid_t sp = H5Screate_simple(1, &dim, NULL);
  hid_t ds = H5Dcreate2(f, "/populations", H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros);
  H5Dclose(ds);
  H5Sclose(sp);
  H5Fclose(f);
  expect_refused(path, "without rheocap's checksum", "HDF5 of another program", NULL);
  expect_refused("scenes/good.ini", "not an HDF5 file", "a text file", NULL);
  expect_refused(top, "not a regular file", "a directory", NULL);
  snprintf(path, sizeof path, "%s/missing.h5", top);
  expect_refused(path, "No such file", "a missing file", NULL);
  snprintf(path, sizeof path, "%s/run.h5", src);
  expect_refused(path, "not a checkpoint", "run.h5", NULL);

  /* another scene, another format */
  expect_refused(ckpt, "[fluid] tau = 0.9 (was 0.8)", "another scene ([fluid] tau)", "fluid.tau=0.9");
  expect_refused(ckpt, "[box] nx = 8 (was 4)", "another scene ([box] nx)", "box.nx=8");
  snprintf(path, sizeof path, "%s/format1.h5", top);
  rc_h5_t *h = NULL;
  double id[9] = {4, 2, 16, 0.8, 1, 0.25, 1, 0.008, 0};
  const size_t nid = 9;
  CHECK(rc_h5_create(path, &h) == RC_OK, "write a format-1 checkpoint");
  rc_h5_attr_long(h, "/", "checkpoint_format", 1);
  rc_h5_write_double(h, "/lattice/identity", 1, &nid, id, 0);
  CHECK(rc_h5_commit(h) == RC_OK, "commit");
  expect_refused(path, "checkpoint format 1", "checkpoint format 1", NULL);

  /* placement = file */
  char ini[600], pd[600], pack[700];
  snprintf(ini, sizeof ini, "%s/pack.ini", top);
  fp = fopen(ini, "w");
  fputs(pack_scene, fp);
  fclose(fp);
  snprintf(pd, sizeof pd, "%s/pack", top);
  snprintf(pack, sizeof pack, "%s/packing.h5", pd);
  const char *packv[] = {"pack", ini, "-q", "-o", pd, NULL};
  CHECK(rc_proc_run(packv, log_, 0) == 0, "a packing");
  expect_refused(pack, "is a packing", "a packing.h5", NULL);
  size_t psize = 0;
  char *pdata = rc_proc_slurp(pack, &psize);
  if (pdata) {
    snprintf(path, sizeof path, "%s/pack_cut.h5", top);
    write_copy(path, pdata, psize / 2, -1, 0);
    expect_placement_refused(ini, path, "truncated", "truncated packing");
    snprintf(path, sizeof path, "%s/pack_flip.h5", top);
    write_copy(path, pdata, psize, (long)psize / 3, 2);
    expect_placement_refused(ini, path, "damaged", "bit-flipped packing");
  }
  free(pdata);
  expect_placement_refused(ini, ckpt, "is a checkpoint", "a checkpoint");
  snprintf(path, sizeof path, "%s/foreign.h5", top);
  expect_placement_refused(ini, path, "without rheocap's checksum", "HDF5 of another program");
  expect_placement_refused(ini, "scenes/good.ini", "not an HDF5 file", "a text file");

  free(data);
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", top);
  CHECK(system(cmd) == 0, "cleanup");
  RC_TEST_END();
}
