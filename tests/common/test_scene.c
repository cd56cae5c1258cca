/* The strict scene parser: values, defaults, overrides, and messages. */
#include <stdlib.h>
#include <string.h>

#include "rc_scene.h"
#include "rc_test.h"

static const rc_key_spec specs[] = {
    {"a", "x", RC_KEY_REAL, "1.5", 0, 10, RC_KEY_MIN_OPEN, NULL, "", "x"},
    {"a", "n", RC_KEY_INT, NULL, 1, 100, 0, NULL, "", "n"},
    {"a", "m", RC_KEY_INT, NULL, 1, 100, 0, NULL, "", "m"},
    {"b", "c", RC_KEY_CHOICE, "p", 0, 0, 0, "p|q", "", "c"},
};

static rc_status load(const char *text, rc_scene_t **out) {
  rc_scene_t *s;
  RC_TRY(rc_scene_create(&s));
  *out = s;
  RC_TRY(rc_scene_add_specs(s, specs, 4));
  RC_TRY(rc_scene_read_string(s, "t.ini", text));
  return rc_scene_resolve(s);
}

static void expect_error(const char *text, const char *fragment) {
  rc_scene_t *s = NULL;
  rc_status st = load(text, &s);
  CHECK(st == RC_EINPUT, "'%s' should be rejected", text);
  CHECK(strstr(rc_last_error(), fragment) != NULL,
        "message '%s' lacks '%s'", rc_last_error(), fragment);
  rc_scene_free(s);
}

int main(void) {
  rc_scene_t *s = NULL;
  CHECK(load("[a]\n; comment\nn = 7 ; inline\n", &s) == RC_OK, "%s",
        rc_last_error());
  double x = 0;
  long n = 0;
  CHECK(rc_scene_get_real(s, "a", "x", &x) == RC_OK && x == 1.5, "default x");
  CHECK(rc_scene_get_int(s, "a", "n", &n) == RC_OK && n == 7, "n = %ld", n);
  CHECK(!rc_scene_has_section(s, "b"), "absent section b");
  CHECK(!rc_scene_has(s, "b", "c"), "no defaults for absent sections");
  CHECK(rc_scene_set(s, "a.x=2.5") == RC_OK, "%s", rc_last_error());
  CHECK(rc_scene_get_real(s, "a", "x", &x) == RC_OK && x == 2.5, "--set x");
  CHECK(rc_scene_set(s, "a.x=0") == RC_EINPUT, "--set out of range");
  CHECK(rc_scene_set(s, "ax=1") == RC_EINPUT, "--set malformed");
  /* --set means what the file line means: trimmed, inline comment dropped
   * (tests/fuzz found "a.x=2.5 " refused while "x = 2.5 " in a file is fine) */
  CHECK(rc_scene_set(s, " a . x = 3.5 ; why") == RC_OK, "%s", rc_last_error());
  CHECK(rc_scene_get_real(s, "a", "x", &x) == RC_OK && x == 3.5, "--set trimmed: %g", x);
  CHECK(rc_scene_set(s, "a.x=2\n[b]") == RC_EINPUT && strstr(rc_last_error(), "line break") &&
            !strchr(rc_last_error(), '\n'),
        "--set with a line break: %s", rc_last_error());
  CHECK(rc_scene_set(s, "b.c=;p") == RC_EINPUT && strstr(rc_last_error(), "starts with ';'"),
        "a value starting with ';': %s", rc_last_error());
  CHECK(rc_scene_set(s, "a.x=2.5") == RC_OK, "%s", rc_last_error());
  char *ini = rc_scene_resolved_ini(s);
  CHECK(ini && strstr(ini, "[a]\nx = 2.5\nn = 7\n"), "resolved: %s", ini);
  free(ini);
  rc_scene_free(s);

  expect_error("[a]\nx = 0\n", "t.ini:2: [a] x = '0': out of range");
  expect_error("[a]\nx = 1e\n", "malformed number");
  expect_error("[a]\nx = 3 # c\n", "inline comments start with ';'");
  expect_error("[a]\nn = 2.5\n", "malformed integer");
  expect_error("[a]\ny = 1\n", "t.ini:2: unknown key 'y' in [a]");
  expect_error("[zz]\n", "t.ini:1: unknown section [zz]");
  expect_error("[b]\nc = r\n", "allowed: one of p|q");
  expect_error("[a]\nn = 1\nn = 2\n", "given twice");
  expect_error("[a]\nthis line\n", "t.ini:2: malformed line");
  expect_error("[a]\nx = nan\n", "not finite");
  {
    rc_scene_t *t = NULL;
    CHECK(load("[a]\nn = 1\nm = 2\n", &t) == RC_OK, "%s", rc_last_error());
    CHECK(rc_scene_exclusive(t, "a", "n", "m") == RC_EINPUT, "exclusive");
    CHECK(strstr(rc_last_error(), "t.ini:3: [a] m = '2' contradicts n") != NULL,
          "%s", rc_last_error());
    rc_scene_free(t);
  }
  RC_TEST_END();
}
