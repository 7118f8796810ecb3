// The portable sine, cosine and arctangent (include/ooze/portable_math.hpp):
// within one unit in the last place of the true value, which the C library's
// double-precision functions give to far better than a float's unit.
#include "ooze/portable_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

// |got - exact| in units of the last place of the float nearest to exact.
double ulps(float got, double exact) {
  const float nearest = static_cast<float>(exact);
  const float unit = std::nextafter(std::fabs(nearest), std::numeric_limits<float>::infinity()) -
                     std::fabs(nearest);
  return std::fabs(static_cast<double>(got) - exact) / unit;
}

TEST(PortableMath, SineAndCosineAreWithinOneUnitInTheLastPlace) {
  double worst_sin = 0, worst_cos = 0;
  // Angles a body reaches after turning many times, not only [-pi, pi].
  for (int i = 0; i <= 400000; ++i) {
    const float x = -200.0f + 400.0f * static_cast<float>(i) / 400000.0f;
    worst_sin = std::max(worst_sin, ulps(ooze::portable_sin(x), std::sin(static_cast<double>(x))));
    worst_cos = std::max(worst_cos, ulps(ooze::portable_cos(x), std::cos(static_cast<double>(x))));
  }
  EXPECT_LE(worst_sin, 1.0);
  EXPECT_LE(worst_cos, 1.0);
}

TEST(PortableMath, ArctangentIsWithinOneUnitInTheLastPlaceInEveryQuadrant) {
  double worst = 0;
  for (int i = 0; i < 720; ++i)
    for (const float r : {1e-3f, 0.7f, 3.0f, 250.0f}) {
      const double a = i * (M_PI / 360.0);
      const float y = r * static_cast<float>(std::sin(a)), x = r * static_cast<float>(std::cos(a));
      worst = std::max(worst, ulps(ooze::portable_atan2(y, x),
                                   std::atan2(static_cast<double>(y), static_cast<double>(x))));
    }
  EXPECT_LE(worst, 1.0);
}

TEST(PortableMath, SpecialValuesFollowTheCLibrary) {
  EXPECT_EQ(ooze::portable_sin(0.0f), 0.0f);
  EXPECT_EQ(ooze::portable_cos(0.0f), 1.0f);
  EXPECT_TRUE(std::isnan(ooze::portable_sin(std::numeric_limits<float>::infinity())));
  EXPECT_TRUE(std::isnan(ooze::portable_cos(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(ooze::portable_atan2(0.0f, 1.0f), 0.0f);
  EXPECT_FLOAT_EQ(ooze::portable_atan2(0.0f, -1.0f), static_cast<float>(M_PI));
  EXPECT_FLOAT_EQ(ooze::portable_atan2(1.0f, 0.0f), static_cast<float>(M_PI / 2));
  EXPECT_FLOAT_EQ(ooze::portable_atan2(-1.0f, 0.0f), static_cast<float>(-M_PI / 2));
  EXPECT_FLOAT_EQ(ooze::portable_atan2(-1.0f, -1.0f), static_cast<float>(-3 * M_PI / 4));
  EXPECT_TRUE(std::isnan(ooze::portable_atan2(std::numeric_limits<float>::quiet_NaN(), 1.0f)));
}

}  // namespace
