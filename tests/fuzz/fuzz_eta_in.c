/* Fuzz target "eta_in": the single-cell intrinsic-viscosity table that
 * `rheocap predict --table FILE` reads (effmed_table_read over rc_csv).
 *
 * Input: the file's bytes.  Properties: a refusal is RC_EINPUT with one
 * line; an accepted table has at least two points per chi block, and
 * eta_in and its log-log slope are finite, and eta_in > 0, at every Ca and
 * chi probed (inside, at and beyond both ends: the continuation), since
 * the ODE right-hand side takes them as they come. */
#include <math.h>
#include <stdio.h>

#include "effmed.h"
#include "fuzz_util.h"

static void probe(const effmed_table_t *t, double ca, double chi) {
  if (!isfinite(ca) || !(ca > 0) || !isfinite(chi)) return;
  double eta, slope;
  rc_status st = effmed_table_eval(t, ca, chi, &eta, &slope);
  if (st != RC_OK) fuzz_fail("eval(ca %g, chi %g) of an accepted table: %s", ca, chi, rc_last_error());
  if (!isfinite(eta) || !(eta > 0) || !isfinite(slope))
    fuzz_fail("accepted table gives eta_in(ca %g, chi %g) = %g, slope %g", ca, chi, eta, slope);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fuzz_begin();
  const char *path = fuzz_file(0, data, size);
  effmed_table_t *t = NULL;
  rc_status st = effmed_table_read(path, &t);
  fuzz_check_status("effmed_table_read", st, 1u << RC_EINPUT);
  if (st != RC_OK) return 0;
  effmed_table_info_t info;
  if (effmed_table_info(t, &info) != RC_OK) fuzz_fail("info: %s", rc_last_error());
  if (info.npoints < 2 * info.nblocks || info.nblocks < 1 || !(info.chi_min <= info.chi_max))
    fuzz_fail("accepted %d points in %d blocks, chi %g..%g", info.npoints, info.nblocks,
              info.chi_min, info.chi_max);
  const double cas[] = {info.ca_min * 0.5, info.ca_min, sqrt(info.ca_min) * sqrt(info.ca_max),
                        info.ca_max, info.ca_max * 2, 1e-300, 1.0, 1e300};
  const double chis[] = {0, info.chi_min, 0.5 * (info.chi_min + info.chi_max), info.chi_max,
                         info.chi_max * 2 + 1};
  for (size_t i = 0; i < sizeof cas / sizeof cas[0]; i++)
    for (size_t j = 0; j < sizeof chis / sizeof chis[0]; j++) probe(t, cas[i], chis[j]);
  effmed_table_free(t);
  return 0;
}
