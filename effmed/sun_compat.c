#include "sun_compat.h"

#include <stdio.h>
#include <stdlib.h>

#include <cvode/cvode.h>

#if SUNDIALS_VERSION_MAJOR >= 7
static void eh7(int line, const char *func, const char *file, const char *msg,
                SUNErrCode code, void *ud, SUNContext ctx) {
  (void)line;
  (void)file;
  (void)code;
  (void)ctx;
  effmed_sun_log_t *log = ud;
  snprintf(log->msg, sizeof log->msg, "%s: %s", func ? func : "sundials",
           msg ? msg : "");
}
#else
static void eh6(int code, const char *module, const char *function, char *msg,
                void *ud) {
  (void)code;
  (void)module;
  effmed_sun_log_t *log = ud;
  snprintf(log->msg, sizeof log->msg, "%s: %s", function ? function : "CVODE",
           msg ? msg : "");
}
#endif

rc_status effmed_sun_context_create(SUNContext *ctx) {
#if SUNDIALS_VERSION_MAJOR >= 7
  int rc = SUNContext_Create(SUN_COMM_NULL, ctx);
#else
  int rc = SUNContext_Create(NULL, ctx);
#endif
  if (rc != 0 || !*ctx)
    return rc_error(RC_ENOMEM, "SUNContext_Create failed (code %d)", rc);
  return RC_OK;
}

rc_status effmed_sun_errors_to(SUNContext ctx, void *cvode_mem,
                               effmed_sun_log_t *log) {
  log->msg[0] = '\0';
#if SUNDIALS_VERSION_MAJOR >= 7
  (void)cvode_mem;
  SUNContext_ClearErrHandlers(ctx);
  if (SUNContext_PushErrHandler(ctx, eh7, log) != 0)
    return rc_error(RC_EINTERNAL, "SUNContext_PushErrHandler failed");
#else
  (void)ctx;
  if (CVodeSetErrHandlerFn(cvode_mem, eh6, log) != CV_SUCCESS)
    return rc_error(RC_EINTERNAL, "CVodeSetErrHandlerFn failed");
#endif
  return RC_OK;
}

void effmed_cv_flag_name(int flag, char *buf, size_t n) {
  char *name = CVodeGetReturnFlagName(flag);
  snprintf(buf, n, "%s", name ? name : "unknown flag");
  free(name);
}
