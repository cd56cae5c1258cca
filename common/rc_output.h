/* Files written whole or not at all: everything goes to a temporary name
 * beside the target and is renamed into place once complete. */
#ifndef RC_OUTPUT_H
#define RC_OUTPUT_H

#include <cjson/cJSON.h>

#include "rc_status.h"

/* Creates `dir` and its parents (like mkdir -p). */
rc_status rc_mkdir_p(const char *dir);
/* "DIR/NAME" into buf; RC_EINPUT if it does not fit. */
rc_status rc_path_join(char *buf, size_t n, const char *dir, const char *name);
/* The temporary name used while `path` is being written. */
void rc_tmp_path(char *buf, size_t n, const char *path);
/* Renames the temporary file of `path` into place and syncs the
 * directory, so that after a crash `path` is the old file or the new one,
 * whole.  The caller has synced the temporary file's contents. */
rc_status rc_commit_tmp(const char *path);
/* fsync of the directory that holds `path`. */
rc_status rc_fsync_parent(const char *path);
/* Removes DIR's temporary files (NAME.tmpPID) whose writer is no longer
 * running: what a killed run left behind.  Never a final name. */
void rc_remove_stale_tmp(const char *dir);

/* Written to the temporary name, synced, then renamed into place; a write
 * failure (no space, file too large) removes the temporary file and names
 * `path` and the reason. */
rc_status rc_file_write_atomic(const char *path, const char *text);
/* Pretty-printed JSON, written atomically. */
rc_status rc_json_write_file(const char *path, const cJSON *root);
rc_status rc_json_read_file(const char *path, cJSON **out);

#endif
