/* The run length and derived quantities of a fluid scene, checked before
 * anything is built: eta0, the driving speed against the Mach limit, the
 * steps from [run] steps or strain, the transient and the sampling
 * interval.  Shared by the driver (lbm_run.c) and the scene fuzz harness,
 * so that both validate a scene the same way. */
#ifndef LBM_DERIVE_H
#define LBM_DERIVE_H

#include "lbm.h"
#include "rc_scene.h"

typedef struct {
  double eta0, shear_rate, wall_u, u_pois, u_max, re, mach;
  long steps, transient, every;
  long steps_run; /* in this invocation (less than steps after a restart) */
} lbm_derived_t;

/* p and rate as lbm_params_from_scene gave them.  RC_EINPUT naming the key
 * for a scene that cannot run (speed above the limit, no [run], a strain
 * without shear, more steps than [run] steps allows, no averaging left). */
rc_status lbm_derive(const rc_scene_t *s, const lbm_params_t *p, double rate,
                     lbm_derived_t *d);

#endif
