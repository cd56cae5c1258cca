#include "rc_scene_diff.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One "key = value" of a section, pointing into a copy of the text. */
typedef struct {
  const char *section, *key, *value;
} item_t;

/* Splits resolved INI text (one "[section]" line, then "key = value"
 * lines) into items; `buf` is modified.  Returns the count (-1: memory). */
static int parse(char *buf, item_t **out) {
  int n = 0, cap = 64;
  item_t *it = malloc(sizeof *it * (size_t)cap);
  if (!it) return -1;
  const char *section = "";
  char *save = NULL;
  for (char *line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    if (line[0] == '[') {
      char *end = strchr(line, ']');
      if (end) *end = '\0';
      section = line + 1;
      continue;
    }
    char *eq = strstr(line, " = ");
    if (!eq) continue;
    *eq = '\0';
    if (n == cap) {
      cap *= 2;
      item_t *g = realloc(it, sizeof *it * (size_t)cap);
      if (!g) {
        free(it);
        return -1;
      }
      it = g;
    }
    it[n++] = (item_t){section, line, eq + 3};
  }
  *out = it;
  return n;
}

static int skipped(const char *section, const char *const *skip) {
  for (int i = 0; skip && skip[i]; i++)
    if (!strcmp(section, skip[i])) return 1;
  return 0;
}

static int same_value(const char *a, const char *b) {
  if (!strcmp(a, b)) return 1;
  char *ea, *eb;
  double x = strtod(a, &ea), y = strtod(b, &eb);
  return ea != a && eb != b && !*ea && !*eb && x == y;
}

static const item_t *find(const item_t *it, int n, const item_t *q) {
  for (int i = 0; i < n; i++)
    if (!strcmp(it[i].section, q->section) && !strcmp(it[i].key, q->key)) return &it[i];
  return NULL;
}

int rc_scene_ini_differ(const char *was, const char *now, const char *const *skip, char *what,
                        size_t n) {
  char *bw = strdup(was ? was : ""), *bn = strdup(now ? now : "");
  item_t *iw = NULL, *in = NULL;
  int nw = bw ? parse(bw, &iw) : -1, nn = bn ? parse(bn, &in) : -1;
  int differ = 0;
  if (nw < 0 || nn < 0) {
    snprintf(what, n, "(out of memory comparing the scenes)");
    differ = 1;
  }
  for (int i = 0; !differ && i < nn; i++) {
    if (skipped(in[i].section, skip)) continue;
    const item_t *o = find(iw, nw, &in[i]);
    if (!o || !same_value(o->value, in[i].value)) {
      snprintf(what, n, "[%s] %s = %s (was %s)", in[i].section, in[i].key, in[i].value,
               o ? o->value : "not set");
      differ = 1;
    }
  }
  for (int i = 0; !differ && i < nw; i++) {
    if (skipped(iw[i].section, skip) || find(in, nn, &iw[i])) continue;
    snprintf(what, n, "[%s] %s is not set (was %s)", iw[i].section, iw[i].key, iw[i].value);
    differ = 1;
  }
  free(iw);
  free(in);
  free(bw);
  free(bn);
  return differ;
}
