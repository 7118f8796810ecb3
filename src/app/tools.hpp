// The sandbox's tools as operations on a World, with no window system: the
// desktop sandbox and the browser page (src/web) call the same ones, so a drag
// emits, pushes and drops bodies alike in both.
#pragma once

#include <string>

#include "ooze/world.hpp"

namespace ooze::app {

inline constexpr float kToolGravity = 9.81f;  // m/s^2, what the arrow keys set
inline constexpr float kMaxEmitSpeed = 8.0f;  // m/s, the fastest a drag throws new particles

// Particles on the lattice inside a disc, skipping places already taken: a
// drag over the same spot adds fluid without stacking particles on each other.
// Returns how many were added.
size_t emit_disc(World& world, Vec2 center, float radius, Vec2 velocity, int material);

// The push of the right button: fluid within reach of the brush is pushed
// away from its centre.
UserForce push_force(Vec2 center, float brush_radius);

// A mouse joint on the body under the point; inactive when there is none.
BodyGrab grab_at(const World& world, Vec2 point);

// A box or circle of the given size (m) and density dropped at a point, kept
// inside a domain of the given size, named after how many bodies there are.
// Its problem, if any, is in *problem (body_problem).
BodyDef dropped_body(bool circle, Vec2 at, float size, float density, Vec2 domain, size_t bodies,
                     std::string* problem);

// The drag's velocity, capped at kMaxEmitSpeed: what emitted particles are thrown with.
Vec2 drag_velocity(Vec2 from, Vec2 to, double seconds);

}  // namespace ooze::app
