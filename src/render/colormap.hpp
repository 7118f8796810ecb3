// Perceptual colour scales for the density and velocity views.
#pragma once

#include <algorithm>

#include "render/snapshot.hpp"

namespace ooze::render {

// Viridis (van der Walt and Smith, matplotlib), as the degree-6 polynomial fit
// of Matt Zucker's shadertoy "viridis approximation"; t in [0, 1].
inline Rgb viridis(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  const float c[7][3] = {
      {0.2777273f, 0.0054073f, 0.3340998f},   {0.1050930f, 1.4046135f, 1.3845902f},
      {-0.3308618f, 0.2148476f, 0.0950952f},  {-4.6342305f, -5.7991010f, -19.3324410f},
      {6.2282699f, 14.1799334f, 56.6905526f}, {4.7763850f, -13.7451454f, -65.3530326f},
      {-5.4354559f, 4.6458526f, 26.3124352f}};
  float out[3];
  for (int k = 0; k < 3; ++k) {
    float v = c[6][k];
    for (int d = 5; d >= 0; --d)
      v = c[d][k] + t * v;
    out[k] = std::clamp(v, 0.0f, 1.0f);
  }
  return {out[0], out[1], out[2]};
}

}  // namespace ooze::render
