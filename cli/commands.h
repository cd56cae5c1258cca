/* Sub-commands of the rheocap executable.  Each returns the process exit
 * status (0 ok, 2 bad input, 3 numerical instability, 1 other). */
#ifndef CLI_COMMANDS_H
#define CLI_COMMANDS_H

#include "rc_status.h"

int cmd_run(int argc, char **argv);
int cmd_mesh(int argc, char **argv);
int cmd_predict(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_bench(int argc, char **argv);
int cmd_pack(int argc, char **argv);

/* Prints "rheocap: MESSAGE" for a failed status and returns its exit code. */
int cli_fail(rc_status s);

#endif
