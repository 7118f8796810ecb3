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

}  // namespace ooze::detail
