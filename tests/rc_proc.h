/* Helpers for the fault tests that drive the rheocap executable (env
 * RHEOCAP) as a child process: start it with its output in a file and an
 * optional file-size limit, wait for it, kill it, look at what it left. */
#ifndef RC_PROC_H
#define RC_PROC_H

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Starts `$RHEOCAP ARGV...` (argv NULL-terminated, without the program)
 * with stdout into `log` and stderr into `log`.err (rc_proc_errors).  fsize > 0 limits the size of every
 * file it writes (RLIMIT_FSIZE, with SIGXFSZ ignored so that a write past
 * the limit fails with EFBIG as on a full disk).  Returns the pid, -1 on
 * failure. */
static inline pid_t rc_proc_start(const char *const *argv, const char *log, long fsize) {
  const char *exe = getenv("RHEOCAP");
  if (!exe) return -1;
  int n = 0;
  while (argv[n]) n++;
  char **av = calloc((size_t)n + 2, sizeof *av);
  if (!av) return -1;
  av[0] = (char *)exe;
  for (int i = 0; i < n; i++) av[i + 1] = (char *)argv[i];
  fflush(stdout);
  pid_t pid = fork();
  if (pid == 0) {
    char err[4200];
    snprintf(err, sizeof err, "%s.err", log);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int fe = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0 && fe >= 0) {
      dup2(fd, 1);
      dup2(fe, 2);
      close(fd);
      close(fe);
    }
    if (fsize > 0) {
      signal(SIGXFSZ, SIG_IGN); /* an ignored disposition survives exec */
      struct rlimit rl = {(rlim_t)fsize, (rlim_t)fsize};
      setrlimit(RLIMIT_FSIZE, &rl);
    }
    execv(exe, av);
    _exit(127);
  }
  free(av);
  return pid;
}

/* Waits for the child: its exit status, or -(signal) if a signal ended it. */
static inline int rc_proc_wait(pid_t pid) {
  int st;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) return -1000;
  return WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? -WTERMSIG(st) : -1000;
}

/* Runs to the end: rc_proc_start + rc_proc_wait. */
static inline int rc_proc_run(const char *const *argv, const char *log, long fsize) {
  pid_t pid = rc_proc_start(argv, log, fsize);
  return pid < 0 ? -1000 : rc_proc_wait(pid);
}

static inline double rc_proc_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* 1 if DIR has an entry whose name starts with `prefix`. */
static inline int rc_proc_has_prefix(const char *dir, const char *prefix) {
  DIR *d = opendir(dir);
  if (!d) return 0;
  struct dirent *e;
  int found = 0;
  while (!found && (e = readdir(d))) found = !strncmp(e->d_name, prefix, strlen(prefix));
  closedir(d);
  return found;
}

/* A whole file, malloc'd and NUL-terminated (NULL if unreadable). */
static inline char *rc_proc_slurp(const char *path, size_t *n) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  fseek(fp, 0, SEEK_END);
  long sz = ftell(fp);
  rewind(fp);
  char *buf = malloc((size_t)(sz > 0 ? sz : 0) + 1);
  size_t got = buf ? fread(buf, 1, (size_t)(sz > 0 ? sz : 0), fp) : 0;
  fclose(fp);
  if (buf) buf[got] = '\0';
  if (n) *n = got;
  return buf;
}

/* What the last child started with `log` wrote to stderr, malloc'd
 * (never NULL). */
static inline char *rc_proc_errors(const char *log) {
  char err[4200];
  snprintf(err, sizeof err, "%s.err", log);
  char *t = rc_proc_slurp(err, NULL);
  return t ? t : strdup("");
}

static inline int rc_proc_exists(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0;
}

static inline int rc_proc_lines(const char *s) {
  int n = 0;
  for (; s && *s; s++) n += *s == '\n';
  return n;
}

/* 1 if both files exist and are byte for byte the same. */
static inline int rc_proc_same_bytes(const char *a, const char *b) {
  size_t na, nb;
  char *x = rc_proc_slurp(a, &na), *y = rc_proc_slurp(b, &nb);
  int same = x && y && na == nb && !memcmp(x, y, na);
  free(x);
  free(y);
  return same;
}

#endif
