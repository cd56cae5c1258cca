/* rc_mpi_same [--only PREFIX]... DIR_A DIR_B: exit 0 if two runs hold the
 * same results to the bit: summary.json (every value but the timing, the
 * command, the thread count and the process grid), and every dataset and
 * attribute of run.h5 and checkpoint.h5 (but the command line).  Prints
 * the first difference.  For the `mpi` tests: runs on any rank count must
 * agree.  With --only, just the datasets whose path starts with one of the
 * prefixes (e.g. lattice/populations, cells/), in both files, and no
 * summary: the MPI build against the serial one, whose reported lattice
 * sums are rounded double sums where the MPI build's are exact. */
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_output.h"
#include "rc_summary_cmp.h"

static int differ = 0;
static char what[1024];
static int nonly = 0;
static const char *only[16];
static long ncompared = 0; /* datasets compared, so that --only is never vacuous */

/* 1 if dataset `name` is compared (no --only: all are). */
static int wanted(const char *name) {
  if (!nonly) return 1;
  for (int i = 0; i < nonly; i++)
    if (!strncmp(name, only[i], strlen(only[i]))) return 1;
  return 0;
}

typedef struct {
  hid_t other;
  const char *file;
} ctx_t;

static int same_bytes(const void *a, const void *b, size_t n) { return !memcmp(a, b, n); }

/* HDF5 has one set of calls for attributes and another for datasets; the
 * comparison is the same for both, so it takes the set to use. */
typedef struct {
  hid_t (*type)(hid_t);
  hid_t (*space)(hid_t);
  herr_t (*read)(hid_t obj, hid_t type, void *buf);
} reader_t;

static herr_t dataset_read(hid_t d, hid_t type, void *buf) {
  return H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
}

static const reader_t attr_reader = {H5Aget_type, H5Aget_space, H5Aread};
static const reader_t dataset_reader = {H5Dget_type, H5Dget_space, dataset_read};

/* 1 if a and b (two attributes or two datasets) hold the same bytes in
 * their file types; their sizes in bytes in *na and *nb, for the message.
 * Each side is read in its own type, so a type change shows as a
 * difference of size or of bytes. */
static int same_contents(hid_t a, hid_t b, const reader_t *r, size_t *na, size_t *nb) {
  hid_t ta = r->type(a), tb = r->type(b);
  hid_t sa = r->space(a), sb = r->space(b);
  *na = H5Tget_size(ta) * (size_t)H5Sget_simple_extent_npoints(sa);
  *nb = H5Tget_size(tb) * (size_t)H5Sget_simple_extent_npoints(sb);
  char *ba = malloc(*na + 1), *bb = malloc(*nb + 1);
  const int same = *na == *nb && ba && bb && r->read(a, ta, ba) >= 0 && r->read(b, tb, bb) >= 0 &&
                   same_bytes(ba, bb, *na);
  free(ba);
  free(bb);
  H5Tclose(ta);
  H5Tclose(tb);
  H5Sclose(sa);
  H5Sclose(sb);
  return same;
}

/* Attributes of object `name` in a against b's; "command" is skipped. */
static herr_t attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *ud) {
  (void)info;
  const ctx_t *c = ud;
  if (!strcmp(name, "command") || differ) return 0;
  hid_t aa = H5Aopen(loc, name, H5P_DEFAULT);
  char objname[512];
  H5Iget_name(loc, objname, sizeof objname);
  hid_t ob = H5Oopen(c->other, objname, H5P_DEFAULT);
  hid_t ab = ob >= 0 && H5Aexists(ob, name) > 0 ? H5Aopen(ob, name, H5P_DEFAULT) : -1;
  if (ab < 0) {
    snprintf(what, sizeof what, "%s: attribute %s:%s only in the first", c->file, objname, name);
    differ = 1;
  } else {
    size_t na, nb;
    if (!same_contents(aa, ab, &attr_reader, &na, &nb)) {
      snprintf(what, sizeof what, "%s: attribute %s:%s differs", c->file, objname, name);
      differ = 1;
    }
    H5Aclose(ab);
  }
  if (ob >= 0) H5Oclose(ob);
  H5Aclose(aa);
  return differ;
}

static herr_t obj_cb(hid_t root, const char *name, const H5O_info_t *info, void *ud) {
  const ctx_t *c = ud;
  if (differ) return 1;
  if (!wanted(name)) return 0;
  hid_t oa = H5Oopen(root, name, H5P_DEFAULT);
  H5Aiterate2(oa, H5_INDEX_NAME, H5_ITER_INC, NULL, attr_cb, ud);
  H5Oclose(oa);
  if (differ || info->type != H5O_TYPE_DATASET) return differ;
  ncompared++;
  hid_t da = H5Dopen2(root, name, H5P_DEFAULT);
  hid_t db = H5Lexists(c->other, name, H5P_DEFAULT) > 0 ? H5Dopen2(c->other, name, H5P_DEFAULT) : -1;
  if (db < 0) {
    snprintf(what, sizeof what, "%s: dataset %s only in the first", c->file, name);
    differ = 1;
  } else {
    size_t na, nb;
    if (!same_contents(da, db, &dataset_reader, &na, &nb)) {
      snprintf(what, sizeof what, "%s: dataset %s differs (%zu vs %zu bytes)", c->file, name, na,
               nb);
      differ = 1;
    }
    H5Dclose(db);
  }
  H5Dclose(da);
  return differ;
}

/* Both directions, so an object only in the second shows too. */
static void compare_h5(const char *a, const char *b, const char *label) {
  for (int dir = 0; dir < 2 && !differ; dir++) {
    hid_t fa = H5Fopen(dir ? b : a, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t fb = H5Fopen(dir ? a : b, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (fa < 0 || fb < 0) {
      snprintf(what, sizeof what, "%s: cannot open %.400s or %.400s", label, a, b);
      differ = 1;
    } else {
      ctx_t c = {fb, label};
      H5Ovisit2(fa, H5_INDEX_NAME, H5_ITER_INC, obj_cb, &c, H5O_INFO_BASIC);
    }
    if (fa >= 0) H5Fclose(fa);
    if (fb >= 0) H5Fclose(fb);
  }
}

static void drop(cJSON *o) {
  static const char *const extra[] = {"threads", "parallel", NULL};
  for (int i = 0; extra[i]; i++) cJSON_DeleteItemFromObjectCaseSensitive(o, extra[i]);
}

int main(int argc, char **argv) {
  while (argc > 3 && !strcmp(argv[1], "--only") && nonly < 16) {
    only[nonly++] = argv[2];
    argv += 2;
    argc -= 2;
  }
  if (argc != 3) {
    fprintf(stderr, "usage: rc_mpi_same [--only PREFIX]... DIR_A DIR_B\n");
    return 2;
  }
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
  char pa[4200], pb[4200];
  snprintf(pa, sizeof pa, "%s/summary.json", argv[1]);
  snprintf(pb, sizeof pb, "%s/summary.json", argv[2]);
  cJSON *ja = NULL, *jb = NULL;
  if (rc_json_read_file(pa, &ja) != RC_OK || rc_json_read_file(pb, &jb) != RC_OK) {
    fprintf(stderr, "rc_mpi_same: %s\n", rc_last_error());
    return 1;
  }
  drop(ja);
  drop(jb);
  if (!nonly && rc_summary_differ_json(ja, jb, "summary", what, sizeof what)) differ = 1;
  cJSON_Delete(ja);
  cJSON_Delete(jb);
  static const char *const files[] = {"run.h5", "checkpoint.h5", NULL};
  for (int i = 0; files[i] && !differ; i++) {
    snprintf(pa, sizeof pa, "%s/%s", argv[1], files[i]);
    snprintf(pb, sizeof pb, "%s/%s", argv[2], files[i]);
    FILE *fa = fopen(pa, "rb"), *fb = fopen(pb, "rb");
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    if (!fa && !fb) continue;
    if (!fa || !fb) {
      snprintf(what, sizeof what, "%s: in one run only", files[i]);
      differ = 1;
      break;
    }
    compare_h5(pa, pb, files[i]);
  }
  if (!differ && nonly && ncompared == 0) {
    snprintf(what, sizeof what, "no dataset matches the --only prefixes");
    differ = 1;
  }
  if (differ) {
    printf("DIFFER %s vs %s: %s\n", argv[1], argv[2], what);
    return 1;
  }
  printf("same: %s and %s\n", argv[1], argv[2]);
  return 0;
}
