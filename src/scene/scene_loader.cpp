// parse_scene and load_scene: text -> syntax check -> positions -> overrides ->
// schema -> Scene, or one SceneLoadError with every issue found on the way.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "issues.hpp"
#include "json_locator.hpp"
#include "json_reader.hpp"
#include "overrides.hpp"
#include "scene_schema.hpp"
#include "suggest.hpp"

namespace ooze {

namespace {

using scene_impl::Json;

// Replays a failed parse through nlohmann's SAX interface, which (unlike the
// exception for an overflowing number) always reports where parsing stopped.
class SyntaxErrorFinder : public nlohmann::json_sax<Json> {
 public:
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t at, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    found = true;
    position = at;
    token = last_token;
    id = ex.id;
    what = ex.what();
    return false;
  }

  bool found = false;
  std::size_t position = 0;  // characters read, the failing one included
  std::string token;
  int id = 0;
  std::string what;
};

// nlohmann's explanation without its "[json.exception.parse_error.101] parse
// error at line 3, column 5: " prefix (the position is given our way) and
// without a leading "syntax error " that would repeat ours.
std::string explanation(const std::string& what) {
  std::string rest = what;
  const std::size_t bracket = rest.find("] ");
  if (bracket != std::string::npos) rest = rest.substr(bracket + 2);
  if (rest.compare(0, 11, "parse error") == 0) {
    const std::size_t colon = rest.find(": ");
    if (colon != std::string::npos) rest = rest.substr(colon + 2);
  }
  if (rest.compare(0, 13, "syntax error ") == 0) rest = rest.substr(13);
  return rest;
}

SceneIssue syntax_issue(const std::string& text, const std::string& origin,
                        const std::string& fallback_what) {
  SyntaxErrorFinder finder;
  Json::sax_parse(text, &finder);
  SceneIssue issue;
  issue.origin = origin;
  if (!finder.found) {  // cannot happen: the DOM parse failed on the same text
    issue.message = "syntax error: " + explanation(fallback_what);
    return issue;
  }
  if (finder.id == 406) {  // number overflow: point at the number itself
    const std::size_t start =
        finder.position >= finder.token.size() ? finder.position - finder.token.size() : 0;
    const scene_impl::TextPosition p = scene_impl::position_of_offset(text, start);
    issue.line = p.line;
    issue.column = p.column;
    issue.path = scene_impl::JsonLocator(text).path_at(p);
    issue.message = "number " + finder.token + " is out of range (numbers must be finite)";
    return issue;
  }
  const scene_impl::TextPosition p =
      scene_impl::position_of_offset(text, finder.position > 0 ? finder.position - 1 : 0);
  issue.line = p.line;
  issue.column = p.column;
  issue.message = "syntax error: " + explanation(finder.what);
  return issue;
}

std::string default_name(const std::string& origin) {
  const std::string stem = std::filesystem::path(origin).stem().string();
  return stem.empty() ? origin : stem;
}

[[noreturn]] void fail(const std::string& origin, const std::string& message) {
  SceneIssue issue;
  issue.origin = origin;
  issue.message = message;
  throw SceneLoadError({issue});
}

// A NUL byte ends the text for the JSON parser, which would then ignore
// whatever follows it: a scene is text, so it is refused where it stands.
void refuse_nul_bytes(const std::string& text, const std::string& origin) {
  const std::size_t at = text.find('\0');
  if (at == std::string::npos) return;
  SceneIssue issue;
  issue.origin = origin;
  issue.line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::size_t line_start = text.rfind('\n', at);
  issue.column = static_cast<int>(at - (line_start == std::string::npos ? 0 : line_start + 1)) + 1;
  issue.message = "contains a NUL byte: a scene file is text";
  throw SceneLoadError({issue});
}

}  // namespace

namespace scene_impl {

Json parse_json_document(const std::string& json_text, const std::string& origin) {
  refuse_nul_bytes(json_text, origin);
  try {
    return Json::parse(json_text);
  } catch (const Json::exception& e) {
    throw SceneLoadError({syntax_issue(json_text, origin, e.what())});
  }
}

void log_duplicate_keys(const JsonLocator& locator, const std::string& origin, IssueLog& log) {
  for (const auto& d : locator.duplicate_keys()) {
    SceneIssue issue;
    issue.origin = origin;
    issue.line = d.position.line;
    issue.column = d.position.column;
    issue.path = parent_path(d.path);
    issue.message = "duplicate key \"" + d.key + "\" (only one of them would be used)";
    log.add(std::move(issue));
  }
}

}  // namespace scene_impl

Scene parse_scene(const std::string& json_text, const std::string& origin,
                  const std::vector<std::string>& overrides) {
  Json doc = scene_impl::parse_json_document(json_text, origin);
  const scene_impl::JsonLocator locator(json_text);
  scene_impl::IssueLog log(origin, &locator);
  scene_impl::log_duplicate_keys(locator, origin, log);
  scene_impl::apply_overrides(doc, overrides, log);
  Scene scene = scene_impl::read_scene(doc, default_name(origin), log);
  if (!log.empty()) log.throw_all();
  return scene;
}

Scene load_scene(const std::string& file_or_builtin, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(file_or_builtin, ec);
  if (fs::is_regular_file(status)) {
    std::ifstream in(file_or_builtin, std::ios::binary);
    if (!in) fail(file_or_builtin, std::string("cannot read scene file: ") + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
      fail(file_or_builtin, std::string("cannot read scene file: ") + std::strerror(errno));
    return parse_scene(text.str(), file_or_builtin, overrides);
  }
  if (const BuiltinScene* builtin = find_builtin_scene(file_or_builtin))
    return parse_scene(builtin->json, builtin->name + ".json", overrides);
  if (fs::exists(status))
    fail(file_or_builtin, fs::is_directory(status) ? "cannot read scene file: it is a directory"
                                                   : "cannot read scene file: not a regular file");
  std::vector<std::string> names;
  for (const BuiltinScene& s : builtin_scenes())
    names.push_back(s.name);
  fail(file_or_builtin, "no such file or built-in scene (see 'ooze scenes')" +
                            scene_impl::did_you_mean(file_or_builtin, names));
}

}  // namespace ooze
