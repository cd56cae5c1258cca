#include "lbm_scene.h"

static const rc_key_spec specs[] = {
    {"box", "nx", RC_KEY_INT, "32", 1, 4096, 0, NULL, "nodes",
     "lattice nodes along x (flow direction, periodic)"},
    {"box", "ny", RC_KEY_INT, "32", 1, 4096, 0, NULL, "nodes",
     "lattice nodes along y (vorticity direction, periodic)"},
    {"box", "nz", RC_KEY_INT, "32", 2, 4096, 0, NULL, "nodes",
     "lattice nodes along z (gradient direction); walls at z = -1/2 and nz - 1/2"},
    {"fluid", "tau", RC_KEY_REAL, "1", 0.5, 100, RC_KEY_MIN_OPEN, NULL, "l.u.",
     "BGK relaxation time; eta0 = (tau - 1/2)/3 at rho = 1"},
    {"fluid", "collision", RC_KEY_CHOICE, "bgk", 0, 0, 0, "bgk|trt", "",
     "collision model: bgk (the paper's) or trt"},
    {"fluid", "magic", RC_KEY_REAL, "0.1875", 0, 10, RC_KEY_MIN_OPEN, NULL, "",
     "TRT magic parameter Lambda = (tau+ - 1/2)(tau- - 1/2); 1/4 or 3/16 usual"},
    {"fluid", "body_force_x", RC_KEY_REAL, "0", -0.01, 0.01, 0, NULL,
     "l.u. force/volume", "uniform body force density along x (Poiseuille)"},
    {"walls", "velocity", RC_KEY_REAL, NULL, -0.1, 0.1, 0, NULL, "l.u./step",
     "wall speed u: top wall moves at +u, bottom at -u along x"},
    {"walls", "shear_rate", RC_KEY_REAL, NULL, -0.1, 0.1, 0, NULL, "1/step",
     "shear rate 2u/nz (alternative to velocity)"},
};

const rc_key_spec *lbm_scene_specs(int *n) {
  *n = (int)(sizeof specs / sizeof specs[0]);
  return specs;
}
