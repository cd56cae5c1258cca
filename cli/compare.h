/* rheocap compare, in three parts: the options (cmd_compare.c), the
 * simulated points and the models (compare_data.c), the per-point CSV and
 * the JSON summary (compare_out.c). */
#ifndef CLI_COMPARE_H
#define CLI_COMPARE_H

#include "effmed.h"
#include "rc_status.h"

enum { CMP_MAX_EDGES = 12 };

typedef struct {
  const char *data, *model, *columns, *csv, *json;
  const char *tables[2];
  int ntables;
  double table_err_pct;
  effmed_params_t p;            /* rtol, method, phi_m, c, v_c, max_steps */
  int nedges;                   /* phi range edges, 0 first and 1 last */
  double edges[CMP_MAX_EDGES];
} cmp_opts_t;

typedef struct {
  int n;
  effmed_sim_point_t *pt;
  int *line;                    /* of DATA.csv */
  char cols[4][64];             /* phi, ca, eta, err as read ("auto": see below) */
  int eta_auto;                 /* eta_rel_bulk where cells_glued > 0, else eta_rel */
  int n_bulk;                   /* points that used eta_rel_bulk */
  int ncomments;
  char **comments;              /* DATA.csv's '#' lines */
} cmp_points_t;

typedef struct {
  effmed_params_t p;
  char table[1024];
  effmed_table_t *t;
  effmed_solver_t *s;
  effmed_cmp_t *res;            /* one per point */
  long rhs_evals;
} cmp_model_t;

rc_status cmp_points_read(const cmp_opts_t *o, cmp_points_t *pts);
void cmp_points_free(cmp_points_t *pts);

/* The models --model asks for, each with its table (given or default). */
rc_status cmp_models_setup(const cmp_opts_t *o, cmp_model_t *m, int *nmodels);
rc_status cmp_model_run(const cmp_opts_t *o, const cmp_points_t *pts, cmp_model_t *m);
void cmp_models_free(cmp_model_t *m, int nmodels);

/* The CSV (stdout or --csv) and the JSON (-o), each atomically. */
rc_status cmp_write(const cmp_opts_t *o, const cmp_points_t *pts, const cmp_model_t *m,
                    int nmodels);

#endif
