#include "rc_provenance.h"

#include <math.h>
#include <stdlib.h>

#include "rc_version.h"

typedef struct {
  cJSON *scene;
  int fail;
} visit_t;

static void visit(const rc_key_spec *k, const char *value, void *ud) {
  visit_t *v = ud;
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
