// A two-component float vector: the only geometry type the public API needs.
#pragma once

#include <cmath>

#include "ooze/portable_math.hpp"

namespace ooze {

struct Vec2 {
  float x = 0.0f;
  float y = 0.0f;
};

inline Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
inline Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
inline Vec2 operator-(Vec2 a) {
  return {-a.x, -a.y};
}
inline Vec2 operator*(Vec2 a, float s) {
  return {a.x * s, a.y * s};
}
inline Vec2 operator*(float s, Vec2 a) {
  return {a.x * s, a.y * s};
}
inline Vec2& operator+=(Vec2& a, Vec2 b) {
  a.x += b.x;
  a.y += b.y;
  return a;
}
inline Vec2& operator-=(Vec2& a, Vec2 b) {
  a.x -= b.x;
  a.y -= b.y;
  return a;
}
inline float dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
inline float cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
inline float length(Vec2 a) {
  return std::sqrt(dot(a, a));
}
inline Vec2 rotate(Vec2 a, float angle) {
  const float c = portable_cos(angle), s = portable_sin(angle);  // the same bits everywhere
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}
inline Vec2 normalized(Vec2 a) {
  const float len = length(a);
  return len > 0.0f ? a * (1.0f / len) : Vec2{0.0f, 0.0f};
}

}  // namespace ooze
