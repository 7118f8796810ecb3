// Spring rows in recycled pages (spring_rows.hpp).
#include "spring_rows.hpp"

#include <algorithm>
#include <cstring>

namespace ooze::detail {

namespace {
// A page given back with less room than this is full: too little for the
// rows of another run of particles.
constexpr uint32_t kMinRoom = 512;
}  // namespace

Springs::Springs(const Springs& other) {
  *this = other;
}

Springs& Springs::operator=(const Springs& other) {
  if (this == &other) return *this;
  pages_.clear();
  pages_.reserve(other.pages_.size());
  for (const std::unique_ptr<Page>& p : other.pages_)
    pages_.push_back(std::make_unique<Page>(*p));
  made_.clear();  // copies are made between passes, when there are none
  free_ = other.free_;
  partly_filled_ = other.partly_filled_;
  page_ = other.page_;
  begin_ = other.begin_;
  count_ = other.count_;
  total_ = other.total_;
  return *this;
}

void Springs::extend(size_t ids) {
  if (count_.size() >= ids) return;
  page_.resize(ids, kNoPage);
  begin_.resize(ids, 0);
  count_.resize(ids, 0);
}

void Springs::remove_row(uint32_t id) {
  if (id >= count_.size() || count_[id] == 0) return;
  drop_rows(page_[id], 1);
  total_ -= count_[id];
  count_[id] = 0;
  page_[id] = kNoPage;
}

Springs::Flat Springs::flatten() const {
  Flat flat;
  flat.count = count_;
  flat.partner.reserve(total_);
  flat.rest.reserve(total_);
  for (uint32_t a = 0; a < count_.size(); ++a) {
    const Row r = row(a);
    flat.partner.insert(flat.partner.end(), r.partner, r.partner + r.count);
    flat.rest.insert(flat.rest.end(), r.rest, r.rest + r.count);
  }
  return flat;
}

void Springs::assign(const Flat& flat) {
  pages_.clear();
  made_.clear();
  free_.clear();
  partly_filled_.clear();
  const size_t ids = flat.count.size();
  page_.assign(ids, kNoPage);
  begin_.assign(ids, 0);
  count_.assign(ids, 0);
  size_t at = 0;
  {
    Writer writer(*this);
    for (uint32_t a = 0; a < ids; ++a) {
      const uint32_t c = flat.count[a];
      if (c == 0) continue;
      const Writer::Slot slot = writer.open_row(c);
      std::memcpy(slot.partner, flat.partner.data() + at, c * sizeof(uint32_t));
      std::memcpy(slot.rest, flat.rest.data() + at, c * sizeof(float));
      writer.close_row(a, c);
      at += c;
    }
  }
  end_pass(at);
}

size_t Springs::bytes() const {
  size_t sum = (page_.capacity() + begin_.capacity() + count_.capacity()) * sizeof(uint32_t);
  for (const std::unique_ptr<Page>& p : pages_)
    sum += p->partner.capacity() * sizeof(uint32_t) + p->rest.capacity() * sizeof(float);
  return sum;
}

void Springs::end_pass(size_t total) {
  for (std::unique_ptr<Page>& p : made_)
    pages_.push_back(std::move(p));
  made_.clear();
  total_ = total;
}

Springs::Page* Springs::page_locked(uint32_t index) {
  return index < pages_.size() ? pages_[index].get() : made_[index - pages_.size()].get();
}

uint32_t Springs::take_page(uint32_t need, Page*& page) {
  std::lock_guard<std::mutex> hold(lock_);
  // A partly filled page first: the list's hold on it passes to the caller.
  for (size_t k = 0; k < partly_filled_.size(); ++k) {
    Page* p = page_locked(partly_filled_[k]);
    if (p->capacity() - p->fill < need) continue;
    const uint32_t index = partly_filled_[k];
    partly_filled_.erase(partly_filled_.begin() + static_cast<std::ptrdiff_t>(k));
    page = p;
    return index;
  }
  uint32_t index;
  if (!free_.empty()) {
    index = free_.back();
    free_.pop_back();
    page = page_locked(index);
  } else {
    // No row written in this pass is read in it, so no one looks for this
    // page in pages_ until end_pass puts it there.
    index = static_cast<uint32_t>(pages_.size() + made_.size());
    made_.push_back(std::make_unique<Page>());
    page = made_.back().get();
  }
  const uint32_t capacity = std::max(need, kPageEntries);
  if (page->capacity() != capacity) {
    // Zeroed: the masked lanes of eight-wide loads past a row read them.
    page->partner.assign(capacity, 0);
    page->rest.assign(capacity, 0.0f);
  }
  page->fill = 0;
  __atomic_store_n(&page->live, 1u, __ATOMIC_RELAXED);  // the caller's hold
  return index;
}

void Springs::return_page(uint32_t index, Page* page, uint32_t fill, uint32_t rows_added) {
  std::lock_guard<std::mutex> hold(lock_);
  page->fill = fill;
  if (page->capacity() == kPageEntries && page->capacity() - fill >= kMinRoom) {
    __atomic_add_fetch(&page->live, rows_added, __ATOMIC_ACQ_REL);
    partly_filled_.push_back(index);  // the caller's hold passes to the list
    return;
  }
  // rows_added - 1 as unsigned arithmetic: adds the rows, drops the hold.
  if (__atomic_add_fetch(&page->live, rows_added - 1u, __ATOMIC_ACQ_REL) == 0)
    free_locked(index, page);
}

void Springs::drop_rows(uint32_t index, uint32_t rows) {
  // Rows read in a pass were written before it: their page is in pages_,
  // which does not change during a pass.
  Page* page = pages_[index].get();
  if (__atomic_sub_fetch(&page->live, rows, __ATOMIC_ACQ_REL) != 0) return;
  std::lock_guard<std::mutex> hold(lock_);
  free_locked(index, page);
}

void Springs::free_locked(uint32_t index, Page* page) {
  if (page->capacity() > kPageEntries) {
    // A page made for one long row: its memory goes back now.
    std::vector<uint32_t>().swap(page->partner);
    std::vector<float>().swap(page->rest);
  }
  free_.push_back(index);
}

Springs::Writer::Slot Springs::Writer::open_row(uint32_t max_count) {
  // Room for the row and the padding after it, whichever row comes last.
  const uint32_t need = max_count + kPadding;
  if (page_ == kNoPage || room_ - fill_ < need) {
    leave_page();
    page_ = springs_.take_page(need, current_);
    fill_ = current_->fill;
    room_ = current_->capacity();
    partner_ = current_->partner.data();
    rest_ = current_->rest.data();
  }
  return {partner_ + fill_, rest_ + fill_};
}

void Springs::Writer::close_row(uint32_t id, uint32_t count) {
  springs_.count_[id] = count;
  if (count == 0) {
    springs_.page_[id] = kNoPage;
    return;
  }
  springs_.page_[id] = page_;
  springs_.begin_[id] = fill_;
  fill_ += count;
  ++page_rows_;
  written_ += count;
}

void Springs::Writer::release_old_row(uint32_t id) {
  if (springs_.count_[id] == 0) return;
  const uint32_t page = springs_.page_[id];
  if (page != read_page_) {
    flush_read();
    read_page_ = page;
  }
  ++read_rows_;
}

void Springs::Writer::flush_read() {
  if (read_rows_ > 0) springs_.drop_rows(read_page_, read_rows_);
  read_page_ = kNoPage;
  read_rows_ = 0;
}

void Springs::Writer::leave_page() {
  if (page_ == kNoPage) return;
  // open_row kept room for the padding after the last row.
  springs_.return_page(page_, current_, fill_ + kPadding, page_rows_);
  page_ = kNoPage;
  current_ = nullptr;
  page_rows_ = 0;
}

void Springs::Writer::finish() {
  leave_page();
  flush_read();
}

}  // namespace ooze::detail
