/* Strict scene (INI) files.
 *
 * Each module declares the keys it understands as a table of rc_key_spec;
 * the scene accepts nothing else.  Every error is one line naming the
 * file, line, section, key, the value and what is allowed.
 *
 * A section that is absent is a part the scene does not need: defaults are
 * filled in only for sections that are present (in the file or through
 * rc_scene_set).  */
#ifndef RC_SCENE_H
#define RC_SCENE_H

#include <math.h>
#include <stddef.h>

#include "rc_status.h"

typedef enum {
  RC_KEY_REAL,    /* finite double within [min, max] */
  RC_KEY_INT,     /* integer within [min, max] */
  RC_KEY_CHOICE,  /* one of the '|'-separated words in `choices` */
  RC_KEY_STRING   /* any non-empty text */
} rc_key_type;

/* RC_KEY_RUNTIME: how the run is carried out, not what it computes (the
 * MPI process grid): left out of the resolved scene, so outputs and
 * checkpoints of runs that differ only there compare equal and restart
 * each other. */
enum { RC_KEY_MIN_OPEN = 1, RC_KEY_MAX_OPEN = 2, RC_KEY_RUNTIME = 4 };

typedef struct {
  const char *section;
  const char *key;
  rc_key_type type;
  const char *defval;  /* NULL: the key stays unset unless given */
  double min, max;     /* allowed range for numbers (use -INFINITY/INFINITY) */
  unsigned flags;      /* RC_KEY_MIN_OPEN / RC_KEY_MAX_OPEN: exclusive bound */
  const char *choices; /* RC_KEY_CHOICE: "bgk|trt" */
  const char *unit;    /* shown in help and the derived-quantity table */
  const char *help;
} rc_key_spec;

typedef struct rc_scene_s rc_scene_t;

rc_status rc_scene_create(rc_scene_t **out);
void rc_scene_free(rc_scene_t *s); /* NULL-safe */

/* Registers keys; the table must outlive the scene (use static tables). */
rc_status rc_scene_add_specs(rc_scene_t *s, const rc_key_spec *specs, int n);

rc_status rc_scene_read_file(rc_scene_t *s, const char *path);
/* `name` is used in messages in place of a file name. */
rc_status rc_scene_read_string(rc_scene_t *s, const char *name, const char *text);
/* "section.key=value", as given to --set; overrides the file. */
rc_status rc_scene_set(rc_scene_t *s, const char *assignment);
/* Fills defaults for present sections.  Call after reading and --set. */
rc_status rc_scene_resolve(rc_scene_t *s);

int rc_scene_has_section(const rc_scene_t *s, const char *section);
/* 1 if the user gave the key (file or --set), 0 if unset or defaulted. */
int rc_scene_is_given(const rc_scene_t *s, const char *section, const char *key);
/* 1 if the key has a value (given or defaulted). */
int rc_scene_has(const rc_scene_t *s, const char *section, const char *key);

/* Getters for resolved keys; asking for an unset key is RC_EINPUT with a
 * message saying the key is required. */
rc_status rc_scene_get_real(const rc_scene_t *s, const char *section,
                            const char *key, double *v);
rc_status rc_scene_get_int(const rc_scene_t *s, const char *section,
                           const char *key, long *v);
rc_status rc_scene_get_string(const rc_scene_t *s, const char *section,
                              const char *key, const char **v);

/* RC_EINPUT if both keys are given, naming both and their lines. */
rc_status rc_scene_exclusive(const rc_scene_t *s, const char *section,
                             const char *key_a, const char *key_b);

/* Formats "FILE:LINE: [section] key = VALUE: MESSAGE" and returns RC_EINPUT;
 * for module-level checks (e.g. a value that contradicts another). */
rc_status rc_scene_key_error(const rc_scene_t *s, const char *section,
                             const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* The resolved scene as INI text (present sections, defaults included);
 * malloc'd, the caller frees. */
char *rc_scene_resolved_ini(const rc_scene_t *s);
/* Name of the scene source (file path or the name given). */
const char *rc_scene_source(const rc_scene_t *s);

/* Visits each key with a value, in declaration order: `value` is the text,
 * `spec` the key's declaration. */
typedef void (*rc_scene_visit_fn)(const rc_key_spec *spec, const char *value,
                                  void *ud);
void rc_scene_foreach(const rc_scene_t *s, rc_scene_visit_fn fn, void *ud);

/* Prints every registered key with its default, range and help. */
void rc_scene_print_keys(const rc_scene_t *s, void *file /* FILE* */);

#endif
