// Strict, issue-collecting readers for JSON values.
//
// Each read either returns a checked value or records a SceneIssue and returns
// nothing, so validation carries on past a bad value and one pass reports every
// problem. ObjectReader also remembers which keys were consulted: whatever is
// left at finish() is an unknown key, reported with a did-you-mean suggestion.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "issues.hpp"
#include "ooze/vec2.hpp"

namespace ooze::scene_impl {

using Json = nlohmann::ordered_json;

// "object", "array", "string", "number", "boolean" or "null".
std::string json_type_name(const Json& v);
// How a value is quoted after "got": numbers and strings as JSON, others by type.
std::string describe_value(const Json& v);
// A number for messages, as JSON writes it: 0.05, -1, 1e-06.
std::string format_number(double x);

// A numeric constraint: lower and upper bounds, each open, closed or absent.
struct Range {
  enum class Bound { kNone, kOpen, kClosed };
  Bound lower = Bound::kNone;
  double lo = 0;
  Bound upper = Bound::kNone;
  double hi = 0;

  static Range any() { return {}; }
  static Range positive() { return {Bound::kOpen, 0, Bound::kNone, 0}; }
  static Range non_negative() { return {Bound::kClosed, 0, Bound::kNone, 0}; }
  static Range unit() { return {Bound::kClosed, 0, Bound::kClosed, 1}; }
  static Range at_least(double x) { return {Bound::kClosed, x, Bound::kNone, 0}; }
  bool contains(double x) const;
  // "must be > 0", "must be in [0, 1]", ...
  std::string requirement() const;
};

// Typed value readers; path names the value in issues.
class ValueReader {
 public:
  explicit ValueReader(IssueLog& log) : log_(log) {}
  IssueLog& log() { return log_; }

  // A finite number within range, fitting a 32-bit float.
  std::optional<double> number(const Json& v, const std::string& path, Range range = {});
  // An integral number (2 and 2.0 both count) within range.
  std::optional<int64_t> integer(const Json& v, const std::string& path, Range range = {});
  // An integral number >= 0, up to 2^64 - 1.
  std::optional<uint64_t> unsigned_integer(const Json& v, const std::string& path);
  std::optional<std::string> string(const Json& v, const std::string& path);
  // true or false (not 0, 1 or "true").
  std::optional<bool> boolean(const Json& v, const std::string& path);
  // One of choices; anything else is reported with a did-you-mean.
  std::optional<std::string> choice(const Json& v, const std::string& path,
                                    const std::vector<std::string>& choices);
  // An array of exactly count numbers, each within range; shape is how the
  // message spells it, e.g. "[x, y]".
  std::optional<std::vector<double>> numbers(const Json& v, const std::string& path,
                                             std::size_t count, const std::string& shape,
                                             Range range = {});
  // [x, y].
  std::optional<Vec2> vec2(const Json& v, const std::string& path);

  // Records "must be an object/array/..., got ..." and returns false if v is
  // not of the type.
  bool expect_object(const Json& v, const std::string& path);
  bool expect_array(const Json& v, const std::string& path);

 private:
  IssueLog& log_;
};

// Reads one JSON object. Construct with the keys it may have; get() and
// require() fetch members; finish() reports every member never asked for.
class ObjectReader {
 public:
  // If v is not an object an issue is recorded and ok() is false; every
  // accessor then returns nothing.
  ObjectReader(ValueReader& reader, const Json& v, std::string path,
               std::vector<std::string> allowed);
  ObjectReader(const ObjectReader&) = delete;
  ObjectReader& operator=(const ObjectReader&) = delete;

  bool ok() const { return object_ != nullptr; }
  const std::string& path() const { return path_; }
  std::string path(const std::string& key) const;
  ValueReader& reader() { return reader_; }

  // The member, or nullptr when absent (or not an object).
  const Json* get(const std::string& key);
  // As get(), recording `missing required key "key"` at the object when absent.
  const Json* require(const std::string& key);

  // Convenience reads of an optional member: return nullopt when absent or bad.
  std::optional<double> number(const std::string& key, Range range = {});
  std::optional<int64_t> integer(const std::string& key, Range range = {});
  std::optional<std::string> string(const std::string& key);
  std::optional<bool> boolean(const std::string& key);
  std::optional<std::string> choice(const std::string& key,
                                    const std::vector<std::string>& choices);
  std::optional<Vec2> vec2(const std::string& key);
  // Required variants: as above, and a missing member is an issue.
  std::optional<Vec2> required_vec2(const std::string& key);
  std::optional<double> required_number(const std::string& key, Range range = {});
  std::optional<std::string> required_string(const std::string& key);

  // Keys that belong to the object's other variants (e.g. "radius" for a
  // rectangle block); they are reported as `key "radius" does not apply to
  // <variant>` rather than as unknown.
  void set_inapplicable(std::vector<std::string> keys, std::string variant);
  // Adds keys the object may have (e.g. once its "shape" is known).
  void allow(const std::vector<std::string>& keys);
  // Reports every member that was not allowed.
  void finish();

 private:
  ValueReader& reader_;
  const Json* object_;
  std::string path_;
  std::vector<std::string> allowed_;
  std::vector<std::string> inapplicable_;
  std::string variant_;
};

}  // namespace ooze::scene_impl
