/* Helpers for tests that drive the rheocap executable (env RHEOCAP):
 * run it with captured output, read a number from a summary.json, read an
 * HDF5 dataset. */
#ifndef RC_CLI_H
#define RC_CLI_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <cjson/cJSON.h>

#include "rc_h5.h"
#include "rc_output.h"

/* Runs `'$RHEOCAP' ARGS 2>&1`, the output into out[n]; returns the exit
 * status (-1 if it could not run or was killed). */
static inline int rc_cli_run(const char *args, char *out, size_t n) {
  const char *exe = getenv("RHEOCAP");
  if (!exe) {
    snprintf(out, n, "RHEOCAP (the rheocap executable) is not set");
    return -1;
  }
  size_t len = strlen(exe) + strlen(args) + 16;
  char *cmd = malloc(len);
  if (!cmd) return -1;
  snprintf(cmd, len, "'%s' %s 2>&1", exe, args);
  FILE *p = popen(cmd, "r");
  free(cmd);
  if (!p) return -1;
  size_t got = fread(out, 1, n - 1, p);
  out[got] = '\0';
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* A number of DIR/summary.json (NaN if absent or not a number). */
static inline double rc_cli_summary(const char *dir, const char *key) {
  char path[4200];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  cJSON *js = NULL;
  double v = NAN;
  if (rc_json_read_file(path, &js) == RC_OK) {
    const cJSON *it = cJSON_GetObjectItem(js, key);
    if (cJSON_IsNumber(it)) v = it->valuedouble;
    cJSON_Delete(js);
  }
  return v;
}

/* A double dataset of an HDF5 file, malloc'd (NULL on failure). */
static inline double *rc_cli_dataset(const char *path, const char *name, size_t *n) {
  rc_h5_t *h;
  if (rc_h5_open_read(path, &h) != RC_OK) return NULL;
  double *buf = NULL;
  if (rc_h5_size(h, name, n) == RC_OK && (buf = malloc(sizeof(double) * *n)))
    if (rc_h5_read_double(h, name, buf, *n) != RC_OK) {
      free(buf);
      buf = NULL;
    }
  rc_h5_close(h);
  return buf;
}

/* The checks of a refused request (with rc_test.h's CHECK): exit status
 * 2 and one line of output containing `fragment`. */
#define RC_CLI_CHECK_REFUSED(rc, out, args, fragment)                                        \
  do {                                                                                       \
    CHECK((rc) == 2, "'%s': exit %d, expected 2: %s", (args), (rc), (out));                  \
    CHECK(strstr((out), (fragment)) != NULL, "'%s': '%s' lacks '%s'", (args), (out),         \
          (fragment));                                                                       \
    CHECK(strchr((out), '\n') == (out) + strlen(out) - 1, "'%s': one line expected: %s",    \
          (args), (out));                                                                    \
  } while (0)

/* A one-cell scene that packs in a blink (placement = random, subdivision
 * 2): for the tests of packing.h5 files and of output folders. */
static const char *const pack_scene =
    "[box]\nnx = 16\nny = 16\nnz = 16\n"
    "[fluid]\ntau = 1\n"
    "[walls]\nshear_rate = 1e-3\n"
    "[capsule]\nshape = sphere\nradius = 3\nsubdivision = 2\n"
    "[membrane]\nkappa_s = 0.05\nkappa_b = 0.01\n"
    "[cells]\nplacement = random\ncount = 1\nseed = 7\n"
    "[run]\nsteps = 20\n"
    "[output]\ncells = none\n";

#endif
