/* Whether two resolved scenes (rc_scene_resolved_ini text) describe the
 * same system: a restart must continue the scene its checkpoint was
 * written by, though it may ask for more steps or other outputs. */
#ifndef RC_SCENE_DIFF_H
#define RC_SCENE_DIFF_H

#include <stddef.h>

/* 0 if every key of every section not in `skip` (NULL-terminated section
 * names) has the same value in both, numbers compared as numbers (0.8 and
 * 0.80 agree); else 1 and `what` says the first difference, as
 * "[section] key = A (was B)" with A from `now` and B from `was`. */
int rc_scene_ini_differ(const char *was, const char *now, const char *const *skip, char *what,
                        size_t n);

#endif
