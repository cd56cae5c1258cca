/* Placeholder until the module behind `rheocap predict` lands. */
#include <stdio.h>

#include "commands.h"

int cmd_predict(int argc, char **argv) {
  (void)argc;
  (void)argv;
  fprintf(stderr, "rheocap predict: not available in this build yet\n");
  return 1;
}
