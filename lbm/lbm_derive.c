/* Derived quantities and run length of a fluid scene (see lbm_derive.h). */
#include "lbm_derive.h"

#include <math.h>
#include <string.h>

/* The most steps a run may have: the range of [run] steps (lbm's run_specs
 * in cli/run_specs.c).  A strain is turned into steps in double precision
 * and checked against it before the conversion to long, which is undefined
 * behaviour beyond LONG_MAX (a strain of 1 at a shear rate of 1e-300). */
#define STEPS_MAX 1e12

rc_status lbm_derive(const rc_scene_t *s, const lbm_params_t *p, double rate,
                     lbm_derived_t *d) {
  memset(d, 0, sizeof *d);
  d->eta0 = (p->tau - 0.5) / 3.0;
  d->shear_rate = rate;
  d->wall_u = p->walls ? p->wall_velocity : 0;
  /* centre speed of the Poiseuille profile the body force would drive */
  d->u_pois = p->walls ? p->force[0] * (double)p->nz * p->nz / (8 * d->eta0) : 0;
  d->u_max = fmax(fabs(d->wall_u), fabs(d->u_pois));
  d->re = d->u_max * p->nz / d->eta0;
  d->mach = d->u_max * sqrt(3.0);
  if (d->u_max > p->max_velocity)
    return rc_error(RC_EINPUT,
                    "%s: the driving gives a speed %.3g above the limit %g "
                    "(Mach %.3g); lower [walls] velocity/shear_rate or "
                    "[fluid] body_force_x",
                    rc_scene_source(s), d->u_max, p->max_velocity, d->mach);
  if (!rc_scene_has_section(s, "run"))
    return rc_error(RC_EINPUT, "%s: no [run] section; give [run] steps or strain",
                    rc_scene_source(s));
  RC_TRY(rc_scene_exclusive(s, "run", "steps", "strain"));
  if (rc_scene_has(s, "run", "steps")) {
    RC_TRY(rc_scene_get_int(s, "run", "steps", &d->steps));
  } else if (rc_scene_has(s, "run", "strain")) {
    double strain;
    RC_TRY(rc_scene_get_real(s, "run", "strain", &strain));
    if (rate == 0)
      return rc_scene_key_error(s, "run", "strain",
                                "needs a sheared scene ([walls] with a non-zero "
                                "velocity or shear_rate); give steps instead");
    const double n = ceil(strain / fabs(rate));
    if (!(n <= STEPS_MAX))
      return rc_scene_key_error(s, "run", "strain",
                                "at the shear rate %g gives %.3g steps; allowed: at "
                                "most %g steps (strain <= %g)",
                                rate, n, STEPS_MAX, STEPS_MAX * fabs(rate));
    d->steps = (long)n;
  } else {
    return rc_error(RC_EINPUT, "%s: [run] needs steps or strain", rc_scene_source(s));
  }
  double ts;
  RC_TRY(rc_scene_get_real(s, "run", "transient_strain", &ts));
  if (ts > 0 && rate == 0)
    return rc_scene_key_error(s, "run", "transient_strain",
                              "needs a sheared scene; without shear the second "
                              "half of the run is averaged");
  /* compared in double first: the transient of a tiny rate may not fit a long */
  const double tr = rate != 0 ? ceil(ts / fabs(rate)) : (double)(d->steps / 2);
  if (!(tr < (double)d->steps))
    return rc_scene_key_error(s, "run", "transient_strain",
                              "leaves nothing to average (%.0f of %ld steps)",
                              tr, d->steps);
  d->transient = (long)tr;
  d->every = 0;
  if (rc_scene_has_section(s, "output")) RC_TRY(rc_scene_get_int(s, "output", "every", &d->every));
  if (d->every <= 0) d->every = d->steps / 200 > 1 ? d->steps / 200 : 1;
  return RC_OK;
}
