/* Whether two summary.json files hold the same results: every value
 * compared exactly (numbers bitwise, as the same double), except the
 * fields that measure the process rather than the physics. */
#ifndef RC_SUMMARY_CMP_H
#define RC_SUMMARY_CMP_H

#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "rc_output.h"

/* Wall-clock figures, the command line and the restart record: they
 * differ between an interrupted run and an uninterrupted one by nature. */
static inline int rc_summary_skipped(const char *key) {
  static const char *const skip[] = {"wall_seconds", "mlups", "steps_this_run", "command",
                                     "restarted_from", "seconds", NULL};
  for (int i = 0; key && skip[i]; i++)
    if (!strcmp(key, skip[i])) return 1;
  return 0;
}

/* 0 if equal; else 1 and `what` names the first path that differs. */
static inline int rc_summary_differ_json(const cJSON *a, const cJSON *b, const char *path,
                                         char *what, size_t n) {
  if (!a || !b || a->type != b->type) {
    snprintf(what, n, "%s: present in one only or of another type", path);
    return 1;
  }
  if (cJSON_IsNumber(a)) {
    if (memcmp(&a->valuedouble, &b->valuedouble, sizeof(double))) {
      snprintf(what, n, "%s: %.17g vs %.17g", path, a->valuedouble, b->valuedouble);
      return 1;
    }
    return 0;
  }
  if (cJSON_IsString(a)) {
    if (strcmp(a->valuestring, b->valuestring)) {
      snprintf(what, n, "%s: '%s' vs '%s'", path, a->valuestring, b->valuestring);
      return 1;
    }
    return 0;
  }
  if (cJSON_IsObject(a) || cJSON_IsArray(a)) {
    int na = cJSON_GetArraySize(a), nb = cJSON_GetArraySize(b);
    if (na != nb && cJSON_IsArray(a)) {
      snprintf(what, n, "%s: %d vs %d items", path, na, nb);
      return 1;
    }
    int i = 0;
    for (const cJSON *x = a->child; x; x = x->next, i++) {
      if (cJSON_IsObject(a) && rc_summary_skipped(x->string)) continue;
      const cJSON *y = cJSON_IsObject(a) ? cJSON_GetObjectItem(b, x->string)
                                         : cJSON_GetArrayItem(b, i);
      char sub[512];
      if (cJSON_IsObject(a))
        snprintf(sub, sizeof sub, "%.400s.%.100s", path, x->string);
      else
        snprintf(sub, sizeof sub, "%.400s[%d]", path, i);
      if (rc_summary_differ_json(x, y, sub, what, n)) return 1;
    }
    for (const cJSON *y = b->child; y && cJSON_IsObject(b); y = y->next)
      if (!rc_summary_skipped(y->string) && !cJSON_GetObjectItem(a, y->string)) {
        snprintf(what, n, "%s.%s: only in the second", path, y->string);
        return 1;
      }
    return 0;
  }
  return 0; /* true, false, null: the types agreed */
}

/* Compares DIR_A/summary.json with DIR_B/summary.json. */
static inline int rc_summary_differ(const char *dir_a, const char *dir_b, char *what, size_t n) {
  char pa[4200], pb[4200];
  snprintf(pa, sizeof pa, "%s/summary.json", dir_a);
  snprintf(pb, sizeof pb, "%s/summary.json", dir_b);
  cJSON *a = NULL, *b = NULL;
  int differ = 1;
  if (rc_json_read_file(pa, &a) != RC_OK || rc_json_read_file(pb, &b) != RC_OK)
    snprintf(what, n, "cannot read %.200s or %.200s", pa, pb);
  else
    differ = rc_summary_differ_json(a, b, "summary", what, n);
  cJSON_Delete(a);
  cJSON_Delete(b);
  return differ;
}

#endif
