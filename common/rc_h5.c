#include "rc_h5.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_output.h"

struct rc_h5_s {
  hid_t file;
  char path[4096];
  int writing;
};

static void quiet(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

rc_status rc_h5_create(const char *path, rc_h5_t **out) {
  quiet();
  rc_h5_t *h = calloc(1, sizeof *h);
  if (!h) return rc_error(RC_ENOMEM, "out of memory");
  snprintf(h->path, sizeof h->path, "%s", path);
  char tmp[4200];
  rc_tmp_path(tmp, sizeof tmp, path);
  h->file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (h->file < 0) {
    free(h);
    return rc_error(RC_EIO, "cannot create HDF5 file %s", tmp);
  }
  h->writing = 1;
  *out = h;
  return RC_OK;
}

rc_status rc_h5_commit(rc_h5_t *h) {
  herr_t e = H5Fclose(h->file);
  char path[4096];
  snprintf(path, sizeof path, "%s", h->path);
  free(h);
  if (e < 0) return rc_error(RC_EIO, "cannot close HDF5 file %s", path);
  return rc_commit_tmp(path);
}

void rc_h5_abort(rc_h5_t *h) {
  if (!h) return;
  H5Fclose(h->file);
  char tmp[4200];
  rc_tmp_path(tmp, sizeof tmp, h->path);
  if (h->writing) remove(tmp);
  free(h);
}

rc_status rc_h5_group(rc_h5_t *h, const char *path) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1;; p++) {
    int end = *p == '\0';
    if (*p == '/' || end) {
      *p = '\0';
      if (H5Lexists(h->file, buf, H5P_DEFAULT) <= 0) {
        hid_t g = H5Gcreate2(h->file, buf, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT);
        if (g < 0) return rc_error(RC_EIO, "HDF5: cannot create group %s", buf);
        H5Gclose(g);
      }
      if (end) break;
      *p = '/';
    }
  }
  return RC_OK;
}

rc_status rc_h5_attr_string(rc_h5_t *h, const char *obj, const char *name,
                            const char *value) {
  if (H5LTset_attribute_string(h->file, obj, name, value) < 0)
    return rc_error(RC_EIO, "HDF5: cannot write attribute %s:%s", obj, name);
  return RC_OK;
}

rc_status rc_h5_attr_double(rc_h5_t *h, const char *obj, const char *name,
                            double value) {
  if (H5LTset_attribute_double(h->file, obj, name, &value, 1) < 0)
    return rc_error(RC_EIO, "HDF5: cannot write attribute %s:%s", obj, name);
  return RC_OK;
}

rc_status rc_h5_attr_long(rc_h5_t *h, const char *obj, const char *name,
                          long value) {
  if (H5LTset_attribute_long(h->file, obj, name, &value, 1) < 0)
    return rc_error(RC_EIO, "HDF5: cannot write attribute %s:%s", obj, name);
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

static rc_status write_any(rc_h5_t *h, const char *path, int rank,
                           const size_t *dims, hid_t type, const void *data,
                           int compress) {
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
  if (compress && total > 0) {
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
  herr_t e = ds < 0 ? -1 : H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  if (ds >= 0) H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
  if (e < 0) return rc_error(RC_EIO, "HDF5: cannot write dataset %s", path);
  return RC_OK;
}

rc_status rc_h5_write_double(rc_h5_t *h, const char *path, int rank,
                             const size_t *dims, const double *data,
                             int compress) {
  return write_any(h, path, rank, dims, H5T_NATIVE_DOUBLE, data, compress);
}

rc_status rc_h5_write_float(rc_h5_t *h, const char *path, int rank,
                            const size_t *dims, const float *data,
                            int compress) {
  return write_any(h, path, rank, dims, H5T_NATIVE_FLOAT, data, compress);
}

rc_status rc_h5_write_int(rc_h5_t *h, const char *path, int rank,
                          const size_t *dims, const int *data) {
  return write_any(h, path, rank, dims, H5T_NATIVE_INT, data, 0);
}

rc_status rc_h5_open_read(const char *path, rc_h5_t **out) {
  quiet();
  rc_h5_t *h = calloc(1, sizeof *h);
  if (!h) return rc_error(RC_ENOMEM, "out of memory");
  snprintf(h->path, sizeof h->path, "%s", path);
  h->file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (h->file < 0) {
    free(h);
    return rc_error(RC_EIO, "cannot open HDF5 file %s", path);
  }
  *out = h;
  return RC_OK;
}

void rc_h5_close(rc_h5_t *h) {
  if (!h) return;
  H5Fclose(h->file);
  free(h);
}

rc_status rc_h5_size(rc_h5_t *h, const char *path, size_t *n) {
  hid_t ds = H5Dopen2(h->file, path, H5P_DEFAULT);
  if (ds < 0) return rc_error(RC_EIO, "%s: no dataset %s", h->path, path);
  hid_t sp = H5Dget_space(ds);
  hssize_t np = H5Sget_simple_extent_npoints(sp);
  H5Sclose(sp);
  H5Dclose(ds);
  if (np < 0) return rc_error(RC_EIO, "%s: cannot size %s", h->path, path);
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
    return rc_error(RC_EIO, "%s: cannot read %s", h->path, path);
  return RC_OK;
}

rc_status rc_h5_read_attr_string(rc_h5_t *h, const char *obj,
                                 const char *name, char **value) {
  hsize_t dims;
  H5T_class_t cls;
  size_t size;
  if (H5LTget_attribute_info(h->file, obj, name, &dims, &cls, &size) < 0)
    return rc_error(RC_EIO, "%s: no attribute %s:%s", h->path, obj, name);
  *value = malloc(size + 1);
  if (!*value) return rc_error(RC_ENOMEM, "out of memory");
  if (H5LTget_attribute_string(h->file, obj, name, *value) < 0) {
    free(*value);
    return rc_error(RC_EIO, "%s: cannot read %s:%s", h->path, obj, name);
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
