#include "json_reader.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "suggest.hpp"

namespace ooze::scene_impl {

std::string json_type_name(const Json& v) {
  switch (v.type()) {
    case Json::value_t::object:
      return "object";
    case Json::value_t::array:
      return "array";
    case Json::value_t::string:
      return "string";
    case Json::value_t::boolean:
      return "boolean";
    case Json::value_t::null:
      return "null";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "number";
    default:
      return "value";
  }
}

std::string describe_value(const Json& v) {
  if (v.is_number() || v.is_boolean() || v.is_null()) return v.dump();
  if (v.is_string()) {
    std::string s = v.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (s.size() > 60) s = s.substr(0, 56) + "...\"";
    return "string " + s;
  }
  return v.is_object() ? "an object" : "an array";
}

std::string format_number(double x) {
  if (std::isfinite(x) && std::floor(x) == x && std::fabs(x) < 1e15)
    return std::to_string(static_cast<int64_t>(x));
  return Json(x).dump();
}

bool Range::contains(double x) const {
  if (lower == Bound::kOpen && !(x > lo)) return false;
  if (lower == Bound::kClosed && !(x >= lo)) return false;
  if (upper == Bound::kOpen && !(x < hi)) return false;
  if (upper == Bound::kClosed && !(x <= hi)) return false;
  return true;
}

std::string Range::requirement() const {
  if (lower != Bound::kNone && upper != Bound::kNone)
    return "must be in " + std::string(lower == Bound::kOpen ? "(" : "[") + format_number(lo) +
           ", " + format_number(hi) + (upper == Bound::kOpen ? ")" : "]");
  if (lower != Bound::kNone)
    return std::string("must be ") + (lower == Bound::kOpen ? "> " : ">= ") + format_number(lo);
  if (upper != Bound::kNone)
    return std::string("must be ") + (upper == Bound::kOpen ? "< " : "<= ") + format_number(hi);
  return "";
}

namespace {

// A number's value for messages: integers exactly, floats as JSON writes them.
std::string got(const Json& v) {
  return ", got " + describe_value(v);
}

}  // namespace

std::optional<double> ValueReader::number(const Json& v, const std::string& path, Range range) {
  if (!v.is_number()) {
    log_.at_value(path, "must be a number" + got(v));
    return std::nullopt;
  }
  const double x = v.get<double>();
  if (!std::isfinite(x)) {
    log_.at_value(path, "must be finite" + got(v));
    return std::nullopt;
  }
  if (!range.contains(x)) {
    log_.at_value(path, range.requirement() + got(v));
    return std::nullopt;
  }
  if (std::fabs(x) > FLT_MAX) {
    log_.at_value(path, "is too large (beyond the 32-bit float range)" + got(v));
    return std::nullopt;
  }
  return x;
}

std::optional<int64_t> ValueReader::integer(const Json& v, const std::string& path, Range range) {
  if (!v.is_number()) {
    log_.at_value(path, "must be an integer" + got(v));
    return std::nullopt;
  }
  int64_t n = 0;
  if (v.is_number_unsigned()) {
    if (v.get<uint64_t>() > static_cast<uint64_t>(INT64_MAX)) {
      log_.at_value(path, "is too large" + got(v));
      return std::nullopt;
    }
    n = static_cast<int64_t>(v.get<uint64_t>());
  } else if (v.is_number_integer()) {
    n = v.get<int64_t>();
  } else {
    const double x = v.get<double>();
    if (!std::isfinite(x) || std::floor(x) != x) {
      log_.at_value(path, "must be an integer" + got(v));
      return std::nullopt;
    }
    if (std::fabs(x) >= 9.2e18) {
      log_.at_value(path, "is too large" + got(v));
      return std::nullopt;
    }
    n = static_cast<int64_t>(x);
  }
  if (!range.contains(static_cast<double>(n))) {
    log_.at_value(path, range.requirement() + got(v));
    return std::nullopt;
  }
  return n;
}

std::optional<uint64_t> ValueReader::unsigned_integer(const Json& v, const std::string& path) {
  if (v.is_number_unsigned()) return v.get<uint64_t>();
  if (v.is_number_integer()) {  // nlohmann stores non-negative integers as unsigned
    log_.at_value(path, "must be >= 0" + got(v));
    return std::nullopt;
  }
  const double x = v.is_number_float() ? v.get<double>() : 0.5;
  if (!std::isfinite(x) || std::floor(x) != x) {
    log_.at_value(path, "must be an integer" + got(v));
    return std::nullopt;
  }
  if (x < 0) {
    log_.at_value(path, "must be >= 0" + got(v));
    return std::nullopt;
  }
  if (x >= 18446744073709551616.0) {
    log_.at_value(path, "is too large" + got(v));
    return std::nullopt;
  }
  return static_cast<uint64_t>(x);
}

std::optional<std::string> ValueReader::string(const Json& v, const std::string& path) {
  if (!v.is_string()) {
    log_.at_value(path, "must be a string" + got(v));
    return std::nullopt;
  }
  return v.get<std::string>();
}

std::optional<bool> ValueReader::boolean(const Json& v, const std::string& path) {
  if (!v.is_boolean()) {
    log_.at_value(path, "must be true or false" + got(v));
    return std::nullopt;
  }
  return v.get<bool>();
}

std::optional<std::string> ValueReader::choice(const Json& v, const std::string& path,
                                               const std::vector<std::string>& choices) {
  if (!v.is_string()) {
    log_.at_value(path, "must be one of " + quoted_list(choices) + got(v));
    return std::nullopt;
  }
  const std::string s = v.get<std::string>();
  if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  log_.at_value(path, "must be one of " + quoted_list(choices) + got(v) + did_you_mean(s, choices));
  return std::nullopt;
}

std::optional<std::vector<double>> ValueReader::numbers(const Json& v, const std::string& path,
                                                        std::size_t count, const std::string& shape,
                                                        Range range) {
  if (!v.is_array()) {
    log_.at_value(path,
                  "must be an array of " + std::to_string(count) + " numbers " + shape + got(v));
    return std::nullopt;
  }
  if (v.size() != count) {
    log_.at_value(path, "must have " + std::to_string(count) + " elements " + shape + ", got " +
                            std::to_string(v.size()));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (std::size_t i = 0; i < count; ++i) {
    const auto x = number(v[i], element_path(path, i), range);
    if (x) out.push_back(*x);
    ok = ok && x.has_value();
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<Vec2> ValueReader::vec2(const Json& v, const std::string& path) {
  const auto xy = numbers(v, path, 2, "[x, y]");
  if (!xy) return std::nullopt;
  return Vec2{static_cast<float>((*xy)[0]), static_cast<float>((*xy)[1])};
}

bool ValueReader::expect_object(const Json& v, const std::string& path) {
  if (v.is_object()) return true;
  log_.at_value(path, "must be an object" + got(v));
  return false;
}

bool ValueReader::expect_array(const Json& v, const std::string& path) {
  if (v.is_array()) return true;
  log_.at_value(path, "must be an array" + got(v));
  return false;
}

ObjectReader::ObjectReader(ValueReader& reader, const Json& v, std::string path,
                           std::vector<std::string> allowed)
    : reader_(reader),
      object_(reader.expect_object(v, path) ? &v : nullptr),
      path_(std::move(path)),
      allowed_(std::move(allowed)) {}

std::string ObjectReader::path(const std::string& key) const {
  return member_path(path_, key);
}

const Json* ObjectReader::get(const std::string& key) {
  if (!object_) return nullptr;
  const auto it = object_->find(key);
  return it == object_->end() ? nullptr : &*it;
}

const Json* ObjectReader::require(const std::string& key) {
  if (!object_) return nullptr;
  const Json* v = get(key);
  if (!v) reader_.log().at_value(path_, "missing required key \"" + key + "\"");
  return v;
}

std::optional<double> ObjectReader::number(const std::string& key, Range range) {
  const Json* v = get(key);
  return v ? reader_.number(*v, path(key), range) : std::nullopt;
}

std::optional<int64_t> ObjectReader::integer(const std::string& key, Range range) {
  const Json* v = get(key);
  return v ? reader_.integer(*v, path(key), range) : std::nullopt;
}

std::optional<std::string> ObjectReader::string(const std::string& key) {
  const Json* v = get(key);
  return v ? reader_.string(*v, path(key)) : std::nullopt;
}

std::optional<bool> ObjectReader::boolean(const std::string& key) {
  const Json* v = get(key);
  return v ? reader_.boolean(*v, path(key)) : std::nullopt;
}

std::optional<std::string> ObjectReader::choice(const std::string& key,
                                                const std::vector<std::string>& choices) {
  const Json* v = get(key);
  return v ? reader_.choice(*v, path(key), choices) : std::nullopt;
}

std::optional<Vec2> ObjectReader::vec2(const std::string& key) {
  const Json* v = get(key);
  return v ? reader_.vec2(*v, path(key)) : std::nullopt;
}

std::optional<Vec2> ObjectReader::required_vec2(const std::string& key) {
  const Json* v = require(key);
  return v ? reader_.vec2(*v, path(key)) : std::nullopt;
}

std::optional<double> ObjectReader::required_number(const std::string& key, Range range) {
  const Json* v = require(key);
  return v ? reader_.number(*v, path(key), range) : std::nullopt;
}

std::optional<std::string> ObjectReader::required_string(const std::string& key) {
  const Json* v = require(key);
  return v ? reader_.string(*v, path(key)) : std::nullopt;
}

void ObjectReader::set_inapplicable(std::vector<std::string> keys, std::string variant) {
  inapplicable_ = std::move(keys);
  variant_ = std::move(variant);
}

void ObjectReader::allow(const std::vector<std::string>& keys) {
  allowed_.insert(allowed_.end(), keys.begin(), keys.end());
}

void ObjectReader::finish() {
  if (!object_) return;
  for (const auto& item : object_->items()) {
    const std::string& key = item.key();
    if (std::find(allowed_.begin(), allowed_.end(), key) != allowed_.end()) continue;
    if (std::find(inapplicable_.begin(), inapplicable_.end(), key) != inapplicable_.end()) {
      reader_.log().at_key(path(key), "key \"" + key + "\" does not apply to " + variant_);
      continue;
    }
    reader_.log().at_key(path(key), "unknown key \"" + key + "\"" + did_you_mean(key, allowed_));
  }
}

}  // namespace ooze::scene_impl
