// Where each value of a JSON text sits, by JSON path.
//
// nlohmann/json parses values but forgets their positions, and scene errors must
// point at the offending line and column. JsonLocator walks text that nlohmann has
// already accepted (so it need not diagnose syntax) and records, for every path
// such as "materials[2].viscosity_linear", the position of the value and of the
// key naming it. It also reports duplicate object keys, which nlohmann silently
// resolves to the last one.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace ooze::scene_impl {

// 1-based line and column; columns count UTF-8 code points, a tab counts as one.
struct TextPosition {
  int line = 0;
  int column = 0;
};

// The position of a byte offset (0-based) in text; an offset at or past the end
// gives the position just after the last character.
TextPosition position_of_offset(const std::string& text, std::size_t offset);

class JsonLocator {
 public:
  struct DuplicateKey {
    std::string path;       // path of the member, e.g. "domain.width"
    std::string key;        // the key itself, "width"
    TextPosition position;  // of the second (or later) occurrence of the key
  };

  JsonLocator() = default;
  // text must be valid JSON (as accepted by nlohmann::json::parse).
  explicit JsonLocator(const std::string& text);

  // The value at path, or at its nearest recorded ancestor ("" is the root).
  TextPosition value(const std::string& path) const;
  // The key of the object member at path; for array elements and the root,
  // the value's position.
  TextPosition key(const std::string& path) const;
  bool has(const std::string& path) const { return entries_.count(path) != 0; }
  // The path of the value that starts at position, or "" when none does.
  std::string path_at(TextPosition position) const;
  const std::vector<DuplicateKey>& duplicate_keys() const { return duplicates_; }

 private:
  struct Entry {
    TextPosition value;
    TextPosition key;
  };
  const Entry* find_nearest(const std::string& path) const;

  std::map<std::string, Entry> entries_;
  std::vector<DuplicateKey> duplicates_;
};

// "a" + "b" -> "a.b", "" + "b" -> "b"; index paths "a" + 2 -> "a[2]".
std::string member_path(const std::string& parent, const std::string& key);
std::string element_path(const std::string& parent, std::size_t index);
// The parent of a path: "a.b[2]" -> "a.b", "a.b" -> "a", "a" -> "".
std::string parent_path(const std::string& path);

}  // namespace ooze::scene_impl
