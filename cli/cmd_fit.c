/* Placeholder until the module behind `rheocap fit` lands. */
#include <stdio.h>

#include "commands.h"

int cmd_fit(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "rheocap fit: not available in this build yet\n");
  return 1;
}
