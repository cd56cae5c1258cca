/* What every output carries so that it can be reproduced from itself:
 * version, commit, command line and the fully resolved scene. */
#ifndef RC_PROVENANCE_H
#define RC_PROVENANCE_H

#include <cjson/cJSON.h>

#include "rc_h5.h"
#include "rc_scene.h"

/* Adds "rheocap_version", "commit", "command" and "scene" (sections as
 * objects, numbers as numbers) to a JSON object. */
rc_status rc_provenance_json(cJSON *obj, const rc_scene_t *s,
                             const char *command_line);
/* The same as attributes of "/" (scene as INI text). */
rc_status rc_provenance_h5(rc_h5_t *h, const rc_scene_t *s,
                           const char *command_line);
/* cJSON number, or null for a non-finite value. */
cJSON *rc_json_number_or_null(cJSON *obj, const char *name, double v);

#endif
