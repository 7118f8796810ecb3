#include "issues.hpp"

#include <algorithm>
#include <tuple>

namespace ooze {

std::string SceneIssue::format() const {
  std::string out = origin;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  out += ": ";
  if (!path.empty()) out += path + ": ";
  out += message;
  return out;
}

namespace {

std::string join_issues(const std::vector<SceneIssue>& issues) {
  std::string out;
  for (const SceneIssue& issue : issues) {
    if (!out.empty()) out += '\n';
    out += issue.format();
  }
  return out.empty() ? std::string("scene could not be loaded") : out;
}

}  // namespace

SceneLoadError::SceneLoadError(std::vector<SceneIssue> issues)
    : std::runtime_error(join_issues(issues)), issues_(std::move(issues)) {}

}  // namespace ooze

namespace ooze::scene_impl {

namespace {

// Whether prefix is path itself or one of its ancestors.
bool covers(const std::string& prefix, const std::string& path) {
  if (path.size() < prefix.size() || path.compare(0, prefix.size(), prefix) != 0) return false;
  return path.size() == prefix.size() || path[prefix.size()] == '.' || path[prefix.size()] == '[';
}

}  // namespace

void IssueLog::add_override_path(const std::string& path, const std::string& origin) {
  overrides_.push_back({path, origin});
}

const std::string* IssueLog::override_origin(const std::string& path) const {
  const OverridePath* best = nullptr;
  for (const OverridePath& o : overrides_)
    if (covers(o.path, path) && (!best || o.path.size() >= best->path.size())) best = &o;
  return best ? &best->origin : nullptr;
}

void IssueLog::at_value(const std::string& path, const std::string& message) {
  SceneIssue issue;
  issue.path = path;
  issue.message = message;
  if (const std::string* origin = override_origin(path)) {
    issue.origin = *origin;
  } else {
    issue.origin = file_origin_;
    if (locator_) {
      const TextPosition p = locator_->value(path);
      issue.line = p.line;
      issue.column = p.column;
    }
  }
  issues_.push_back(std::move(issue));
}

void IssueLog::at_key(const std::string& member, const std::string& message) {
  SceneIssue issue;
  issue.path = parent_path(member);
  issue.message = message;
  if (const std::string* origin = override_origin(member)) {
    issue.origin = *origin;
  } else {
    issue.origin = file_origin_;
    if (locator_) {
      const TextPosition p = locator_->key(member);
      issue.line = p.line;
      issue.column = p.column;
    }
  }
  issues_.push_back(std::move(issue));
}

std::vector<SceneIssue> IssueLog::sorted() const {
  std::vector<SceneIssue> out = issues_;
  const auto from_file = [this](const SceneIssue& i) { return i.origin == file_origin_; };
  std::stable_sort(out.begin(), out.end(), [&](const SceneIssue& a, const SceneIssue& b) {
    const bool fa = from_file(a), fb = from_file(b);
    if (fa != fb) return fa;
    if (!fa) return false;
    return std::tie(a.line, a.column) < std::tie(b.line, b.column);
  });
  std::vector<SceneIssue> unique;
  for (const SceneIssue& i : out) {
    const bool seen = std::any_of(unique.begin(), unique.end(), [&](const SceneIssue& u) {
      return u.origin == i.origin && u.line == i.line && u.column == i.column && u.path == i.path &&
             u.message == i.message;
    });
    if (!seen) unique.push_back(i);
  }
  return unique;
}

void IssueLog::throw_all() const {
  throw SceneLoadError(sorted());
}

}  // namespace ooze::scene_impl
