/* Replays files through a fuzz harness without libFuzzer, so that the
 * corpora and every input that once crashed run as a quick ctest with gcc
 * (and under the CI's AddressSanitizer build):
 *   fuzz_replay_TARGET DIR_OR_FILE...
 * Every regular file of each directory (sorted, not recursive) is given to
 * LLVMFuzzerTestOneInput; a harness aborts on a violated property.  A
 * missing or empty directory is an error, so a moved corpus cannot make
 * the test pass by replaying nothing. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fuzz_util.h"

static int replay_file(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    fprintf(stderr, "replay: cannot open %s\n", path);
    return 1;
  }
  size_t cap = 4096, n = 0;
  unsigned char *buf = malloc(cap);
  for (size_t got; buf && (got = fread(buf + n, 1, cap - n, fp)) > 0;) {
    n += got;
    if (n == cap) {
      unsigned char *b = realloc(buf, cap *= 2);
      if (!b) free(buf);
      buf = b;
    }
  }
  fclose(fp);
  if (!buf) {
    fprintf(stderr, "replay: out of memory reading %s\n", path);
    return 1;
  }
  /* an exact-size copy, so that ASan sees a read past the input's end */
  unsigned char *exact = malloc(n ? n : 1);
  if (!exact) {
    free(buf);
    return 1;
  }
  memcpy(exact, buf, n);
  free(buf);
  LLVMFuzzerTestOneInput(exact, n);
  free(exact);
  return 0;
}

static int cmp(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

static int replay_dir(const char *dir, int *count) {
  DIR *d = opendir(dir);
  if (!d) {
    fprintf(stderr, "replay: cannot open directory %s\n", dir);
    return 1;
  }
  char **names = NULL;
  int n = 0, cap = 0, bad = 0;
  for (struct dirent *e; (e = readdir(d));) {
    if (e->d_name[0] == '.') continue;
    if (n == cap) {
      char **nn = realloc(names, sizeof *names * (size_t)(cap = cap ? 2 * cap : 64));
      if (!nn) {
        bad = 1;
        break;
      }
      names = nn;
    }
    size_t len = strlen(dir) + strlen(e->d_name) + 2;
    names[n] = malloc(len);
    if (!names[n]) {
      bad = 1;
      break;
    }
    snprintf(names[n++], len, "%s/%s", dir, e->d_name);
  }
  closedir(d);
  if (n) qsort(names, (size_t)n, sizeof *names, cmp);
  int files = 0;
  for (int i = 0; i < n; i++) {
    struct stat st;
    if (!bad && !stat(names[i], &st) && S_ISREG(st.st_mode)) {
      bad |= replay_file(names[i]);
      files++;
    }
    free(names[i]);
  }
  free(names);
  if (!files) {
    fprintf(stderr, "replay: no files in %s\n", dir);
    bad = 1;
  }
  *count += files;
  return bad;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s DIR_OR_FILE...\n", argv[0]);
    return 2;
  }
  int bad = 0, count = 0;
  for (int i = 1; i < argc; i++) {
    struct stat st;
    if (!stat(argv[i], &st) && S_ISDIR(st.st_mode)) {
      bad |= replay_dir(argv[i], &count);
    } else {
      bad |= replay_file(argv[i]);
      count++;
    }
  }
  /* stdout may be /dev/null by now (fuzz_begin): report on stderr */
  fprintf(stderr, "replay: %d inputs, %s\n", count, bad ? "errors" : "no property violated");
  return bad;
}
