/* rheocap bench dense: the coupled step of the packed dense box of
 * data/scenes/dense.ini (60 x 60 x 120, phi_eff 0.9, r = 9) against the
 * fluid-only step of the same box, in the same run, per phase as bench
 * coupled prints them.  Last line: dense_ratio <coupled / fluid-only>. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "bench_util.h"

#ifndef RHEOCAP_DATA_DIR
#define RHEOCAP_DATA_DIR "data"
#endif

int bench_dense(int argc, char **argv) {
  const char *packing = NULL;
  char scene[1200];
  snprintf(scene, sizeof scene, "%s/scenes/dense.ini", RHEOCAP_DATA_DIR);
  long steps = 10;
  const char *sets[34] = {"cells.placement=file", NULL};
  int nsets = 2;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--packing") && i + 1 < argc) packing = argv[++i];
    else if (!strcmp(argv[i], "--set") && i + 1 < argc && nsets < 34) sets[nsets++] = argv[++i];
    else if (!strcmp(argv[i], "--scene") && i + 1 < argc) snprintf(scene, sizeof scene, "%s", argv[++i]);
    else if (!strcmp(argv[i], "--steps") && i + 1 < argc) steps = atol(argv[++i]);
    else {
      printf("usage: rheocap bench dense [--packing DIR/packing.h5] [--scene FILE] [--steps S (10)]\n"
             "                          [--set SECTION.KEY=VALUE]...\n"
             "Times the coupled step of the dense scene (default data/scenes/dense.ini:\n"
             "60 x 60 x 120, phi_eff 0.9, glued walls) against the fluid-only step of the\n"
             "same box, per phase.  Without --packing the cells are packed first (placement\n"
             "= random, tens of minutes); `rheocap pack data/scenes/dense.ini -o DIR` makes\n"
             "a packing to reuse.  Last line: dense_ratio <coupled / fluid-only time per step>.\n");
      return strcmp(argv[i], "--help") ? 2 : 0;
    }
  }
  char file_set[1200];
  snprintf(file_set, sizeof file_set, "cells.file=%s", packing ? packing : "");
  static char text[65536];
  if (bench_scene_text("dense", scene, text, sizeof text)) return 2;
  sets[1] = file_set;
  /* without a packing the scene packs its own cells: no file keys */
  return bench_coupled_scene("dense", scene, text, packing ? sets : sets + 2,
                             packing ? nsets : nsets - 2, steps, 0, NULL);
}
