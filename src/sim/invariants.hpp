// Checked invariants of the solver's state. The sanitizer build defines
// OOZE_CHECK_INVARIANTS (or -DOOZE_CHECK_INVARIANTS=ON): OOZE_ASSERT is then
// live, the sort by cell checks its order, and every substep ends by checking
// the whole world (substep.cpp). In other builds they cost nothing.
#pragma once

#include <string>

namespace ooze::detail {

struct WorldState;

#ifdef OOZE_CHECK_INVARIANTS
constexpr bool kCheckInvariants = true;
#else
constexpr bool kCheckInvariants = false;
#endif

// Prints where and what, then aborts: a broken invariant is a bug in Ooze,
// never a user's input (those are refused with a message before they reach
// the solver).
[[noreturn]] void invariant_broken(const char* condition, const std::string& what, const char* file,
                                   int line);

// The first invariant of a world after a substep that does not hold, or ""
// when all do:
// - every particle array has one entry per particle, and materials exist;
// - ids are below next_id, unique, and index_of_id maps each to its particle;
// - every spring lies in the row of its lower id, both ends alive, its rest
//   length finite, and the rows add up to the count stored;
// - the grid's cell ranges hold each of its particles;
// - the padded copies' padding holds its sentinel;
// - positions and velocities are finite, unless the world has failed.
std::string world_invariant_problem(const WorldState& s);

// OOZE_ASSERT(world_invariant_problem(s).empty()), with the problem as message.
void validate_world(const WorldState& s);

// Right after the sort by cell, before anything moves: each particle's cell,
// from its position, is the one the grid holds it in. "" when it is.
std::string sort_problem(const WorldState& s);
void validate_sort(const WorldState& s);

}  // namespace ooze::detail

#ifdef OOZE_CHECK_INVARIANTS
#define OOZE_ASSERT(condition, what) \
  ((condition) ? void(0) : ::ooze::detail::invariant_broken(#condition, (what), __FILE__, __LINE__))
#else
#define OOZE_ASSERT(condition, what) void(0)
#endif
