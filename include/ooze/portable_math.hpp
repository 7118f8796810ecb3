// Sine, cosine and arctangent that give the same bits on every platform.
//
// The C libraries differ in the last bit of sinf, cosf and atan2f (glibc,
// and its FMA variant chosen at run time on CPUs that have FMA, against
// emscripten's musl), and a rigid body's rotation goes through them every
// substep, so a scene with bodies would drift apart bit by bit between
// machines and between the desktop and the browser build. These are computed
// in double precision with IEEE additions and multiplications only (the build
// never fuses them, CMakeLists.txt), after fdlibm's algorithms: a float
// result is within one unit in the last place of the true value.
// Box2D is built with its sinf, cosf and atan2f mapped to these
// (docs/MODEL.md section 11).
#pragma once

namespace ooze {

double portable_sin(double x);
double portable_cos(double x);
double portable_atan2(double y, double x);

inline float portable_sin(float x) {
  return static_cast<float>(portable_sin(static_cast<double>(x)));
}
inline float portable_cos(float x) {
  return static_cast<float>(portable_cos(static_cast<double>(x)));
}
inline float portable_atan2(float y, float x) {
  return static_cast<float>(portable_atan2(static_cast<double>(y), static_cast<double>(x)));
}

}  // namespace ooze

// The names Box2D's sources are compiled with in place of sinf, cosf and
// atan2f (CMakeLists.txt, web/CMakeLists.txt).
extern "C" {
float ooze_box2d_sinf(float x);
float ooze_box2d_cosf(float x);
float ooze_box2d_atan2f(float y, float x);
}
