#include "rc_provenance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_version.h>

#include "rc_version.h"

#define RC_STR2(x) #x
#define RC_STR(x) RC_STR2(x)

int rc_build_dirty(void) { return RHEOCAP_GIT_DIRTY; }

/* "RUNTIME" or "RUNTIME (headers HEADERS)" into buf. */
static const char *lib_version(char *buf, size_t n, const char *runtime,
                               const char *headers) {
  if (!strcmp(runtime, headers))
    snprintf(buf, n, "%s", runtime);
  else
    snprintf(buf, n, "%s (headers %s)", runtime, headers);
  return buf;
}

typedef struct {
  char sundials[64], gsl[64], hdf5[64];
} libs_t;

static void libraries(libs_t *l) {
  char rt[32] = "unknown";
  if (SUNDIALSGetVersion(rt, (int)sizeof rt) != 0) snprintf(rt, sizeof rt, "unknown");
  lib_version(l->sundials, sizeof l->sundials, rt, SUNDIALS_VERSION);
  lib_version(l->gsl, sizeof l->gsl, gsl_version, GSL_VERSION);
  unsigned maj = 0, min = 0, rel = 0;
  if (H5get_libversion(&maj, &min, &rel) < 0)
    snprintf(rt, sizeof rt, "unknown");
  else
    snprintf(rt, sizeof rt, "%u.%u.%u", maj, min, rel);
  lib_version(l->hdf5, sizeof l->hdf5, rt,
              RC_STR(H5_VERS_MAJOR) "." RC_STR(H5_VERS_MINOR) "." RC_STR(H5_VERS_RELEASE));
}

static const struct {
  const char *key, *value;
} fields[] = {
    {"version", RHEOCAP_VERSION},
    {"commit", RHEOCAP_GIT_SHA},
    {"describe", RHEOCAP_GIT_COMMIT},
    {"compiler", RHEOCAP_COMPILER},
    {"build_type", RHEOCAP_BUILD_TYPE},
    {"c_flags", RHEOCAP_C_FLAGS},
    {"compile_options", RHEOCAP_OPTIONS},
    {"source_options", RHEOCAP_SOURCE_OPTIONS},
    {"link_options", RHEOCAP_LINK_OPTIONS},
    {"openmp", RHEOCAP_OPENMP},
    {"cmake", RHEOCAP_CMAKE},
};
enum { NFIELDS = sizeof fields / sizeof fields[0] };

cJSON *rc_build_json(void) {
  cJSON *b = cJSON_CreateObject();
  if (!b) return NULL;
  int ok = 1;
  for (int i = 0; i < NFIELDS; i++) {
    ok = ok && cJSON_AddStringToObject(b, fields[i].key, fields[i].value);
    if (i == 2) {  /* after describe: the dirty flag and the diff's hash */
      ok = ok && cJSON_AddBoolToObject(b, "dirty", RHEOCAP_GIT_DIRTY);
      ok = ok && (RHEOCAP_GIT_DIFF_SHA256[0]
                      ? cJSON_AddStringToObject(b, "diff_sha256", RHEOCAP_GIT_DIFF_SHA256)
                      : cJSON_AddNullToObject(b, "diff_sha256"));
    }
  }
  libs_t l;
  libraries(&l);
  cJSON *lj = cJSON_AddObjectToObject(b, "libraries");
  ok = ok && lj && cJSON_AddStringToObject(lj, "SUNDIALS", l.sundials) &&
       cJSON_AddStringToObject(lj, "GSL", l.gsl) && cJSON_AddStringToObject(lj, "HDF5", l.hdf5);
  if (!ok) {
    cJSON_Delete(b);
    return NULL;
  }
  return b;
}

void rc_build_print(FILE *fp) {
  libs_t l;
  libraries(&l);
  fprintf(fp, "rheocap %s (commit %s)\n", RHEOCAP_VERSION, RHEOCAP_GIT_COMMIT);
  for (int i = 0; i < NFIELDS; i++) {
    fprintf(fp, "%s: %s\n", fields[i].key, fields[i].value);
    if (i == 2)
      fprintf(fp, "dirty: %s\ndiff_sha256: %s\n", RHEOCAP_GIT_DIRTY ? "true" : "false",
              RHEOCAP_GIT_DIFF_SHA256[0] ? RHEOCAP_GIT_DIFF_SHA256 : "none");
  }
  fprintf(fp, "SUNDIALS: %s\nGSL: %s\nHDF5: %s\n", l.sundials, l.gsl, l.hdf5);
}

typedef struct {
  cJSON *scene;
  int fail;
} visit_t;

static void visit(const rc_key_spec *k, const char *value, void *ud) {
  visit_t *v = ud;
  if (k->flags & RC_KEY_RUNTIME) return; /* how it ran: "parallel" in the summary */
  cJSON *sec = cJSON_GetObjectItemCaseSensitive(v->scene, k->section);
  if (!sec) sec = cJSON_AddObjectToObject(v->scene, k->section);
  if (!sec) {
    v->fail = 1;
    return;
  }
  cJSON *item = (k->type == RC_KEY_REAL || k->type == RC_KEY_INT)
                    ? cJSON_AddNumberToObject(sec, k->key, strtod(value, NULL))
                    : cJSON_AddStringToObject(sec, k->key, value);
  if (!item) v->fail = 1;
}

rc_status rc_provenance_json(cJSON *obj, const rc_scene_t *s,
                             const char *command_line) {
  cJSON_AddStringToObject(obj, "rheocap_version", RHEOCAP_VERSION);
  cJSON_AddStringToObject(obj, "commit", RHEOCAP_GIT_COMMIT);
  cJSON *b = rc_build_json();
  if (!b || !cJSON_AddItemToObject(obj, "build", b)) {
    cJSON_Delete(b);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  cJSON_AddStringToObject(obj, "command", command_line ? command_line : "");
  visit_t v = {.scene = cJSON_AddObjectToObject(obj, "scene")};
  if (!v.scene) return rc_error(RC_ENOMEM, "out of memory");
  cJSON_AddStringToObject(v.scene, "source", rc_scene_source(s));
  rc_scene_foreach(s, visit, &v);
  return v.fail ? rc_error(RC_ENOMEM, "out of memory") : RC_OK;
}

rc_status rc_provenance_h5(rc_h5_t *h, const rc_scene_t *s,
                           const char *command_line) {
  RC_TRY(rc_h5_attr_string(h, "/", "rheocap_version", RHEOCAP_VERSION));
  RC_TRY(rc_h5_attr_string(h, "/", "commit", RHEOCAP_GIT_COMMIT));
  RC_TRY(rc_h5_attr_string(h, "/", "build_commit", RHEOCAP_GIT_SHA));
  RC_TRY(rc_h5_attr_long(h, "/", "build_dirty", RHEOCAP_GIT_DIRTY));
  RC_TRY(rc_h5_attr_string(h, "/", "build_diff_sha256", RHEOCAP_GIT_DIFF_SHA256));
  RC_TRY(rc_h5_attr_string(h, "/", "build_compiler", RHEOCAP_COMPILER));
  RC_TRY(rc_h5_attr_string(h, "/", "build_flags", RHEOCAP_C_FLAGS " " RHEOCAP_OPTIONS));
  cJSON *b = rc_build_json();
  char *text = b ? cJSON_PrintUnformatted(b) : NULL;
  cJSON_Delete(b);
  if (!text) return rc_error(RC_ENOMEM, "out of memory");
  rc_status bst = rc_h5_attr_string(h, "/", "build", text);
  cJSON_free(text);
  RC_TRY(bst);
  RC_TRY(rc_h5_attr_string(h, "/", "command", command_line ? command_line : ""));
  char *ini = rc_scene_resolved_ini(s);
  if (!ini) return rc_error(RC_ENOMEM, "out of memory");
  rc_status st = rc_h5_attr_string(h, "/", "scene", ini);
  free(ini);
  if (st == RC_OK) st = rc_h5_attr_string(h, "/", "scene_source", rc_scene_source(s));
  return st;
}

cJSON *rc_json_number_or_null(cJSON *obj, const char *name, double v) {
  return isfinite(v) ? cJSON_AddNumberToObject(obj, name, v)
                     : cJSON_AddNullToObject(obj, name);
}
