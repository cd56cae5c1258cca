/* What every output carries so that it can be reproduced from itself:
 * version, the build identity (commit, dirty flag and diff hash, compiler,
 * flags, library versions), command line and the fully resolved scene. */
#ifndef RC_PROVENANCE_H
#define RC_PROVENANCE_H

#include <stdio.h>

#include <cjson/cJSON.h>

#include "rc_h5.h"
#include "rc_scene.h"

/* Adds "rheocap_version", "commit" (12 hex digits of HEAD, "-dirty" when
 * the tree differed from it), "build" (rc_build_json), "command" and
 * "scene" (sections as objects, numbers as numbers) to a JSON object. */
rc_status rc_provenance_json(cJSON *obj, const rc_scene_t *s,
                             const char *command_line);
/* The same as attributes of "/" (scene as INI text, build as JSON text in
 * "build" and its main fields as build_* attributes). */
rc_status rc_provenance_h5(rc_h5_t *h, const rc_scene_t *s,
                           const char *command_line);
/* cJSON number, or null for a non-finite value. */
cJSON *rc_json_number_or_null(cJSON *obj, const char *name, double v);

/* The exact identity of this binary, a new object (NULL: out of memory):
 * version, commit (full SHA), describe, dirty, diff_sha256 (null when
 * clean), compiler, build_type, c_flags, compile_options, source_options,
 * link_options, openmp, cmake, libraries {SUNDIALS, GSL, HDF5} (the
 * versions running; "(headers X)" added where the headers it was compiled
 * against differ). */
cJSON *rc_build_json(void);
/* 1 when the binary was built from a tree with changes against its commit. */
int rc_build_dirty(void);
/* `rheocap --version`: one "key: value" line per field of rc_build_json. */
void rc_build_print(FILE *fp);

#endif
