#include "body_engine.hpp"

#include <cmath>

#include "body_shape.hpp"
#include "ooze/portable_math.hpp"
#include "world_state.hpp"

// The smallest body side the scene and the World allow must keep Box2D's
// polygon hull from welding corners (half its linear slop) and degenerating.
static_assert(ooze::kMinBodySide >= b2_linearSlop, "bodies smaller than Box2D handles");

namespace ooze::detail {

namespace {

b2Vec2 to_b2(Vec2 v) {
  return {v.x, v.y};
}

// Box2D's usual iteration counts; the step is short (a substep), so they suffice.
constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;

void add_box(b2Body* body, Vec2 center, Vec2 half, float angle, float friction) {
  b2PolygonShape shape;
  shape.SetAsBox(half.x, half.y, to_b2(center), angle);
  b2FixtureDef fd;
  fd.shape = &shape;
  fd.friction = friction;
  body->CreateFixture(&fd);
}

}  // namespace

BodyEngine::BodyEngine(const WorldState& s) {
  const WorldSettings& set = s.settings;
  world_ = std::make_unique<b2World>(to_b2(set.gravity));
  world_->SetAllowSleeping(false);  // bodies in a fluid are never at rest for long

  // Domain walls: thick static boxes just outside the domain.
  b2BodyDef walls_def;
  b2Body* walls = world_->CreateBody(&walls_def);
  const float t = 1.0f, w = set.width, h = set.height;
  const float wall_friction = 0.6f;
  add_box(walls, {-t, h / 2}, {t, h / 2 + 2 * t}, 0, wall_friction);
  add_box(walls, {w + t, h / 2}, {t, h / 2 + 2 * t}, 0, wall_friction);
  add_box(walls, {w / 2, -t}, {w / 2 + 2 * t, t}, 0, wall_friction);
  add_box(walls, {w / 2, h + t}, {w / 2 + 2 * t, t}, 0, wall_friction);

  // Static obstacles, so that bodies collide with them too.
  for (const Obstacle& o : s.obstacles) {
    b2BodyDef def;
    b2Body* body = world_->CreateBody(&def);
    switch (o.shape) {
      case Obstacle::Shape::kBox:
        add_box(body, o.center, o.half_extents, o.angle, wall_friction);
        break;
      case Obstacle::Shape::kCircle: {
        b2CircleShape circle;
        circle.m_p = to_b2(o.center);
        circle.m_radius = o.radius;
        b2FixtureDef fd;
        fd.shape = &circle;
        fd.friction = wall_friction;
        body->CreateFixture(&fd);
        break;
      }
      case Obstacle::Shape::kSegment: {
        const Vec2 d = o.b - o.a;
        add_box(body, (o.a + o.b) * 0.5f, {0.5f * length(d), 0.5f * o.thickness},
                portable_atan2(d.y, d.x), wall_friction);
        break;
      }
    }
  }

  for (const BodyState& b : s.bodies) {
    b2BodyDef def;
    def.type = b.def.dynamic ? b2_dynamicBody : b2_staticBody;
    def.position = to_b2(b.position);
    def.angle = b.angle;
    def.bullet = true;  // continuous collision against other bodies
    b2Body* body = world_->CreateBody(&def);
    b2FixtureDef fd;
    fd.density = b.def.density;
    fd.friction = b.def.friction;
    fd.restitution = b.def.restitution;
    b2PolygonShape polygon;
    b2CircleShape circle;
    if (b.def.shape == BodyDef::Shape::kCircle) {
      circle.m_radius = b.def.radius;
      fd.shape = &circle;
    } else {
      const std::vector<Vec2> vertices = body_polygon(b.def);
      std::vector<b2Vec2> points;
      for (const Vec2& v : vertices)
        points.push_back(to_b2(v));
      polygon.Set(points.data(), static_cast<int32>(points.size()));
      fd.shape = &polygon;
    }
    body->CreateFixture(&fd);
    // Velocities after the fixture, so that they refer to the final centre of mass.
    body->SetLinearVelocity(to_b2(b.linear_velocity));
    body->SetAngularVelocity(b.angular_velocity);
    bodies_.push_back(body);
  }
}

void BodyEngine::step(float dt) {
  world_->Step(dt, kVelocityIterations, kPositionIterations);
}

void BodyEngine::read_back(std::vector<BodyState>& bodies) const {
  for (size_t k = 0; k < bodies_.size(); ++k) {
    const b2Body* body = bodies_[k];
    bodies[k].position = {body->GetPosition().x, body->GetPosition().y};
    bodies[k].angle = body->GetAngle();
    bodies[k].linear_velocity = {body->GetLinearVelocity().x, body->GetLinearVelocity().y};
    bodies[k].angular_velocity = body->GetAngularVelocity();
  }
}

}  // namespace ooze::detail
