// The rigid bodies' Box2D world.
//
// It is rebuilt from the saved body states at the start of every World::step
// and read back at its end, so that the state between steps is just each
// body's pose and velocity: a saved and reloaded world continues
// bit-identically (Box2D's contact cache and broad-phase tree cannot be saved).
// Within a step, Box2D keeps its contacts across substeps as usual.
#pragma once

#include <box2d/box2d.h>

#include <memory>
#include <vector>

#include "ooze/world.hpp"

namespace ooze::detail {

struct WorldState;

class BodyEngine {
 public:
  // A Box2D world holding the domain walls, the static obstacles and the bodies.
  explicit BodyEngine(const WorldState& s);
  void step(float dt);
  // Writes each body's pose and velocity back into the states.
  void read_back(std::vector<BodyState>& bodies) const;
  b2Body* body(size_t index) const { return bodies_[index]; }
  size_t size() const { return bodies_.size(); }

 private:
  std::unique_ptr<b2World> world_;
  std::vector<b2Body*> bodies_;
};

// The impulses a pass gives the bodies, summed per body in the order they
// are added (so the same for any thread count), then applied to the dynamic
// ones: each at a point, as a linear impulse at the centre and its torque.
class BodyImpulses {
 public:
  explicit BodyImpulses(size_t bodies) : linear_(bodies, b2Vec2(0, 0)), angular_(bodies, 0.0f) {}
  void add(const BodyEngine& engine, size_t k, float x, float y, b2Vec2 j) {
    const b2Vec2 center = engine.body(k)->GetWorldCenter();
    linear_[k] += j;
    angular_[k] += (x - center.x) * j.y - (y - center.y) * j.x;
  }
  void apply(const std::vector<BodyState>& bodies, BodyEngine& engine) const {
    for (size_t k = 0; k < bodies.size(); ++k) {
      if (!bodies[k].def.dynamic) continue;
      engine.body(k)->ApplyLinearImpulseToCenter(linear_[k], true);
      engine.body(k)->ApplyAngularImpulse(angular_[k], true);
    }
  }

 private:
  std::vector<b2Vec2> linear_;
  std::vector<float> angular_;
};

}  // namespace ooze::detail
