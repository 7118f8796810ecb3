// Collects scene issues and decides where each one is reported.
//
// Validation code only knows JSON paths. IssueLog turns a path into an origin and
// a position: a value that came from a --set override is reported against that
// override (no line:column, since it is not in the file); anything else against
// the file, at the position JsonLocator recorded for the path.
#pragma once

#include <string>
#include <vector>

#include "json_locator.hpp"
#include "ooze/scene.hpp"

namespace ooze::scene_impl {

class IssueLog {
 public:
  IssueLog(std::string file_origin, const JsonLocator* locator)
      : file_origin_(std::move(file_origin)), locator_(locator) {}

  // Marks the value at path (and everything below it) as set by an override.
  void add_override_path(const std::string& path, const std::string& origin);

  // A problem with the value at path (wrong type, out of range, missing key of
  // the object at path, ...): reported at the value.
  void at_value(const std::string& path, const std::string& message);
  // A problem with the key of the member at member: reported at the key, with
  // the path of the enclosing object.
  void at_key(const std::string& member, const std::string& message);
  // An issue with its origin already decided.
  void add(SceneIssue issue) { issues_.push_back(std::move(issue)); }

  bool empty() const { return issues_.empty(); }
  std::size_t size() const { return issues_.size(); }
  // Issues from the file first, by position, then those from overrides, in the
  // order found; exact duplicates removed.
  std::vector<SceneIssue> sorted() const;
  [[noreturn]] void throw_all() const;

 private:
  const std::string* override_origin(const std::string& path) const;

  struct OverridePath {
    std::string path;
    std::string origin;
  };
  std::string file_origin_;
  const JsonLocator* locator_;
  std::vector<OverridePath> overrides_;
  std::vector<SceneIssue> issues_;
};

}  // namespace ooze::scene_impl
