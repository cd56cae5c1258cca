/* rheocap mesh --shape rbc|sphere|ellipsoid --subdivision N --radius R
 *              [--axes A,B,C] [--input FILE.off] [--h5 PREFIX] [--off FILE]
 * Builds (or reads and validates) a capsule mesh and prints its geometry
 * as JSON on stdout. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "mem.h"
#include "rc_output.h"

static void help(FILE *fp) {
  fprintf(fp,
          "usage: rheocap mesh [--shape rbc|sphere|ellipsoid] [--subdivision N]\n"
          "                    [--radius R] [--axes A,B,C] [--input FILE.off]\n"
          "                    [--h5 PREFIX] [--off FILE]\n\n"
          "Builds an icosahedral capsule mesh of edge frequency N (10N^2+2 nodes,\n"
          "20N^2 faces; N = 9 gives the paper's 812/1620) projected on the sphere\n"
          "and mapped to a sphere of radius R, an Evans-Fung biconcave disc of\n"
          "large radius R (axis z), or an ellipsoid of semi-axes A,B,C; or reads\n"
          "and checks an OFF file (--input).  Prints JSON: nodes, faces, edges,\n"
          "area, volume, min_edge, max_edge, mean_edge, reduced_volume.\n\n"
          "  --shape S          sphere | rbc | ellipsoid (default rbc)\n"
          "  --subdivision N    edge frequency, 1..200 (default 9)\n"
          "  --radius R         radius / RBC large radius (default 1)\n"
          "  --axes A,B,C       ellipsoid semi-axes (default R,R,R)\n"
          "  --input FILE.off   validate and measure a mesh file instead\n"
          "  --h5 PREFIX        also write PREFIX.h5 + PREFIX.xmf (ParaView)\n"
          "  --off FILE         also write the mesh as OFF\n\n"
          "exit status: 0 ok, 2 bad input (message names the element)\n");
}

static int bad(const char *fmt, const char *arg) {
  fprintf(stderr, "rheocap mesh: ");
  fprintf(stderr, fmt, arg);
  fprintf(stderr, " (see rheocap mesh --help)\n");
  return 2;
}

static int parse_real(const char *s, double *v) {
  char *end;
  *v = strtod(s, &end);
  return end != s && *end == '\0' && isfinite(*v);
}

int cmd_mesh(int argc, char **argv) {
  mem_mesh_params_t p = mem_mesh_params_default();
  const char *input = NULL, *h5 = NULL, *off = NULL;
  int axes_given = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      help(stdout);
      return 0;
    }
    if (i + 1 >= argc) return bad("%s needs a value", a);
    const char *v = argv[++i];
    if (!strcmp(a, "--shape")) {
      if (mem_shape_from_name(v, &p.shape) != RC_OK)
        return bad("unknown shape '%s' (allowed: sphere|rbc|ellipsoid)", v);
    } else if (!strcmp(a, "--subdivision")) {
      char *end;
      long n = strtol(v, &end, 10);
      if (end == v || *end || n < 1 || n > 200)
        return bad("--subdivision '%s': expected an integer 1..200", v);
      p.subdivision = (int)n;
    } else if (!strcmp(a, "--radius")) {
      if (!parse_real(v, &p.radius) || !(p.radius > 0))
        return bad("--radius '%s': expected a positive number", v);
    } else if (!strcmp(a, "--axes")) {
      if (sscanf(v, "%lf,%lf,%lf", &p.axes[0], &p.axes[1], &p.axes[2]) != 3 ||
          !(p.axes[0] > 0 && p.axes[1] > 0 && p.axes[2] > 0))
        return bad("--axes '%s': expected three positive numbers A,B,C", v);
      axes_given = 1;
    } else if (!strcmp(a, "--input")) {
      input = v;
    } else if (!strcmp(a, "--h5")) {
      h5 = v;
    } else if (!strcmp(a, "--off")) {
      off = v;
    } else {
      return bad("unknown option '%s'", a);
    }
  }
  if (!axes_given) p.axes[0] = p.axes[1] = p.axes[2] = p.radius;
  mem_mesh_t *m = NULL;
  rc_status st = input ? mem_mesh_read_off(input, 0, &m) : mem_mesh_create(&p, &m);
  if (st != RC_OK) return cli_fail(st);
  mem_geometry_t g;
  mem_mesh_geometry(m, mem_mesh_positions(m), &g);
  if (h5 && st == RC_OK) st = mem_mesh_write_h5(m, NULL, h5);
  if (off && st == RC_OK) st = mem_mesh_write_off(m, NULL, off);
  if (st != RC_OK) {
    mem_mesh_free(m);
    return cli_fail(st);
  }
  cJSON *o = cJSON_CreateObject();
  if (input) {
    cJSON_AddStringToObject(o, "input", input);
  } else {
    cJSON_AddStringToObject(o, "shape", mem_shape_name(p.shape));
    cJSON_AddNumberToObject(o, "subdivision", p.subdivision);
    if (p.shape == MEM_SHAPE_ELLIPSOID) {
      cJSON *ax = cJSON_CreateDoubleArray(p.axes, 3);
      cJSON_AddItemToObject(o, "axes", ax);
    } else {
      cJSON_AddNumberToObject(o, "radius", p.radius);
    }
  }
  int nn = mem_mesh_nnodes(m), nf = mem_mesh_nfaces(m), ne = mem_mesh_nedges(m);
  cJSON_AddNumberToObject(o, "nodes", nn);
  cJSON_AddNumberToObject(o, "faces", nf);
  cJSON_AddNumberToObject(o, "edges", ne);
  cJSON_AddNumberToObject(o, "euler", nn - ne + nf);
  cJSON_AddNumberToObject(o, "area", g.area);
  cJSON_AddNumberToObject(o, "volume", g.volume);
  cJSON_AddNumberToObject(o, "min_edge", g.min_edge);
  cJSON_AddNumberToObject(o, "max_edge", g.max_edge);
  cJSON_AddNumberToObject(o, "mean_edge", g.mean_edge);
  cJSON_AddNumberToObject(o, "bending_weights_clamped",
                          mem_mesh_clamped_bending_weights(m));
  /* V / (4 pi/3 (A/4 pi)^(3/2)): 1 for a sphere, 0.644 for the RBC. */
  cJSON_AddNumberToObject(o, "reduced_volume",
                          g.volume / (4.0 * M_PI / 3.0 * pow(g.area / (4 * M_PI), 1.5)));
  if (h5) {
    char buf[4200];
    snprintf(buf, sizeof buf, "%s.h5", h5);
    cJSON_AddStringToObject(o, "h5", buf);
    snprintf(buf, sizeof buf, "%s.xmf", h5);
    cJSON_AddStringToObject(o, "xdmf", buf);
  }
  char *txt = cJSON_Print(o);
  printf("%s\n", txt);
  free(txt);
  cJSON_Delete(o);
  mem_mesh_free(m);
  return 0;
}
