#include "rc_output.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rc_par.h"

rc_status rc_mkdir_p(const char *dir) {
  char buf[4096];
  if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf)
    return rc_error(RC_EINPUT, "output directory name too long: %s", dir);
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buf, 0777) && errno != EEXIST)
      return rc_error(RC_EIO, "cannot create directory %s: %s", buf,
                      strerror(errno));
    *p = '/';
  }
  if (mkdir(buf, 0777) && errno != EEXIST)
    return rc_error(RC_EIO, "cannot create directory %s: %s", buf,
                    strerror(errno));
  struct stat st;
  if (stat(buf, &st) || !S_ISDIR(st.st_mode))
    return rc_error(RC_EIO, "%s exists and is not a directory", buf);
  return RC_OK;
}

rc_status rc_path_join(char *buf, size_t n, const char *dir, const char *name) {
  if (snprintf(buf, n, "%s/%s", dir, name) >= (int)n)
    return rc_error(RC_EINPUT, "path too long: %s/%s", dir, name);
  return RC_OK;
}

void rc_tmp_path(char *buf, size_t n, const char *path) {
  snprintf(buf, n, "%s.tmp%ld", path, (long)getpid());
}

rc_status rc_fsync_parent(const char *path) {
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", path);
  char *slash = strrchr(dir, '/');
  if (!slash)
    snprintf(dir, sizeof dir, ".");
  else if (slash == dir)
    dir[1] = '\0';
  else
    *slash = '\0';
  int fd = open(dir, O_RDONLY | O_DIRECTORY);
  if (fd < 0) return rc_error(RC_EIO, "cannot open directory %s: %s", dir, strerror(errno));
  /* some file systems cannot sync a directory (EINVAL): nothing to wait for */
  int bad = fsync(fd) && errno != EINVAL;
  int e = errno;
  close(fd);
  if (bad) return rc_error(RC_EIO, "cannot sync directory %s: %s", dir, strerror(e));
  return RC_OK;
}

rc_status rc_commit_tmp(const char *path) {
  char tmp[4200];
  rc_tmp_path(tmp, sizeof tmp, path);
  if (rename(tmp, path)) {
    int e = errno;
    remove(tmp);
    return rc_error(RC_EIO, "cannot rename %s to %s: %s", tmp, path,
                    strerror(e));
  }
  /* the rename itself reaches the disk only with its directory */
  return rc_fsync_parent(path);
}

rc_status rc_file_write_atomic(const char *path, const char *text) {
  if (!rc_par_is_root()) return RC_OK; /* one writer under MPI: rank 0 */
  char tmp[4200];
  rc_tmp_path(tmp, sizeof tmp, path);
  FILE *fp = fopen(tmp, "wb");
  if (!fp)
    return rc_error(RC_EIO, "cannot write %s: %s", tmp, strerror(errno));
  size_t len = strlen(text);
  /* the first failure's errno: ENOSPC or EFBIG usually shows at the flush */
  int e = 0;
  if (fwrite(text, 1, len, fp) != len) e = errno;
  if (!e && fflush(fp)) e = errno;
  if (!e && fsync(fileno(fp))) e = errno;
  if (fclose(fp) && !e) e = errno;
  if (e) {
    remove(tmp);
    return rc_error(RC_EIO, "cannot write %s: %s", path, strerror(e));
  }
  return rc_commit_tmp(path);
}

void rc_remove_stale_tmp(const char *dir) {
  if (!rc_par_is_root()) return;
  DIR *d = opendir(dir);
  if (!d) return;
  struct dirent *ent;
  while ((ent = readdir(d))) {
    const char *t = strstr(ent->d_name, ".tmp");
    if (!t || t == ent->d_name) continue;
    /* NAME.tmpPID: the last ".tmp" followed by digits only */
    for (const char *u; (u = strstr(t + 1, ".tmp"));) t = u;
    char *end;
    long pid = strtol(t + 4, &end, 10);
    if (t[4] == '\0' || *end != '\0' || pid <= 0) continue;
    if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue; /* alive, or not ours to judge */
    char path[4200];
    if (snprintf(path, sizeof path, "%s/%s", dir, ent->d_name) < (int)sizeof path) remove(path);
  }
  closedir(d);
}

rc_status rc_json_write_file(const char *path, const cJSON *root) {
  char *text = cJSON_Print(root);
  if (!text) return rc_error(RC_ENOMEM, "cannot format JSON for %s", path);
  size_t len = strlen(text);
  char *t2 = realloc(text, len + 2);
  if (!t2) {
    cJSON_free(text);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  t2[len] = '\n';
  t2[len + 1] = '\0';
  rc_status st = rc_file_write_atomic(path, t2);
  free(t2);
  return st;
}

rc_status rc_json_read_file(const char *path, cJSON **out) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return rc_error(RC_EIO, "cannot open %s: %s", path, strerror(errno));
  fseek(fp, 0, SEEK_END);
  long sz = ftell(fp);
  rewind(fp);
  char *buf = malloc((size_t)(sz > 0 ? sz : 0) + 1);
  if (!buf) {
    fclose(fp);
    return rc_error(RC_ENOMEM, "out of memory");
  }
  size_t got = fread(buf, 1, (size_t)(sz > 0 ? sz : 0), fp);
  fclose(fp);
  buf[got] = '\0';
  *out = cJSON_Parse(buf);
  free(buf);
  if (!*out) return rc_error(RC_EINPUT, "%s: not valid JSON", path);
  return RC_OK;
}
