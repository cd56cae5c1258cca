/* The one place that knows SUNDIALS 6.x from 7.x (ecosystem.md §1.3):
 * context creation and the error handler, which 7.x moved from the CVODE
 * memory to the context.  Branches only on SUNDIALS_VERSION_MAJOR. */
#ifndef EFFMED_SUN_COMPAT_H
#define EFFMED_SUN_COMPAT_H

#include <stddef.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>

#if SUNDIALS_VERSION_MAJOR < 6
#error "SUNDIALS >= 6.0 required (SUNContext API)"
#endif

#include "rc_status.h"

/* Where SUNDIALS error messages go instead of stderr: the last one is kept
 * so that a failed CVode call can be reported in one line. */
typedef struct {
  char msg[512];
} effmed_sun_log_t;

rc_status effmed_sun_context_create(SUNContext *ctx);
/* Routes the error messages of `cvode_mem` (6.x) or of `ctx` (7.x) into
 * `log`, replacing the default handler that prints to stderr. */
rc_status effmed_sun_errors_to(SUNContext ctx, void *cvode_mem,
                               effmed_sun_log_t *log);
/* CVODE's name of a return flag ("CV_TOO_MUCH_WORK") copied into buf;
 * CVodeGetReturnFlagName returns malloc'd memory in both versions. */
void effmed_cv_flag_name(int flag, char *buf, size_t n);

#endif
