/* Fuzz target "fit": the CSV files `rheocap fit KIND DATA.csv` reads, and
 * the fits themselves, through the command (cli/cmd_fit.c: options,
 * rc_csv_read, column selection, jam_etable_read for contact, the GSL fit,
 * the JSON).
 *
 * Input: byte 0 picks the kind (hb, yield, contact, powerlaw, collapse);
 * then the data file up to the first NUL, the dE table (--table, read by
 * every contact fit) up to the second NUL, then up to 8 NUL-separated
 * extra arguments (--window A:B, --columns ..., --where, --group, ...).
 * Arguments that name an output or a table file (-o, --output, --table,
 * --group-table) are dropped: the harness must not write wherever the
 * fuzzer says.  stdout (the JSON) goes to /dev/null.
 *
 * Data files and tables of more than MAX_LINES lines are skipped (below).
 *
 * Properties: the exit status is 0, 2 (bad input, RC_EINPUT) or 1 only for
 * a fit that failed (RC_ESOLVER), and a failure leaves one line in
 * rc_last_error(). */
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "fuzz_util.h"

/* Inputs whose data file or dE table has more lines are not run.  The
 * fits cost rows x starts (collapse: x the splits between distinct phi),
 * and with 100-row inputs the harness made 100 executions a second, too
 * few for 10^6; the CSV reader's growth past 64 rows is fuzzed by the
 * eta_in target, which shares rc_csv. */
enum { MAX_OPTS = 8, MAX_LINES = 48 };

static int too_long(const char *text) {
  int n = 0;
  for (const char *p = text; (p = strchr(p, '\n')); p++)
    if (++n > MAX_LINES) return 1;
  return 0;
}

static int writes_a_file(const char *arg) {
  /* every option of cmd_fit that names a file to write (or, --table, one
   * the harness gives itself): a new one must be added here */
  static const char *const named[] = {"-o", "--output", "--table", "--group-table"};
  size_t len = strcspn(arg, "=");
  for (size_t i = 0; i < sizeof named / sizeof named[0]; i++)
    if (len == strlen(named[i]) && !strncmp(arg, named[i], len)) return 1;
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const char *const kinds[] = {"hb", "yield", "contact", "powerlaw", "collapse"};
  if (size < 1) return 0;
  fuzz_begin();
  const char *kind = kinds[data[0] % 5];
  char *parts[2 + MAX_OPTS];
  const int n = fuzz_split(data + 1, size - 1, parts, 2 + MAX_OPTS, NULL);
  if (too_long(parts[0]) || (n > 1 && too_long(parts[1]))) {
    fuzz_parts_free(parts, n);
    return 0;
  }
  const char *csv = fuzz_file(0, parts[0], strlen(parts[0]));
  const char *table = fuzz_file(1, n > 1 ? parts[1] : "", n > 1 ? strlen(parts[1]) : 0);
  char *argv[6 + MAX_OPTS + 1];
  int argc = 0;
  argv[argc++] = "fit";
  argv[argc++] = (char *)kind;
  argv[argc++] = (char *)csv;
  if (!strcmp(kind, "contact")) {
    argv[argc++] = "--table";
    argv[argc++] = (char *)table;
  }
  for (int i = 2; i < n; i++)
    if (!writes_a_file(parts[i])) argv[argc++] = parts[i];
  argv[argc] = NULL;
  fuzz_cli_allowed = 1u << RC_EINPUT | 1u << RC_ESOLVER;
  const int rc = cmd_fit(argc, argv);
  if (rc != 0 && rc != 1 && rc != 2) fuzz_fail("rheocap fit %s: exit status %d", kind, rc);
  fuzz_parts_free(parts, n);
  return 0;
}
