#include "io/brdf_file.h"
#include "io/scene_path.h"
#include "math/constants.h"
#include "math/number_text.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace coray {

namespace {

constexpr uint32_t kMaxNameBytes = 4096;
constexpr const char* kTextMagic = "coray_brdf_text";

[[noreturn]] void parse_error(const std::string& where, const std::string& message) {
  throw SceneFileError(SceneFileError::Kind::kParse, where + ": " + message);
}

// Regular files only, within max_file_bytes (a folder, FIFO or device is kIo naming it).
std::string read_whole_file(const std::string& path) { return read_file_text(path, "BRDF file"); }

std::string degrees_text(double rad) {
  std::ostringstream s;
  s.precision(4);
  s << rad << " rad (" << rad * 180.0 / kPi << " deg)";
  return s.str();
}

// Where an incident node lies, for messages: "theta_in = 1.5 rad (86 deg)[, phi_in = ...]".
std::string incident_node_text(const BrdfTable& table, int64_t node) {
  if (table.kind() != BrdfTableKind::kAnisotropic)
    return "theta_in = " + degrees_text(table.axis(0)[std::size_t(node)]);
  const int64_t n1 = int64_t(table.axis(1).size());
  return "theta_in = " + degrees_text(table.axis(0)[std::size_t(node / n1)]) +
         ", phi_in = " + degrees_text(table.axis(1)[std::size_t(node % n1)]);
}

// The energy policy of brdf_file.h, applied to a freshly read table.
void apply_energy_policy(BrdfTable& table, BrdfEnergyPolicy energy, const std::string& where) {
  const BrdfTable::MaxAlbedo m = table.max_albedo();
  if (m.value <= 1.0 + kBrdfAlbedoTolerance) return;
  if (energy == BrdfEnergyPolicy::kRenormalize) {
    renormalize_energy(table);
    return;
  }
  static const char* const kChannel[3] = {"r", "g", "b"};
  std::ostringstream msg;
  msg.precision(6);
  msg << "the table reflects more energy than it receives: directional albedo " << m.value << " (channel "
      << kChannel[m.channel] << ") at " << incident_node_text(table, m.incident_node) << " exceeds 1 + "
      << kBrdfAlbedoTolerance;
  parse_error(where, msg.str());
}

// ---------------------------------------------------------------------------
// Binary form

uint32_t load_u32(const char* p) {
  const auto* u = reinterpret_cast<const unsigned char*>(p);
  return uint32_t(u[0]) | (uint32_t(u[1]) << 8) | (uint32_t(u[2]) << 16) | (uint32_t(u[3]) << 24);
}
float load_f32(const char* p) { return std::bit_cast<float>(load_u32(p)); }
void append_u32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(char((v >> (8 * i)) & 0xffu));
}
void append_f32(std::string& out, float v) { append_u32(out, std::bit_cast<uint32_t>(v)); }

struct ByteCursor {
  const std::string& bytes;
  const std::string& name;
  std::size_t pos = 0;

  std::string where(std::size_t at) const { return name + ": byte " + std::to_string(at); }
  void need(std::size_t n, const char* what) const {
    if (bytes.size() - pos < n)
      parse_error(where(pos), std::string("truncated: expected ") + what + " (" + std::to_string(n) +
                                  " bytes), the file ends at byte " + std::to_string(bytes.size()));
  }
  uint32_t u32(const char* what) {
    need(4, what);
    const uint32_t v = load_u32(bytes.data() + pos);
    pos += 4;
    return v;
  }
};

// Checks one axis value as BrdfTable::check would, with the value's position.
// `where` makes the position text, only when there is an error.
template <class Where>
void check_axis_value(BrdfTableKind kind, int k, const std::vector<float>& a, std::size_t i, const Where& where) {
  const float hi = brdf_axis_max(kind, k);
  const bool in_domain = std::isfinite(a[i]) && a[i] >= 0.0f && a[i] <= hi;
  const bool increasing = i == 0 || a[i] > a[i - 1];
  if (in_domain && increasing) return;
  const std::string what = std::string("axis ") + std::to_string(k) + " (" + brdf_axis_name(kind, k) + ") value " +
                           std::to_string(i) + " = " + number_text(a[i]);
  if (!in_domain) parse_error(where(), what + " is outside [0, " + number_text(hi) + "]");
  parse_error(where(), what + " is not greater than value " + std::to_string(i - 1) + " = " + number_text(a[i - 1]));
}

template <class Where>
void check_rgb_value(float v, std::size_t i, const Where& where) {
  if (std::isfinite(v) && v >= 0.0f) return;
  static const char* const kChannel[3] = {"r", "g", "b"};
  const std::string what = "rgb value " + std::to_string(i) + " (node " + std::to_string(i / 3) + ", " +
                           kChannel[i % 3] + ") = " + number_text(v);
  parse_error(where(), what + (std::isfinite(v) ? " is negative" : " is not finite"));
}

BrdfTable make_table(BrdfTableKind kind, std::vector<std::vector<float>> axes, const std::vector<float>& rgb,
                     std::string table_name, const std::string& where) {
  try {
    return BrdfTable(kind, std::move(axes), rgb, std::move(table_name));
  } catch (const std::invalid_argument& e) {
    parse_error(where, e.what());
  }
}

BrdfTable parse_binary(const std::string& bytes, const std::string& name, BrdfEnergyPolicy energy) {
  ByteCursor in{bytes, name};
  in.need(8, "the magic");
  in.pos = 8;
  std::size_t at = in.pos;
  const uint32_t version = in.u32("the version");
  if (version != kBrdfFileVersion)
    parse_error(in.where(at), "version " + std::to_string(version) + " is not supported (this reader reads " +
                                  std::to_string(kBrdfFileVersion) + ")");
  at = in.pos;
  const uint32_t kind_value = in.u32("the kind");
  const BrdfTableKind kind = BrdfTableKind(kind_value);
  const int axis_count = brdf_axis_count(kind);
  if (axis_count == 0) parse_error(in.where(at), "kind " + std::to_string(kind_value) + " is not 1, 2 or 3");
  at = in.pos;
  const uint32_t stored_axes = in.u32("the axis count");
  if (stored_axes != uint32_t(axis_count))
    parse_error(in.where(at), "axis count " + std::to_string(stored_axes) + " does not match kind " +
                                  brdf_kind_name(kind) + " (" + std::to_string(axis_count) + " axes)");
  uint32_t size[4] = {0, 0, 0, 0};
  int64_t nodes = 1, axis_values = 0;
  for (int k = 0; k < axis_count; ++k) {
    at = in.pos;
    size[k] = in.u32("an axis size");
    if (size[k] < 2 || size[k] > uint32_t(kBrdfMaxAxisSize))
      parse_error(in.where(at), "axis " + std::to_string(k) + " (" + brdf_axis_name(kind, k) + ") size " +
                                    std::to_string(size[k]) + " is outside [2, " + std::to_string(kBrdfMaxAxisSize) + "]");
    nodes *= int64_t(size[k]);
    axis_values += int64_t(size[k]);
    if (nodes > kBrdfMaxNodeCount)
      parse_error(in.where(at), "the table has more than " + std::to_string(kBrdfMaxNodeCount) + " nodes");
  }
  at = in.pos;
  const uint32_t name_bytes = in.u32("the name length");
  if (name_bytes > kMaxNameBytes)
    parse_error(in.where(at), "name length " + std::to_string(name_bytes) + " exceeds " + std::to_string(kMaxNameBytes));
  in.need(name_bytes, "the name");
  std::string table_name = bytes.substr(in.pos, name_bytes);
  in.pos += name_bytes;
  const std::size_t expected = std::size_t(4 * axis_values + 12 * nodes);
  const std::size_t present = bytes.size() - in.pos;
  if (present < expected)
    parse_error(in.where(in.pos), "truncated: " + std::to_string(axis_count) + " axes and " + std::to_string(nodes) +
                                      " nodes need " + std::to_string(expected) + " more bytes, the file has " +
                                      std::to_string(present));
  if (present > expected)
    parse_error(in.where(in.pos + expected), std::to_string(present - expected) + " trailing bytes after the data");
  std::vector<std::vector<float>> axes(static_cast<std::size_t>(axis_count));
  for (int k = 0; k < axis_count; ++k) {
    std::vector<float>& a = axes[std::size_t(k)];
    a.resize(size[k]);
    for (std::size_t i = 0; i < a.size(); ++i) {
      a[i] = load_f32(bytes.data() + in.pos);
      check_axis_value(kind, k, a, i, [&] { return in.where(in.pos); });
      in.pos += 4;
    }
  }
  const std::size_t data_at = in.pos;
  std::vector<float> rgb(std::size_t(3 * nodes));
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    rgb[i] = load_f32(bytes.data() + in.pos);
    check_rgb_value(rgb[i], i, [&] { return in.where(in.pos); });
    in.pos += 4;
  }
  BrdfTable table = make_table(kind, std::move(axes), rgb, std::move(table_name), in.where(data_at));
  apply_energy_policy(table, energy, name);
  return table;
}

// ---------------------------------------------------------------------------
// Text form

struct Token {
  std::string_view text;
  int line = 0, column = 0;
};

// Whitespace-separated tokens with their line:column; '#' starts a comment to the end
// of its line.
class TextTokens {
 public:
  TextTokens(const std::string& bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  std::string where(const Token& t) const {
    return name_ + ":" + std::to_string(t.line) + ":" + std::to_string(t.column);
  }
  std::string where_here() const { return name_ + ":" + std::to_string(line_) + ":" + std::to_string(column()); }

  bool next(Token& t) {
    skip_space();
    if (pos_ >= bytes_.size()) return false;
    const std::size_t start = pos_;
    t.line = line_;
    t.column = column();
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_]) && bytes_[pos_] != '#') ++pos_;
    t.text = std::string_view(bytes_).substr(start, pos_ - start);
    return true;
  }
  Token expect(const char* what) {
    Token t;
    if (!next(t)) parse_error(where_here(), std::string("unexpected end of file, expected ") + what);
    return t;
  }
  void expect_word(const char* word) {
    const Token t = expect(word);
    if (t.text != word)
      parse_error(where(t), std::string("expected '") + word + "', got '" + std::string(t.text.substr(0, 40)) + "'");
  }
  // The rest of the current line after the last token, comment removed, trimmed.
  std::string rest_of_line() {
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
    std::string s = bytes_.substr(start, pos_ - start);
    const std::size_t hash = s.find('#');
    if (hash != std::string::npos) s.resize(hash);
    const std::size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  uint64_t unsigned_value(const char* what, uint64_t max) {
    const Token t = expect(what);
    uint64_t v = 0;
    const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size())
      parse_error(where(t), std::string("expected ") + what + ", got '" + std::string(t.text.substr(0, 40)) + "'");
    if (v > max) parse_error(where(t), std::string(what) + " " + std::to_string(v) + " exceeds " + std::to_string(max));
    return v;
  }
  float float_value(const char* what, Token& t) {
    t = expect(what);
    float v = 0.0f;
    const auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
    if (r.ptr != t.text.data() + t.text.size() || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
      parse_error(where(t), std::string("expected ") + what + ", got '" + std::string(t.text.substr(0, 40)) + "'");
    if (r.ec == std::errc::result_out_of_range && std::fabs(std::strtod(std::string(t.text).c_str(), nullptr)) > 1.0)
      parse_error(where(t), std::string(what) + " " + std::string(t.text.substr(0, 40)) + " is out of the float range");
    return v;
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
  int column() const { return int(pos_ - line_start_) + 1; }
  void skip_space() {
    while (pos_ < bytes_.size()) {
      const char c = bytes_[pos_];
      if (c == '\n') {
        ++pos_;
        ++line_;
        line_start_ = pos_;
      } else if (is_space(c)) {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < bytes_.size() && bytes_[pos_] != '\n') ++pos_;
      } else {
        return;
      }
    }
  }

  const std::string& bytes_;
  const std::string& name_;
  std::size_t pos_ = 0, line_start_ = 0;
  int line_ = 1;
};

BrdfTable parse_text(const std::string& bytes, const std::string& name, BrdfEnergyPolicy energy) {
  TextTokens in(bytes, name);
  Token t;
  if (!in.next(t) || t.text != kTextMagic)
    parse_error(name, std::string("not a coray BRDF table: it starts with neither the binary magic nor '") +
                          kTextMagic + "'");
  const Token version_token = in.expect("the version");
  if (version_token.text != std::to_string(kBrdfFileVersion))
    parse_error(in.where(version_token), "version '" + std::string(version_token.text.substr(0, 40)) +
                                             "' is not supported (this reader reads " +
                                             std::to_string(kBrdfFileVersion) + ")");
  in.expect_word("kind");
  const Token kind_token = in.expect("a kind");
  BrdfTableKind kind = BrdfTableKind::kIsotropic;
  bool known = false;
  for (BrdfTableKind k : {BrdfTableKind::kIsotropic, BrdfTableKind::kIsotropicFull, BrdfTableKind::kAnisotropic})
    if (kind_token.text == brdf_kind_name(k)) {
      kind = k;
      known = true;
    }
  if (!known)
    parse_error(in.where(kind_token), "kind '" + std::string(kind_token.text.substr(0, 40)) +
                                          "' is not isotropic, isotropic_full or anisotropic");
  const int axis_count = brdf_axis_count(kind);
  std::string table_name;
  Token word = in.expect("'name' or 'axis'");
  if (word.text == "name") {
    table_name = in.rest_of_line();
    if (table_name.size() > kMaxNameBytes) parse_error(in.where(word), "the name is longer than 4096 bytes");
    word = in.expect("'axis'");
  }
  std::vector<std::vector<float>> axes(static_cast<std::size_t>(axis_count));
  int64_t nodes = 1;
  for (int k = 0; k < axis_count; ++k) {
    if (k > 0) word = in.expect("'axis'");
    if (word.text != "axis")
      parse_error(in.where(word), "expected 'axis', got '" + std::string(word.text.substr(0, 40)) + "'");
    const Token axis_name = in.expect("an axis name");
    if (axis_name.text != brdf_axis_name(kind, k))
      parse_error(in.where(axis_name), "axis " + std::to_string(k) + " of " + "an " + brdf_kind_name(kind) +
                                           " table is " + brdf_axis_name(kind, k) + ", got '" +
                                           std::string(axis_name.text.substr(0, 40)) + "'");
    const uint64_t n = in.unsigned_value("an axis size", uint64_t(kBrdfMaxAxisSize));
    if (n < 2) parse_error(in.where(axis_name), "axis " + std::string(axis_name.text) + " has " + std::to_string(n) +
                                                    " values, not 2 to " + std::to_string(kBrdfMaxAxisSize));
    nodes *= int64_t(n);
    if (nodes > kBrdfMaxNodeCount)
      parse_error(in.where(axis_name), "the table has more than " + std::to_string(kBrdfMaxNodeCount) + " nodes");
    std::vector<float>& a = axes[std::size_t(k)];
    for (std::size_t i = 0; i < n; ++i) {
      Token value;
      a.push_back(in.float_value("an axis value", value));
      check_axis_value(kind, k, a, i, [&] { return in.where(value); });
    }
  }
  in.expect_word("data");
  std::vector<float> rgb;  // grows with the values present, never reserved from the sizes
  Token data_start;
  for (int64_t i = 0; i < 3 * nodes; ++i) {
    Token value;
    rgb.push_back(in.float_value("an rgb value", value));
    if (i == 0) data_start = value;
    check_rgb_value(rgb.back(), std::size_t(i), [&] { return in.where(value); });
  }
  in.expect_word("end");
  if (in.next(t)) parse_error(in.where(t), "unexpected '" + std::string(t.text.substr(0, 40)) + "' after 'end'");
  BrdfTable table = make_table(kind, std::move(axes), rgb, std::move(table_name), in.where(data_start));
  apply_energy_policy(table, energy, name);
  return table;
}

// ---------------------------------------------------------------------------
// MERL fit CSVs

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (std::string& f : fields) {
    while (!f.empty() && (f.back() == '\r' || f.back() == ' ')) f.pop_back();
    while (!f.empty() && f.front() == ' ') f.erase(f.begin());
  }
  return fields;
}

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> row_lines;
};

CsvTable read_csv(const std::string& path) {
  const std::string bytes = read_whole_file(path);
  CsvTable csv;
  std::istringstream in(bytes);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (line.find('"') != std::string::npos)
      parse_error(path + ":" + std::to_string(line_number), "quoted CSV fields are not supported");
    std::vector<std::string> fields = split_csv_line(line);
    if (csv.header.empty()) {
      csv.header = std::move(fields);
      continue;
    }
    if (fields.size() != csv.header.size())
      parse_error(path + ":" + std::to_string(line_number), std::to_string(fields.size()) + " fields, the header has " +
                                                                std::to_string(csv.header.size()));
    csv.rows.push_back(std::move(fields));
    csv.row_lines.push_back(line_number);
  }
  if (csv.header.empty()) parse_error(path, "empty file");
  if (csv.rows.empty()) parse_error(path, "no rows after the header");
  return csv;
}

void expect_header(const CsvTable& csv, const std::vector<std::string>& expected, const std::string& path) {
  if (csv.header != expected) {
    for (std::size_t i = 0; i < std::max(csv.header.size(), expected.size()); ++i) {
      const std::string got = i < csv.header.size() ? csv.header[i] : "(none)";
      const std::string want = i < expected.size() ? expected[i] : "(none)";
      if (got != want) parse_error(path + ":1", "column " + std::to_string(i + 1) + " is '" + got + "', expected '" + want + "'");
    }
  }
}

double csv_number(const CsvTable& csv, std::size_t row, std::size_t column, const std::string& path) {
  const std::string& s = csv.rows[row][column];
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  const std::string where = path + ":" + std::to_string(csv.row_lines[row]);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    parse_error(where, "column '" + csv.header[column] + "' = '" + s + "' is not a number");
  if (!std::isfinite(v)) parse_error(where, "column '" + csv.header[column] + "' = '" + s + "' is not finite");
  return v;
}

std::vector<std::string> sgd_header() {
  std::vector<std::string> h = {"name", "other_name"};
  for (const char* f : {"rhoD", "rhoS", "alpha", "p", "f0", "f1", "kap", "lambda", "c", "k", "theta0", "error"})
    for (const char* c : {"_r", "_g", "_b"}) h.push_back(std::string(f) + c);
  return h;
}

std::vector<std::string> abc_header() {
  return {"name", "kD_r", "kD_g", "kD_b", "A_r", "A_g", "A_b", "B", "C", "ior"};
}

std::vector<SgdFit> sgd_fits_from(const CsvTable& csv, const std::string& path) {
  expect_header(csv, sgd_header(), path);
  std::vector<SgdFit> fits;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    SgdFit f;
    f.name = csv.rows[r][0];
    f.other_name = csv.rows[r][1];
    if (f.name.empty()) parse_error(path + ":" + std::to_string(csv.row_lines[r]), "column 'name' is empty");
    double* fields[12] = {f.rho_d, f.rho_s, f.alpha, f.p, f.f0, f.f1, f.kap, f.lambda, f.c, f.k, f.theta0, f.error};
    for (int i = 0; i < 12; ++i)
      for (int c = 0; c < 3; ++c) fields[i][c] = csv_number(csv, r, std::size_t(2 + 3 * i + c), path);
    fits.push_back(std::move(f));
  }
  return fits;
}

std::vector<AbcFit> abc_fits_from(const CsvTable& csv, const std::string& path) {
  expect_header(csv, abc_header(), path);
  std::vector<AbcFit> fits;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    AbcFit f;
    f.name = csv.rows[r][0];
    if (f.name.empty()) parse_error(path + ":" + std::to_string(csv.row_lines[r]), "column 'name' is empty");
    for (int c = 0; c < 3; ++c) {
      f.kd[c] = csv_number(csv, r, std::size_t(1 + c), path);
      f.a[c] = csv_number(csv, r, std::size_t(4 + c), path);
    }
    f.b = csv_number(csv, r, 7, path);
    f.c = csv_number(csv, r, 8, path);
    f.ior = csv_number(csv, r, 9, path);
    if (f.ior < 1.0)
      parse_error(path + ":" + std::to_string(csv.row_lines[r]), "column 'ior' = " + csv.rows[r][9] + " is below 1");
    fits.push_back(std::move(f));
  }
  return fits;
}

ImportedBrdf import_table(std::string name, BrdfTable table) {
  ImportedBrdf out;
  out.name = std::move(name);
  out.energy = renormalize_energy(table);
  out.table = std::make_shared<const BrdfTable>(std::move(table));
  return out;
}

// ---------------------------------------------------------------------------
// Mitsuba tensor files

struct TensorField {
  std::string name;
  uint8_t dtype = 0;
  uint64_t offset = 0;
  std::vector<uint64_t> shape;
  uint64_t count = 0;  // elements
};

// Bytes per element of Mitsuba's Struct::Type (1 uint8, 2 int8, 3 uint16, 4 int16,
// 5 uint32, 6 int32, 7 uint64, 8 int64, 9 float16, 10 float32, 11 float64); 0 unknown.
int dtype_size(uint8_t dtype) {
  static const int kSize[12] = {0, 1, 1, 2, 2, 4, 4, 8, 8, 2, 4, 8};
  return dtype < 12 ? kSize[dtype] : 0;
}

uint64_t load_u64(const char* p) { return uint64_t(load_u32(p)) | (uint64_t(load_u32(p + 4)) << 32); }

std::vector<TensorField> parse_tensor_fields(const std::string& bytes, const std::string& name) {
  ByteCursor in{bytes, name};
  in.need(12, "the magic 'tensor_file'");
  if (std::memcmp(bytes.data(), "tensor_file\0", 12) != 0) parse_error(in.where(0), "not a tensor file (bad magic)");
  in.pos = 12;
  in.need(2, "the version");
  const int major = static_cast<unsigned char>(bytes[12]);
  if (major != 1) parse_error(in.where(12), "tensor file version " + std::to_string(major) + " is not supported (1)");
  in.pos = 14;
  std::size_t at = in.pos;
  const uint32_t count = in.u32("the field count");
  if (count > 1024) parse_error(in.where(at), "field count " + std::to_string(count) + " exceeds 1024");
  std::vector<TensorField> fields;
  for (uint32_t f = 0; f < count; ++f) {
    TensorField field;
    at = in.pos;
    in.need(2, "a field name length");
    const uint32_t name_len = uint32_t(static_cast<unsigned char>(bytes[in.pos])) |
                              (uint32_t(static_cast<unsigned char>(bytes[in.pos + 1])) << 8);
    in.pos += 2;
    in.need(name_len, "a field name");
    field.name = bytes.substr(in.pos, name_len);
    in.pos += name_len;
    in.need(3, "a field's dimension count and type");
    const uint32_t ndim = uint32_t(static_cast<unsigned char>(bytes[in.pos])) |
                          (uint32_t(static_cast<unsigned char>(bytes[in.pos + 1])) << 8);
    field.dtype = static_cast<uint8_t>(bytes[in.pos + 2]);
    if (ndim > 8) parse_error(in.where(in.pos), "field '" + field.name + "' has " + std::to_string(ndim) + " dimensions (at most 8)");
    if (dtype_size(field.dtype) == 0)
      parse_error(in.where(in.pos + 2), "field '" + field.name + "' has unknown type " + std::to_string(field.dtype));
    in.pos += 3;
    in.need(8 + 8 * std::size_t(ndim), "a field's offset and shape");
    field.offset = load_u64(bytes.data() + in.pos);
    in.pos += 8;
    field.count = 1;
    for (uint32_t d = 0; d < ndim; ++d) {
      const uint64_t s = load_u64(bytes.data() + in.pos);
      in.pos += 8;
      field.shape.push_back(s);
      if (s != 0 && field.count > (uint64_t(1) << 40) / s)
        parse_error(in.where(at), "field '" + field.name + "' is larger than the file");
      field.count *= s;
    }
    const uint64_t nbytes = field.count * uint64_t(dtype_size(field.dtype));
    if (field.offset > bytes.size() || nbytes > bytes.size() - field.offset)
      parse_error(in.where(at), "field '" + field.name + "' (" + std::to_string(nbytes) + " bytes at offset " +
                                    std::to_string(field.offset) + ") lies outside the file of " +
                                    std::to_string(bytes.size()) + " bytes");
    fields.push_back(std::move(field));
  }
  return fields;
}

const TensorField& find_field(const std::vector<TensorField>& fields, const char* field, const std::string& name) {
  for (const TensorField& f : fields)
    if (f.name == field) return f;
  parse_error(name, std::string("no field '") + field + "'");
}

// A grid field: float32 of shape (k, N) with k = 0 (absent: the uniform default on
// [lo, hi]) or k = 1 (N values, increasing).
std::vector<float> grid_field(const std::string& bytes, const std::vector<TensorField>& fields, const char* field,
                              double lo, double hi, const std::string& name, bool& stored) {
  const TensorField& f = find_field(fields, field, name);
  if (f.dtype != 10 || f.shape.size() != 2 || f.shape[0] > 1 || f.shape[1] < 2 || f.shape[1] > 4096)
    parse_error(name, std::string("field '") + field + "' is not a float32 grid of shape (0 or 1, 2..4096)");
  const std::size_t n = std::size_t(f.shape[1]);
  std::vector<float> g(n);
  if (f.shape[0] == 0) {
    stored = false;
    for (std::size_t i = 0; i < n; ++i) g[i] = float(lo + (hi - lo) * double(i) / double(n - 1));
    return g;
  }
  for (std::size_t i = 0; i < n; ++i) {
    g[i] = load_f32(bytes.data() + f.offset + 4 * i);
    if (!std::isfinite(g[i]) || (i > 0 && !(g[i] > g[i - 1])))
      parse_error(name + ": byte " + std::to_string(f.offset + 4 * i),
                  std::string("field '") + field + "' value " + std::to_string(i) + " = " + number_text(g[i]) +
                      " is not finite and increasing");
  }
  return g;
}

// The cell of x on an increasing grid and the weight of the upper node (clamped).
void grid_locate(const std::vector<float>& a, double x, std::size_t& i, double& t) {
  if (!(x > a.front())) {
    i = 0;
    t = 0.0;
    return;
  }
  if (x >= a.back()) {
    i = a.size() - 2;
    t = 1.0;
    return;
  }
  i = std::size_t(std::upper_bound(a.begin(), a.end(), float(x)) - a.begin());
  i = std::clamp<std::size_t>(i, 1, a.size() - 1) - 1;
  t = std::clamp((x - a[i]) / (double(a[i + 1]) - a[i]), 0.0, 1.0);
}

// Rusinkiewicz coordinates of a pair (as Mitsuba's directions_to_rusinkiewicz, with i
// the light direction): theta_h, theta_d and phi_d of i about the half vector, the
// frame's tangent in the plane of h and the normal; at theta_h = 0 the frame is +X, +Y.
void rusinkiewicz(const double i[3], const double o[3], double& theta_h, double& theta_d, double& phi_d) {
  double h[3] = {i[0] + o[0], i[1] + o[1], i[2] + o[2]};
  const double len = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  for (double& v : h) v /= len;
  theta_h = std::acos(std::clamp(h[2], -1.0, 1.0));
  const double cos_d = i[0] * h[0] + i[1] * h[1] + i[2] * h[2];
  theta_d = std::acos(std::clamp(cos_d, -1.0, 1.0));
  double b[3] = {-h[1], h[0], 0.0};  // n x h
  const double blen = std::sqrt(b[0] * b[0] + b[1] * b[1]);
  double t[3];
  if (blen < 1e-12) {
    b[0] = 0.0, b[1] = 1.0, b[2] = 0.0;
    t[0] = 1.0, t[1] = 0.0, t[2] = 0.0;
  } else {
    b[0] /= blen, b[1] /= blen;
    t[0] = b[1] * h[2] - b[2] * h[1];  // b x h
    t[1] = b[2] * h[0] - b[0] * h[2];
    t[2] = b[0] * h[1] - b[1] * h[0];
  }
  const double p[3] = {i[0] - cos_d * h[0], i[1] - cos_d * h[1], i[2] - cos_d * h[2]};
  phi_d = std::atan2(p[0] * b[0] + p[1] * b[1] + p[2] * b[2], p[0] * t[0] + p[1] * t[1] + p[2] * t[2]);
}

}  // namespace

// ---------------------------------------------------------------------------
// Public functions

BrdfTable parse_brdf_table(const std::string& bytes, const std::string& name, BrdfEnergyPolicy energy) {
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kBrdfBinaryMagic, 8) == 0) return parse_binary(bytes, name, energy);
  return parse_text(bytes, name, energy);
}

BrdfTable read_brdf_file(const std::string& path, BrdfEnergyPolicy energy) {
  return parse_brdf_table(read_whole_file(path), path, energy);
}

std::string brdf_table_to_binary(const BrdfTable& table) {
  std::string out(kBrdfBinaryMagic, 8);
  append_u32(out, kBrdfFileVersion);
  append_u32(out, uint32_t(table.kind()));
  append_u32(out, uint32_t(table.axis_count()));
  for (int k = 0; k < table.axis_count(); ++k) append_u32(out, uint32_t(table.axis(k).size()));
  const std::string& name = table.name().size() > kMaxNameBytes ? table.name().substr(0, kMaxNameBytes) : table.name();
  append_u32(out, uint32_t(name.size()));
  out += name;
  for (int k = 0; k < table.axis_count(); ++k)
    for (float v : table.axis(k)) append_f32(out, v);
  for (float v : table.rgb()) append_f32(out, v);
  return out;
}

std::string brdf_table_to_text(const BrdfTable& table) {
  std::string out = std::string(kTextMagic) + " " + std::to_string(kBrdfFileVersion) + "\n";
  out += "# coray BRDF table (docs/brdf_format.md): values in 1/sr, angles in radians\n";
  out += std::string("kind ") + brdf_kind_name(table.kind()) + "\n";
  if (!table.name().empty()) {
    std::string name = table.name().substr(0, kMaxNameBytes);
    for (char& c : name)
      if (c == '#' || c == '\n' || c == '\r') c = '_';
    out += "name " + name + "\n";
  }
  for (int k = 0; k < table.axis_count(); ++k) {
    out += std::string("axis ") + brdf_axis_name(table.kind(), k) + " " + std::to_string(table.axis(k).size()) + "\n";
    for (std::size_t i = 0; i < table.axis(k).size(); ++i)
      out += number_text(table.axis(k)[i]) + ((i + 1) % 8 == 0 || i + 1 == table.axis(k).size() ? "\n" : " ");
  }
  out += "data\n";
  const std::vector<float> rgb = table.rgb();
  for (std::size_t i = 0; i < rgb.size(); i += 3)
    out += number_text(rgb[i]) + " " + number_text(rgb[i + 1]) + " " + number_text(rgb[i + 2]) + "\n";
  out += "end\n";
  return out;
}

void write_brdf_file(const std::string& path, const BrdfTable& table, BrdfFileFormat format) {
  const std::string bytes = format == BrdfFileFormat::kBinary ? brdf_table_to_binary(table) : brdf_table_to_text(table);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw SceneFileError(SceneFileError::Kind::kIo, path + ": cannot create: " + std::strerror(errno));
  out.write(bytes.data(), std::streamsize(bytes.size()));
  out.close();
  if (!out) throw SceneFileError(SceneFileError::Kind::kIo, path + ": write error");
}

std::vector<SgdFit> read_merl_sgd_fits(const std::string& path) { return sgd_fits_from(read_csv(path), path); }
std::vector<AbcFit> read_merl_abc_fits(const std::string& path) { return abc_fits_from(read_csv(path), path); }

std::vector<ImportedBrdf> load_merl_fit_tables(const std::string& csv_path, int theta_count, int phi_count) {
  const CsvTable csv = read_csv(csv_path);
  std::vector<ImportedBrdf> out;
  auto tabulate = [&](const std::string& name, const BrdfFunction& f) {
    try {
      out.push_back(import_table(name, tabulate_brdf(BrdfTableKind::kIsotropic, brdf_isotropic_grid(theta_count, phi_count),
                                                     f, name)));
    } catch (const std::invalid_argument& e) {
      parse_error(csv_path, e.what());
    }
  };
  if (csv.header.size() > 1 && csv.header[1] == "other_name") {
    for (const SgdFit& fit : sgd_fits_from(csv, csv_path))
      tabulate(fit.name, [&fit](const double wi[3], const double wo[3]) { return sgd_brdf(fit, wi, wo); });
  } else if (csv.header.size() > 1 && csv.header[1] == "kD_r") {
    for (const AbcFit& fit : abc_fits_from(csv, csv_path))
      tabulate(fit.name, [&fit](const double wi[3], const double wo[3]) { return abc_brdf(fit, wi, wo); });
  } else {
    parse_error(csv_path + ":1", "neither an SGD fit table (name, other_name, rhoD_r, ...) nor an ABC one (name, kD_r, ...)");
  }
  return out;
}

PbsdfData parse_pbsdf(const std::string& bytes, const std::string& name) {
  const std::vector<TensorField> fields = parse_tensor_fields(bytes, name);
  PbsdfData data;
  bool stored_p = true, stored_d = true, stored_h = true;
  data.phi_d = grid_field(bytes, fields, "phi_d", -kPi, kPi, name, stored_p);
  data.theta_d = grid_field(bytes, fields, "theta_d", 0.0, 0.5 * kPi, name, stored_d);
  data.theta_h = grid_field(bytes, fields, "theta_h", 0.0, 0.5 * kPi, name, stored_h);
  data.grids_stored = stored_p && stored_d && stored_h;
  const TensorField& wvls = find_field(fields, "wvls", name);
  if (wvls.dtype != 3 || wvls.shape.size() != 1 || wvls.shape[0] < 1 || wvls.shape[0] > 64)
    parse_error(name, "field 'wvls' is not a uint16 vector of 1 to 64 wavelengths");
  for (uint64_t i = 0; i < wvls.shape[0]; ++i) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + wvls.offset + 2 * i);
    data.wavelengths.push_back(float(uint32_t(p[0]) | (uint32_t(p[1]) << 8)));
  }
  const TensorField& m = find_field(fields, "M", name);
  const std::vector<uint64_t> expected = {data.phi_d.size(), data.theta_d.size(), data.theta_h.size(),
                                          data.wavelengths.size(), 4, 4};
  if (m.dtype != 10 || m.shape != expected)
    parse_error(name, "field 'M' is not float32 of shape (phi_d, theta_d, theta_h, wavelengths, 4, 4) = (" +
                          std::to_string(expected[0]) + ", " + std::to_string(expected[1]) + ", " +
                          std::to_string(expected[2]) + ", " + std::to_string(expected[3]) + ", 4, 4)");
  const uint64_t cells = m.count / 16;
  data.m00.resize(std::size_t(cells));
  for (uint64_t c = 0; c < cells; ++c) {
    const float v = load_f32(bytes.data() + m.offset + 64 * c);  // element [.., 0, 0]
    data.m00[std::size_t(c)] = std::isnan(v) ? 0.0f : v;
    if (std::isinf(v))
      parse_error(name + ": byte " + std::to_string(m.offset + 64 * c), "M00 value " + number_text(v) + " is infinite");
  }
  return data;
}

PbsdfData read_pbsdf_file(const std::string& path) { return parse_pbsdf(read_whole_file(path), path); }

std::shared_ptr<const BrdfTable> brdf_material_table(const std::string& bytes, const std::string& name) {
  if (bytes.size() >= 12 && std::memcmp(bytes.data(), "tensor_file\0", 12) == 0)
    return pbsdf_table(parse_pbsdf(bytes, name), name).table;
  return std::make_shared<const BrdfTable>(parse_brdf_table(bytes, name, BrdfEnergyPolicy::kReject));
}

std::shared_ptr<const BrdfTable> read_brdf_material_file(const std::string& path) {
  return brdf_material_table(read_whole_file(path), path);
}

std::shared_ptr<const BrdfTable> merl_fit_table(const std::string& csv_path, const std::string& fit_name) {
  for (ImportedBrdf& b : load_merl_fit_tables(csv_path))
    if (b.name == fit_name) return b.table;
  throw SceneFileError(SceneFileError::Kind::kParse, csv_path + ": no fit named \"" + fit_name + "\"");
}

ImportedBrdf pbsdf_table(const PbsdfData& data, const std::string& name, int theta_count, int phi_count) {
  // Wavelength bands to channels (r, g, b).
  std::vector<int> band[3];
  for (std::size_t w = 0; w < data.wavelengths.size(); ++w) {
    const float l = data.wavelengths[w];
    band[l >= 575.0f ? 0 : (l >= 490.0f ? 1 : 2)].push_back(int(w));
  }
  const float centre[3] = {610.0f, 530.0f, 460.0f};
  for (int c = 0; c < 3; ++c)
    if (band[c].empty()) {
      int nearest = 0;
      for (std::size_t w = 1; w < data.wavelengths.size(); ++w)
        if (std::fabs(data.wavelengths[w] - centre[c]) < std::fabs(data.wavelengths[std::size_t(nearest)] - centre[c]))
          nearest = int(w);
      band[c].push_back(nearest);
    }
  auto lookup = [&](const double wi[3], const double wo[3]) {
    double theta_h, theta_d, phi_d;
    rusinkiewicz(wi, wo, theta_h, theta_d, phi_d);
    std::size_t ip, id, ih;
    double tp, td, th;
    grid_locate(data.phi_d, phi_d, ip, tp);
    grid_locate(data.theta_d, theta_d, id, td);
    grid_locate(data.theta_h, theta_h, ih, th);
    std::array<double, 3> rgb = {0.0, 0.0, 0.0};
    for (int c = 0; c < 3; ++c) {
      double sum = 0.0;
      for (int w : band[c])
        for (int corner = 0; corner < 8; ++corner) {
          const int up = corner & 1, ud = (corner >> 1) & 1, uh = corner >> 2;
          const double weight = (up ? tp : 1.0 - tp) * (ud ? td : 1.0 - td) * (uh ? th : 1.0 - th);
          if (weight > 0.0) sum += weight * data.m00_at(ip + up, id + ud, ih + uh, std::size_t(w));
        }
      rgb[c] = std::max(0.0, sum / double(band[c].size()));
    }
    return rgb;
  };
  std::vector<std::vector<float>> axes = {brdf_grazing_axis(theta_count), brdf_grazing_axis(theta_count),
                                          brdf_uniform_axis(phi_count, 0.0, 2.0 * kPi)};
  try {
    return import_table(name, tabulate_brdf(BrdfTableKind::kIsotropicFull, std::move(axes), lookup, name, 0.5 * kPi));
  } catch (const std::invalid_argument& e) {
    parse_error(name, e.what());
  }
}

}  // namespace coray
