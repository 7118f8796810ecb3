// The spring store (src/sim/spring_rows.hpp): rows keep what was written,
// survive being rewritten pass after pass by several threads, and a pass
// that rewrites every row needs barely more pages than the rows fill.
#include "sim/spring_rows.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "ooze/thread_pool.hpp"

namespace ooze {
namespace {

using detail::Springs;

// Rows of varying length with recognisable contents: row a holds partners
// a + 1 + k and rest lengths a + k / 8.
Springs::Flat make_rows(uint32_t ids, uint32_t (*length)(uint32_t)) {
  Springs::Flat flat;
  for (uint32_t a = 0; a < ids; ++a) {
    const uint32_t c = length(a);
    flat.count.push_back(c);
    for (uint32_t k = 0; k < c; ++k) {
      flat.partner.push_back(a + 1 + k);
      flat.rest.push_back(static_cast<float>(a) + static_cast<float>(k) / 8.0f);
    }
  }
  return flat;
}

uint32_t thirteen_or_so(uint32_t a) {
  return (a * 7) % 27;
}

void expect_same(const Springs::Flat& a, const Springs::Flat& b) {
  EXPECT_EQ(a.count, b.count);
  EXPECT_EQ(a.partner, b.partner);
  EXPECT_EQ(a.rest, b.rest);
}

// One pass the way springs.cpp makes it: each row read, then written again
// (here with its springs' rest lengths grown by `grow`, and the first spring
// dropped from rows whose id is a multiple of drop_every), over chunks of
// ids taken in parallel.
void rewrite_all(Springs& springs, ThreadPool& pool, float grow, uint32_t drop_every) {
  const size_t ids = springs.ids();
  std::vector<size_t> written(ThreadPool::chunk_count(0, ids, 1000), 0);
  pool.parallel_for(0, ids, 1000, [&](size_t begin, size_t end) {
    Springs::Writer writer(springs);
    for (size_t a = begin; a < end; ++a) {
      const uint32_t id = static_cast<uint32_t>(a);
      const Springs::Row row = springs.row(id);
      const Springs::Writer::Slot out = writer.open_row(row.count);
      uint32_t kept = 0;
      for (uint32_t k = 0; k < row.count; ++k) {
        if (k == 0 && drop_every > 0 && id % drop_every == 0) continue;
        out.partner[kept] = row.partner[k];
        out.rest[kept++] = row.rest[k] + grow;
      }
      writer.release_old_row(id);
      writer.close_row(id, kept);
    }
    written[begin / 1000] = writer.written();
  });
  size_t total = 0;
  for (size_t w : written)
    total += w;
  springs.end_pass(total);
}

TEST(SpringRows, AssignedRowsReadBackAsWritten) {
  const Springs::Flat flat = make_rows(5000, thirteen_or_so);
  Springs springs;
  springs.assign(flat);
  EXPECT_EQ(springs.stored(), flat.partner.size());
  EXPECT_EQ(springs.ids(), 5000u);
  const Springs::Row r = springs.row(10);
  ASSERT_EQ(r.count, thirteen_or_so(10));
  EXPECT_EQ(r.partner[0], 11u);
  EXPECT_EQ(r.rest[3], 10.375f);
  EXPECT_EQ(springs.row(0).count, 0u);      // 0 * 7 % 27
  EXPECT_EQ(springs.row(99999).count, 0u);  // beyond the ids
  expect_same(springs.flatten(), flat);
}

TEST(SpringRows, RowsRewrittenInParallelKeepTheirContents) {
  Springs::Flat flat = make_rows(60000, thirteen_or_so);
  Springs springs;
  springs.assign(flat);
  ThreadPool pool(2);
  for (int pass = 0; pass < 6; ++pass)
    rewrite_all(springs, pool, 0.5f, 0);
  for (float& r : flat.rest)
    r += 3.0f;  // 0.5 six times: exact in float for these magnitudes
  expect_same(springs.flatten(), flat);
  EXPECT_EQ(springs.stored(), flat.partner.size());
}

TEST(SpringRows, ARewritePassRecyclesPagesInsteadOfDoublingThem) {
  Springs springs;
  springs.assign(make_rows(200000, thirteen_or_so));
  const size_t filled = (springs.stored() + Springs::kPageEntries - 1) / Springs::kPageEntries;
  ThreadPool pool(2);
  for (int pass = 0; pass < 10; ++pass) {
    rewrite_all(springs, pool, 0.0f, 0);
    // Two copies of every row would need twice the pages; recycling needs the
    // rows' pages and a few per thread that are being filled or read.
    EXPECT_LE(springs.page_count(), filled + 8) << "pass " << pass;
  }
}

TEST(SpringRows, DroppedSpringsAndRemovedRowsFreeTheirPages) {
  Springs springs;
  Springs::Flat flat = make_rows(100000, thirteen_or_so);
  springs.assign(flat);
  ThreadPool pool(2);
  rewrite_all(springs, pool, 0.0f, 2);  // even ids lose their first spring
  size_t expected = 0;
  for (uint32_t a = 0; a < 100000; ++a) {
    const uint32_t c = thirteen_or_so(a);
    const uint32_t kept = (a % 2 == 0 && c > 0) ? c - 1 : c;
    ASSERT_EQ(springs.row(a).count, kept) << a;
    if (kept > 0 && a % 2 == 0) {
      ASSERT_EQ(springs.row(a).partner[0], a + 2);
    }
    expected += kept;
  }
  EXPECT_EQ(springs.stored(), expected);
  for (uint32_t a = 0; a < 100000; ++a)
    springs.remove_row(a);
  EXPECT_EQ(springs.stored(), 0u);
  // Only pages held to be filled further are left in use.
  EXPECT_LE(springs.pages_in_use(), 4u);
}

TEST(SpringRows, ARowLongerThanAPageGetsAPageOfItsOwn) {
  const uint32_t long_row = Springs::kPageEntries + 1000;
  Springs::Flat flat =
      make_rows(300, [](uint32_t a) { return a == 150 ? Springs::kPageEntries + 1000 : 20u; });
  Springs springs;
  springs.assign(flat);
  ASSERT_EQ(springs.row(150).count, long_row);
  ThreadPool pool(2);
  for (int pass = 0; pass < 3; ++pass)
    rewrite_all(springs, pool, 0.0f, 0);
  expect_same(springs.flatten(), flat);
  const size_t with_long_row = springs.bytes();
  springs.remove_row(150);
  // Its page's memory goes back at once, not when the page is next taken.
  EXPECT_LE(springs.bytes() + long_row * 8, with_long_row);
}

TEST(SpringRows, ACopyIsIndependentOfTheOriginal) {
  const Springs::Flat flat = make_rows(20000, thirteen_or_so);
  Springs springs;
  springs.assign(flat);
  Springs copy = springs;
  ThreadPool pool(2);
  rewrite_all(springs, pool, 1.0f, 3);
  expect_same(copy.flatten(), flat);
  rewrite_all(copy, pool, 0.0f, 0);
  expect_same(copy.flatten(), flat);
}

}  // namespace
}  // namespace ooze
