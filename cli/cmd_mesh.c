/* Placeholder until the module behind `rheocap mesh` lands. */
#include <stdio.h>

#include "commands.h"

int cmd_mesh(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "rheocap mesh: not available in this build yet\n");
  return 1;
}
