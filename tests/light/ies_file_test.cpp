// The IES LM-63 parser (src/io/ies_file.h): the 12 real files of tests/data/ies
// with the header values SOURCES.md lists, synthetic files for what no real file has
// (LM-63-2019, TILT=INCLUDE, TILT=<file>, types A and B), every malformed input the
// parser must refuse with "<name>:<line>: ..." and a mutation fuzz that gets nothing
// but SceneFileError out of it.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "test_util.h"

#include "io/ies_file.h"

using namespace coray;
namespace fs = std::filesystem;

namespace {

const std::string kIesDir = coray_test_data_path("ies");

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

bool have_data() {
  if (fs::is_directory(kIesDir)) return true;
  std::printf("ies data folder %s absent: real-file cases not run\n", kIesDir.c_str());
  return false;
}

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

// Parses `text`, which must fail with kParse and a message holding every part.
void expect_parse_error(const std::string& text, std::initializer_list<const char*> parts) {
  try {
    parse_ies(text, "bad.ies");
  } catch (const SceneFileError& e) {
    std::printf("  refused: %s\n", e.what());
    assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kParse));
    for (const char* part : parts) {
      if (!contains(e.what(), part)) std::printf("  missing '%s'\n", part);
      assert_true(contains(e.what(), part));
    }
    return;
  }
  std::printf("  accepted, expected an error with '%s'\n", *parts.begin());
  fail();
}

// ---------------------------------------------------------------------------
// The real files

struct Expected {
  const char* file;
  IesVersion version;
  IesUnits units;
  int lamps;
  double lumens;
  double multiplier;
  int nv;
  float v_first, v_last;
  int nh;
  HorizontalSymmetry symmetry;
  bool crlf;
};

const Expected kFiles[] = {
    {"erco_lm63-1986_double_focus_downlight.ies", IesVersion::kLm63_1986, IesUnits::kMeters, 1, 2200, 2.2, 19, 0, 90, 1,
     HorizontalSymmetry::kAxial, false},
    {"erco_lm63-1986_chm70_par38_display.ies", IesVersion::kLm63_1986, IesUnits::kMeters, 1, 4100, 4.1, 73, 0, 90, 2,
     HorizontalSymmetry::kQuadrant, false},
    {"lithonia_iesna91_hqm_lamphead.ies", IesVersion::kLm63_1991, IesUnits::kFeet, 1, 68, 1, 37, 0, 90, 5,
     HorizontalSymmetry::kQuadrant, false},
    {"halo_iesna91_recessed.ies", IesVersion::kLm63_1991, IesUnits::kFeet, 1, 900, 1, 36, 0, 90, 1, HorizontalSymmetry::kAxial,
     false},
    {"infinity_lm63-1995_tight_focused.ies", IesVersion::kLm63_1995, IesUnits::kFeet, 1, 12800, 1, 19, 0, 90, 9,
     HorizontalSymmetry::kBilateral0_180, false},
    {"qssi_lm63-1995_area_light.ies", IesVersion::kLm63_1995, IesUnits::kFeet, 1, 41000, 1.27, 35, 0, 180, 35,
     HorizontalSymmetry::kBilateral0_180, false},
    {"hewilliams_lm63-1995_overhead_8lamps.ies", IesVersion::kLm63_1995, IesUnits::kFeet, 8, 5000, 1, 19, 0, 90, 5,
     HorizontalSymmetry::kQuadrant, false},
    {"erco_lm63-2002_medium_scatter.ies", IesVersion::kLm63_2002, IesUnits::kMeters, 1, 1615, 1, 37, 0, 90, 73,
     HorizontalSymmetry::kBilateral0_180, false},
    {"hewilliams_lm63-2002_bollard.ies", IesVersion::kLm63_2002, IesUnits::kFeet, 1, 9000, 1, 35, 0, 180, 1,
     HorizontalSymmetry::kAxial, false},
    {"interlight_lm63-2002_highbay_ovni_absolute.ies", IesVersion::kLm63_2002, IesUnits::kMeters, 1, -1, 0.4597, 361, 0, 180,
     1, HorizontalSymmetry::kAxial, true},
    {"aec_lm63-2002_italo1_absolute.ies", IesVersion::kLm63_2002, IesUnits::kMeters, 1, -1, 1, 181, 0, 180, 73,
     HorizontalSymmetry::kNone, true},
    {"roadway_lm63-1995_os8988_60w.ies", IesVersion::kLm63_1995, IesUnits::kMeters, 1, 9155.7, 1, 361, 0, 180, 73,
     HorizontalSymmetry::kNone, true},
};

void IesFile_real_files_have_the_listed_headers(void**) {
  if (!have_data()) fail_msg("shared test data not found (ies)");
  for (const Expected& x : kFiles) {
    const std::string path = kIesDir + "/" + x.file;
    const IesProfile p = read_ies_file(path);
    std::printf("%-48s %s %-6s %d x %-7g mult %-6g V %3zu (%g..%g) H %2zu %-19s keywords %2zu warnings %zu\n", x.file,
                ies_version_name(p.version), p.units == IesUnits::kFeet ? "feet" : "metres", p.lamp_count, p.lumens_per_lamp,
                p.candela_multiplier, p.vertical_deg.size(), p.vertical_deg.front(), p.vertical_deg.back(),
                p.horizontal_deg.size(), horizontal_symmetry_name(p.symmetry), p.keywords.size(), p.warnings.size());
    assert_int_equal(int(p.version), int(x.version));
    assert_int_equal(int(p.units), int(x.units));
    assert_int_equal(p.lamp_count, x.lamps);
    assert_true(p.lumens_per_lamp == x.lumens);
    assert_true(p.absolute_photometry() == (x.lumens < 0));
    assert_true(p.candela_multiplier == x.multiplier);
    assert_int_equal(int(p.vertical_deg.size()), x.nv);
    assert_true(p.vertical_deg.front() == x.v_first && p.vertical_deg.back() == x.v_last);
    assert_int_equal(int(p.horizontal_deg.size()), x.nh);
    assert_int_equal(int(p.symmetry), int(x.symmetry));
    assert_int_equal(int(p.candela.size()), x.nv * x.nh);
    assert_int_equal(int(p.photometric_type), int(IesPhotometricType::kC));
    assert_int_equal(int(p.tilt_kind), int(IesTiltKind::kNone));
    assert_true(p.warnings.empty());
    assert_true(p.ballast_factor == 1.0 && p.ballast_lamp_field == 1.0);
    assert_true(p.name == path);
    // Same result from the text (parse_ies) as from the file; CRLF where listed.
    const std::string text = read_text(path);
    assert_true(contains(text, "\r\n") == x.crlf);
    const IesProfile q = parse_ies(text, x.file);
    assert_true(q.candela == p.candela && q.vertical_deg == p.vertical_deg && q.horizontal_deg == p.horizontal_deg);
  }
}

void IesFile_edge_cases_of_the_real_files(void**) {
  if (!have_data()) fail_msg("shared test data not found (ies)");
  {  // 1986: free text header, one number per line, END and 0x1A after the data.
    const IesProfile p = read_ies_file(kIesDir + "/erco_lm63-1986_double_focus_downlight.ies");
    assert_true(p.version_line.empty() && p.keywords.empty());
    assert_int_equal(int(p.header_text.size()), 9);
    assert_string_equal(p.header_text[0].c_str(), "ERCO Leuchten GmbH");
    assert_string_equal(p.header_text[6].c_str(), "light output ratio: 0.5912");
    assert_true(p.candela[0] == 681.879276637 && p.candela[18] == 0.0);
    assert_true(p.input_watts == 100.0);
    assert_true(p.candela_scale() == 2.2);
  }
  {  // Latin-1 0xB0 in [LUMINAIRE] becomes UTF-8; CRLF; absolute photometry; circular opening.
    const IesProfile p = read_ies_file(kIesDir + "/interlight_lm63-2002_highbay_ovni_absolute.ies");
    assert_string_equal(p.version_line.c_str(), "IESNA:LM-63-2002");
    assert_string_equal(p.keyword("LUMINAIRE")->c_str(), "HIGHBAY OVNI 60W 5300LM 5000K 120\xC2\xB0");
    assert_string_equal(p.keyword("lampcat")->c_str(), "");  // "[LAMPCAT]" with nothing after it
    assert_int_equal(int(p.opening.shape), int(IesOpeningShape::kCircular));
    assert_true(p.opening.width == -0.3 && std::fabs(p.opening.width_m - 0.3) < 1e-12);
    assert_true(p.input_watts == 60.0);
  }
  {  // Empty keywords (trailing space), a keyword with a unit in its value.
    const IesProfile p = read_ies_file(kIesDir + "/roadway_lm63-1995_os8988_60w.ies");
    assert_int_equal(int(p.keywords.size()), 15);
    assert_string_equal(p.keyword("MANUFAC")->c_str(), "");
    assert_string_equal(p.keyword("TESTDIST")->c_str(), "10.927 m");
    assert_int_equal(p.keywords[0].line, 2);
    assert_int_equal(int(p.opening.shape), int(IesOpeningShape::kPoint));
  }
  {  // Column-aligned values, a non-standard keyword.
    const IesProfile p = read_ies_file(kIesDir + "/qssi_lm63-1995_area_light.ies");
    assert_string_equal(p.keyword("LUMCAT")->c_str(), "KH40A-Type III");
    assert_string_equal(p.keyword("SKTPOSITION")->c_str(), "Horizontal  Socket Position 5, Street Side Lamp Holder");
    assert_int_equal(int(p.opening.shape), int(IesOpeningShape::kRectangular));
    assert_true(std::fabs(p.opening.width_m - 1.25 * 0.3048) < 1e-12);
  }
  {  // Keywords without a space after ']', [MORE] continuing [LAMP], commas between numbers.
    const IesProfile p = read_ies_file(kIesDir + "/lithonia_iesna91_hqm_lamphead.ies");
    assert_string_equal(p.keyword("MANUFAC")->c_str(), "LITHONIA - ESG MODEL HQM LAMPHEAD");
    assert_string_equal(p.keyword("LAMP")->c_str(),
                        "ONE GE#939 INCANDESCENT WEDGE MINIATURE LAMP.. LUMEN RATING = 68 LMS.\n"
                        "6 VOLTS DC OPERATING AT .9 AMPS AND 5.4 WATTS");
    assert_string_equal(p.keyword("OTHER")->c_str(), "LITHONIA- ESG LIGHTING\nDECATUR, GA");
    assert_true(p.horizontal_deg[1] == 22.5f && p.candela[0] == 166.0);
  }
  {  // Eight lamps, input watts, a pre-2002 circular opening given by one negative value.
    const IesProfile p = read_ies_file(kIesDir + "/hewilliams_lm63-1995_overhead_8lamps.ies");
    assert_true(p.input_watts == 432.0);
    assert_int_equal(int(p.opening.shape), int(IesOpeningShape::kRectangular));
    const IesProfile chm = read_ies_file(kIesDir + "/erco_lm63-1986_chm70_par38_display.ies");
    assert_int_equal(int(chm.opening.shape), int(IesOpeningShape::kCircular));
    assert_true(std::fabs(chm.opening.width_m - 0.12) < 1e-12);
    const IesProfile bollard = read_ies_file(kIesDir + "/hewilliams_lm63-2002_bollard.ies");
    assert_int_equal(int(bollard.opening.shape), int(IesOpeningShape::kVerticalCylinder));
    assert_true(std::fabs(bollard.opening.height_m - 0.406 * 0.3048) < 1e-12);
  }
}

// ---------------------------------------------------------------------------
// Synthetic files

// LM-63-2019, TILT=INCLUDE, a 90-270 web, a spherical opening, a user keyword.
const char* kFile2019 =
    "IES:LM-63-2019\r\n"
    "[TEST] T-2024-001\r\n"
    "[TESTLAB] Coray Photometry Lab\r\n"
    "[ISSUEDATE] 2024-05-06\r\n"
    "[MANUFAC] Acme\r\n"
    "[LUMINOUSGEOMETRY] sphere\r\n"
    "[_SERIAL] 42\r\n"
    "TILT=INCLUDE\r\n"
    "1\r\n"
    "3\r\n"
    "0 45 90\r\n"
    "1.0 0.9 0.7\r\n"
    "1 1000 1 3 2 1 2 -0.1 -0.1 -0.1\r\n"
    "0.9 1.10000 50\r\n"
    "0 45 90\r\n"
    "90 270\r\n"
    "100 80 0\r\n"
    "60 40 0\r\n";

void IesFile_lm63_2019_with_tilt_include(void**) {
  const IesProfile p = parse_ies(kFile2019, "synthetic2019.ies");
  assert_int_equal(int(p.version), int(IesVersion::kLm63_2019));
  assert_int_equal(int(p.keywords.size()), 6);
  assert_string_equal(p.keyword("_serial")->c_str(), "42");
  assert_true(p.warnings.empty());
  assert_int_equal(int(p.tilt_kind), int(IesTiltKind::kInclude));
  assert_int_equal(p.tilt.lamp_to_luminaire_geometry, 1);
  assert_int_equal(int(p.tilt.angles_deg.size()), 3);
  assert_true(p.tilt.factor(0) == 1.0 && std::fabs(p.tilt.factor(22.5) - 0.95) < 1e-7 && std::fabs(p.tilt.factor(67.5) - 0.8) < 1e-7);
  assert_true(std::fabs(p.tilt.factor(120) - 0.7) < 1e-7 && p.tilt.factor(-5) == 1.0);
  assert_int_equal(int(p.opening.shape), int(IesOpeningShape::kSphere));
  // 2019: the field after the ballast factor is the file generation type, not a factor.
  assert_true(p.ballast_lamp_field == 1.1 && p.ballast_lamp_factor() == 1.0);
  assert_true(p.candela_scale() == 0.9);
  assert_int_equal(int(p.symmetry), int(HorizontalSymmetry::kBilateral90_270));
  const GoniometricDistribution d0 = goniometric_distribution(p);
  assert_true(d0.intensity(0.0, 90.0) == float(100.0 * 0.9));
  const GoniometricDistribution d45 = goniometric_distribution(p, 45.0);
  assert_true(d45.intensity(0.0, 90.0) == float(100.0 * (0.9 * double(0.9f))));
  // Without one of the keywords 2019 requires: accepted with a warning.
  std::string missing = kFile2019;
  missing.erase(missing.find("[TESTLAB]"), std::strlen("[TESTLAB] Coray Photometry Lab\r\n"));
  const IesProfile m = parse_ies(missing, "m.ies");
  assert_int_equal(int(m.warnings.size()), 1);
  std::printf("  warning: %s\n", m.warnings[0].c_str());
  assert_true(contains(m.warnings[0], "m.ies:7: LM-63-2019 requires the keyword [TESTLAB]"));
}

// LM-63-1995 with TILT=INCLUDE, numbers split over lines anywhere, commas, LF and a
// lone CR as line ends.
void IesFile_tilt_include_with_numbers_split_over_lines(void**) {
  const std::string text =
      "IESNA:LM-63-1995\n[TEST] split\n[MANUFAC]NoSpace\nTILT=INCLUDE\n"
      "3\n5\n0 22.5\n45,67.5\r90\n"
      "1 .95\n.9 .85 .8\n"
      "2 500. 2.0 3\n2 1 1 1.5\n0.5 0 1\n1 1.0E+02\n"
      "0 45\n90 0 90 10 20 30 11\n22\n33\n";
  const IesProfile p = parse_ies(text, "split.ies");
  assert_int_equal(p.tilt.lamp_to_luminaire_geometry, 3);
  assert_int_equal(int(p.tilt.factors.size()), 5);
  assert_true(p.tilt.factors[4] == 0.8f && p.tilt.angles_deg[3] == 67.5f);
  assert_int_equal(p.lamp_count, 2);
  assert_true(p.lumens_per_lamp == 500.0 && p.candela_multiplier == 2.0);
  assert_int_equal(int(p.units), int(IesUnits::kFeet));
  assert_true(p.input_watts == 100.0);
  assert_int_equal(int(p.symmetry), int(HorizontalSymmetry::kQuadrant));
  assert_string_equal(p.keyword("MANUFAC")->c_str(), "NoSpace");
  const double expected[] = {10, 20, 30, 11, 22, 33};
  for (int i = 0; i < 6; ++i) assert_true(p.candela[i] == expected[i]);
}

void IesFile_tilt_file_next_to_the_ies_file(void**) {
  const fs::path dir = fs::path(CORAY_BINARY_DIR) / "ies_test_files";
  fs::create_directories(dir);
  const std::string text =
      "IESNA:LM-63-2002\n[TEST] t\n[MANUFAC] m\nTILT=lamp_tilt.dat\n1 1000 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n50 25\n";
  std::ofstream(dir / "with_tilt_file.ies") << text;
  std::ofstream(dir / "lamp_tilt.dat") << "2\n2\n0 90\n1 0.5\n";
  const IesProfile p = read_ies_file((dir / "with_tilt_file.ies").string());
  assert_int_equal(int(p.tilt_kind), int(IesTiltKind::kFile));
  assert_string_equal(p.tilt_file.c_str(), "lamp_tilt.dat");
  assert_int_equal(p.tilt.lamp_to_luminaire_geometry, 2);
  assert_true(p.tilt.factor(45) == 0.75);
  // parse_ies has no folder to look in: a clear refusal.
  expect_parse_error(text, {"bad.ies:4: TILT=lamp_tilt.dat names a separate tilt file", "load the IES file from its path"});
  // A missing tilt file is an I/O error naming both files.
  fs::remove(dir / "lamp_tilt.dat");
  try {
    read_ies_file((dir / "with_tilt_file.ies").string());
    fail();
  } catch (const SceneFileError& e) {
    std::printf("  %s\n", e.what());
    assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kIo));
    assert_true(contains(e.what(), "lamp_tilt.dat: cannot open the TILT file named at"));
    assert_true(contains(e.what(), "with_tilt_file.ies:4"));
  }
  // A broken tilt file reports its own name and line.
  std::ofstream(dir / "lamp_tilt.dat") << "2\n2\n0 90\n1 -0.5\n";
  try {
    read_ies_file((dir / "with_tilt_file.ies").string());
    fail();
  } catch (const SceneFileError& e) {
    std::printf("  %s\n", e.what());
    assert_true(contains(e.what(), "lamp_tilt.dat:4: TILT multiplying factor -0.5 is outside"));
  }
  try {
    read_ies_file((dir / "absent.ies").string());
    fail();
  } catch (const SceneFileError& e) {
    assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kIo));
    assert_true(contains(e.what(), "absent.ies: cannot open IES file"));
  }
}

// A small valid LM-63-2002 file; the malformed cases edit it.
std::string small_file(const std::string& counts = "1 1000 1 3 2 1 2 0 0 0", const std::string& vertical = "0 45 90",
                       const std::string& horizontal = "0 90", const std::string& candela = "100 50 0\n80 40 0",
                       const std::string& type_line = "") {
  return "IESNA:LM-63-2002\n[TEST] x\n[MANUFAC] y\nTILT=NONE\n" + (type_line.empty() ? counts : type_line) + "\n1 1 10\n" + vertical +
         "\n" + horizontal + "\n" + candela + "\n";
}

void IesFile_types_a_and_b_are_refused(void**) {
  assert_true(parse_ies(small_file(), "ok.ies").candela.size() == 6);
  expect_parse_error(small_file("1 1000 1 3 2 2 2 0 0 0"),
                     {"bad.ies:5: photometric type 2 (type B", "not supported", "type C (1) files only"});
  expect_parse_error(small_file("1 1000 1 3 2 3 2 0 0 0"), {"bad.ies:5: photometric type 3 (type A", "not supported"});
  expect_parse_error(small_file("1 1000 1 3 2 4 2 0 0 0"), {"bad.ies:5: photometric type 4 is not 1 (C), 2 (B) or 3 (A)"});
}

void IesFile_malformed_inputs_are_refused_with_their_line(void**) {
  const std::string good = small_file();
  // Truncated: in the candela table, in the angles, in the header.
  expect_parse_error(good.substr(0, good.size() - 6), {"bad.ies:10: the file ends before candela value 2 of 3 at horizontal angle 90"});
  expect_parse_error(good.substr(0, good.find("0 90")), {"bad.ies:5: 3 vertical x 2 horizontal angles need 11 more numbers"});
  expect_parse_error(good.substr(0, good.find("0 90")) + std::string(40, ' '), {"bad.ies:8: the file ends before horizontal angle 1 of 2"});
  expect_parse_error("IESNA:LM-63-2002\n[TEST] x\n", {"bad.ies:2: no TILT= line"});
  expect_parse_error("", {"bad.ies:1: no TILT= line"});
  // Wrong counts: more angles declared than given, fewer declared than given.
  expect_parse_error(small_file("1 1000 1 4 2 1 2 0 0 0"), {"bad.ies:8: vertical angle 4 = 0 is not above the previous one (90)"});
  expect_parse_error(small_file("1 1000 1 3 1 1 2 0 0 0"), {"bad.ies:9: a number ('0') after the last candela value"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 90", "0 90", "100 50 0\n80 40 0 7"),
                     {"bad.ies:10: a number ('7') after the last candela value", "(3 vertical x 2 horizontal angles)"});
  // Non-monotone and out-of-range angles.
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 45"), {"bad.ies:7: vertical angle 3 = 45 is not above the previous one (45)"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 50 45"), {"vertical angle 3 = 45 is not above"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 190"), {"vertical angle 3 = 190 is outside [0, 180]"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 90", "90 0"), {"bad.ies:8: horizontal angle 2 = 0 is not above"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 90", "0 120"), {"horizontal angles 0..120 match no LM-63 symmetry"});
  // Negative, NaN, infinite, non-numeric candela.
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 90", "0 90", "100 50 0\n80 -40 0"),
                     {"bad.ies:10: candela value -40 at horizontal angle 90, vertical angle 45 is negative"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 90", "0 90", "100 nan 0\n80 40 0"),
                     {"bad.ies:9: expected candela value 2 of 3 at horizontal angle 0, found 'nan'"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 90", "0 90", "100 50 0\n80 inf 0"), {"found 'inf'"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 90", "0 90", "100 50 0\n80 4x0 0"), {"found '4x0'"});
  expect_parse_error(small_file("1 1000 1 3 2 1 2 0 0 0", "0 45 90", "0 90", "1e300 50 0\n80 40 0"), {"overflows a float"});
  // Huge or impossible counts: refused before anything is allocated.
  expect_parse_error(small_file("1 1000 1 100000 100000 1 2 0 0 0"),
                     {"bad.ies:5: 100000 vertical x 100000 horizontal angles need 10000200000 more numbers", "holds at most"});
  expect_parse_error(small_file("1 1000 1 1e12 2 1 2 0 0 0"), {"the number of vertical angles = 1e+12 is not an integer in [2, 1000000]"});
  expect_parse_error(small_file("1 1000 1 2.5 2 1 2 0 0 0"), {"the number of vertical angles = 2.5 is not an integer"});
  expect_parse_error(small_file("1 1000 1 1 2 1 2 0 0 0"), {"the number of vertical angles = 1 is not an integer in [2,"});
  expect_parse_error(small_file("0 1000 1 3 2 1 2 0 0 0"), {"the number of lamps = 0"});
  // Header fields.
  expect_parse_error(small_file("1 0 1 3 2 1 2 0 0 0"), {"lumens per lamp = 0 is neither positive nor -1"});
  expect_parse_error(small_file("1 -2 1 3 2 1 2 0 0 0"), {"lumens per lamp = -2"});
  expect_parse_error(small_file("1 1000 -1 3 2 1 2 0 0 0"), {"candela multiplier = -1 is not positive"});
  expect_parse_error(small_file("1 1000 1 3 2 1 3 0 0 0"), {"the units type (1 feet, 2 metres) = 3"});
  expect_parse_error("IESNA:LM-63-2030\nTILT=NONE\n", {"bad.ies:1: unknown LM-63 version line 'IESNA:LM-63-2030'"});
  expect_parse_error("IESNA:LM-63-2002\nTILT=\n", {"bad.ies:2: TILT= names neither NONE, INCLUDE nor a file"});
  expect_parse_error("IESNA:LM-63-2002\nTILT=INCLUDE\n4 2 0 90 1 1\n", {"bad.ies:3: the lamp-to-luminaire geometry (TILT) = 4"});
  expect_parse_error("IESNA:LM-63-2002\nTILT=INCLUDE\n1 2 90 0 1 1\n", {"TILT angle 2 = 0 is not above the previous one"});
  expect_parse_error("IESNA:LM-63-2002\nTILT=INCLUDE\n1 100000000 0 90\n", {"the number of TILT angles = 1e+08 is not an integer in [1, 100000]"});
  expect_parse_error("IESNA:LM-63-2002\nTILT=INCLUDE\n1 50000 0 90\n", {"50000 TILT angles need 100000 more numbers"});
  expect_parse_error(std::string("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 3 2 1 2 0 0 0\n1 1 10\n0 45 90\n0 90\n100 50 0\n\x1A"),
                     {"bad.ies:8: expected candela value 1 of 3 at horizontal angle 90, found the DOS end-of-file byte 0x1A"});
  // Non-numbers after the table end the data (LM-63-1986's END, 0x1A).
  const IesProfile ended = parse_ies(good + "END\n\x1A" + "garbage 1 2 3", "ended.ies");
  assert_true(ended.candela.size() == 6);
  // The 2002 "future use" field not 1: accepted with a warning, not applied.
  const IesProfile fu = parse_ies("IESNA:LM-63-2002\nTILT=NONE\n1 1000 1 2 1 1 2 0 0 0\n1 0.5 10\n0 90\n0\n5 0\n", "fu.ies");
  assert_int_equal(int(fu.warnings.size()), 1);
  assert_true(contains(fu.warnings[0], "fu.ies:4: the future-use field"));
  assert_true(fu.candela_scale() == 1.0);
  // 1995: the ballast-lamp factor is applied.
  const IesProfile blf = parse_ies("IESNA:LM-63-1995\nTILT=NONE\n1 1000 2 2 1 1 2 0 0 0\n0.5 0.25 10\n0 90\n0\n5 0\n", "blf.ies");
  assert_true(blf.candela_scale() == 2.0 * 0.5 * 0.25);
  // A UTF-8 byte-order mark before the version line.
  const IesProfile bom = parse_ies("\xEF\xBB\xBF" + good, "bom.ies");
  assert_int_equal(int(bom.version), int(IesVersion::kLm63_2002));
}

// ---------------------------------------------------------------------------
// Mutation fuzz: truncations, byte flips, digit and separator edits, deleted and
// duplicated spans of the real files and of the synthetic LM-63-2019 file. Every outcome is a profile (which then builds a
// distribution with a finite flux) or SceneFileError (kParse) with a "name:line:"
// message; anything else fails the test, and a crash ends it.
void IesFile_mutation_fuzz_only_throws_scene_file_error(void**) {
  if (!have_data()) fail_msg("shared test data not found (ies)");
  std::mt19937 rng(20261213);
  const char* alphabet = "0123456789.-+ ,\n\r\tEe";
  int parsed = 0, rejected = 0;
  const int per_file = 600;
  std::vector<std::string> corpus = {kFile2019};  // TILT=INCLUDE and a 90-270 web
  for (const Expected& x : kFiles) corpus.push_back(read_text(kIesDir + "/" + x.file));
  for (const std::string& original : corpus) {
    for (int iter = 0; iter < per_file; ++iter) {
      std::string t = original;
      const int edits = 1 + int(rng() % 4);
      for (int e = 0; e < edits && !t.empty(); ++e) {
        const std::size_t at = rng() % t.size();
        switch (rng() % 7) {
          case 0: t.resize(at); break;
          case 1: t[at] = char(t[at] ^ (1 << (rng() % 8))); break;
          case 2: t[at] = alphabet[rng() % std::strlen(alphabet)]; break;
          case 3: t.erase(at, 1 + rng() % 64); break;
          case 4: t.insert(at, t.substr(at, 1 + rng() % 64)); break;
          case 5: t.insert(at, std::to_string(int(rng() % 2000000) - 1000000)); break;
          case 6: t[at] = char(rng() % 256); break;
        }
      }
      try {
        const IesProfile p = parse_ies(t, "fuzz.ies");
        const GoniometricDistribution d = goniometric_distribution(p);
        assert_true(std::isfinite(d.total_flux_lumens()) && d.total_flux_lumens() >= 0.0);
        assert_true(std::isfinite(d.intensity_max()));
        assert_true(std::isfinite(d.intensity(30.0, 10.0)));
        ++parsed;
      } catch (const SceneFileError& e) {
        assert_int_equal(int(e.kind()), int(SceneFileError::Kind::kParse));
        assert_true(std::strncmp(e.what(), "fuzz.ies:", 9) == 0);
        ++rejected;
      }
    }
  }
  std::printf("mutation fuzz: %d mutated files parsed, %d rejected with SceneFileError\n", parsed, rejected);
  assert_int_equal(parsed + rejected, per_file * int(corpus.size()));
  assert_true(parsed > 0 && rejected > 0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(IesFile_real_files_have_the_listed_headers),
      cmocka_unit_test(IesFile_edge_cases_of_the_real_files),
      cmocka_unit_test(IesFile_lm63_2019_with_tilt_include),
      cmocka_unit_test(IesFile_tilt_include_with_numbers_split_over_lines),
      cmocka_unit_test(IesFile_tilt_file_next_to_the_ies_file),
      cmocka_unit_test(IesFile_types_a_and_b_are_refused),
      cmocka_unit_test(IesFile_malformed_inputs_are_refused_with_their_line),
      cmocka_unit_test(IesFile_mutation_fuzz_only_throws_scene_file_error),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
