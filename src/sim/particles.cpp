#include "particles.hpp"

#include "ooze/thread_pool.hpp"

namespace ooze::detail {

void Particles::resize(size_t n) {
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
static void permute_array(std::vector<T>& a, std::vector<T>& scratch,
                          const std::vector<uint32_t>& order, ThreadPool* pool) {
  scratch.resize(a.size());
  // A gather: every output element is written once, so chunks are independent.
  auto gather = [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i)
      scratch[i] = a[order[i]];
  };
  if (pool)
    pool->parallel_for(0, order.size(), 16384, gather);
  else
    gather(0, order.size());
  a.swap(scratch);
}

void Particles::permute(const std::vector<uint32_t>& order, Particles& scratch, ThreadPool* pool) {
  permute_array(x, scratch.x, order, pool);
  permute_array(y, scratch.y, order, pool);
  permute_array(vx, scratch.vx, order, pool);
  permute_array(vy, scratch.vy, order, pool);
  permute_array(px, scratch.px, order, pool);
  permute_array(py, scratch.py, order, pool);
  permute_array(material, scratch.material, order, pool);
  permute_array(id, scratch.id, order, pool);
  permute_array(life, scratch.life, order, pool);
  permute_array(newborn, scratch.newborn, order, pool);
}

}  // namespace ooze::detail
