#include "out_guard.h"

#include <stdio.h>
#include <sys/stat.h>

#include "rc_output.h"

rc_status out_guard_dir(const rc_scene_t *s, const char *outdir, const char **dir) {
  *dir = outdir;
  if (!*dir && rc_scene_has(s, "output", "dir")) RC_TRY(rc_scene_get_string(s, "output", "dir", dir));
  if (!*dir) *dir = "out";
  return RC_OK;
}

static int exists(const char *dir, const char *name, char *path, size_t n) {
  struct stat sb;
  return rc_path_join(path, n, dir, name) == RC_OK && stat(path, &sb) == 0;
}

rc_status out_guard_check(const char *dir, const char *restart, int overwrite, const char *cmd) {
  if (overwrite) return RC_OK;
  char ckpt[4200], path[4200];
  const int has_ckpt = exists(dir, "checkpoint.h5", ckpt, sizeof ckpt);
  struct stat a, b;
  /* --restart DIR/checkpoint.h5 -o DIR: the user asked to go on in place */
  if (restart && has_ckpt && !stat(restart, &a) && !stat(ckpt, &b) && a.st_dev == b.st_dev &&
      a.st_ino == b.st_ino)
    return RC_OK;
  static const char *const finished[] = {"packing.h5", "summary.json", "run.h5"};
  for (int i = 0; i < 3; i++)
    if (exists(dir, finished[i], path, sizeof path))
      return rc_error(RC_EINPUT, "%s holds the results of an earlier %s (%s): give --overwrite "
                      "to replace them, or another -o DIR", dir, i == 0 ? "pack" : "run", path);
  if (has_ckpt)
    return rc_error(RC_EINPUT, "%s holds the checkpoint of an unfinished run (%s): continue it "
                    "with `rheocap %s ... --restart %s`, or give --overwrite to start again",
                    dir, ckpt, cmd, ckpt);
  return RC_OK;
}
