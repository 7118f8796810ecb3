// ooze run --set KEY=VALUE: edits to the scene JSON made before validation.
#pragma once

#include <string>
#include <vector>

#include "issues.hpp"
#include "json_reader.hpp"

namespace ooze::scene_impl {

// Applies each override to doc, whose root must be an object, in order. KEY is
// a dotted path: an object member by name; in an array, an integer segment is an
// index and any other selects the element whose "name" equals it (the top-level
// "materials" array gains {"name": segment} when none does; in the top-level
// "bodies" array an element without "name" answers to its default, body<index>). Missing
// intermediate objects are created. VALUE is JSON, or else a JSON string.
// A malformed override is recorded in log (origin "--set KEY=VALUE") and leaves
// doc unchanged; the paths each applied override wrote are registered with log,
// so later issues about them name the override.
void apply_overrides(Json& doc, const std::vector<std::string>& overrides, IssueLog& log);

}  // namespace ooze::scene_impl
