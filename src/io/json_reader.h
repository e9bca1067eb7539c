// Strict reading of JSON scene files with nlohmann::json: every failure becomes a
// SceneFileError kParse whose message names the file and where the problem is,
// "scene.json:12:7: ..." for syntax (line:column, 1-based) and
// "scene.json: /materials/2/diffuse/0: ..." (a JSON pointer, RFC 6901) for values.
//
// Strictness is the point: duplicate keys, unknown keys, a string where a number
// belongs, a number that does not fit a float and a fraction where an integer belongs
// are all errors, so that a typo never silently falls back to a default. Keys that
// start with '_' are comments and are ignored wherever keys are checked.
#pragma once
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace coray {

// Parses JSON text (RFC 8259, UTF-8). Throws SceneFileError kParse naming
// `file_name` and the line:column of a syntax error, or the pointer of a duplicate
// key. Nesting deeper than the max_json_depth limit in effect (image/file_read.h,
// default 64) is rejected before any value is built (no recursion can overflow).
nlohmann::json parse_json_text(const std::string& text, const std::string& file_name);

// The byte offset of the first '[' or '{' that opens a container deeper than
// max_depth levels, scanning text as JSON (brackets inside strings do not count), or
// npos when none does. Linear, no recursion, no allocation: a guard for parsers that
// recurse (tinygltf's).
std::size_t json_depth_exceeded_at(std::string_view text, uint32_t max_depth);

// "line:column" (1-based) of the byte at `offset` of text.
std::string json_line_column(std::string_view text, std::size_t offset);


// A JSON pointer (RFC 6901) one level down: escapes '~' and '/' in a key.
std::string json_pointer_child(const std::string& pointer, const std::string& key);
std::string json_pointer_child(const std::string& pointer, std::size_t index);

// A borrowed JSON value with its file and pointer, for messages. Valid while the
// parsed document lives.
class JsonValue {
 public:
  JsonValue(const nlohmann::json& value, const std::string& file_name, std::string pointer)
      : value_(&value), file_(&file_name), pointer_(std::move(pointer)) {}

  const nlohmann::json& json() const { return *value_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& file_name() const { return *file_; }
  // Throws SceneFileError kParse "<file>: <pointer>: <problem>" ("<file>: <problem>" at
  // the root).
  [[noreturn]] void fail(const std::string& problem) const;

  // A readable name of the value's JSON type for messages ("a string", "an array").
  const char* type_description() const;

  // Typed reads: each fails with "expected <what>, got <type>" when the type differs.
  const std::string& string() const;
  bool boolean() const;
  double number() const;  // any JSON number
  // A number that is finite in float (1e39 and 1e-50 are fine as JSON but the first
  // is not a float: error; the second rounds to 0).
  float to_float() const;
  // An integer (a JSON integer, or a number with no fractional part) in [lo, hi].
  int64_t integer(int64_t lo, int64_t hi) const;
  // An array of exactly n numbers, each to_float().
  void floats(float* out, std::size_t n) const;
  // An array (any length); its elements with their pointers.
  std::vector<JsonValue> elements() const;
  // One of `choices` (a string); returns its position. Error lists the choices.
  int choice(std::initializer_list<const char*> choices) const;

 private:
  const nlohmann::json* value_;
  const std::string* file_;
  std::string pointer_;
};

// A JSON object whose keys are all known. The constructor fails unless the value is
// an object and every key (except '_' comments) is in `allowed`; `what` names the
// object in messages ("a material").
class JsonObject {
 public:
  JsonObject(const JsonValue& value, std::initializer_list<const char*> allowed, const char* what);

  const JsonValue& value() const { return value_; }
  [[noreturn]] void fail(const std::string& problem) const { value_.fail(problem); }

  bool has(const char* key) const;
  std::optional<JsonValue> find(const char* key) const;
  JsonValue at(const char* key) const;  // a required key: fails when absent
  // Fails at `key` (when present) with "<key> <reason>", for keys that the object's
  // type makes meaningless ("applies to spot lights only").
  void forbid(const char* key, const std::string& reason) const;

  float get_float(const char* key, float fallback) const;
  bool get_bool(const char* key, bool fallback) const;
  std::string get_string(const char* key, const std::string& fallback) const;
  // Three floats: [a, b, c], or one number meaning [x, x, x] when `scalar_ok`.
  void get_rgb(const char* key, float out[3], bool scalar_ok = true) const;

  // Fails with a check_*() message ("diffuse[1] = 1.5 is outside [0, 1]") at the JSON
  // pointer of the field it names: the message's leading field path (after renames
  // from struct names to JSON keys, e.g. {"samples_per_pixel", "spp"}) is followed
  // down the object as far as the keys exist ("/materials/2/diffuse/1").
  [[noreturn]] void fail_check(const std::string& problem,
                               std::initializer_list<std::pair<const char*, const char*>> renames = {}) const;

 private:
  JsonValue value_;
};

}  // namespace coray
