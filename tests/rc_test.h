/* A minimal test harness: CHECK macros print file:line on failure and the
 * program ends with the line "N passed, N failed". */
#ifndef RC_TEST_H
#define RC_TEST_H

#include <math.h>
#include <stdio.h>

static int rc_test_passed, rc_test_failed;

#define CHECK(cond, ...)                                        \
  do {                                                          \
    if (cond) {                                                 \
      rc_test_passed++;                                         \
    } else {                                                    \
      rc_test_failed++;                                         \
      printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);    \
      printf(__VA_ARGS__);                                      \
      printf("\n");                                             \
    }                                                           \
  } while (0)

/* |a - b| <= rtol |b| (b is the reference). */
#define CHECK_REL(a, b, rtol, what)                                           \
  do {                                                                        \
    double a_ = (a), b_ = (b), e_ = fabs(a_ - b_) / fabs(b_);                 \
    CHECK(e_ <= (rtol), "%s: got %.15g, expected %.15g, rel err %.3g > %.3g", \
          what, a_, b_, e_, (double)(rtol));                                  \
  } while (0)

#define CHECK_ABS(a, b, atol, what)                                           \
  do {                                                                        \
    double a_ = (a), b_ = (b), e_ = fabs(a_ - b_);                            \
    CHECK(e_ <= (atol), "%s: got %.15g, expected %.15g, abs err %.3g > %.3g", \
          what, a_, b_, e_, (double)(atol));                                  \
  } while (0)

#define RC_TEST_END()                                             \
  do {                                                            \
    printf("%d passed, %d failed\n", rc_test_passed, rc_test_failed); \
    return rc_test_failed ? 1 : 0;                                \
  } while (0)

#endif
