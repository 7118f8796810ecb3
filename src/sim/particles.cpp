#include "particles.hpp"

#include <algorithm>

#include "ooze/thread_pool.hpp"

namespace ooze::detail {

// Makes room for n elements in v. Growing past the capacity moves the
// elements to new storage; with a keeper, the old storage goes to it instead
// of being freed, so a view of it stays readable (World::keep_replaced_buffers).
template <class T>
static void make_room(std::vector<T>& v, size_t n, ReplacedBuffers* keeper) {
  if (n <= v.capacity() || !keeper) return;
  std::vector<T> bigger;
  bigger.reserve(std::max(n, 2 * v.capacity()));
  bigger.assign(v.begin(), v.end());
  keeper->push_back(std::make_shared<std::vector<T>>(std::move(v)));
  v = std::move(bigger);
}

void Particles::make_room_for(size_t n) {
  make_room(x, n, replaced);
  make_room(y, n, replaced);
  make_room(vx, n, replaced);
  make_room(vy, n, replaced);
  make_room(px, n, replaced);
  make_room(py, n, replaced);
  make_room(material, n, replaced);
  make_room(id, n, replaced);
  make_room(life, n, replaced);
  make_room(newborn, n, replaced);
}

void Particles::resize(size_t n) {
  make_room_for(n);
  x.resize(n);
  y.resize(n);
  vx.resize(n);
  vy.resize(n);
  px.resize(n);
  py.resize(n);
  material.resize(n);
  id.resize(n);
  life.resize(n);
  newborn.resize(n);
}

void Particles::reserve(size_t n) {
  make_room_for(n);
  x.reserve(n);
  y.reserve(n);
  vx.reserve(n);
  vy.reserve(n);
  px.reserve(n);
  py.reserve(n);
  material.reserve(n);
  id.reserve(n);
  life.reserve(n);
  newborn.reserve(n);
}

void Particles::push_back(float x0, float y0, float vx0, float vy0, uint16_t mat, uint32_t pid,
                          float life0) {
  make_room_for(size() + 1);
  x.push_back(x0);
  y.push_back(y0);
  vx.push_back(vx0);
  vy.push_back(vy0);
  px.push_back(x0);
  py.push_back(y0);
  material.push_back(mat);
  id.push_back(pid);
  life.push_back(life0);
  newborn.push_back(1);
}

template <class T>
static void compact_array(std::vector<T>& a, const std::vector<uint8_t>& keep) {
  size_t out = 0;
  for (size_t i = 0; i < a.size(); ++i)
    if (keep[i]) a[out++] = a[i];
  a.resize(out);
}

void Particles::compact(const std::vector<uint8_t>& keep) {
  compact_array(x, keep);
  compact_array(y, keep);
  compact_array(vx, keep);
  compact_array(vy, keep);
  compact_array(px, keep);
  compact_array(py, keep);
  compact_array(material, keep);
  compact_array(id, keep);
  compact_array(life, keep);
  compact_array(newborn, keep);
}

template <class T>
static void gather_into(const std::vector<T>& a, std::vector<T>& out,
                        const std::vector<uint32_t>& order, size_t begin, size_t end) {
  for (size_t i = begin; i < end; ++i)
    out[i] = a[order[i]];
}

void Particles::permute(const std::vector<uint32_t>& order, Particles& scratch, ThreadPool* pool) {
  // px and py are not moved: predict_positions sets them before anything reads
  // them, so between substeps they are dead (a fifth of the sort's traffic).
  scratch.make_room_for(size());
  scratch.x.resize(size());
  scratch.y.resize(size());
  scratch.vx.resize(size());
  scratch.vy.resize(size());
  scratch.material.resize(size());
  scratch.id.resize(size());
  scratch.life.resize(size());
  scratch.newborn.resize(size());
  // A gather: every output element is written once, so chunks are independent.
  // All arrays in one parallel_for: one wait instead of one per array.
  auto gather = [&](size_t begin, size_t end) {
    gather_into(x, scratch.x, order, begin, end);
    gather_into(y, scratch.y, order, begin, end);
    gather_into(vx, scratch.vx, order, begin, end);
    gather_into(vy, scratch.vy, order, begin, end);
    gather_into(material, scratch.material, order, begin, end);
    gather_into(id, scratch.id, order, begin, end);
    gather_into(life, scratch.life, order, begin, end);
    gather_into(newborn, scratch.newborn, order, begin, end);
  };
  if (pool)
    pool->parallel_for(0, order.size(), 16384, gather);
  else
    gather(0, order.size());
  x.swap(scratch.x);
  y.swap(scratch.y);
  vx.swap(scratch.vx);
  vy.swap(scratch.vy);
  material.swap(scratch.material);
  id.swap(scratch.id);
  life.swap(scratch.life);
  newborn.swap(scratch.newborn);
}

}  // namespace ooze::detail
