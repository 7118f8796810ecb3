// JsonLocator: a position scanner for JSON text that nlohmann/json has already
// accepted. It is deliberately forgiving (it never diagnoses syntax: the parser
// did) and iterative, so deeply nested input cannot overflow the stack.
#include "json_locator.hpp"

#include <algorithm>
#include <set>

namespace ooze::scene_impl {

namespace {

bool is_continuation_byte(unsigned char c) {
  return (c & 0xC0) == 0x80;
}

bool has_bom(const std::string& text) {
  return text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
         static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF;
}

void append_utf8(std::string& out, unsigned long cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// Maps byte offsets to line:column with a table of line starts. The scanner
// asks for offsets in increasing order, so the column count carries on from
// the last answer on the same line: a document all on one line costs its
// length once, not its length for every value in it.
class LineTable {
 public:
  explicit LineTable(const std::string& text) : text_(text), bom_(has_bom(text)) {
    starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') starts_.push_back(i + 1);
  }

  TextPosition at(std::size_t offset) {
    offset = std::min(offset, text_.size());
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), offset) - 1;
    const int line = static_cast<int>(it - starts_.begin()) + 1;
    if (line != last_line_ || offset < last_offset_) {
      last_line_ = line;
      last_offset_ = *it;
      last_code_points_ = 0;
    }
    for (std::size_t i = last_offset_; i < offset; ++i)
      if (!is_continuation_byte(static_cast<unsigned char>(text_[i]))) ++last_code_points_;
    last_offset_ = offset;
    TextPosition p;
    p.line = line;
    p.column = last_code_points_ + 1;
    if (line == 1 && bom_ && offset >= 3) --p.column;  // the byte-order mark is invisible
    return p;
  }

 private:
  const std::string& text_;
  bool bom_;
  std::vector<std::size_t> starts_;
  // The last offset asked for, its line, and the code points before it on that line.
  int last_line_ = 0;
  std::size_t last_offset_ = 0;
  int last_code_points_ = 0;
};

// Values nested deeper than this are not recorded (their issues are reported at
// the deepest recorded ancestor): no scene nests anywhere near it, and paths of
// pathologically deep documents would otherwise take quadratic memory.
constexpr std::size_t kMaxRecordedDepth = 32;

class Scanner {
 public:
  explicit Scanner(const std::string& text) : text_(text), lines_(text) {
    if (has_bom(text)) i_ = 3;
  }

  template <class Record, class Duplicate>
  void run(Record record, Duplicate duplicate) {
    struct Frame {
      bool object;
      std::string path;
      std::size_t count = 0;
      std::set<std::string> keys;
    };
    std::vector<Frame> stack;
    std::string path;  // the path of the value about to be read
    TextPosition key_pos;
    bool have_key = false;

    for (;;) {
      // A value starts here.
      skip_ws();
      if (i_ >= text_.size()) return;
      const bool recorded = stack.size() <= kMaxRecordedDepth;
      if (recorded) {
        const TextPosition value_pos = lines_.at(i_);
        record(path, value_pos, have_key ? key_pos : value_pos);
      }
      have_key = false;
      const char c = text_[i_];
      bool value_done = true;
      if (c == '{' || c == '[') {
        ++i_;
        stack.push_back(Frame{c == '{', path, 0, {}});
        skip_ws();
        if (i_ < text_.size() && (text_[i_] == '}' || text_[i_] == ']')) {
          ++i_;
          stack.pop_back();
        } else if (c == '{') {
          value_done = false;
          if (!read_key(stack.back(), path, key_pos, duplicate, recorded)) return;
          have_key = true;
        } else {
          value_done = false;
          if (recorded) path = element_path(stack.back().path, 0);
        }
      } else if (c == '"') {
        read_string();
      } else {
        while (i_ < text_.size() && !is_delimiter(text_[i_]))
          ++i_;
      }
      if (!value_done) continue;

      // After a complete value: close containers or move to the next member.
      for (;;) {
        skip_ws();
        if (stack.empty() || i_ >= text_.size()) return;
        Frame& frame = stack.back();
        const bool members_recorded = stack.size() <= kMaxRecordedDepth;
        const char d = text_[i_++];
        if (d == ',') {
          if (frame.object) {
            if (!read_key(frame, path, key_pos, duplicate, members_recorded)) return;
            have_key = true;
          } else if (members_recorded) {
            path = element_path(frame.path, ++frame.count);
          }
          break;
        }
        stack.pop_back();  // '}' or ']'
      }
    }
  }

 private:
  static bool is_delimiter(char c) {
    return c == ',' || c == ']' || c == '}' || c == ' ' || c == '\t' || c == '\n' || c == '\r';
  }

  void skip_ws() {
    while (i_ < text_.size() &&
           (text_[i_] == ' ' || text_[i_] == '\t' || text_[i_] == '\n' || text_[i_] == '\r'))
      ++i_;
  }

  template <class Frame, class Duplicate>
  bool read_key(Frame& frame, std::string& path, TextPosition& key_pos, Duplicate duplicate,
                bool recorded) {
    skip_ws();
    if (i_ >= text_.size() || text_[i_] != '"') return false;
    if (recorded) key_pos = lines_.at(i_);
    const std::string key = read_string();
    skip_ws();
    if (i_ < text_.size() && text_[i_] == ':') ++i_;
    if (!recorded) return true;
    path = member_path(frame.path, key);
    if (!frame.keys.insert(key).second) duplicate(path, key, key_pos);
    return true;
  }

  unsigned hex4() {
    unsigned v = 0;
    for (int k = 0; k < 4 && i_ < text_.size(); ++k, ++i_) {
      const char h = text_[i_];
      v = v * 16 + static_cast<unsigned>(h >= 'a'   ? h - 'a' + 10
                                         : h >= 'A' ? h - 'A' + 10
                                                    : h - '0');
    }
    return v;
  }

  // Reads the string starting at the quote under i_ and returns it decoded.
  std::string read_string() {
    std::string out;
    ++i_;
    while (i_ < text_.size() && text_[i_] != '"') {
      const char c = text_[i_++];
      if (c != '\\') {
        out += c;
        continue;
      }
      if (i_ >= text_.size()) break;
      const char e = text_[i_++];
      switch (e) {
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          unsigned long cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00 && i_ + 1 < text_.size() && text_[i_] == '\\' &&
              text_[i_ + 1] == 'u') {
            i_ += 2;
            const unsigned long low = hex4();
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, cp);
          break;
        }
        default:
          out += e;
          break;  // '"', '\\', '/'
      }
    }
    if (i_ < text_.size()) ++i_;  // closing quote
    return out;
  }

  const std::string& text_;
  LineTable lines_;
  std::size_t i_ = 0;
};

}  // namespace

TextPosition position_of_offset(const std::string& text, std::size_t offset) {
  return LineTable(text).at(offset);
}

JsonLocator::JsonLocator(const std::string& text) {
  Scanner scanner(text);
  scanner.run(
      [this](const std::string& path, TextPosition value, TextPosition key) {
        entries_[path] = Entry{value, key};
      },
      [this](const std::string& path, const std::string& key, TextPosition pos) {
        duplicates_.push_back({path, key, pos});
      });
}

const JsonLocator::Entry* JsonLocator::find_nearest(const std::string& path) const {
  std::string p = path;
  for (;;) {
    const auto it = entries_.find(p);
    if (it != entries_.end()) return &it->second;
    if (p.empty()) return nullptr;
    p = parent_path(p);
  }
}

std::string JsonLocator::path_at(TextPosition position) const {
  for (const auto& [path, entry] : entries_)
    if (entry.value.line == position.line && entry.value.column == position.column) return path;
  return "";
}

TextPosition JsonLocator::value(const std::string& path) const {
  const Entry* e = find_nearest(path);
  return e ? e->value : TextPosition{};
}

TextPosition JsonLocator::key(const std::string& path) const {
  const auto it = entries_.find(path);
  if (it != entries_.end()) return it->second.key;
  return value(path);
}

std::string member_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string element_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string parent_path(const std::string& path) {
  const std::size_t cut = path.find_last_of(".[");
  return cut == std::string::npos ? std::string() : path.substr(0, cut);
}

}  // namespace ooze::scene_impl
