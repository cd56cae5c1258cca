#include "rc_range.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { RC_RANGE_MAX = 10000000 };

static rc_status parse_number(const char *s, const char *end, const char *what,
                              const char *spec, double *v) {
  char buf[64];
  size_t len = (size_t)(end - s);
  if (len == 0 || len >= sizeof buf)
    return rc_error(RC_EINPUT, "%s '%s': empty or overlong value; allowed: a "
                    "comma list of numbers or a:b:n", what, spec);
  memcpy(buf, s, len);
  buf[len] = '\0';
  char *endp;
  errno = 0;
  *v = strtod(buf, &endp);
  if (*endp != '\0' || errno == ERANGE || !isfinite(*v))
    return rc_error(RC_EINPUT, "%s '%s': '%s' is not a finite number; allowed: "
                    "a comma list of numbers or a:b:n", what, spec, buf);
  return RC_OK;
}

static rc_status parse_colon(const char *spec, rc_range_spacing spacing,
                             const char *what, double **vals, int *n) {
  const char *c1 = strchr(spec, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
  if (!c2 || strchr(c2 + 1, ':'))
    return rc_error(RC_EINPUT, "%s '%s': a range is a:b:n (three fields)", what,
                    spec);
  double a, b, dn;
  RC_TRY(parse_number(spec, c1, what, spec, &a));
  RC_TRY(parse_number(c1 + 1, c2, what, spec, &b));
  RC_TRY(parse_number(c2 + 1, c2 + 1 + strlen(c2 + 1), what, spec, &dn));
  if (dn < 1 || dn > RC_RANGE_MAX || dn != floor(dn))
    return rc_error(RC_EINPUT, "%s '%s': n = %g must be an integer in 1..%d",
                    what, spec, dn, RC_RANGE_MAX);
  if (spacing == RC_RANGE_LOG && (a <= 0 || b <= 0))
    return rc_error(RC_EINPUT, "%s '%s': a logarithmic range needs a > 0 and "
                    "b > 0", what, spec);
  int m = (int)dn;
  if (m == 1 && a != b)
    return rc_error(RC_EINPUT, "%s '%s': one point needs a = b", what, spec);
  double *v = malloc((size_t)m * sizeof *v);
  if (!v) return rc_error(RC_ENOMEM, "out of memory");
  for (int i = 0; i < m; i++) {
    double f = m == 1 ? 0.0 : (double)i / (double)(m - 1);
    v[i] = spacing == RC_RANGE_LOG ? exp(log(a) + f * (log(b) - log(a)))
                                   : a + f * (b - a);
  }
  /* Exact end points: users compare against them (e.g. phi = 0.9). */
  v[0] = a;
  v[m - 1] = b;
  *vals = v;
  *n = m;
  return RC_OK;
}

rc_status rc_range_parse(const char *spec, rc_range_spacing spacing,
                         const char *what, double **vals, int *n) {
  *vals = NULL;
  *n = 0;
  if (!spec || !*spec)
    return rc_error(RC_EINPUT, "%s: missing value; allowed: a comma list of "
                    "numbers or a:b:n", what);
  if (strchr(spec, ':')) return parse_colon(spec, spacing, what, vals, n);
  int m = 1;
  for (const char *p = spec; *p; p++) m += *p == ',';
  double *v = malloc((size_t)m * sizeof *v);
  if (!v) return rc_error(RC_ENOMEM, "out of memory");
  const char *s = spec;
  for (int i = 0; i < m; i++) {
    const char *e = strchr(s, ',');
    if (!e) e = s + strlen(s);
    rc_status st = parse_number(s, e, what, spec, &v[i]);
    if (st != RC_OK) {
      free(v);
      return st;
    }
    s = e + 1;
  }
  *vals = v;
  *n = m;
  return RC_OK;
}
