// fdlibm's reduction by pi/2 (e_rem_pio2.c, three-part Cody-Waite) and its
// sine, cosine and arctangent kernels (k_sin.c, k_cos.c, s_atan.c), in plain
// double arithmetic. Arguments beyond 2^28 radians lose accuracy in the
// reduction but stay deterministic.
#include "ooze/portable_math.hpp"

#include <cmath>

namespace ooze {

namespace {

constexpr double kTwoOverPi = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;   // the first 33 bits of pi/2
constexpr double kPio2_2 = 6.07710050630396597660e-11;   // the next 33 bits
constexpr double kPio2_3 = 2.02226624871116645580e-21;   // the next 33 bits
constexpr double kPio2_3t = 8.47842766036889956997e-32;  // pi/2 - (the three above)

// x = k pi/2 + r with |r| <= pi/4 (for |x| < 2^28); returns k mod 4.
int reduce(double x, double* r) {
  const double k = std::floor(x * kTwoOverPi + 0.5);
  *r = ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3 - k * kPio2_3t;
  const double quadrant = k - 4.0 * std::floor(k * 0.25);
  return static_cast<int>(quadrant);
}

// sin(r) on [-pi/4, pi/4] (k_sin.c).
double kernel_sin(double r) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = r * r;
  return r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
}

// cos(r) on [-pi/4, pi/4] (k_cos.c).
double kernel_cos(double r) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = r * r;
  return 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
}

// atan(x) for x >= 0 (s_atan.c): reduced to |t| < 7/16 about the nearest of
// atan(1/2), atan(1), atan(3/2) and pi/2, then an odd polynomial.
double atan_nonnegative(double x) {
  static const double kHi[] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                               9.82793723247329054082e-01, 1.57079632679489655800e+00};
  static const double kLo[] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                               1.39033110312309984516e-17, 6.12323399573676603587e-17};
  static const double kT[] = {
      3.33333333333329318027e-01,  -1.99999999998764832476e-01, 1.42857142725034663711e-01,
      -1.11111104054623557880e-01, 9.09088713343650656196e-02,  -7.69187620504482999495e-02,
      6.66107313738753120669e-02,  -5.83357013379057348645e-02, 4.97687799461593236017e-02,
      -3.65315727442169155270e-02, 1.62858201153657823623e-02};
  int id = -1;
  if (x >= 0.4375) {
    if (x < 0.6875) {
      id = 0;
      x = (2.0 * x - 1.0) / (2.0 + x);
    } else if (x < 1.1875) {
      id = 1;
      x = (x - 1.0) / (x + 1.0);
    } else if (x < 2.4375) {
      id = 2;
      x = (x - 1.5) / (1.0 + 1.5 * x);
    } else {
      id = 3;
      x = -1.0 / x;
    }
  }
  const double z = x * x, w = z * z;
  const double s1 =
      z * (kT[0] + w * (kT[2] + w * (kT[4] + w * (kT[6] + w * (kT[8] + w * kT[10])))));
  const double s2 = w * (kT[1] + w * (kT[3] + w * (kT[5] + w * (kT[7] + w * kT[9]))));
  if (id < 0) return x - x * (s1 + s2);
  return kHi[id] - ((x * (s1 + s2) - kLo[id]) - x);
}

}  // namespace

double portable_sin(double x) {
  if (!std::isfinite(x)) return x - x;  // NaN
  double r = 0;
  switch (reduce(x, &r)) {
    case 0:
      return kernel_sin(r);
    case 1:
      return kernel_cos(r);
    case 2:
      return -kernel_sin(r);
    default:
      return -kernel_cos(r);
  }
}

double portable_cos(double x) {
  if (!std::isfinite(x)) return x - x;
  double r = 0;
  switch (reduce(x, &r)) {
    case 0:
      return kernel_cos(r);
    case 1:
      return -kernel_sin(r);
    case 2:
      return -kernel_cos(r);
    default:
      return kernel_sin(r);
  }
}

// The quadrant by the signs (e_atan2.c), the angle from atan(|y / x|).
double portable_atan2(double y, double x) {
  constexpr double kPi = 3.1415926535897931160e+00, kPiLo = 1.2246467991473531772e-16;
  constexpr double kHalfPi = 1.5707963267948965580e+00;
  if (std::isnan(x) || std::isnan(y)) return x + y;
  if (y == 0) {
    if (std::signbit(x)) return std::signbit(y) ? -kPi : kPi;
    return y;  // +-0
  }
  if (x == 0) return y > 0 ? kHalfPi : -kHalfPi;
  if (std::isinf(x) || std::isinf(y)) {
    const double a = std::isinf(x)
                         ? (std::isinf(y) ? (x > 0 ? 0.25 * kPi : 0.75 * kPi) : (x > 0 ? 0.0 : kPi))
                         : kHalfPi;
    return y > 0 ? a : -a;
  }
  const double t = atan_nonnegative(std::fabs(y / x));
  if (x > 0) return y > 0 ? t : -t;
  const double a = kPi - (t - kPiLo);
  return y > 0 ? a : -a;
}

}  // namespace ooze

extern "C" {
float ooze_box2d_sinf(float x) {
  return ooze::portable_sin(x);
}
float ooze_box2d_cosf(float x) {
  return ooze::portable_cos(x);
}
float ooze_box2d_atan2f(float y, float x) {
  return ooze::portable_atan2(y, x);
}
}
