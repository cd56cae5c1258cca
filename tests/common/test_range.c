/* rc_range: comma lists and a:b:n (log for Ca, linear for phi). */
#include <stdlib.h>
#include <string.h>

#include "rc_range.h"
#include "rc_test.h"

int main(void) {
  double *v;
  int n;
  CHECK(rc_range_parse("1e-3:10:5", RC_RANGE_LOG, "--ca", &v, &n) == RC_OK && n == 5,
        "log range");
  if (v) {
    CHECK(v[0] == 1e-3 && v[4] == 10, "exact ends");
    CHECK_REL(v[1], 1e-2, 1e-14, "log spacing");
    CHECK_REL(v[3], 1.0, 1e-14, "log spacing");
    free(v);
  }
  CHECK(rc_range_parse("0:0.9:91", RC_RANGE_LIN, "--phi", &v, &n) == RC_OK && n == 91,
        "linear range");
  if (v) {
    CHECK_ABS(v[45], 0.45, 1e-15, "linear spacing");
    CHECK(v[90] == 0.9, "exact end");
    free(v);
  }
  CHECK(rc_range_parse("0.1,0.2,0.45", RC_RANGE_LIN, "--phi", &v, &n) == RC_OK && n == 3 &&
            v[2] == 0.45,
        "comma list");
  free(v);
  CHECK(rc_range_parse("0.5:0.5:1", RC_RANGE_LIN, "--phi", &v, &n) == RC_OK && n == 1,
        "one point");
  free(v);
  const char *bad[] = {"", "1:2", "1:2:3:4", "1:2:0", "1:2:2.5", "a,b", "0.1,,0.2",
                       "1:2:1", "inf", "0.1,nan"};
  for (int i = 0; i < 10; i++) {
    CHECK(rc_range_parse(bad[i], RC_RANGE_LIN, "--phi", &v, &n) == RC_EINPUT,
          "'%s' rejected", bad[i]);
    CHECK(strstr(rc_last_error(), "--phi") != NULL, "message names the option: %s",
          rc_last_error());
  }
  CHECK(rc_range_parse("0:1:3", RC_RANGE_LOG, "--ca", &v, &n) == RC_EINPUT &&
            strstr(rc_last_error(), "a > 0"),
        "log range needs a > 0: %s", rc_last_error());
  RC_TEST_END();
}
