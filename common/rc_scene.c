#include "rc_scene.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  const rc_key_spec *spec;
  char *value;   /* NULL: unset */
  int given;     /* by the user (file or --set) */
  int line;      /* line in the file, 0 for --set or a default */
} entry_t;

struct rc_scene_s {
  entry_t *entries;
  int n, cap;
  char **present; /* sections present */
  int npresent;
  char source[512];
  /* parse state */
  int line;
  int err_line;
  int overlong;
  rc_status err;
  char errmsg[2048];
};

rc_status rc_scene_create(rc_scene_t **out) {
  rc_scene_t *s = calloc(1, sizeof *s);
  if (!s) return rc_error(RC_ENOMEM, "scene: out of memory");
  snprintf(s->source, sizeof s->source, "(no scene)");
  *out = s;
  return RC_OK;
}

void rc_scene_free(rc_scene_t *s) {
  if (!s) return;
  for (int i = 0; i < s->n; i++) free(s->entries[i].value);
  for (int i = 0; i < s->npresent; i++) free(s->present[i]);
  free(s->entries);
  free(s->present);
  free(s);
}

rc_status rc_scene_add_specs(rc_scene_t *s, const rc_key_spec *specs, int n) {
  if (s->n + n > s->cap) {
    int cap = 2 * (s->n + n);
    entry_t *e = realloc(s->entries, (size_t)cap * sizeof *e);
    if (!e) return rc_error(RC_ENOMEM, "scene: out of memory");
    s->entries = e;
    s->cap = cap;
  }
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < s->n; j++)
      if (!strcmp(s->entries[j].spec->section, specs[i].section) &&
          !strcmp(s->entries[j].spec->key, specs[i].key))
        return rc_error(RC_EINTERNAL, "scene: key [%s] %s declared twice",
                        specs[i].section, specs[i].key);
    s->entries[s->n++] = (entry_t){.spec = &specs[i]};
  }
  return RC_OK;
}

static entry_t *find(const rc_scene_t *s, const char *sec, const char *key) {
  for (int i = 0; i < s->n; i++)
    if (!strcmp(s->entries[i].spec->section, sec) &&
        !strcmp(s->entries[i].spec->key, key))
      return &s->entries[i];
  return NULL;
}

static int section_known(const rc_scene_t *s, const char *sec) {
  for (int i = 0; i < s->n; i++)
    if (!strcmp(s->entries[i].spec->section, sec)) return 1;
  return 0;
}

int rc_scene_has_section(const rc_scene_t *s, const char *sec) {
  for (int i = 0; i < s->npresent; i++)
    if (!strcmp(s->present[i], sec)) return 1;
  return 0;
}

static rc_status mark_present(rc_scene_t *s, const char *sec) {
  if (rc_scene_has_section(s, sec)) return RC_OK;
  char **p = realloc(s->present, (size_t)(s->npresent + 1) * sizeof *p);
  if (!p) return rc_error(RC_ENOMEM, "scene: out of memory");
  s->present = p;
  p[s->npresent] = strdup(sec);
  if (!p[s->npresent]) return rc_error(RC_ENOMEM, "scene: out of memory");
  s->npresent++;
  return RC_OK;
}

/* "FILE:LINE: " or "--set: " */
static void where(const rc_scene_t *s, int line, char *buf, size_t n) {
  if (line > 0)
    snprintf(buf, n, "%s:%d: ", s->source, line);
  else
    snprintf(buf, n, "%s: ", s->source);
}

static void list_keys(const rc_scene_t *s, const char *sec, char *buf,
                      size_t n) {
  buf[0] = '\0';
  size_t len = 0;
  for (int i = 0; i < s->n && len + 2 < n; i++) {
    if (strcmp(s->entries[i].spec->section, sec)) continue;
    len += (size_t)snprintf(buf + len, n - len, "%s%s", len ? ", " : "",
                            s->entries[i].spec->key);
  }
}

static void list_sections(const rc_scene_t *s, char *buf, size_t n) {
  buf[0] = '\0';
  size_t len = 0;
  for (int i = 0; i < s->n && len + 2 < n; i++) {
    const char *sec = s->entries[i].spec->section;
    int seen = 0;
    for (int j = 0; j < i; j++)
      if (!strcmp(s->entries[j].spec->section, sec)) seen = 1;
    if (seen) continue;
    len += (size_t)snprintf(buf + len, n - len, "%s[%s]", len ? ", " : "", sec);
  }
}

static void describe_allowed(const rc_key_spec *k, char *buf, size_t n) {
  switch (k->type) {
    case RC_KEY_CHOICE:
      snprintf(buf, n, "one of %s", k->choices);
      return;
    case RC_KEY_STRING:
      snprintf(buf, n, "a non-empty text");
      return;
    default: break;
  }
  const char *what = k->type == RC_KEY_INT ? "an integer" : "a finite number";
  int lo = isfinite(k->min), hi = isfinite(k->max);
  const char *lop = (k->flags & RC_KEY_MIN_OPEN) ? ">" : ">=";
  const char *hip = (k->flags & RC_KEY_MAX_OPEN) ? "<" : "<=";
  if (lo && hi)
    snprintf(buf, n, "%s %s %g and %s %g", what, lop, k->min, hip, k->max);
  else if (lo)
    snprintf(buf, n, "%s %s %g", what, lop, k->min);
  else if (hi)
    snprintf(buf, n, "%s %s %g", what, hip, k->max);
  else
    snprintf(buf, n, "%s", what);
}

/* Checks one value against its declaration; on failure fills msg. */
static int check_value(const rc_key_spec *k, const char *v, char *msg,
                       size_t n) {
  char allowed[256];
  describe_allowed(k, allowed, sizeof allowed);
  const char *hint = strchr(v, '#') ? " (inline comments start with ';')" : "";
  if (!*v) {
    snprintf(msg, n, "empty value; allowed: %s", allowed);
    return 0;
  }
  /* the resolved scene writes "key = VALUE", where a leading ';' would
   * read back as a comment (found by tests/fuzz) */
  if (*v == ';') {
    snprintf(msg, n, "starts with ';', which reads as a comment after 'key = '; allowed: %s",
             allowed);
    return 0;
  }
  if (k->type == RC_KEY_STRING) return 1;
  if (k->type == RC_KEY_CHOICE) {
    size_t lv = strlen(v);
    for (const char *c = k->choices; c && *c;) {
      const char *bar = strchr(c, '|');
      size_t lc = bar ? (size_t)(bar - c) : strlen(c);
      if (lc == lv && !strncmp(c, v, lc)) return 1;
      c = bar ? bar + 1 : NULL;
    }
    snprintf(msg, n, "not a valid choice; allowed: %s%s", allowed, hint);
    return 0;
  }
  char *end;
  errno = 0;
  double x;
  if (k->type == RC_KEY_INT) {
    long l = strtol(v, &end, 10);
    x = (double)l;
  } else {
    x = strtod(v, &end);
  }
  if (end == v || *end != '\0' || errno == ERANGE) {
    snprintf(msg, n, "malformed %s; allowed: %s%s",
             k->type == RC_KEY_INT ? "integer" : "number", allowed, hint);
    return 0;
  }
  if (!isfinite(x)) {
    snprintf(msg, n, "not finite; allowed: %s", allowed);
    return 0;
  }
  int bad_lo = (k->flags & RC_KEY_MIN_OPEN) ? !(x > k->min) : !(x >= k->min);
  int bad_hi = (k->flags & RC_KEY_MAX_OPEN) ? !(x < k->max) : !(x <= k->max);
  if (bad_lo || bad_hi) {
    snprintf(msg, n, "out of range; allowed: %s", allowed);
    return 0;
  }
  return 1;
}

/* Stores a value after all checks; returns 0 and fills s->errmsg on error. */
static int store(rc_scene_t *s, const char *sec, const char *key,
                 const char *value, int line) {
  char loc[600], msg[512];
  where(s, line, loc, sizeof loc);
  if (!section_known(s, sec)) {
    char secs[400];
    list_sections(s, secs, sizeof secs);
    snprintf(s->errmsg, sizeof s->errmsg,
             "%sunknown section [%s]; allowed sections: %s", loc, sec, secs);
    return 0;
  }
  entry_t *e = find(s, sec, key);
  if (!e) {
    char keys[400];
    list_keys(s, sec, keys, sizeof keys);
    snprintf(s->errmsg, sizeof s->errmsg,
             "%sunknown key '%s' in [%s]; allowed keys: %s", loc, key, sec,
             keys);
    return 0;
  }
  if (e->given && line > 0 && e->line > 0) {
    snprintf(s->errmsg, sizeof s->errmsg,
             "%s[%s] %s given twice (first at line %d); give each key once",
             loc, sec, key, e->line);
    return 0;
  }
  if (!check_value(e->spec, value, msg, sizeof msg)) {
    snprintf(s->errmsg, sizeof s->errmsg, "%s[%s] %s = '%s': %s", loc, sec,
             key, value, msg);
    return 0;
  }
  char *copy = strdup(value);
  if (!copy) {
    snprintf(s->errmsg, sizeof s->errmsg, "scene: out of memory");
    return 0;
  }
  free(e->value);
  e->value = copy;
  e->given = 1;
  e->line = line;
  if (mark_present(s, sec) != RC_OK) return 0;
  return 1;
}

static int handler(void *user, const char *sec, const char *key,
                   const char *value) {
  rc_scene_t *s = user;
  if (s->err != RC_OK) return 1; /* keep only the first error */
  if (!*sec) {
    char loc[600];
    where(s, s->line, loc, sizeof loc);
    snprintf(s->errmsg, sizeof s->errmsg,
             "%skey '%s' before any [section]", loc, key);
    s->err = RC_EINPUT;
    s->err_line = s->line;
    return 0;
  }
  if (!store(s, sec, key, value, s->line)) {
    s->err = RC_EINPUT;
    s->err_line = s->line;
    return 0;
  }
  return 1;
}

/* Counts lines so that messages can name them (libinih's handler does not
 * receive the line number in Debian's build). */
typedef struct {
  rc_scene_t *s;
  const char *text; /* string source */
  FILE *fp;         /* file source */
} reader_t;

static char *read_line(char *str, int num, void *stream) {
  reader_t *r = stream;
  char *out;
  if (r->fp) {
    out = fgets(str, num, r->fp);
  } else {
    if (!*r->text) return NULL;
    const char *nl = strchr(r->text, '\n');
    size_t len = nl ? (size_t)(nl - r->text) + 1 : strlen(r->text);
    if (len >= (size_t)num) len = (size_t)num - 1;
    memcpy(str, r->text, len);
    str[len] = '\0';
    r->text += len;
    out = str;
  }
  if (!out) return NULL;
  size_t l = strlen(str);
  int at_end = r->fp ? feof(r->fp) : !*r->text;
  if (l > 0 && str[l - 1] != '\n' && !at_end && !r->s->overlong)
    r->s->overlong = r->s->line + 1;
  /* Each physical line counts once, even when split by the buffer. */
  if (l == 0 || str[l - 1] == '\n' || at_end) r->s->line++;
  return out;
}

static rc_status parse(rc_scene_t *s, reader_t *r) {
  s->line = 0;
  s->err = RC_OK;
  s->errmsg[0] = '\0';
  s->overlong = 0;
  int rl = ini_parse_stream(read_line, r, handler, s);
  if (s->overlong) {
    return rc_error(RC_EINPUT, "%s:%d: line longer than %d characters",
                    s->source, s->overlong, INI_MAX_LINE - 2);
  }
  if (rl < 0) return rc_error(RC_EIO, "%s: cannot read", s->source);
  if (rl > 0 && (s->err == RC_OK || rl < s->err_line))
    return rc_error(RC_EINPUT,
                    "%s:%d: malformed line; expected '[section]', "
                    "'key = value' or a comment starting with ';' or '#'",
                    s->source, rl);
  if (s->err != RC_OK) return rc_error(s->err, "%s", s->errmsg);
  return RC_OK;
}

/* Sections that appear with no keys are still present: libinih does not
 * report them, so scan for headers. */
static rc_status scan_sections(rc_scene_t *s, const char *text) {
  int line = 0;
  for (const char *p = text; *p;) {
    line++;
    const char *nl = strchr(p, '\n');
    size_t len = nl ? (size_t)(nl - p) : strlen(p);
    const char *q = p;
    while (q < p + len && (*q == ' ' || *q == '\t')) q++;
    if (q < p + len && *q == '[') {
      const char *e = memchr(q, ']', (size_t)(p + len - q));
      if (e) {
        char sec[128];
        size_t sl = (size_t)(e - q - 1);
        if (sl >= sizeof sec) sl = sizeof sec - 1;
        memcpy(sec, q + 1, sl);
        sec[sl] = '\0';
        char *a = sec, *b = sec + strlen(sec);
        while (*a == ' ') a++;
        while (b > a && b[-1] == ' ') *--b = '\0';
        if (!section_known(s, a)) {
          char secs[400];
          list_sections(s, secs, sizeof secs);
          return rc_error(RC_EINPUT,
                          "%s:%d: unknown section [%s]; allowed sections: %s",
                          s->source, line, a, secs);
        }
        RC_TRY(mark_present(s, a));
      }
    }
    p = nl ? nl + 1 : p + len;
  }
  return RC_OK;
}

rc_status rc_scene_read_string(rc_scene_t *s, const char *name,
                               const char *text) {
  snprintf(s->source, sizeof s->source, "%s", name);
  reader_t r = {.s = s, .text = text};
  RC_TRY(parse(s, &r));
  return scan_sections(s, text);
}

rc_status rc_scene_read_file(rc_scene_t *s, const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return rc_error(RC_EINPUT, "%s: cannot open scene file: %s", path,
                    strerror(errno));
  fseek(fp, 0, SEEK_END);
  long sz = ftell(fp);
  rewind(fp);
  char *text = malloc((size_t)(sz > 0 ? sz : 0) + 1);
  if (!text) {
    fclose(fp);
    return rc_error(RC_ENOMEM, "scene: out of memory");
  }
  size_t got = fread(text, 1, (size_t)(sz > 0 ? sz : 0), fp);
  fclose(fp);
  text[got] = '\0';
  if (memchr(text, '\0', got)) {
    free(text);
    return rc_error(RC_EINPUT, "%s: not a text file", path);
  }
  rc_status st = rc_scene_read_string(s, path, text);
  free(text);
  return st;
}

/* Trims whitespace (isspace, as libinih does) from both ends of
 * [*a, *b). */
static void trim_range(const char **a, const char **b) {
  while (*a < *b && isspace((unsigned char)**a)) (*a)++;
  while (*b > *a && isspace((unsigned char)(*b)[-1])) (*b)--;
}

rc_status rc_scene_set(rc_scene_t *s, const char *assignment) {
  const char *dot = strchr(assignment, '.');
  const char *eq = strchr(assignment, '=');
  if (!dot || !eq || dot > eq || dot == assignment || dot + 1 == eq)
    return rc_error(RC_EINPUT,
                    "--set '%s': expected section.key=value (e.g. "
                    "fluid.tau=0.8)",
                    assignment);
  /* A line break cannot be in a scene file's value, and the resolved scene
   * (run.h5, summary.json) holds one key per line. */
  if (strchr(eq + 1, '\n'))
    return rc_error(RC_EINPUT, "--set '%s': the value holds a line break; allowed: one line",
                    assignment);
  /* --set sec.key=value means what the line "key=value" in [sec] means:
   * names and value trimmed, an inline comment (';' after whitespace)
   * dropped, as libinih reads a file.  Without it "--set fluid.tau=0.8 "
   * was malformed, and "output.dir= a" made the directory " a". */
  const char *sa = assignment, *sb = dot, *ka = dot + 1, *kb = eq;
  trim_range(&sa, &sb);
  trim_range(&ka, &kb);
  const char *va = eq + 1, *vb = va;
  for (int was_space = 0; *vb && !(was_space && *vb == ';'); vb++)
    was_space = isspace((unsigned char)*vb);
  trim_range(&va, &vb);
  char sec[128], key[128];
  size_t ls = (size_t)(sb - sa), lk = (size_t)(kb - ka);
  if (ls >= sizeof sec || lk >= sizeof key)
    return rc_error(RC_EINPUT, "--set '%s': name too long", assignment);
  memcpy(sec, sa, ls);
  sec[ls] = '\0';
  memcpy(key, ka, lk);
  key[lk] = '\0';
  char *value = malloc((size_t)(vb - va) + 1);
  if (!value) return rc_error(RC_ENOMEM, "scene: out of memory");
  memcpy(value, va, (size_t)(vb - va));
  value[vb - va] = '\0';
  char saved[512];
  snprintf(saved, sizeof saved, "%s", s->source);
  snprintf(s->source, sizeof s->source, "--set %s", assignment);
  int ok = store(s, sec, key, value, 0);
  snprintf(s->source, sizeof s->source, "%s", saved);
  free(value);
  if (!ok) return rc_error(RC_EINPUT, "%s", s->errmsg);
  return RC_OK;
}

rc_status rc_scene_resolve(rc_scene_t *s) {
  for (int i = 0; i < s->n; i++) {
    entry_t *e = &s->entries[i];
    if (e->value || !e->spec->defval) continue;
    if (!rc_scene_has_section(s, e->spec->section)) continue;
    e->value = strdup(e->spec->defval);
    if (!e->value) return rc_error(RC_ENOMEM, "scene: out of memory");
  }
  return RC_OK;
}

int rc_scene_is_given(const rc_scene_t *s, const char *sec, const char *key) {
  const entry_t *e = find(s, sec, key);
  return e && e->given;
}

int rc_scene_has(const rc_scene_t *s, const char *sec, const char *key) {
  const entry_t *e = find(s, sec, key);
  return e && e->value;
}

static rc_status get_entry(const rc_scene_t *s, const char *sec,
                           const char *key, const entry_t **out) {
  const entry_t *e = find(s, sec, key);
  if (!e) return rc_error(RC_EINTERNAL, "scene: no key [%s] %s declared", sec, key);
  if (!e->value)
    return rc_error(RC_EINPUT, "%s: [%s] %s is required (%s)", s->source, sec,
                    key, e->spec->help ? e->spec->help : "no default");
  *out = e;
  return RC_OK;
}

rc_status rc_scene_get_real(const rc_scene_t *s, const char *sec,
                            const char *key, double *v) {
  const entry_t *e = NULL;
  RC_TRY(get_entry(s, sec, key, &e));
  *v = strtod(e->value, NULL);
  return RC_OK;
}

rc_status rc_scene_get_int(const rc_scene_t *s, const char *sec,
                           const char *key, long *v) {
  const entry_t *e = NULL;
  RC_TRY(get_entry(s, sec, key, &e));
  *v = strtol(e->value, NULL, 10);
  return RC_OK;
}

rc_status rc_scene_get_string(const rc_scene_t *s, const char *sec,
                              const char *key, const char **v) {
  const entry_t *e = NULL;
  RC_TRY(get_entry(s, sec, key, &e));
  *v = e->value;
  return RC_OK;
}

static void entry_loc(const rc_scene_t *s, const entry_t *e, char *buf,
                      size_t n) {
  if (e && e->line > 0)
    snprintf(buf, n, "%s:%d", s->source, e->line);
  else if (e && e->given)
    snprintf(buf, n, "--set");
  else
    snprintf(buf, n, "%s", s->source);
}

rc_status rc_scene_exclusive(const rc_scene_t *s, const char *sec,
                             const char *a, const char *b) {
  const entry_t *ea = find(s, sec, a), *eb = find(s, sec, b);
  if (!(ea && eb && ea->given && eb->given)) return RC_OK;
  char la[600], lb[600];
  entry_loc(s, ea, la, sizeof la);
  entry_loc(s, eb, lb, sizeof lb);
  return rc_error(RC_EINPUT,
                  "%s: [%s] %s = '%s' contradicts %s = '%s' (%s); give only "
                  "one of %s and %s",
                  lb, sec, b, eb->value, a, ea->value, la, a, b);
}

rc_status rc_scene_key_error(const rc_scene_t *s, const char *sec,
                             const char *key, const char *fmt, ...) {
  const entry_t *e = find(s, sec, key);
  char loc[600], msg[600];
  entry_loc(s, e, loc, sizeof loc);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return rc_error(RC_EINPUT, "%s: [%s] %s = '%s': %s", loc, sec, key,
                  e && e->value ? e->value : "(unset)", msg);
}

char *rc_scene_resolved_ini(const rc_scene_t *s) {
  size_t cap = 256, len = 0;
  char *out = malloc(cap);
  if (!out) return NULL;
  out[0] = '\0';
  for (int i = 0; i < s->n; i++) {
    const char *sec = s->entries[i].spec->section;
    int first = 1;
    for (int j = 0; j < i; j++)
      if (!strcmp(s->entries[j].spec->section, sec)) first = 0;
    if (!first || !rc_scene_has_section(s, sec)) continue;
    for (int pass = 0; pass < 2; pass++) {
      for (int j = i; j < s->n; j++) {
        const entry_t *e = &s->entries[j];
        if (strcmp(e->spec->section, sec)) continue;
        if (e->spec->flags & RC_KEY_RUNTIME) continue;
        if (pass == 1 && !e->value) continue;
        size_t need = strlen(sec) + strlen(e->spec->key) +
                      (e->value ? strlen(e->value) : 0) + 16;
        if (len + need >= cap) {
          cap = 2 * (len + need);
          char *n = realloc(out, cap);
          if (!n) {
            free(out);
            return NULL;
          }
          out = n;
        }
        if (pass == 0) {
          len += (size_t)snprintf(out + len, cap - len, "%s[%s]\n",
                                  len ? "\n" : "", sec);
          break;
        }
        len += (size_t)snprintf(out + len, cap - len, "%s = %s\n",
                                e->spec->key, e->value);
      }
    }
  }
  return out;
}

const char *rc_scene_source(const rc_scene_t *s) { return s->source; }

void rc_scene_foreach(const rc_scene_t *s, rc_scene_visit_fn fn, void *ud) {
  for (int i = 0; i < s->n; i++)
    if (s->entries[i].value) fn(s->entries[i].spec, s->entries[i].value, ud);
}

void rc_scene_print_keys(const rc_scene_t *s, void *file) {
  FILE *fp = file;
  const char *last = "";
  for (int i = 0; i < s->n; i++) {
    const rc_key_spec *k = s->entries[i].spec;
    char allowed[256];
    describe_allowed(k, allowed, sizeof allowed);
    if (strcmp(last, k->section)) fprintf(fp, "[%s]\n", k->section);
    last = k->section;
    if (k->unit && *k->unit)
      fprintf(fp, "  %-18s %s [%s]\n", k->key, k->help ? k->help : "", k->unit);
    else
      fprintf(fp, "  %-18s %s\n", k->key, k->help ? k->help : "");
    fprintf(fp, "%22s allowed: %s; default: %s\n", "", allowed,
            k->defval ? k->defval : "(none)");
  }
}
