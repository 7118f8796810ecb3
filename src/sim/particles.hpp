// Structure-of-arrays particle store. Hot arrays are contiguous and reordered
// by cell every substep (DESIGN.md 3); ids are stable across reorders.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace ooze {
class ThreadPool;
}

namespace ooze::detail {
using std::size_t;

inline constexpr uint32_t kNoIndex = std::numeric_limits<uint32_t>::max();

struct Particles {
  std::vector<float> x, y;    // position, m
  std::vector<float> vx, vy;  // velocity, m/s
  std::vector<float> px, py;  // position at the start of the substep (x_prev)
  std::vector<uint16_t> material;
  std::vector<uint32_t> id;
  std::vector<float> life;       // seconds left to live; infinity = forever
  std::vector<uint8_t> newborn;  // 1 until its elastic springs are made

  size_t size() const { return x.size(); }
  void resize(size_t n);
  void reserve(size_t n);
  void push_back(float x0, float y0, float vx0, float vy0, uint16_t mat, uint32_t pid, float life0);
  // Keeps the particles whose keep[i] != 0, in order.
  void compact(const std::vector<uint8_t>& keep);
  // Reorders every array but px and py (dead between substeps):
  // new[i] = old[order[i]], using scratch storage. With a pool (may be null), in parallel.
  void permute(const std::vector<uint32_t>& order, Particles& scratch, ThreadPool* pool);
};

// Springs, each stored once: in the row of its end with the lower stable id,
// which never changes, so sorting the particles moves no spring. The row of
// id a holds the partners' ids and the rest lengths. Rows live in
// blocks, one per chunk of particles that built them (springs.cpp): block[a],
// from begin[a], count[a] springs. Ids without a row have count 0.
struct Springs {
  // Entries after a block's last row, so that eight-wide loads of a row stay
  // inside its block.
  static constexpr size_t kPadding = 8;
  struct Block {
    std::vector<uint32_t> partner;  // stable id of the higher-id end
    std::vector<float> rest;        // rest length L, m
  };
  struct Row {
    const uint32_t* partner;
    const float* rest;
    uint32_t count;
  };
  std::vector<Block> blocks;
  std::vector<uint32_t> block, begin, count;  // per id
  size_t total = 0;                           // springs in all rows

  size_t stored() const { return total; }
  Row row(uint32_t id) const {
    if (id >= count.size() || count[id] == 0) return {nullptr, nullptr, 0};
    const Block& b = blocks[block[id]];
    return {b.partner.data() + begin[id], b.rest.data() + begin[id], count[id]};
  }
  // Grows the per-id arrays to ids [0, ids) with empty rows.
  void extend(size_t ids) {
    if (count.size() >= ids) return;
    block.resize(ids, 0);
    begin.resize(ids, 0);
    count.resize(ids, 0);
  }
  // Rewrites the rows into one block in id order: the canonical layout that
  // state files and the state hash see (the rows' contents do not change).
  void compact();
  // After blocks[0] (without padding) and count were set in that layout: the
  // rest of it, the padding included.
  void index_compact();
};

}  // namespace ooze::detail
