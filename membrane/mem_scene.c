/* The membrane module's scene keys (lattice units unless stated). */
#include <string.h>

#include "mem_io.h"
#include "mem_scene.h"

static const rc_key_spec specs[] = {
    {"capsule", "shape", RC_KEY_CHOICE, "rbc", 0, 0, 0, "sphere|rbc|ellipsoid",
     "", "reference shape: sphere (radius), Evans-Fung RBC (large radius, axis "
     "z), ellipsoid (axis_a/b/c)"},
    {"capsule", "radius", RC_KEY_REAL, "9", 0, 1e6, RC_KEY_MIN_OPEN, NULL,
     "l.u.", "sphere radius / RBC large radius r (the paper: 9)"},
    {"capsule", "subdivision", RC_KEY_INT, "9", 1, 200, 0, NULL, "",
     "icosahedron edge frequency n: 10n^2+2 nodes (9: 812 nodes, 1620 faces)"},
    {"capsule", "axis_a", RC_KEY_REAL, "9", 0, 1e6, RC_KEY_MIN_OPEN, NULL,
     "l.u.", "ellipsoid semi-axis along x"},
    {"capsule", "axis_b", RC_KEY_REAL, "9", 0, 1e6, RC_KEY_MIN_OPEN, NULL,
     "l.u.", "ellipsoid semi-axis along y"},
    {"capsule", "axis_c", RC_KEY_REAL, "9", 0, 1e6, RC_KEY_MIN_OPEN, NULL,
     "l.u.", "ellipsoid semi-axis along z"},
    {"capsule", "mesh_file", RC_KEY_STRING, NULL, 0, 0, 0, NULL, "",
     "OFF file with the reference mesh (replaces shape/radius/subdivision)"},
    {"membrane", "law", RC_KEY_CHOICE, "skalak", 0, 0, 0, "skalak|neohookean",
     "", "shear law: Skalak (eq_shear_energy) or neo-Hookean (no kappa_alpha)"},
    {"membrane", "bending_law", RC_KEY_CHOICE, "cosine", 0, 0, 0, "cosine|harmonic", "",
     "per edge 2 kB w [1 - cos(theta - theta0)] (cosine), or kB w (theta - theta0)^2 (harmonic, "
     "the paper's Krueger/HemeLB form): the same for small angles, but the cosine's restoring "
     "force falls past 90 degrees, so a crease can fold; see docs/membrane.md"},
    {"membrane", "kappa_s", RC_KEY_REAL, "0.1", 0, 1e6, 0, NULL, "l.u.",
     "shear modulus kS (Krueger's; surface shear modulus Gs = kS/3)"},
    {"membrane", "kappa_alpha", RC_KEY_REAL, "1", 0, 1e6, 0, NULL, "l.u.",
     "Skalak area-dilation modulus ka: K = (kS + 2 ka)/3"},
    {"membrane", "kappa_b", RC_KEY_REAL, "0.02", 0, 1e6, 0, NULL, "l.u.",
     "bending modulus kB (Helfrich rigidity, see docs/membrane.md)"},
    {"membrane", "kappa_a", RC_KEY_REAL, "1", 0, 1e6, 0, NULL, "l.u.",
     "global area modulus kA (eq_area_energy)"},
    {"membrane", "kappa_v", RC_KEY_REAL, "1", 0, 1e6, 0, NULL, "l.u.",
     "volume modulus kV (eq_volume_energy)"},
    {"membrane", "bending_reference", RC_KEY_CHOICE, "shape", 0, 0, 0,
     "shape|flat", "", "reference dihedral angles: the reference shape's "
     "(spontaneous curvature of the shape, the paper's) or flat (zero)"},
    {"membrane", "bending_weights", RC_KEY_CHOICE, "cotangent", 0, 0, 0,
     "cotangent|uniform", "", "per-edge bending weights: cotangent (converges "
     "to Helfrich on a sphere) or uniform sqrt(3)/2 (plain dihedral)"},
    {"squeeze", "delta_min", RC_KEY_REAL, "0.005", 0, 1, RC_KEY_MIN_OPEN |
     RC_KEY_MAX_OPEN, NULL, "", "smallest indentation delta/r = 1 - H/(2r)"},
    {"squeeze", "delta_max", RC_KEY_REAL, "0.3", 0, 1, RC_KEY_MIN_OPEN |
     RC_KEY_MAX_OPEN, NULL, "", "largest indentation delta/r"},
    {"squeeze", "points", RC_KEY_INT, "16", 2, 10000, 0, NULL, "",
     "number of plate separations"},
    {"squeeze", "spacing", RC_KEY_CHOICE, "log", 0, 0, 0, "log|linear", "",
     "spacing of delta/r between delta_min and delta_max"},
    {"squeeze", "wall_stiffness", RC_KEY_REAL, "100", 0, 1e12,
     RC_KEY_MIN_OPEN, NULL, "l.u. force/length",
     "penalty stiffness per node of the plates (delta is also measured)"},
    {"squeeze", "gtol", RC_KEY_REAL, "1e-5", 0, 1, RC_KEY_MIN_OPEN, NULL, "",
     "converged when the largest nodal force < gtol * kS * mean edge"},
    {"squeeze", "max_iter", RC_KEY_INT, "20000", 1, 1e9, 0, NULL, "",
     "iterations per separation"},
    {"squeeze", "minimizer", RC_KEY_CHOICE, "bfgs2", 0, 0, 0, "bfgs2|cg", "",
     "GSL multimin: vector_bfgs2 or conjugate_fr"},
    {"squeeze", "fit_max", RC_KEY_REAL, "0.05", 0, 1, RC_KEY_MIN_OPEN, NULL,
     "", "the small-delta exponent is fitted on delta/r <= fit_max"},
};

const rc_key_spec *mem_scene_specs(int *n) {
  *n = (int)(sizeof specs / sizeof specs[0]);
  return specs;
}

rc_status mem_scene_mesh(const rc_scene_t *s, int cell_id, mem_mesh_t **out) {
  *out = NULL;
  const char *txt;
  mem_mesh_t *m = NULL;
  if (rc_scene_has(s, "capsule", "mesh_file")) {
    RC_TRY(rc_scene_get_string(s, "capsule", "mesh_file", &txt));
    RC_TRY(mem_mesh_read_off(txt, cell_id, &m));
  } else if (!rc_scene_has_section(s, "capsule")) {
    mem_mesh_params_t p = mem_mesh_params_default();
    p.radius = 9.0;
    p.cell_id = cell_id;
    RC_TRY(mem_mesh_create(&p, &m));
  } else {
    mem_mesh_params_t p = mem_mesh_params_default();
    long nsub;
    RC_TRY(rc_scene_get_string(s, "capsule", "shape", &txt));
    RC_TRY(mem_shape_from_name(txt, &p.shape));
    RC_TRY(rc_scene_get_real(s, "capsule", "radius", &p.radius));
    RC_TRY(rc_scene_get_int(s, "capsule", "subdivision", &nsub));
    RC_TRY(rc_scene_get_real(s, "capsule", "axis_a", &p.axes[0]));
    RC_TRY(rc_scene_get_real(s, "capsule", "axis_b", &p.axes[1]));
    RC_TRY(rc_scene_get_real(s, "capsule", "axis_c", &p.axes[2]));
    p.subdivision = (int)nsub;
    p.cell_id = cell_id;
    RC_TRY(mem_mesh_create(&p, &m));
  }
  if (rc_scene_has(s, "membrane", "bending_reference")) {
    rc_status st = rc_scene_get_string(s, "membrane", "bending_reference", &txt);
    if (st == RC_OK && !strcmp(txt, "flat"))
      st = mem_mesh_set_flat_bending_reference(m);
    if (st == RC_OK)
      st = rc_scene_get_string(s, "membrane", "bending_weights", &txt);
    if (st == RC_OK && !strcmp(txt, "uniform"))
      st = mem_mesh_set_uniform_bending_weights(m);
    if (st != RC_OK) {
      mem_mesh_free(m);
      return st;
    }
  }
  *out = m;
  return RC_OK;
}

rc_status mem_scene_moduli(const rc_scene_t *s, mem_moduli_t *k) {
  const char *law;
  *k = mem_moduli_default();
  if (!rc_scene_has_section(s, "membrane")) return RC_OK;
  RC_TRY(rc_scene_get_string(s, "membrane", "law", &law));
  k->law = strcmp(law, "neohookean") ? MEM_LAW_SKALAK : MEM_LAW_NEOHOOKEAN;
  RC_TRY(rc_scene_get_string(s, "membrane", "bending_law", &law));
  k->bending_law = strcmp(law, "harmonic") ? MEM_BENDING_COSINE : MEM_BENDING_HARMONIC;
  RC_TRY(rc_scene_get_real(s, "membrane", "kappa_s", &k->kappa_s));
  RC_TRY(rc_scene_get_real(s, "membrane", "kappa_alpha", &k->kappa_alpha));
  RC_TRY(rc_scene_get_real(s, "membrane", "kappa_b", &k->kappa_b));
  RC_TRY(rc_scene_get_real(s, "membrane", "kappa_a", &k->kappa_a));
  RC_TRY(rc_scene_get_real(s, "membrane", "kappa_v", &k->kappa_v));
  return RC_OK;
}

rc_status mem_scene_squeeze(const rc_scene_t *s, mem_squeeze_params_t *p) {
  *p = mem_squeeze_params_default();
  long v;
  const char *txt;
  RC_TRY(rc_scene_get_real(s, "squeeze", "delta_min", &p->delta_min));
  RC_TRY(rc_scene_get_real(s, "squeeze", "delta_max", &p->delta_max));
  if (!(p->delta_max > p->delta_min))
    return rc_scene_key_error(s, "squeeze", "delta_max",
                              "must exceed delta_min = %g", p->delta_min);
  RC_TRY(rc_scene_get_int(s, "squeeze", "points", &v));
  p->points = (int)v;
  RC_TRY(rc_scene_get_string(s, "squeeze", "spacing", &txt));
  p->log_spacing = !strcmp(txt, "log");
  RC_TRY(rc_scene_get_real(s, "squeeze", "wall_stiffness", &p->wall_stiffness));
  RC_TRY(rc_scene_get_real(s, "squeeze", "gtol", &p->gtol));
  RC_TRY(rc_scene_get_int(s, "squeeze", "max_iter", &v));
  p->max_iter = (int)v;
  RC_TRY(rc_scene_get_string(s, "squeeze", "minimizer", &txt));
  p->minimizer = strcmp(txt, "cg") ? MEM_MIN_BFGS2 : MEM_MIN_CG;
  RC_TRY(rc_scene_get_real(s, "squeeze", "fit_max", &p->fit_max));
  return RC_OK;
}
