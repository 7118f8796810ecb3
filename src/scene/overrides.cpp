#include "overrides.hpp"

#include <algorithm>
#include <cctype>

namespace ooze::scene_impl {

namespace {

bool is_index(const std::string& s) {
  return !s.empty() && s.size() <= 9 &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = key.find('.', start);
    out.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return out;
    start = dot + 1;
  }
}

Json parse_value(const std::string& text) {
  Json v = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (v.is_discarded()) return Json(text);
  return v;
}

struct Failure {
  std::string path;
  std::string message;
};

// Applies one override to doc; returns the paths written, or a failure.
bool apply_one(Json& doc, const std::vector<std::string>& segments, const Json& value,
               std::vector<std::string>& written, Failure& failure) {
  Json* node = &doc;
  std::string path;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const std::string& seg = segments[k];
    const bool last = k + 1 == segments.size();
    if (node->is_object()) {
      const std::string member = member_path(path, seg);
      if (last) {
        (*node)[seg] = value;
        written.push_back(member);
        return true;
      }
      if (!node->contains(seg)) {
        const bool materials = path.empty() && seg == "materials";
        (*node)[seg] = materials ? Json::array() : Json::object();
        written.push_back(member);
      }
      node = &(*node)[seg];
      path = member;
    } else if (node->is_array()) {
      std::size_t index = 0;
      if (is_index(seg)) {
        index = std::stoul(seg);
        if (index >= node->size()) {
          failure = {path, "index " + seg + " is out of range (the array has " +
                               std::to_string(node->size()) + " elements)"};
          return false;
        }
      } else {
        std::size_t matches = 0;
        for (std::size_t i = 0; i < node->size(); ++i) {
          const Json& e = (*node)[i];
          // An unnamed body answers to its default name, body<index>.
          const bool named =
              e.is_object() &&
              (e.contains("name") ? e["name"] == seg
                                  : path == "bodies" && seg == "body" + std::to_string(i));
          if (named) {
            if (matches++ == 0) index = i;
          }
        }
        if (matches > 1) {
          failure = {path, "several elements are named \"" + seg + "\"; use an index"};
          return false;
        }
        if (matches == 0) {
          if (path != "materials") {
            failure = {path, "no element is named \"" + seg + "\""};
            return false;
          }
          node->push_back(Json::object({{"name", seg}}));
          index = node->size() - 1;
          written.push_back(element_path(path, index));
        }
      }
      const std::string element = element_path(path, index);
      if (last) {
        (*node)[index] = value;
        written.push_back(element);
        return true;
      }
      node = &(*node)[index];
      path = element;
    } else {
      failure = {path, "is " +
                           std::string(node->is_null() ? "null" : "a " + json_type_name(*node)) +
                           ", so it has no member \"" + seg + "\""};
      return false;
    }
  }
  return true;
}

}  // namespace

void apply_overrides(Json& doc, const std::vector<std::string>& overrides, IssueLog& log) {
  for (const std::string& text : overrides) {
    const std::string origin = "--set " + text;
    const auto fail = [&](const std::string& path, const std::string& message) {
      SceneIssue issue;
      issue.origin = origin;
      issue.path = path;
      issue.message = message;
      log.add(std::move(issue));
    };
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos) {
      fail("", "expected KEY=VALUE, e.g. --set gravity=[0,0]");
      continue;
    }
    const std::string key = text.substr(0, eq);
    const std::vector<std::string> segments = split_key(key);
    if (std::any_of(segments.begin(), segments.end(),
                    [](const std::string& s) { return s.empty(); })) {
      fail("", "KEY \"" + key + "\" must be a dotted path such as materials.water.density");
      continue;
    }
    if (!doc.is_object()) {
      fail("", "the scene is not a JSON object");
      continue;
    }
    Json edited = doc;
    std::vector<std::string> written;
    Failure failure;
    if (!apply_one(edited, segments, parse_value(text.substr(eq + 1)), written, failure)) {
      fail(failure.path, failure.message);
      continue;
    }
    doc = std::move(edited);
    for (const std::string& path : written)
      log.add_override_path(path, origin);
  }
}

}  // namespace ooze::scene_impl
