// Spring storage: each spring once, in the row of its end with the lower
// stable id, which never changes, so sorting the particles moves no spring.
// The row of id a holds the partners' ids and the rest lengths.
//
// The spring pass (springs.cpp) rewrites every row each substep: springs
// yield, break and form. Rows live in pages that are recycled as the pass
// goes: a page goes back to the free list as soon as the pass has read its
// last row, and the rows written next take it. So only the pages the pass is
// between are alive twice; new rows written beside the old ones would keep
// two copies of every spring, more than half a slime's memory (PERFORMANCE.md,
// optimisation 22).
//
// Threads: during a pass each id's row is read and rewritten by one thread
// only, and no row written in a pass is read in it. Pages are taken and
// given back under a lock, a page at a time; a page's count of live rows is
// atomic.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

namespace ooze::detail {

class Springs {
  struct Page;

 public:
  // Entries left unused after each run of rows written together, so that
  // eight-wide loads of a row never read entries that a thread may be writing.
  static constexpr uint32_t kPadding = 8;
  // Entries in a page (128 KiB of springs); a longer row gets a page of its own.
  static constexpr uint32_t kPageEntries = 16384;

  struct Row {
    const uint32_t* partner;  // stable ids of the higher-id ends
    const float* rest;        // rest lengths L, m
    uint32_t count;
  };

  Springs() = default;
  Springs(const Springs& other);
  Springs& operator=(const Springs& other);

  size_t stored() const { return total_; }
  // Ids with a row (possibly empty): [0, ids()).
  size_t ids() const { return count_.size(); }
  Row row(uint32_t id) const {
    if (id >= count_.size() || count_[id] == 0) return {nullptr, nullptr, 0};
    const Page& p = *pages_[page_[id]];
    return {p.partner.data() + begin_[id], p.rest.data() + begin_[id], count_[id]};
  }
  // Grows the per-id arrays to ids [0, ids) with empty rows.
  void extend(size_t ids);
  // Drops the row of id (its particle is gone).
  void remove_row(uint32_t id);

  // The canonical layout that state files use: per id its count, then all
  // rows' partners and rest lengths in id order.
  struct Flat {
    std::vector<uint32_t> count, partner;
    std::vector<float> rest;
  };
  Flat flatten() const;
  // Replaces every row with those of flat, which must be consistent
  // (count sums to the sizes of partner and rest).
  void assign(const Flat& flat);

  // Writes rows during a pass; one per thread at a time. Rows are written
  // back to back into the pages the writer takes.
  class Writer {
   public:
    explicit Writer(Springs& springs) : springs_(springs) {}
    ~Writer() { finish(); }
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    // Where the next row, of at most max_count springs, is written.
    struct Slot {
      uint32_t* partner;
      float* rest;
    };
    Slot open_row(uint32_t max_count);
    // The row opened last, for id, holds count springs. Rows the pass read
    // are given up with release_old_row before: the write replaces id's row.
    void close_row(uint32_t id, uint32_t count);
    // Says the pass has read id's present row for the last time.
    void release_old_row(uint32_t id);
    // Gives back the page being written and the pages read; the destructor
    // calls it.
    void finish();
    size_t written() const { return written_; }

   private:
    Springs& springs_;
    uint32_t page_ = kNoPage;  // being written
    Page* current_ = nullptr;
    uint32_t fill_ = 0;       // its entries used
    uint32_t room_ = 0;       // its entries available to rows
    uint32_t page_rows_ = 0;  // rows written into it by this writer, not yet counted
    uint32_t* partner_ = nullptr;
    float* rest_ = nullptr;
    uint32_t read_page_ = kNoPage;  // rows read in a page, given up together
    uint32_t read_rows_ = 0;
    size_t written_ = 0;
    void leave_page();
    void flush_read();
  };
  // After a pass's writers have finished: pages made during it join the
  // others, and the total is set.
  void end_pass(size_t total);

  // Bytes held by pages and per-id arrays (for tests and the bench).
  size_t bytes() const;
  size_t page_count() const { return pages_.size(); }
  // Pages holding rows, or held to be filled further.
  size_t pages_in_use() const { return pages_.size() - free_.size(); }

 private:
  static constexpr uint32_t kNoPage = UINT32_MAX;
  struct Page {
    std::vector<uint32_t> partner;
    std::vector<float> rest;
    // Rows stored in the page not yet read by the pass, plus one while a
    // writer or the partly-filled list holds it; atomic (__atomic builtins).
    uint32_t live = 0;
    uint32_t fill = 0;  // entries written, including padding
    uint32_t capacity() const { return static_cast<uint32_t>(partner.size()); }
  };

  // A page with room for need entries, held by the caller; under the lock.
  uint32_t take_page(uint32_t need, Page*& page);
  // Returns a held page: kept for later writers if it still has room.
  void return_page(uint32_t index, Page* page, uint32_t fill, uint32_t rows_added);
  // Subtracts rows from a page's live count; frees it at zero.
  void drop_rows(uint32_t index, uint32_t rows);
  Page* page_locked(uint32_t index);
  void free_locked(uint32_t index, Page* page);

  std::vector<std::unique_ptr<Page>> pages_;
  std::vector<std::unique_ptr<Page>> made_;  // made during a pass, index pages_.size() + k
  std::vector<uint32_t> free_;               // pages holding no rows
  std::vector<uint32_t> partly_filled_;      // pages with room, held by the list
  std::mutex lock_;
  std::vector<uint32_t> page_, begin_, count_;  // per id
  size_t total_ = 0;
};

}  // namespace ooze::detail
