/* Value lists for the command line: either a comma list "0.1,0.2,0.45" or a
 * range "a:b:n" of n points from a to b inclusive, spaced logarithmically
 * (RC_RANGE_LOG, for capillary numbers) or linearly (RC_RANGE_LIN, for
 * volume fractions).  This is the ARCHITECTURE.md contract for --ca/--phi. */
#ifndef RC_RANGE_H
#define RC_RANGE_H

#include "rc_status.h"

typedef enum { RC_RANGE_LIN = 0, RC_RANGE_LOG = 1 } rc_range_spacing;

/* Parses `spec` into a malloc'd array `*vals` of `*n` finite values.  `what`
 * names the option in messages ("--ca").  A log range needs a, b > 0.
 * RC_EINPUT with a message saying what is allowed on bad input. */
rc_status rc_range_parse(const char *spec, rc_range_spacing spacing,
                         const char *what, double **vals, int *n);

#endif
