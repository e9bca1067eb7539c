// IES LM-63 photometric files (1986, 1991, 1995, 2002, 2019): the parser, and the
// photometric web and goniometric distribution a profile gives (light/goniometric.h).
//
// What is read (docs/ies.md has the details):
//   * the version line (none in LM-63-1986: its header is free text), the keyword
//     lines "[KEY] value" ([MORE] continues the previous keyword; a space after "]" is
//     optional; empty values are kept), other header lines as free text; Latin-1 bytes
//     are converted to UTF-8, a UTF-8 byte-order mark is skipped;
//   * TILT=NONE, TILT=INCLUDE (lamp-to-luminaire geometry, the angle and factor table)
//     and TILT=<file> (read_ies_file reads it from the IES file's folder; parse_ies,
//     which has no folder, refuses it);
//   * the numbers after the TILT line as one stream: separators are white space and
//     commas, line breaks anywhere (CR, LF, CRLF), exactly as many values as the counts
//     ask for; after the last candela value only non-numbers may follow (LM-63-1986's
//     "END" and the DOS end-of-file byte 0x1A, for instance), more numbers are an error.
//   * photometric type C (1). Types B (2) and A (3) are refused with a message
//     naming the type: their webs have a horizontal polar axis, and resampling them
//     onto a type C grid would change the data between its angles.
//
// Errors: SceneFileError (io/scene_description.h), kind kParse with the message
// "<name>:<line>: <problem>" (line counted from 1, the line of the offending value),
// or kIo for a file that cannot be read. Nothing else escapes parse_ies for any input.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "io/scene_description.h"
#include "light/goniometric.h"

namespace coray {

enum class IesVersion : uint32_t { kLm63_1986 = 0, kLm63_1991 = 1, kLm63_1995 = 2, kLm63_2002 = 3, kLm63_2019 = 4 };
// "LM-63-1986", ..., "LM-63-2019".
const char* ies_version_name(IesVersion version);

enum class IesUnits : uint32_t { kFeet = 1, kMeters = 2 };
enum class IesPhotometricType : uint32_t { kC = 1, kB = 2, kA = 3 };
enum class IesTiltKind : uint32_t { kNone = 0, kInclude = 1, kFile = 2 };

// The shape of the luminous opening, from the signs of width, length and height
// (LM-63-2002 table 1; LM-63-2019 the same): 0 = none, positive = a rectangle's side,
// negative = the diameter of a curved shape.
enum class IesOpeningShape : uint32_t {
  kPoint = 0,                              //  0,  0,  0
  kRectangular,                            // +w, +l,  0
  kRectangularWithLuminousSides,           // +w, +l, +h
  kCircular,                               // -w = -l, 0 (also one negative and a zero: pre-2002 files)
  kEllipse,                                // -w != -l, 0
  kVerticalCylinder,                       // -w = -l, +h
  kVerticalEllipticalCylinder,             // -w != -l, +h
  kSphere,                                 // -w = -l = -h
  kEllipsoidalSpheroid,                    // -w, -l, -h not all equal
  kHorizontalCylinderAlongLength,          // -w, +l, -h, w = h (axis along the 0-180 plane)
  kHorizontalEllipticalCylinderAlongLength,//                 w != h
  kHorizontalCylinderAlongWidth,           // +w, -l, -h, l = h (axis along the 90-270 plane)
  kHorizontalEllipticalCylinderAlongWidth, //                 l != h
  kVerticalCircleFacing0,                  // -w, 0, -h, w = h (faces the 0 plane)
  kVerticalEllipseFacing0,                 //                w != h
  kVerticalCircleFacing90,                 // 0, -l, -h, l = h
  kVerticalEllipseFacing90,                //                l != h
  kOther,                                  // a sign pattern the standard does not list
};
const char* ies_opening_shape_name(IesOpeningShape shape);

struct IesLuminousOpening {
  double width = 0.0, length = 0.0, height = 0.0;  // as in the file, in its units, signs kept
  IesOpeningShape shape = IesOpeningShape::kPoint;
  // Magnitudes in metres (feet x 0.3048); for curved shapes these are diameters.
  double width_m = 0.0, length_m = 0.0, height_m = 0.0;
};

struct IesKeyword {
  std::string name;   // between the brackets, as written (e.g. "MANUFAC", "_USER")
  std::string value;  // trimmed; [MORE] lines appended after a '\n'
  int line = 0;
};

// The TILT data: the lamp-to-luminaire geometry and the factor table (angles and
// factors, TiltTable::factor()).
struct IesTilt : TiltTable {
  int lamp_to_luminaire_geometry = 0;  // 1 vertical lamp, 2 horizontal staying horizontal, 3 horizontal tilting
};

struct IesProfile {
  std::string name;                      // the name given to the parser (the path for read_ies_file)
  IesVersion version = IesVersion::kLm63_1986;
  std::string version_line;              // "" for LM-63-1986
  std::vector<std::string> header_text;  // LM-63-1986 header lines; other non-keyword header lines
  std::vector<IesKeyword> keywords;      // in file order

  IesTiltKind tilt_kind = IesTiltKind::kNone;
  std::string tilt_file;                 // TILT=<file>: the name as written
  IesTilt tilt;                          // empty for TILT=NONE

  int lamp_count = 1;
  double lumens_per_lamp = 0.0;          // -1: absolute photometry
  double candela_multiplier = 1.0;
  IesPhotometricType photometric_type = IesPhotometricType::kC;
  IesUnits units = IesUnits::kMeters;
  IesLuminousOpening opening;
  double ballast_factor = 1.0;
  // The field after the ballast factor, as written: the ballast-lamp photometric
  // factor in LM-63-1986 to 1995, "future use" (1) in LM-63-2002, the file generation
  // type in LM-63-2019 (1.00001 undefined, 1.00010 simulation, 1.0xxxx unaccredited
  // lab, 1.1xxxx accredited lab; x: lumen scaled 0.001, interpolated 0.01).
  double ballast_lamp_field = 1.0;
  double input_watts = 0.0;

  std::vector<float> vertical_deg;       // as in the file
  std::vector<float> horizontal_deg;     // as in the file
  std::vector<double> candela;           // as in the file: candela[h * vertical count + v]
  HorizontalSymmetry symmetry = HorizontalSymmetry::kAxial;

  std::vector<std::string> warnings;     // "<name>:<line>: ..." for accepted deviations

  bool absolute_photometry() const { return lumens_per_lamp < 0.0; }
  // The ballast-lamp factor the candela are multiplied by: the field for 1986-1995,
  // 1 for 2002 (future use) and 2019 (file generation type).
  double ballast_lamp_factor() const;
  // candela_multiplier x ballast_factor x ballast_lamp_factor(): candela in the file
  // times this (times a TILT factor) are the luminaire's candela.
  double candela_scale() const;
  // The value of the first keyword of that name (case-insensitive), null when absent.
  const std::string* keyword(std::string_view name) const;
};

// Parses LM-63 text; `name` prefixes error messages. Throws SceneFileError (kParse).
IesProfile parse_ies(const std::string& text, const std::string& name);
// Reads and parses a file (and its TILT=<file>, relative to the file's folder).
// Throws SceneFileError: kIo when a file cannot be read, kParse otherwise.
IesProfile read_ies_file(const std::string& path);

// The type C web of a profile with every factor applied: the multiplier, the ballast
// factors and, for TILT=INCLUDE or TILT=<file>, the tilt factor at lamp_tilt_deg (the
// luminaire's tilt from its photometric position, see luminaire_tilt_deg()).
PhotometricWeb photometric_web(const IesProfile& profile, double lamp_tilt_deg = 0.0);
// GoniometricDistribution(photometric_web(profile, lamp_tilt_deg)). Throws
// SceneFileError (kParse, "<name>: photometric web: ...") where the distribution
// refuses the web: a parsed profile is refused only when its symmetry-expanded grid
// is too large for 32-bit lookup indices.
GoniometricDistribution goniometric_distribution(const IesProfile& profile, double lamp_tilt_deg = 0.0);
// The photometry a goniometric light holds: the distribution at tilt factor 1 and the
// profile's tilt table (applied per light, by its orientation). Throws as
// goniometric_distribution().
std::shared_ptr<const Photometry> ies_photometry(const IesProfile& profile);

}  // namespace coray
