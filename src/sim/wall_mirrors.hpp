// The reflections of the domain's walls that can bring a neighbour's mirror
// image within h of a particle (docs/MODEL.md section 7, mirror walls): shared
// by the scalar image loops (wall_boundary.cpp) and the eight-lane ones
// (wall_images.cpp).
#pragma once

#include "ooze/world_config.hpp"

namespace ooze::detail {

// Whether a coordinate lies within h of either wall of its axis.
inline bool near_either_wall(float coordinate, float extent, float h) {
  return coordinate < h || extent - coordinate < h;
}

// The reflections for a particle at (x, y): in the walls it is closer than h
// to, and in both of two such walls. Image of (x, y) = (sx x + ox, sy y + oy).
struct WallMirrors {
  int count = 0;
  float sx[3], ox[3], sy[3], oy[3];
  WallMirrors(const WorldSettings& set, float x, float y) {
    const float h = set.h;
    const bool near_x = near_either_wall(x, set.width, h);
    const bool near_y = near_either_wall(y, set.height, h);
    // The mirror of the nearer wall: x' = 2 wall - x.
    const float cx = x < h ? 0.0f : 2 * set.width, cy = y < h ? 0.0f : 2 * set.height;
    if (near_x) add(-1, cx, 1, 0);
    if (near_y) add(1, 0, -1, cy);
    if (near_x && near_y) add(-1, cx, -1, cy);
  }
  void add(float a, float b, float c, float d) {
    sx[count] = a;
    ox[count] = b;
    sy[count] = c;
    oy[count] = d;
    ++count;
  }
};

}  // namespace ooze::detail
