#include "io/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <regex>
#include <unordered_set>

#include "image/file_read.h"
#include "io/scene_description.h"

namespace coray {
namespace {

using Json = nlohmann::json;

[[noreturn]] void fail_json(const std::string& message) {
  throw SceneFileError(SceneFileError::Kind::kParse, message);
}

// nlohmann's message without its "[json.exception...] parse error at line 1, column 2: "
// prefix (the position is given in the file:line:column form instead).
std::string strip_nlohmann_prefix(const std::string& what) {
  std::size_t at = what.find("] ");
  std::string message = at == std::string::npos ? what : what.substr(at + 2);
  static const std::regex position_prefix("^parse error( at line [0-9]+, column [0-9]+)?: ");
  return std::regex_replace(message, position_prefix, "", std::regex_constants::format_first_only);
}

// The stack of open containers while parsing, to name the pointer of a duplicate key.
struct OpenJsonContainer {
  bool is_object = true;
  long index = -1;           // arrays: the element being parsed
  std::string key;           // objects: the member being parsed
  std::unordered_set<std::string> keys;
};

std::string open_containers_pointer(const std::vector<OpenJsonContainer>& open, std::size_t levels) {
  std::string pointer;
  for (std::size_t i = 0; i < levels; ++i)
    pointer = open[i].is_object ? json_pointer_child(pointer, open[i].key)
                                : json_pointer_child(pointer, std::size_t(open[i].index));
  return pointer;
}

// Edit distance, for "did you mean" hints on unknown keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string json_line_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < offset; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  return std::to_string(line) + ":" + std::to_string(offset - line_start + 1);
}

std::size_t json_depth_exceeded_at(std::string_view text, uint32_t max_depth) {
  uint64_t depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::string_view::npos;
}


std::string json_pointer_child(const std::string& pointer, const std::string& key) {
  std::string escaped;
  for (char c : key) {
    if (c == '~') escaped += "~0";
    else if (c == '/') escaped += "~1";
    else escaped += c;
  }
  return pointer + "/" + escaped;
}

std::string json_pointer_child(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

// A SAX pass before the DOM is built: nesting deeper than the limit and duplicate
// keys fail, with the JSON pointer of where they are. (nlohmann's callback parser
// would do this in one pass, but it scans an object's parent at the end of every
// object: quadratic in an array of objects, seconds for 80k instances.)
class JsonStructureCheck {
 public:
  using number_integer_t = Json::number_integer_t;
  using number_unsigned_t = Json::number_unsigned_t;
  using number_float_t = Json::number_float_t;
  using string_t = Json::string_t;
  using binary_t = Json::binary_t;

  JsonStructureCheck(const std::string& file_name, std::size_t max_depth) : file_name_(file_name), max_depth_(max_depth) {}

  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(number_integer_t) { return value(); }
  bool number_unsigned(number_unsigned_t) { return value(); }
  bool number_float(number_float_t, const string_t&) { return value(); }
  bool string(string_t&) { return value(); }
  bool binary(binary_t&) { return value(); }
  bool start_object(std::size_t) { return open(true); }
  bool start_array(std::size_t) { return open(false); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(string_t& key) {
    OpenJsonContainer& object = open_.back();
    if (!object.keys.insert(key).second)
      fail_json(file_name_ + ": " + json_pointer_child(open_containers_pointer(open_, open_.size() - 1), key) +
                ": duplicate key \"" + key + "\"");
    object.key = key;
    return true;
  }
  // A syntax error ends the pass; the DOM parse that follows reports it.
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) { return false; }

 private:
  bool value() {
    if (!open_.empty() && !open_.back().is_object) ++open_.back().index;
    return true;
  }
  bool open(bool is_object) {
    value();
    if (open_.size() >= max_depth_)
      fail_json(file_name_ + ": " + open_containers_pointer(open_, open_.size()) + ": nesting deeper than " +
                std::to_string(max_depth_) + " levels (the limit max_json_depth, device config)");
    open_.push_back({is_object, -1, {}, {}});
    return true;
  }
  bool close() {
    open_.pop_back();
    return true;
  }

  const std::string& file_name_;
  std::size_t max_depth_;
  std::vector<OpenJsonContainer> open_;
};

Json parse_json_text(const std::string& text, const std::string& file_name) {
  JsonStructureCheck check(file_name, current_read_limits().max_json_depth);
  Json::sax_parse(text, &check, nlohmann::detail::input_format_t::json, /*strict=*/true, /*ignore_comments=*/false);
  try {
    return Json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const Json::parse_error& e) {
    // e.byte counts from 1 and points at the offending character.
    fail_json(file_name + ":" + json_line_column(text, e.byte == 0 ? 0 : e.byte - 1) + ": " + strip_nlohmann_prefix(e.what()));
  } catch (const Json::out_of_range& e) {
    // Number overflow ("number overflow parsing '1e999'"): nlohmann gives no position,
    // so point at the first occurrence of the literal.
    std::string message = strip_nlohmann_prefix(e.what());
    std::string position;
    const std::size_t open_quote = message.find('\''), close_quote = message.rfind('\'');
    if (open_quote != std::string::npos && close_quote > open_quote + 1) {
      const std::size_t at = text.find(message.substr(open_quote + 1, close_quote - open_quote - 1));
      if (at != std::string::npos) position = ":" + json_line_column(text, at);
    }
    fail_json(file_name + position + ": " + message + " (the number does not fit a double)");
  } catch (const Json::exception& e) {
    fail_json(file_name + ": " + strip_nlohmann_prefix(e.what()));
  }
}

// ---------------------------------------------------------------------------
// JsonValue

void JsonValue::fail(const std::string& problem) const {
  fail_json(pointer_.empty() ? *file_ + ": " + problem : *file_ + ": " + pointer_ + ": " + problem);
}

const char* JsonValue::type_description() const {
  switch (value_->type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::string: return "a string";
    case Json::value_t::array: return "an array";
    case Json::value_t::object: return "an object";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

const std::string& JsonValue::string() const {
  if (!value_->is_string()) fail(std::string("expected a string, got ") + type_description());
  return value_->get_ref<const std::string&>();
}

bool JsonValue::boolean() const {
  if (!value_->is_boolean()) fail(std::string("expected true or false, got ") + type_description());
  return value_->get<bool>();
}

double JsonValue::number() const {
  if (!value_->is_number()) fail(std::string("expected a number, got ") + type_description());
  return value_->get<double>();
}

float JsonValue::to_float() const {
  const double d = number();
  if (!std::isfinite(float(d))) fail(value_->dump() + " does not fit a float (largest 3.4e38)");
  return float(d);
}

int64_t JsonValue::integer(int64_t lo, int64_t hi) const {
  if (!value_->is_number()) fail(std::string("expected an integer, got ") + type_description());
  bool in_range;
  if (value_->is_number_unsigned()) {
    in_range = value_->get<uint64_t>() <= uint64_t(std::max<int64_t>(hi, 0)) && (lo <= 0 || value_->get<uint64_t>() >= uint64_t(lo));
  } else if (value_->is_number_integer()) {
    const int64_t v = value_->get<int64_t>();
    in_range = v >= lo && v <= hi;
  } else {
    const double d = value_->get<double>();
    if (d != std::floor(d)) fail("expected an integer, got " + value_->dump());
    in_range = d >= double(lo) && d <= double(hi);
  }
  if (!in_range) fail(value_->dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return value_->is_number_unsigned() ? int64_t(value_->get<uint64_t>())
         : value_->is_number_integer() ? value_->get<int64_t>()
                                       : int64_t(value_->get<double>());
}

void JsonValue::floats(float* out, std::size_t n) const {
  if (!value_->is_array() || value_->size() != n)
    fail("expected an array of " + std::to_string(n) + " numbers, got " +
         (value_->is_array() ? "an array of " + std::to_string(value_->size()) : std::string(type_description())));
  for (std::size_t i = 0; i < n; ++i) out[i] = JsonValue((*value_)[i], *file_, json_pointer_child(pointer_, i)).to_float();
}

std::vector<JsonValue> JsonValue::elements() const {
  if (!value_->is_array()) fail(std::string("expected an array, got ") + type_description());
  std::vector<JsonValue> result;
  result.reserve(value_->size());
  for (std::size_t i = 0; i < value_->size(); ++i) result.emplace_back((*value_)[i], *file_, json_pointer_child(pointer_, i));
  return result;
}

int JsonValue::choice(std::initializer_list<const char*> choices) const {
  std::string listed;
  for (const char* c : choices) listed += (listed.empty() ? "\"" : ", \"") + std::string(c) + "\"";
  if (!value_->is_string()) fail("expected one of " + listed + ", got " + type_description());
  int index = 0;
  for (const char* c : choices) {
    if (value_->get_ref<const std::string&>() == c) return index;
    ++index;
  }
  fail("expected one of " + listed + ", got " + value_->dump());
}

// ---------------------------------------------------------------------------
// JsonObject

JsonObject::JsonObject(const JsonValue& value, std::initializer_list<const char*> allowed, const char* what)
    : value_(value) {
  if (!value.json().is_object()) value.fail(std::string("expected ") + what + " (an object), got " + value.type_description());
  for (const auto& item : value.json().items()) {
    const std::string& key = item.key();
    if (!key.empty() && key[0] == '_') continue;
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* k) { return key == k; }) != allowed.end()) continue;
    std::string known, hint;
    for (const char* k : allowed) {
      known += (known.empty() ? "" : ", ") + std::string(k);
      if (hint.empty() && edit_distance(key, k) <= 2) hint = std::string(" (did you mean \"") + k + "\"?)";
    }
    JsonValue(item.value(), value.file_name(), json_pointer_child(value.pointer(), key))
        .fail("unknown key \"" + key + "\" in " + what + hint + "; known keys: " + known);
  }
}

bool JsonObject::has(const char* key) const { return value_.json().contains(key); }

std::optional<JsonValue> JsonObject::find(const char* key) const {
  auto it = value_.json().find(key);
  if (it == value_.json().end()) return std::nullopt;
  return JsonValue(*it, value_.file_name(), json_pointer_child(value_.pointer(), key));
}

JsonValue JsonObject::at(const char* key) const {
  std::optional<JsonValue> v = find(key);
  if (!v) fail(std::string("missing required key \"") + key + "\"");
  return *v;
}

void JsonObject::forbid(const char* key, const std::string& reason) const {
  if (std::optional<JsonValue> v = find(key)) v->fail(std::string(key) + " " + reason);
}

float JsonObject::get_float(const char* key, float fallback) const {
  std::optional<JsonValue> v = find(key);
  return v ? v->to_float() : fallback;
}

bool JsonObject::get_bool(const char* key, bool fallback) const {
  std::optional<JsonValue> v = find(key);
  return v ? v->boolean() : fallback;
}

std::string JsonObject::get_string(const char* key, const std::string& fallback) const {
  std::optional<JsonValue> v = find(key);
  return v ? v->string() : fallback;
}

void JsonObject::get_rgb(const char* key, float out[3], bool scalar_ok) const {
  std::optional<JsonValue> v = find(key);
  if (!v) return;
  if (scalar_ok && v->json().is_number()) {
    out[0] = out[1] = out[2] = v->to_float();
    return;
  }
  if (!v->json().is_array())
    v->fail(std::string("expected an array of 3 numbers") + (scalar_ok ? " (or one number)" : "") + ", got " +
            v->type_description());
  v->floats(out, 3);
}

void JsonObject::fail_check(const std::string& problem,
                            std::initializer_list<std::pair<const char*, const char*>> renames) const {
  static const std::regex leading_field("^([A-Za-z_][A-Za-z0-9_.]*)(\\[([0-9]+)\\])?");
  std::smatch match;
  std::string pointer = value_.pointer();
  if (std::regex_search(problem, match, leading_field)) {
    std::string field = match[1].str();
    for (const auto& [from, to] : renames)
      if (field == from) field = to;
    const Json* node = &value_.json();
    bool complete = true;
    std::size_t start = 0;
    while (start <= field.size()) {
      const std::size_t dot = std::min(field.find('.', start), field.size());
      const std::string segment = field.substr(start, dot - start);
      if (!node->is_object() || !node->contains(segment)) {
        complete = false;
        break;
      }
      node = &(*node)[segment];
      pointer = json_pointer_child(pointer, segment);
      start = dot + 1;
    }
    if (complete && match[3].matched && node->is_array()) {
      const std::size_t index = std::stoul(match[3].str());
      if (index < node->size()) pointer = json_pointer_child(pointer, index);
    }
  }
  JsonValue(value_.json(), value_.file_name(), pointer).fail(problem);
}

}  // namespace coray
