#include "io/ies_file.h"
#include "io/scene_path.h"
#include "math/number_text.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace coray {

namespace {

constexpr double kFootInMetres = 0.3048;
constexpr std::size_t kMaxFileBytes = std::size_t(256) << 20;

[[noreturn]] void fail(const std::string& name, int line, const std::string& problem) {
  throw SceneFileError(SceneFileError::Kind::kParse, name + ":" + std::to_string(line) + ": " + problem);
}

// A token for a message: at most 40 bytes, non-printable bytes as \xHH.
std::string printable(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += char(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (s.size() > 40) out += "...";
  return out;
}

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n\v\f";
  const std::size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

char upper(char c) { return (c >= 'a' && c <= 'z') ? char(c - 'a' + 'A') : c; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (upper(a[i]) != upper(b[i])) return false;
  return true;
}

bool valid_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int n;
    if (c < 0x80) n = 0;
    else if (c >= 0xC2 && c <= 0xDF) n = 1;
    else if (c >= 0xE0 && c <= 0xEF) n = 2;
    else if (c >= 0xF0 && c <= 0xF4) n = 3;
    else return false;
    if (i + std::size_t(n) >= s.size()) return false;
    for (int k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return false;
    i += std::size_t(n) + 1;
  }
  return true;
}

// Header text as UTF-8: kept when it is UTF-8 already, else read as Latin-1.
std::string to_utf8(std::string_view s) {
  if (valid_utf8(s)) return std::string(s);
  std::string out;
  out.reserve(s.size() + 8);
  for (char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x80) {
      out += ch;
    } else {
      out += char(0xC0 | (c >> 6));
      out += char(0x80 | (c & 0x3F));
    }
  }
  return out;
}

// The lines of the header: LF, CRLF or a lone CR ends a line.
class LineReader {
 public:
  explicit LineReader(const std::string& text) : text_(text) {
    if (text_.size() >= 3 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
  }
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
    line = std::string_view(text_).substr(start, pos_ - start);
    if (pos_ < text_.size()) {
      if (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
      ++pos_;
    }
    ++line_;
    return true;
  }
  int line() const { return line_; }          // of the last line returned
  std::size_t position() const { return pos_; }  // just after it

 private:
  const std::string& text_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

std::string describe(const char* what) { return what; }
template <class F>
std::string describe(const F& what) {
  return what();
}

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == ',' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// Parses a whole token as a finite double ("+1", ".5", "5.", "1E-3").
bool parse_number(std::string_view tok, double& value) {
  if (!tok.empty() && tok[0] == '+') {
    tok.remove_prefix(1);
    if (tok.empty() || tok[0] == '+' || tok[0] == '-') return false;
  }
  const char* b = tok.data();
  const char* e = b + tok.size();
  const auto r = std::from_chars(b, e, value, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(value);
}

// The numbers after the TILT line: one stream, separators anywhere.
class NumberStream {
 public:
  NumberStream(const std::string& text, std::size_t pos, int line, const std::string& name)
      : text_(text), pos_(pos), line_(line), name_(name) {}

  // The next token, false at the end of the text; token_line() is its line.
  bool next_token(std::string_view& tok) {
    while (pos_ < text_.size() && is_separator(text_[pos_])) {
      if (text_[pos_] == '\n' || (text_[pos_] == '\r' && (pos_ + 1 >= text_.size() || text_[pos_ + 1] != '\n'))) ++line_;
      ++pos_;
    }
    if (pos_ >= text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_separator(text_[pos_])) ++pos_;
    tok = std::string_view(text_).substr(start, pos_ - start);
    token_line_ = line_;
    return true;
  }

  // The next number; `what` names it for messages (a string, or a callable giving
  // one, so that no message is built for a value that parses).
  template <class What>
  double number(const What& what) {
    std::string_view tok;
    if (!next_token(tok)) fail(name_, line_, "the file ends before " + describe(what));
    double v;
    if (!parse_number(tok, v)) {
      std::string found = "'" + printable(tok) + "'";
      if (tok == "\x1A") found = "the DOS end-of-file byte 0x1A";
      fail(name_, token_line_, "expected " + describe(what) + ", found " + found);
    }
    return v;
  }

  int integer(const char* what, int lo, int hi) {
    const double v = number(what);
    if (!(v >= lo && v <= hi) || v != std::floor(v))
      fail(name_, token_line_,
           std::string(what) + " = " + number_text(v) + " is not an integer in [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
    return int(v);
  }

  // An upper bound on the numbers the rest of the text can hold (each needs a
  // character and a separator).
  std::size_t max_numbers_left() const { return (text_.size() - pos_ + 1) / 2; }
  int token_line() const { return token_line_; }
  const std::string& name() const { return name_; }

 private:
  const std::string& text_;
  std::size_t pos_;
  int line_;
  int token_line_ = 0;
  const std::string& name_;
};

IesVersion detect_version(std::string_view line, bool& is_version_line, const std::string& name, int line_no) {
  std::string u;
  for (char c : line)
    if (c != ' ' && c != '\t') u += upper(c);
  is_version_line = true;
  auto starts = [&](const char* p) { return u.compare(0, std::strlen(p), p) == 0; };
  if (starts("IESNA91") || starts("IESNA:LM-63-1991")) return IesVersion::kLm63_1991;
  if (starts("IESNA:LM-63-1995")) return IesVersion::kLm63_1995;
  if (starts("IESNA:LM-63-2002")) return IesVersion::kLm63_2002;
  if (starts("IES:LM-63-2019") || starts("IESNA:LM-63-2019")) return IesVersion::kLm63_2019;
  if (starts("IESNA:LM-63") || starts("IES:LM-63") || starts("IESNA9")) {
    fail(name, line_no,
         "unknown LM-63 version line '" + printable(line) +
             "' (known: none for 1986, IESNA91, IESNA:LM-63-1995, IESNA:LM-63-2002, IES:LM-63-2019)");
  }
  is_version_line = false;
  return IesVersion::kLm63_1986;
}

bool same(double a, double b) { return std::fabs(a - b) <= 1e-6 * std::max(std::fabs(a), std::fabs(b)); }

IesOpeningShape classify_opening(double w, double l, double h) {
  auto sign = [](double x) { return x > 0.0 ? 1 : (x < 0.0 ? -1 : 0); };
  const int sw = sign(w), sl = sign(l), sh = sign(h);
  if (sw == 0 && sl == 0 && sh == 0) return IesOpeningShape::kPoint;
  if (sw > 0 && sl > 0 && sh == 0) return IesOpeningShape::kRectangular;
  if (sw > 0 && sl > 0 && sh > 0) return IesOpeningShape::kRectangularWithLuminousSides;
  if (sw < 0 && sl < 0 && sh == 0) return same(w, l) ? IesOpeningShape::kCircular : IesOpeningShape::kEllipse;
  if (((sw < 0 && sl == 0) || (sw == 0 && sl < 0)) && sh == 0) return IesOpeningShape::kCircular;
  if (sw < 0 && sl < 0 && sh > 0)
    return same(w, l) ? IesOpeningShape::kVerticalCylinder : IesOpeningShape::kVerticalEllipticalCylinder;
  if (sw < 0 && sl < 0 && sh < 0)
    return same(w, l) && same(l, h) ? IesOpeningShape::kSphere : IesOpeningShape::kEllipsoidalSpheroid;
  if (sw < 0 && sl > 0 && sh < 0)
    return same(w, h) ? IesOpeningShape::kHorizontalCylinderAlongLength
                      : IesOpeningShape::kHorizontalEllipticalCylinderAlongLength;
  if (sw > 0 && sl < 0 && sh < 0)
    return same(l, h) ? IesOpeningShape::kHorizontalCylinderAlongWidth
                      : IesOpeningShape::kHorizontalEllipticalCylinderAlongWidth;
  if (sw < 0 && sl == 0 && sh < 0)
    return same(w, h) ? IesOpeningShape::kVerticalCircleFacing0 : IesOpeningShape::kVerticalEllipseFacing0;
  if (sw == 0 && sl < 0 && sh < 0)
    return same(l, h) ? IesOpeningShape::kVerticalCircleFacing90 : IesOpeningShape::kVerticalEllipseFacing90;
  return IesOpeningShape::kOther;
}

// The TILT block: geometry, count, angles, factors.
IesTilt read_tilt(NumberStream& in) {
  IesTilt t;
  t.lamp_to_luminaire_geometry = in.integer("the lamp-to-luminaire geometry (TILT)", 1, 3);
  const int n = in.integer("the number of TILT angles", 1, 100000);
  if (std::size_t(n) * 2 > in.max_numbers_left())
    fail(in.name(), in.token_line(),
         std::to_string(n) + " TILT angles need " + std::to_string(2 * n) + " more numbers, but the rest of the file holds at most " +
             std::to_string(in.max_numbers_left()));
  t.angles_deg.resize(std::size_t(n));
  t.factors.resize(std::size_t(n));
  for (int i = 0; i < n; ++i) {
    const double a = in.number([&] { return "TILT angle " + std::to_string(i + 1) + " of " + std::to_string(n); });
    const float af = float(a);
    if (!(a >= 0.0 && a <= 180.0)) fail(in.name(), in.token_line(), "TILT angle " + number_text(a) + " is outside [0, 180]");
    if (i > 0 && !(af > t.angles_deg[i - 1]))
      fail(in.name(), in.token_line(),
           "TILT angle " + std::to_string(i + 1) + " = " + number_text(a) + " is not above the previous one (" +
               number_text(t.angles_deg[i - 1]) + ")");
    t.angles_deg[i] = af;
  }
  for (int i = 0; i < n; ++i) {
    const double f = in.number([&] { return "TILT multiplying factor " + std::to_string(i + 1) + " of " + std::to_string(n); });
    if (!(f >= 0.0 && f <= 1e6))
      fail(in.name(), in.token_line(), "TILT multiplying factor " + number_text(f) + " is outside [0, 1e6]");
    t.factors[i] = float(f);
  }
  return t;
}

using TiltLoader = std::function<std::string(const std::string& file, int line, std::string& tilt_name)>;

using WarnFn = std::function<void(int line, const std::string& what)>;

// The lines up to TILT=: the version line, keywords and free text into p; returns
// the TILT value and sets its line. The numbers start after it (lines.position()).
std::string read_header(LineReader& lines, IesProfile& p, int& tilt_line, const WarnFn& warn) {
  const std::string& name = p.name;
  std::string_view line;
  bool first = true, found_tilt = false;
  std::string tilt_value;
  tilt_line = 0;
  while (lines.next(line)) {
    const std::string_view t = trim(line);
    if (first) {
      first = false;
      bool is_version = false;
      p.version = detect_version(t, is_version, name, lines.line());
      if (is_version) {
        p.version_line = to_utf8(t);
        continue;
      }
    }
    if (t.empty()) continue;
    if (t.size() >= 4 && iequals(t.substr(0, 4), "TILT")) {
      const std::string_view rest = trim(t.substr(4));
      if (!rest.empty() && rest[0] == '=') {
        tilt_value = std::string(trim(rest.substr(1)));
        tilt_line = lines.line();
        found_tilt = true;
        break;
      }
    }
    if (p.version != IesVersion::kLm63_1986 && t[0] == '[') {
      const std::size_t close = t.find(']');
      if (close == std::string_view::npos) {
        warn(lines.line(), "keyword line without ']' kept as text");
        p.header_text.push_back(to_utf8(t));
        continue;
      }
      IesKeyword k{to_utf8(trim(t.substr(1, close - 1))), to_utf8(trim(t.substr(close + 1))), lines.line()};
      if (iequals(k.name, "MORE") && !p.keywords.empty()) {
        p.keywords.back().value += "\n" + k.value;
      } else {
        p.keywords.push_back(std::move(k));
      }
      continue;
    }
    p.header_text.push_back(to_utf8(t));
  }
  if (!found_tilt) fail(name, std::max(lines.line(), 1), "no TILT= line: the file ends in its header");

  if (p.version == IesVersion::kLm63_2019)
    for (const char* required : {"TEST", "TESTLAB", "ISSUEDATE", "MANUFAC"})
      if (!p.keyword(required)) warn(tilt_line, std::string("LM-63-2019 requires the keyword [") + required + "], absent");
  return tilt_value;
}

// The TILT section: none, inline (INCLUDE) or a separate file through tilt_loader.
void read_tilt_section(NumberStream& in, const std::string& tilt_value, int tilt_line, const TiltLoader* tilt_loader,
                       IesProfile& p) {
  const std::string& name = p.name;
  if (iequals(tilt_value, "NONE")) {
    p.tilt_kind = IesTiltKind::kNone;
  } else if (iequals(tilt_value, "INCLUDE")) {
    p.tilt_kind = IesTiltKind::kInclude;
    p.tilt = read_tilt(in);
  } else if (tilt_value.empty()) {
    fail(name, tilt_line, "TILT= names neither NONE, INCLUDE nor a file");
  } else {
    p.tilt_kind = IesTiltKind::kFile;
    p.tilt_file = to_utf8(tilt_value);
    if (!tilt_loader)
      fail(name, tilt_line,
           "TILT=" + printable(tilt_value) +
               " names a separate tilt file, which cannot be found without the IES file's folder: load the IES file from its path");
    std::string tilt_name;
    const std::string tilt_text = (*tilt_loader)(tilt_value, tilt_line, tilt_name);
    NumberStream tin(tilt_text, 0, 1, tilt_name);
    p.tilt = read_tilt(tin);
  }
}

// One axis of the web: count strictly increasing angles in [0, max_degrees] ("vertical",
// "horizontal"; range_note follows the range in messages).
std::vector<float> read_angles(NumberStream& in, const std::string& name, const char* axis, int count,
                               double max_degrees, const char* range_note) {
  std::vector<float> angles(static_cast<std::size_t>(count));
  const std::string label = std::string(axis) + " angle ";
  const std::string range = "[0, " + number_text(max_degrees) + "]" + range_note;
  for (int i = 0; i < count; ++i) {
    const double a = in.number([&] { return label + std::to_string(i + 1) + " of " + std::to_string(count); });
    const float af = float(a);
    if (!(a >= 0.0 && a <= max_degrees))
      fail(name, in.token_line(), label + std::to_string(i + 1) + " = " + number_text(a) + " is outside " + range);
    if (i > 0 && !(af > angles[i - 1]))
      fail(name, in.token_line(),
           label + std::to_string(i + 1) + " = " + number_text(a) + " is not above the previous one (" +
               number_text(angles[i - 1]) + ")");
    angles[i] = af;
  }
  return angles;
}

IesProfile parse_impl(const std::string& text, const std::string& name, const TiltLoader* tilt_loader) {
  IesProfile p;
  p.name = name;
  const WarnFn warn = [&](int line, const std::string& what) {
    p.warnings.push_back(name + ":" + std::to_string(line) + ": " + what);
  };
  LineReader lines(text);
  int tilt_line = 0;
  const std::string tilt_value = read_header(lines, p, tilt_line, warn);
  NumberStream in(text, lines.position(), tilt_line + 1, name);
  read_tilt_section(in, tilt_value, tilt_line, tilt_loader, p);
  float tilt_factor_max = 1.0f;
  for (float f : p.tilt.factors) tilt_factor_max = std::max(tilt_factor_max, f);

  // ---- The photometric numbers.
  p.lamp_count = in.integer("the number of lamps", 1, 1000000);
  p.lumens_per_lamp = in.number("the lumens per lamp");
  if (!(p.lumens_per_lamp > 0.0 || p.lumens_per_lamp == -1.0))
    fail(name, in.token_line(), "lumens per lamp = " + number_text(p.lumens_per_lamp) + " is neither positive nor -1 (absolute photometry)");
  p.candela_multiplier = in.number("the candela multiplier");
  if (!(p.candela_multiplier > 0.0)) fail(name, in.token_line(), "candela multiplier = " + number_text(p.candela_multiplier) + " is not positive");
  const int nv = in.integer("the number of vertical angles", 2, 1000000);
  const int nh = in.integer("the number of horizontal angles", 1, 1000000);
  const int count_line = in.token_line();
  const double type = in.number("the photometric type");
  if (type == 2.0 || type == 3.0)
    fail(name, in.token_line(),
         std::string("photometric type ") + (type == 2.0 ? "2 (type B, floodlights: polar axis horizontal)" : "3 (type A, polar axis along the length)") +
             " is not supported: coray reads type C (1) files only; convert the file to type C");
  if (type != 1.0) fail(name, in.token_line(), "photometric type " + number_text(type) + " is not 1 (C), 2 (B) or 3 (A)");
  p.photometric_type = IesPhotometricType::kC;
  p.units = IesUnits(in.integer("the units type (1 feet, 2 metres)", 1, 2));
  p.opening.width = in.number("the luminous opening width");
  p.opening.length = in.number("the luminous opening length");
  p.opening.height = in.number("the luminous opening height");
  p.opening.shape = classify_opening(p.opening.width, p.opening.length, p.opening.height);
  const double to_m = p.units == IesUnits::kFeet ? kFootInMetres : 1.0;
  p.opening.width_m = std::fabs(p.opening.width) * to_m;
  p.opening.length_m = std::fabs(p.opening.length) * to_m;
  p.opening.height_m = std::fabs(p.opening.height) * to_m;
  if (p.opening.shape == IesOpeningShape::kOther)
    warn(in.token_line(), "luminous opening " + number_text(p.opening.width) + " x " + number_text(p.opening.length) + " x " +
                              number_text(p.opening.height) + " has a sign pattern LM-63 does not define");
  p.ballast_factor = in.number("the ballast factor");
  if (!(p.ballast_factor > 0.0)) fail(name, in.token_line(), "ballast factor = " + number_text(p.ballast_factor) + " is not positive");
  p.ballast_lamp_field = in.number(p.version <= IesVersion::kLm63_1995 ? "the ballast-lamp photometric factor"
                                   : p.version == IesVersion::kLm63_2002 ? "the future-use field (ballast-lamp factor)"
                                                                          : "the file generation type");
  if (p.version <= IesVersion::kLm63_1995 && !(p.ballast_lamp_field > 0.0))
    fail(name, in.token_line(), "ballast-lamp photometric factor = " + number_text(p.ballast_lamp_field) + " is not positive");
  if (p.version == IesVersion::kLm63_2002 && p.ballast_lamp_field != 1.0)
    warn(in.token_line(), "the future-use field after the ballast factor is " + number_text(p.ballast_lamp_field) +
                              ", not 1; LM-63-2002 gives it no meaning, it is not applied");
  p.input_watts = in.number("the input watts");
  const double scale = p.candela_scale();
  if (!(scale > 0.0 && scale * tilt_factor_max < 1e30))
    fail(name, in.token_line(), "candela multiplier x ballast factors = " + number_text(scale) + " is not in (0, 1e30)");

  const uint64_t needed = uint64_t(nv) + uint64_t(nh) + uint64_t(nv) * uint64_t(nh);
  if (needed > in.max_numbers_left())
    fail(name, count_line,
         std::to_string(nv) + " vertical x " + std::to_string(nh) + " horizontal angles need " + std::to_string(needed) +
             " more numbers, but the rest of the file holds at most " + std::to_string(in.max_numbers_left()));

  p.vertical_deg = read_angles(in, name, "vertical", nv, 180.0, " (type C)");
  if ((p.vertical_deg.front() != 0.0f && p.vertical_deg.front() != 90.0f) ||
      (p.vertical_deg.back() != 90.0f && p.vertical_deg.back() != 180.0f))
    warn(in.token_line(), "vertical angles " + number_text(p.vertical_deg.front()) + ".." + number_text(p.vertical_deg.back()) +
                              " do not start at 0 or 90 and end at 90 or 180; 0 candela is used outside them");
  p.horizontal_deg = read_angles(in, name, "horizontal", nh, 360.0, "");
  std::string message;
  if (!classify_horizontal_angles(p.horizontal_deg, p.symmetry, message)) fail(name, in.token_line(), message);

  p.candela.resize(std::size_t(nv) * std::size_t(nh));
  const double limit = 3.0e38 / (scale * tilt_factor_max);
  for (int h = 0; h < nh; ++h)
    for (int v = 0; v < nv; ++v) {
      const double c = in.number([&] {
        return "candela value " + std::to_string(v + 1) + " of " + std::to_string(nv) + " at horizontal angle " +
               number_text(p.horizontal_deg[h]);
      });
      if (!(c >= 0.0))
        fail(name, in.token_line(),
             "candela value " + number_text(c) + " at horizontal angle " + number_text(p.horizontal_deg[h]) +
                 ", vertical angle " + number_text(p.vertical_deg[v]) + " is negative");
      if (!(c <= limit))
        fail(name, in.token_line(), "candela value " + number_text(c) + " times the multiplier and ballast factors overflows a float");
      p.candela[std::size_t(h) * nv + v] = c;
    }

  // After the table: nothing, or a non-number (END, 0x1A, text) that ends the data.
  std::string_view tok;
  double extra;
  if (in.next_token(tok) && parse_number(tok, extra))
    fail(name, in.token_line(),
         "a number ('" + printable(tok) + "') after the last candela value: the counts (" + std::to_string(nv) + " vertical x " +
             std::to_string(nh) + " horizontal angles) do not match the data");
  return p;
}

std::string read_whole_file(const std::string& path, const std::string& what) {
  std::string text = read_file_text(path, what.c_str());  // regular files only, within max_file_bytes
  if (text.size() > kMaxFileBytes)
    throw SceneFileError(SceneFileError::Kind::kParse, path + ": " + what + " of " + std::to_string(text.size()) +
                                                           " bytes is larger than 256 MiB");
  return text;
}

}  // namespace

const char* ies_version_name(IesVersion version) {
  switch (version) {
    case IesVersion::kLm63_1986: return "LM-63-1986";
    case IesVersion::kLm63_1991: return "LM-63-1991";
    case IesVersion::kLm63_1995: return "LM-63-1995";
    case IesVersion::kLm63_2002: return "LM-63-2002";
    case IesVersion::kLm63_2019: return "LM-63-2019";
  }
  return "?";
}

const char* ies_opening_shape_name(IesOpeningShape shape) {
  switch (shape) {
    case IesOpeningShape::kPoint: return "point";
    case IesOpeningShape::kRectangular: return "rectangular";
    case IesOpeningShape::kRectangularWithLuminousSides: return "rectangular with luminous sides";
    case IesOpeningShape::kCircular: return "circular";
    case IesOpeningShape::kEllipse: return "ellipse";
    case IesOpeningShape::kVerticalCylinder: return "vertical cylinder";
    case IesOpeningShape::kVerticalEllipticalCylinder: return "vertical elliptical cylinder";
    case IesOpeningShape::kSphere: return "sphere";
    case IesOpeningShape::kEllipsoidalSpheroid: return "ellipsoidal spheroid";
    case IesOpeningShape::kHorizontalCylinderAlongLength: return "horizontal cylinder along the length";
    case IesOpeningShape::kHorizontalEllipticalCylinderAlongLength: return "horizontal elliptical cylinder along the length";
    case IesOpeningShape::kHorizontalCylinderAlongWidth: return "horizontal cylinder along the width";
    case IesOpeningShape::kHorizontalEllipticalCylinderAlongWidth: return "horizontal elliptical cylinder along the width";
    case IesOpeningShape::kVerticalCircleFacing0: return "vertical circle facing the 0 plane";
    case IesOpeningShape::kVerticalEllipseFacing0: return "vertical ellipse facing the 0 plane";
    case IesOpeningShape::kVerticalCircleFacing90: return "vertical circle facing the 90 plane";
    case IesOpeningShape::kVerticalEllipseFacing90: return "vertical ellipse facing the 90 plane";
    case IesOpeningShape::kOther: return "other";
  }
  return "?";
}

double IesProfile::ballast_lamp_factor() const {
  return version <= IesVersion::kLm63_1995 ? ballast_lamp_field : 1.0;
}

double IesProfile::candela_scale() const { return candela_multiplier * ballast_factor * ballast_lamp_factor(); }

const std::string* IesProfile::keyword(std::string_view key) const {
  for (const IesKeyword& k : keywords)
    if (iequals(k.name, key)) return &k.value;
  return nullptr;
}

IesProfile parse_ies(const std::string& text, const std::string& name) { return parse_impl(text, name, nullptr); }

IesProfile read_ies_file(const std::string& path) {
  const std::string text = read_whole_file(path, "IES file");
  const TiltLoader loader = [&](const std::string& file, int line, std::string& tilt_name) {
    const std::filesystem::path p = std::filesystem::path(path).parent_path() / std::filesystem::path(file);
    tilt_name = p.string();
    return read_whole_file(tilt_name, "the TILT file named at " + path + ":" + std::to_string(line));
  };
  return parse_impl(text, path, &loader);
}

PhotometricWeb photometric_web(const IesProfile& profile, double lamp_tilt_deg) {
  PhotometricWeb w;
  w.vertical_deg = profile.vertical_deg;
  w.horizontal_deg = profile.horizontal_deg;
  w.candela = profile.candela;
  w.scale = profile.candela_scale() * profile.tilt.factor(lamp_tilt_deg);
  return w;
}

std::shared_ptr<const Photometry> ies_photometry(const IesProfile& profile) {
  auto photometry = std::make_shared<Photometry>();
  photometry->name = profile.name;
  photometry->tilt = profile.tilt;  // the TiltTable part
  PhotometricWeb web = photometric_web(profile);
  web.scale = profile.candela_scale();  // the tilt factor is the light's, by its orientation
  try {
    photometry->distribution = GoniometricDistribution(web);
  } catch (const std::invalid_argument& e) {
    throw SceneFileError(SceneFileError::Kind::kParse, profile.name + ": " + e.what());
  }
  return photometry;
}

GoniometricDistribution goniometric_distribution(const IesProfile& profile, double lamp_tilt_deg) {
  try {
    return GoniometricDistribution(photometric_web(profile, lamp_tilt_deg));
  } catch (const std::invalid_argument& e) {
    // Only a web too large for 32-bit lookup indices gets here from a parsed profile.
    throw SceneFileError(SceneFileError::Kind::kParse, profile.name + ": " + e.what());
  }
}

}  // namespace coray
