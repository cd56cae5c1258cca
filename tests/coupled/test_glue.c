/* Glued wall layers and bulk rheometry ([walls] glued_layer, lbm_glue.c,
 * lbm_bulk.c):
 *  (a) one glued sphere in Couette flow lags its target by zeta V_rel / K_g
 *      within 5 %, with the drag coefficient zeta measured independently
 *      (the same cell dragged by the glue through fluid between walls at
 *      rest) and V_rel = V_free - U_w from a free cell in the same flow;
 *  (b) per step, the change of the fluid momentum is the bounce-back
 *      momentum exchange plus the glue forces (the membrane and repulsion
 *      forces are internal), to round-off;
 *  (d) through `rheocap run`: the profile is linear in the bulk, the bulk
 *      rate and the glue counts are reported, the two walls' stresses
 *      (bounce-back + glue) agree, profile.csv and /profile/ux_mean are
 *      written, and a restart with glue is bitwise identical;
 *  (e) bad input: glue_stiffness <= 0, glued_layer above half the gap,
 *      glue without cells, stop with exit 2 and one line naming the key;
 *      a lag above 0.5 l.u. stops with exit 3 naming the cell. */
#include <stdlib.h>
#include <string.h>

#include "lbm.h"
#include "lbm_cells.h"
#include "lbm_glue.h"
#include "lbm_scene.h"
#include "mem_scene.h"
#include "rc_cli.h"
#include "rc_scene.h"
#include "rc_test.h"

static char out[16384];
static int run(const char *args) { return rc_cli_run(args, out, sizeof out); }

/* One sphere, r = 4 (162 nodes), quasi-rigid, 24^3 between walls. */
static const char *box = "[box]\nnx = 24\nny = 24\nnz = %d\n";
static const char *base =
    "[fluid]\ntau = 1.5\n"
    "[capsule]\nshape = sphere\nradius = 4\nsubdivision = 4\n"
    "[membrane]\nkappa_s = 0.1333\nkappa_b = 0\nkappa_a = 0\nkappa_v = 0\n";

typedef struct {
  rc_scene_t *s;
  lbm_params_t p;
  lbm_cells_t *cells;
  lbm_t *lb;
  double rate;
} sim_t;

static void sim_free(sim_t *m) {
  lbm_cells_free(m->cells);
  lbm_free(m->lb);
  rc_scene_free(m->s);
}

/* Builds scene base + extra; the fluid starts with the Couette profile. */
static int sim_make(sim_t *m, int nz, const char *extra) {
  memset(m, 0, sizeof *m);
  char text[4096];
  int len = snprintf(text, sizeof text, box, nz);
  snprintf(text + len, sizeof text - (size_t)len, "%s%s", base, extra);
  int n;
  rc_status st = rc_scene_create(&m->s);
  const rc_key_spec *k = lbm_scene_specs(&n);
  if (st == RC_OK) st = rc_scene_add_specs(m->s, k, n);
  if (st == RC_OK) st = lbm_cells_add_specs(m->s);
  k = mem_scene_specs(&n);
  if (st == RC_OK && n > 0) st = rc_scene_add_specs(m->s, k, n);
  if (st == RC_OK) st = rc_scene_read_string(m->s, "test_glue", text);
  if (st == RC_OK) st = rc_scene_resolve(m->s);
  if (st == RC_OK) st = lbm_params_from_scene(m->s, &m->p, &m->rate);
  if (st == RC_OK) st = lbm_cells_create(m->s, &m->p, m->rate, (m->p.tau - 0.5) / 3, &m->cells);
  m->p.force_field = 1;
  if (st == RC_OK) st = lbm_create(&m->p, &m->lb);
  double *u = calloc(3 * (size_t)m->p.nx * m->p.ny * m->p.nz, sizeof(double));
  if (st == RC_OK && u) {
    for (long i = 0; i < (long)m->p.nx * m->p.ny * m->p.nz; i++) {
      const int z = (int)(i / ((long)m->p.nx * m->p.ny));
      u[3 * i] = m->p.wall_velocity * (2 * (z + 0.5) / m->p.nz - 1);
    }
    st = lbm_init(m->lb, NULL, u);
  }
  free(u);
  if (st != RC_OK) printf("setup: %s\n", rc_last_error());
  return st == RC_OK;
}

static void centroid(const sim_t *m, int k, double c[3]) {
  const int *off = lbm_cells_offsets(m->cells);
  const double *x = lbm_cells_positions(m->cells);
  c[0] = c[1] = c[2] = 0;
  for (int i = off[k]; i < off[k + 1]; i++)
    for (int a = 0; a < 3; a++) c[a] += x[3 * i + a] / (off[k + 1] - off[k]);
}

/* Mean glue force on cell 0 over steps [from, to). */
static int glued_force(sim_t *m, lbm_glue_t *g, long from, long to, double F[3]) {
  F[0] = F[1] = F[2] = 0;
  for (long t = 0; t < to; t++) {
    if (lbm_cells_step(m->cells, m->lb) != RC_OK) {
      printf("step %ld: %s\n", t, rc_last_error());
      return 0;
    }
    if (t >= from) {
      double f[3];
      lbm_glue_cell_force(g, 0, f);
      for (int a = 0; a < 3; a++) F[a] += f[a] / (double)(to - from);
    }
  }
  return 1;
}

static void test_lag(void) {
  const double K = 0.3, zc = 5;
  const long t_on = 1000, t_end = 2500;
  char extra[512];
  snprintf(extra, sizeof extra,
           "[walls]\nshear_rate = 0.0005\n[cells]\ncount = 1\nplacement = center\ncenter_z = %g\n"
           "kappa_wall = 0\n",
           zc);
  /* (1) the glued cell in Couette flow */
  sim_t m;
  lbm_glue_t *g = NULL;
  CHECK(sim_make(&m, 24, extra), "glued scene");
  lbm_glue_params_t gp = {2.0, K, {-m.p.wall_velocity, m.p.wall_velocity}};
  CHECK(lbm_glue_create(&gp, &m.p, m.cells, 0, &g) == RC_OK, "%s", rc_last_error());
  int nb = 0, nt = 0;
  if (g) lbm_glue_counts(g, &nb, &nt);
  CHECK(nb == 1 && nt == 0, "the cell at z = %g is glued to the bottom (%d, %d)", zc, nb, nt);
  lbm_cells_set_glue(m.cells, g);
  double Fa[3] = {0, 0, 0};
  CHECK(g && glued_force(&m, g, t_on, t_end, Fa), "glued run");
  const double Uw = -m.p.wall_velocity, lag = -Fa[0] / K;
  sim_free(&m);
  lbm_glue_free(g);

  /* (2) the free cell in the same flow: its drift velocity */
  CHECK(sim_make(&m, 24, extra), "free scene");
  double c0[3] = {0, 0, 0}, c1[3], z0 = 0;
  for (long t = 0; t < t_end; t++) {
    if (t == t_on) {
      centroid(&m, 0, c0);
      z0 = c0[2];
    }
    CHECK(lbm_cells_step(m.cells, m.lb) == RC_OK, "%s", rc_last_error());
  }
  centroid(&m, 0, c1);
  const double Vfree = (c1[0] - c0[0]) / (double)(t_end - t_on);
  sim_free(&m);

  /* (3) drag coefficient: the same cell dragged at the relative speed of
   * (1) through fluid between walls at rest, by the glue itself */
  const double Vd = Uw - Vfree;
  snprintf(extra, sizeof extra,
           "[walls]\nvelocity = 0\n[cells]\ncount = 1\nplacement = center\ncenter_z = %g\n"
           "kappa_wall = 0\n",
           zc);
  CHECK(sim_make(&m, 24, extra), "drag scene");
  lbm_glue_params_t gd = {2.0, K, {Vd, 0}};
  CHECK(lbm_glue_create(&gd, &m.p, m.cells, 0, &g) == RC_OK, "%s", rc_last_error());
  lbm_cells_set_glue(m.cells, g);
  double Fd[3] = {0, 0, 0};
  CHECK(g && glued_force(&m, g, t_on, t_end, Fd), "drag run");
  const double zeta = Fd[0] / Vd;
  sim_free(&m);
  lbm_glue_free(g);

  const double pred = zeta * (Vfree - Uw) / K;
  printf("(a) lag %.6g l.u. (force %.4g), free drift %.6g at z %.3g -> %.3g (wall %.6g), "
         "zeta %.4g (6 pi eta0 r = %.4g), predicted lag %.6g, ratio %.4f\n",
         lag, Fa[0], Vfree, z0, c1[2], Uw, zeta, 6 * M_PI * (1.0 / 3) * 4, pred, lag / pred);
  CHECK(lag > 0.05 && lag < LBM_GLUE_LAG_MAX, "a measurable lag below the guard (%g)", lag);
  CHECK(fabs(c1[2] - z0) < 0.1, "the free cell stays at its height (%.4f -> %.4f)", z0, c1[2]);
  CHECK_REL(lag, pred, 0.05, "steady lag of the glued cell against zeta V_rel / K_g");
  CHECK(fabs(Fa[1]) < 1e-3 * fabs(Fa[0]), "no lag across the flow (F_y %g)", Fa[1]);
}

/* Cells on a lattice in 24 x 24 x nz, glued within 3 l.u. of the walls
 * (K_g 1); *g NULL if the scene or the glue failed (then m is freed). */
static lbm_glue_t *glued_lattice(sim_t *m, int nz, int count, int *nb, int *nt) {
  char extra[256];
  snprintf(extra, sizeof extra, "[walls]\nshear_rate = 0.0005\n[cells]\ncount = %d\n"
           "placement = lattice\nkappa_int = 0.01\nkappa_wall = 0\n", count);
  lbm_glue_t *g = NULL;
  if (!sim_make(m, nz, extra)) {
    CHECK(0, "%d-cell scene", count);
    return NULL;
  }
  lbm_glue_params_t gp = {3.0, 1.0, {-m->p.wall_velocity, m->p.wall_velocity}};
  CHECK(lbm_glue_create(&gp, &m->p, m->cells, 0, &g) == RC_OK, "%s", rc_last_error());
  if (!g) {
    sim_free(m);
    return NULL;
  }
  lbm_glue_counts(g, nb, nt);
  lbm_cells_set_glue(m->cells, g);
  return g;
}

/* (b) d/dt (fluid momentum) = bounce-back exchange + glue, per step. */
static void test_momentum(void) {
  sim_t m;
  int nb, nt;
  lbm_glue_t *g = glued_lattice(&m, 24, 3, &nb, &nt);
  if (!g) return;
  CHECK(nb > 0 && nt > 0, "cells glued to both walls (%d, %d)", nb, nt);
  double worst = 0, gmax = 0;
  for (long t = 0; t < 400; t++) {
    double p0[3], p1[3], top[3], bot[3], gb0[3], gt0[3], gb1[3], gt1[3];
    long n, ng0, ng1;
    lbm_momentum(m.lb, p0);
    lbm_glue_force_sums(g, gb0, gt0, &ng0);
    lbm_wall_reset(m.lb);
    if (lbm_cells_step(m.cells, m.lb) != RC_OK) {
      CHECK(0, "step %ld: %s", t, rc_last_error());
      break;
    }
    lbm_momentum(m.lb, p1);
    lbm_wall_momentum(m.lb, top, bot, &n);
    lbm_glue_force_sums(g, gb1, gt1, &ng1);
    /* relative to the largest term of the step */
    double scale = 0, e = 0;
    for (int a = 0; a < 3; a++)
      scale = fmax(scale, fmax(fmax(fabs(top[a]), fabs(bot[a])),
                               fmax(fabs(gb1[a] - gb0[a]), fabs(gt1[a] - gt0[a]))));
    for (int a = 0; a < 3; a++) {
      const double G = (gb1[a] - gb0[a]) + (gt1[a] - gt0[a]);
      const double pred = -(top[a] + bot[a]) + G;
      e = fmax(e, fabs((p1[a] - p0[a]) - pred) / scale);
      if (a == 0 && fabs(G) > gmax) gmax = fabs(G);
    }
    if (e > worst) worst = e;
  }
  printf("(b) momentum balance over 400 steps: worst relative residual %.3g (glue force up to "
         "%.3g)\n",
         worst, gmax);
  CHECK(gmax > 1e-4, "the glue carries a force (%g)", gmax);
  CHECK(worst < 1e-11, "d/dt P = F_bb,bot + F_bb,top + sum F_glue to round-off (%.3g)", worst);
  sim_free(&m);
  lbm_glue_free(g);
}

/* The slab's shear by planes (P_bulk_xz) against the free cells'
 * stresslets (S_bulk_xz): 12 spheres on a lattice, the middle layer of 4
 * free and apart from all others, so every free cell lies inside the slab
 * with forces summing to zero, and the glued ones outside it: the two
 * sums agree to round-off. */
static void test_slab(void) {
  sim_t m;
  int nb, nt;
  lbm_glue_t *g = glued_lattice(&m, 36, 12, &nb, &nt);
  if (!g) return;
  CHECK(nb == 4 && nt == 4, "a layer glued to each wall, one free (%d, %d of 12)", nb, nt);
  for (long t = 0; t < 200; t++)
    if (lbm_cells_step(m.cells, m.lb) != RC_OK) {
      CHECK(0, "step %ld: %s", t, rc_last_error());
      break;
    }
  double row[16];
  CHECK(lbm_glue_ncolumns() == 10 && !strcmp(lbm_glue_column(9), "P_bulk_xz"), "glue columns");
  CHECK(lbm_glue_sample(g, m.cells, (double)m.p.nx * m.p.ny, row) == RC_OK, "%s", rc_last_error());
  printf("(c) slab shear over 200 steps: by planes %.10g, the free cells' stresslets %.10g\n",
         row[9], row[8]);
  CHECK(fabs(row[8]) > 1e-3 && fabs(row[9] - row[8]) < 1e-9 * fabs(row[8]),
        "planes %.10g = stresslets %.10g of the free cells to round-off", row[9], row[8]);
  sim_free(&m);
  lbm_glue_free(g);
}

static int same(const char *a, const char *b, const char *name) {
  size_t na = 0, nb = 0;
  double *x = rc_cli_dataset(a, name, &na), *y = rc_cli_dataset(b, name, &nb);
  int ok = x && y && na == nb && na > 0 && !memcmp(x, y, na * sizeof(double));
  free(x);
  free(y);
  return ok;
}

static void write_scene(const char *path, int nz, const char *extra) {
  FILE *f = fopen(path, "w");
  if (!f) return;
  fprintf(f, box, nz);
  fprintf(f, "%s%s", base, extra);
  fclose(f);
}

static void test_cli(const char *dir) {
  char scene[512], args[4096], d1[512], d2[512], d3[512], a[600], b[600];
  snprintf(scene, sizeof scene, "%s/glue.ini", dir);
  /* 24 x 24 x 40: the lattice placement puts 2 cells at each wall and 4
   * in the bulk */
  write_scene(scene, 40, "[walls]\nshear_rate = 0.0005\nglued_layer = 3\nglue_stiffness = 1\n[cells]\ncount = 8\n"
                     "placement = lattice\nkappa_int = 0.01\n[run]\nstrain = 1.5\n"
                     "transient_strain = 0.75\n[output]\nevery = 50\n");
  /* (d) the profile and the summary */
  snprintf(d1, sizeof d1, "%s/full", dir);
  snprintf(args, sizeof args, "run %s -q -o %s --set output.checkpoint_every=1000", scene, d1);
  CHECK(run(args) == 0, "glued run: %s", out);
  CHECK(strstr(out, "cells glued (bottom, top)") != NULL, "the table shows the glued cells: %s", out);
  char path[700];
  snprintf(path, sizeof path, "%s/summary.json", d1);
  cJSON *js = NULL;
  CHECK(rc_json_read_file(path, &js) == RC_OK, "summary");
  const cJSON *cg = js ? cJSON_GetObjectItem(js, "cells_glued") : NULL;
  CHECK(cJSON_GetArraySize(cg) == 2 && cJSON_GetArrayItem(cg, 0)->valueint > 0 &&
            cJSON_GetArrayItem(cg, 1)->valueint > 0,
        "cells_glued (bottom, top) both > 0");
  const cJSON *bulk = js ? cJSON_GetObjectItem(js, "bulk") : NULL;
  const cJSON *res = cJSON_GetObjectItem(bulk, "profile_residual_max");
  CHECK(cJSON_IsNumber(res) && res->valuedouble < 0.05, "linear bulk profile (residual %g)",
        cJSON_IsNumber(res) ? res->valuedouble : NAN);
  cJSON_Delete(js);
  const double gb = rc_cli_summary(d1, "shear_rate_bulk"),
               gbe = rc_cli_summary(d1, "shear_rate_bulk_err"),
               top = rc_cli_summary(d1, "sigma_xz_top"), bot = rc_cli_summary(d1, "sigma_xz_bottom"),
               te = rc_cli_summary(d1, "sigma_xz_top_err"),
               be = rc_cli_summary(d1, "sigma_xz_bottom_err");
  printf("(d) bulk rate %.6g +- %.2g (nominal 5e-4), eta_rel_bulk %.5f, walls %.6g / %.6g, "
         "ca %.5g, ca_eff %.5g\n",
         gb, gbe, rc_cli_summary(d1, "eta_rel_bulk"), top, bot, rc_cli_summary(d1, "ca"),
         rc_cli_summary(d1, "ca_eff"));
  CHECK(gb > 5e-4 && gbe > 0 && gbe < 0.05 * gb, "the bulk sees more than the nominal rate");
  CHECK(fabs(top - bot) < 3 * hypot(te, be) + 1e-3 * fabs(top),
        "the two walls (bounce-back + glue) carry the same stress: %.6g +- %.2g vs %.6g +- %.2g",
        top, te, bot, be);
  CHECK(fabs(rc_cli_summary(d1, "ca") / rc_cli_summary(d1, "capillary_number") - gb / 5e-4) < 1e-9,
        "ca uses the bulk rate");
  snprintf(path, sizeof path, "%s/profile.csv", d1);
  FILE *f = fopen(path, "r");
  char line[256] = "";
  CHECK(f && fgets(line, sizeof line, f) && !strncmp(line, "z,ux_mean", 9), "profile.csv: %s", line);
  if (f) fclose(f);
  snprintf(path, sizeof path, "%s/run.h5", d1);
  size_t n = 0;
  double *prof = rc_cli_dataset(path, "/profile/ux_mean", &n);
  CHECK(prof && n == 40, "/profile/ux_mean in run.h5 (%zu)", n);
  free(prof);

  /* restart with glue: bitwise */
  snprintf(d2, sizeof d2, "%s/split", dir);
  snprintf(args, sizeof args, "run %s -q -o %s --set output.checkpoint_every=1000 --set run.strain=1",
           scene, d2);
  CHECK(run(args) == 0, "first part: %s", out);
  snprintf(args, sizeof args, "run %s -q -o %s --set output.checkpoint_every=1000 --restart %s/checkpoint.h5",
           scene, d2, d2);
  CHECK(run(args) == 0, "restart: %s", out);
  snprintf(a, sizeof a, "%s/checkpoint.h5", d1);
  snprintf(b, sizeof b, "%s/checkpoint.h5", d2);
  CHECK(same(a, b, "/lattice/populations") && same(a, b, "/cells/positions") &&
            same(a, b, "/cells/glue_reference") && same(a, b, "/bulk/profiles"),
        "restart with glue: populations, nodes, glue references and profiles bitwise identical");
  CHECK(rc_cli_summary(d1, "shear_rate_bulk") == rc_cli_summary(d2, "shear_rate_bulk") &&
            rc_cli_summary(d1, "sigma_xz_wall") == rc_cli_summary(d2, "sigma_xz_wall"),
        "restart with glue: identical bulk rate and wall stress");

  /* (e) bad input: exit 2, one line naming the key */
  struct {
    const char *set, *key;
  } bad[] = {{"--set walls.glue_stiffness=0", "glue_stiffness"},
             {"--set walls.glue_stiffness=-1", "glue_stiffness"},
             {"--set walls.glued_layer=20.5", "glued_layer"},
             {"--set walls.glued_layer=0.1", "glued_layer"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(d3, sizeof d3, "%s/bad%zu", dir, i);
    snprintf(args, sizeof args, "run %s -q -o %s %s", scene, d3, bad[i].set);
    const int rc = run(args);
    const char *nl = strchr(out, '\n');
    CHECK(rc == 2 && strstr(out, bad[i].key) && (!nl || !nl[1]),
          "%s: exit 2 with one line naming %s (exit %d): %s", bad[i].set, bad[i].key, rc, out);
  }
  snprintf(path, sizeof path, "%s/nocells.ini", dir);
  write_scene(path, 24, "[walls]\nshear_rate = 0.0005\nglued_layer = 3\n[run]\nsteps = 10\n");
  snprintf(args, sizeof args, "run %s -q -o %s/nocells", path, dir);
  int rc = run(args);
  CHECK(rc == 2 && strstr(out, "glued_layer") && strstr(out, "[cells]"),
        "glue without cells: exit 2 (%d): %s", rc, out);
  snprintf(path, sizeof path, "%s/stiff.ini", dir);
  write_scene(path, 24, "[walls]\nshear_rate = 0.0005\nglue_stiffness = 0.3\n[cells]\n[run]\nsteps = 10\n");
  snprintf(args, sizeof args, "run %s -q -o %s/stiff", path, dir);
  rc = run(args);
  CHECK(rc == 2 && strstr(out, "glue_stiffness") && strstr(out, "glued_layer"),
        "glue_stiffness without glued_layer: exit 2 (%d): %s", rc, out);
  /* the lag guard: a soft glue cannot hold the cell */
  snprintf(args, sizeof args, "run %s -q -o %s/soft --set walls.glue_stiffness=0.005", scene, dir);
  rc = run(args);
  CHECK(rc == 3 && strstr(out, "glue lag check tripped") && strstr(out, "cell ") &&
            strstr(out, "raise [walls] glue_stiffness or lower the shear rate"),
        "a soft glue stops with exit 3 naming the cell and the lag (exit %d): %s", rc, out);
}

int main(void) {
  test_lag();
  test_momentum();
  test_slab();
  if (getenv("RHEOCAP")) {
    char dir[] = "/tmp/rheocap_glue_XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    test_cli(dir);
    char args[256];
    snprintf(args, sizeof args, "rm -rf '%s'", dir);
    CHECK(system(args) == 0, "cleanup");
  }
  RC_TEST_END();
}
