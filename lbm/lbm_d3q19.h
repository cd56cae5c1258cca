/* D3Q19 velocity set shared by the lattice files (not public).
 * Directions come in opposite pairs: i and i + 9 for i = 1..9. */
#ifndef LBM_D3Q19_H
#define LBM_D3Q19_H

enum { Q = 19 };

static const int CX[Q] = {0, 1, 0, 0, 1, 1, 1, 1, 0, 0, -1, 0, 0, -1, -1, -1, -1, 0, 0};
static const int CY[Q] = {0, 0, 1, 0, 1, -1, 0, 0, 1, 1, 0, -1, 0, -1, 1, 0, 0, -1, -1};
static const int CZ[Q] = {0, 0, 0, 1, 0, 0, 1, -1, 1, -1, 0, 0, -1, 0, 0, -1, 1, -1, 1};
static const double W[Q] = {1. / 3,  1. / 18, 1. / 18, 1. / 18, 1. / 36,
                            1. / 36, 1. / 36, 1. / 36, 1. / 36, 1. / 36,
                            1. / 18, 1. / 18, 1. / 18, 1. / 36, 1. / 36,
                            1. / 36, 1. / 36, 1. / 36, 1. / 36};

static inline int lbm_opp(int i) { return i == 0 ? 0 : (i <= 9 ? i + 9 : i - 9); }

#endif
