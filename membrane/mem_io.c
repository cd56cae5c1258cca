/* Mesh file input (OFF) and visualisation output (HDF5 + XDMF). */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mem_io.h"
#include "rc_h5.h"
#include "rc_output.h"

/* Next non-empty, non-comment line; returns NULL at EOF. */
static char *next_line(FILE *fp, char *buf, int n, int *lineno) {
  while (fgets(buf, n, fp)) {
    (*lineno)++;
    char *h = strchr(buf, '#');
    if (h) *h = '\0';
    char *p = buf;
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') p++;
    if (*p) return p;
  }
  return NULL;
}

/* Up to n integers separated by blanks, with strtol: sscanf's %d is
 * undefined behaviour for a number out of int's range ("3 0 1
 * 99999999999"), and strtol says so.  Returns how many were read; a number
 * out of range counts as not read. */
static int read_ints(const char *p, long *v, int n) {
  int k = 0;
  for (; k < n; k++) {
    char *end;
    errno = 0;
    v[k] = strtol(p, &end, 10);
    if (end == p || errno == ERANGE || v[k] < INT_MIN || v[k] > INT_MAX) break;
    p = end;
  }
  return k;
}

rc_status mem_mesh_read_off(const char *path, int cell_id, mem_mesh_t **out) {
  *out = NULL;
  FILE *fp = fopen(path, "r");
  if (!fp)
    return rc_error(RC_EINPUT, "cannot open mesh file %s: %s", path,
                    strerror(errno));
  char buf[1024];
  int ln = 0, nv = 0, nf = 0;
  double *x = NULL;
  int *tri = NULL;
  rc_status st = RC_OK;
  char *p = next_line(fp, buf, sizeof buf, &ln);
  if (!p || strncmp(p, "OFF", 3)) {
    st = rc_error(RC_EINPUT, "%s:%d: not an OFF file (first line must be "
                  "'OFF')", path, ln);
    goto done;
  }
  p += 3;
  while (*p == ' ' || *p == '\t') p++;
  if (!*p || *p == '\n' || *p == '\r') p = next_line(fp, buf, sizeof buf, &ln);
  long cnt[3];
  const int ncnt = p ? read_ints(p, cnt, 3) : 0;
  if (ncnt >= 2) {
    nv = cnt[0] > 10000000 ? -1 : (int)cnt[0];
    nf = cnt[1] > 20000000 ? -1 : (int)cnt[1];
  }
  if (ncnt < 2 || nv < 3 || nf < 2) {
    st = rc_error(RC_EINPUT, "%s:%d: expected 'NV NF NE' counts (NV >= 3, "
                  "NF >= 2)", path, ln);
    goto done;
  }
  x = malloc(sizeof(double) * 3 * (size_t)nv);
  tri = malloc(sizeof(int) * 3 * (size_t)nf);
  if (!x || !tri) {
    st = rc_error(RC_ENOMEM, "%s: out of memory for %d nodes", path, nv);
    goto done;
  }
  for (int i = 0; i < nv; i++) {
    p = next_line(fp, buf, sizeof buf, &ln);
    char *end;
    for (int d = 0; d < 3 && p; d++) {
      errno = 0;
      x[3 * i + d] = strtod(p, &end);
      if (end == p) p = NULL;
      else p = end;
    }
    if (!p) {
      st = rc_error(RC_EINPUT, "%s:%d: node %d: expected three coordinates "
                    "'x y z'", path, ln, i);
      goto done;
    }
  }
  for (int f = 0; f < nf; f++) {
    p = next_line(fp, buf, sizeof buf, &ln);
    long v[4];
    if (!p || read_ints(p, v, 4) != 4 || v[0] != 3) {
      st = rc_error(RC_EINPUT, "%s:%d: face %d: expected a triangle '3 a b c'",
                    path, ln, f);
      goto done;
    }
    tri[3 * f] = (int)v[1];
    tri[3 * f + 1] = (int)v[2];
    tri[3 * f + 2] = (int)v[3];
  }
  st = mem_mesh_create_from_arrays(nv, x, nf, tri, cell_id, path, out);
  if (st == RC_OK) {
    /* A closed, consistently oriented surface can still enclose nothing
     * (two triangles on the same three nodes, found by tests/fuzz): a cell
     * read from a file needs a volume, the volume and bending energies
     * divide by it.  Relative to area^(3/2), so that units do not matter (a
     * sphere has 0.094).  (Built in code, such a "pillow" is a legitimate
     * test of one triangle's energy, so the check is here.) */
    const double vol = mem_mesh_volume0(*out), area = mem_mesh_area0(*out);
    if (!(vol > 1e-10 * area * sqrt(area))) {
      st = rc_error(RC_EINPUT, "%s: the surface encloses no volume (volume %g, area %g); "
                    "allowed: a closed surface around a volume > 0", path, vol, area);
      mem_mesh_free(*out);
      *out = NULL;
    }
  }
done:
  fclose(fp);
  free(x);
  free(tri);
  return st;
}

rc_status mem_mesh_write_off(const mem_mesh_t *m, const double *x,
                             const char *path) {
  if (!x) x = mem_mesh_positions_const(m);
  const int nn = mem_mesh_nnodes(m), nf = mem_mesh_nfaces(m);
  const int *t = mem_mesh_triangles(m);
  size_t cap = 64 + 80 * (size_t)nn + 40 * (size_t)nf;
  char *buf = malloc(cap);
  if (!buf) return rc_error(RC_ENOMEM, "out of memory");
  size_t len = (size_t)snprintf(buf, cap, "OFF\n%d %d %d\n", nn, nf,
                                mem_mesh_nedges(m));
  for (int i = 0; i < nn && len < cap; i++)
    len += (size_t)snprintf(buf + len, cap - len, "%.17g %.17g %.17g\n",
                            x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  for (int f = 0; f < nf && len < cap; f++)
    len += (size_t)snprintf(buf + len, cap - len, "3 %d %d %d\n", t[3 * f],
                            t[3 * f + 1], t[3 * f + 2]);
  rc_status st = rc_file_write_atomic(path, buf);
  free(buf);
  return st;
}

rc_status mem_mesh_write_h5(const mem_mesh_t *m, const double *x,
                            const char *prefix) {
  char h5path[4096], xmfpath[4096];
  if (snprintf(h5path, sizeof h5path, "%s.h5", prefix) >= (int)sizeof h5path ||
      snprintf(xmfpath, sizeof xmfpath, "%s.xmf", prefix) >= (int)sizeof xmfpath)
    return rc_error(RC_EINPUT, "output name too long: %s", prefix);
  if (!x) x = mem_mesh_positions_const(m);
  const int nn = mem_mesh_nnodes(m), nf = mem_mesh_nfaces(m);
  int *cid = malloc(sizeof(int) * (size_t)nn);
  if (!cid) return rc_error(RC_ENOMEM, "out of memory");
  for (int i = 0; i < nn; i++) cid[i] = mem_mesh_cell_id(m);
  rc_h5_t *h;
  rc_status st = rc_h5_create(h5path, &h);
  if (st != RC_OK) {
    free(cid);
    return st;
  }
  size_t dn[2] = {(size_t)nn, 3}, df[2] = {(size_t)nf, 3}, dc[1] = {(size_t)nn};
  st = rc_h5_group(h, "/mesh");
  if (st == RC_OK) st = rc_h5_write_double(h, "/mesh/position", 2, dn, x, 0);
  if (st == RC_OK)
    st = rc_h5_write_int(h, "/mesh/triangles", 2, df, mem_mesh_triangles(m));
  if (st == RC_OK) st = rc_h5_write_int(h, "/mesh/cell_id", 1, dc, cid);
  if (st == RC_OK) st = rc_h5_attr_long(h, "/mesh", "nodes", nn);
  if (st == RC_OK) st = rc_h5_attr_long(h, "/mesh", "faces", nf);
  if (st == RC_OK) st = rc_h5_attr_double(h, "/mesh", "area0", mem_mesh_area0(m));
  if (st == RC_OK)
    st = rc_h5_attr_double(h, "/mesh", "volume0", mem_mesh_volume0(m));
  free(cid);
  if (st != RC_OK) {
    rc_h5_abort(h);
    return st;
  }
  RC_TRY(rc_h5_commit(h));
  /* The sidecar refers to the .h5 by its base name: both sit together. */
  const char *base = strrchr(h5path, '/');
  base = base ? base + 1 : h5path;
  char *xml = malloc(4096 + 4 * strlen(base));
  if (!xml) return rc_error(RC_ENOMEM, "out of memory");
  sprintf(xml,
          "<?xml version=\"1.0\" ?>\n"
          "<Xdmf Version=\"3.0\"><Domain><Grid Name=\"membrane\" "
          "GridType=\"Uniform\">\n"
          " <Topology TopologyType=\"Triangle\" NumberOfElements=\"%d\">\n"
          "  <DataItem Dimensions=\"%d 3\" NumberType=\"Int\" Precision=\"4\" "
          "Format=\"HDF\">%s:/mesh/triangles</DataItem></Topology>\n"
          " <Geometry GeometryType=\"XYZ\">\n"
          "  <DataItem Dimensions=\"%d 3\" NumberType=\"Float\" Precision=\"8\" "
          "Format=\"HDF\">%s:/mesh/position</DataItem></Geometry>\n"
          " <Attribute Name=\"cell_id\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          "  <DataItem Dimensions=\"%d\" NumberType=\"Int\" Precision=\"4\" "
          "Format=\"HDF\">%s:/mesh/cell_id</DataItem></Attribute>\n"
          "</Grid></Domain></Xdmf>\n",
          nf, nf, base, nn, base, nn, base);
  st = rc_file_write_atomic(xmfpath, xml);
  free(xml);
  return st;
}
