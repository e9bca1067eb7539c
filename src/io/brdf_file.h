// BRDF table files: coray's own format (binary, and text for small tables; the layout
// is in docs/brdf_format.md), and readers for what ../shared/data/brdf holds: the MERL
// fit parameter CSVs (tables built from the fitted analytic models) and Mitsuba's
// polarimetric "tensor file" (.pbsdf, its unpolarized M00 part).
//
// Every failure throws SceneFileError (io/scene_description.h): kIo when a file cannot
// be opened or read, kParse for its contents, with a message that names the file and
// the position: "ward.cbrdf: byte 24: axis 1 (phi_in) size 0 is outside [2, 4096]",
// "ward.txt:7:12: axis theta_out value 3 = 0.2 is not greater than value 2 = 0.3",
// "merl_sgd_fits.csv:12: column 'alpha_g' = 'x' is not a number". Nothing half-read is
// returned. Sizes are checked against the limits of brdf_table.h and against the bytes
// actually present before anything is allocated, so a corrupt or hostile file costs at
// most its own size in memory.
//
// Energy: a table whose directional albedo exceeds 1 + kBrdfAlbedoTolerance at some
// incident direction (brdf_table.h computes it exactly for the interpolant) is
//   * rejected (kParse, naming the incident angle, channel and albedo) by the coray
//     readers under the default BrdfEnergyPolicy::kReject: a coray file is written by a
//     tool that should have conserved energy, and silently changing it would hide that;
//   * renormalized (renormalize_energy(): the offending incident slices scaled down to
//     albedo 1) under kRenormalize, which the importers of external data always use:
//     fitted models (MERL fits) and measurements exceed 1 near grazing angles, and the
//     report says by how much.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "io/scene_description.h"
#include "material/brdf_generate.h"
#include "material/brdf_table.h"

namespace coray {

enum class BrdfEnergyPolicy { kReject, kRenormalize };
enum class BrdfFileFormat { kBinary, kText };

// The first 8 bytes of a binary file; a text file starts with "coray_brdf_text".
inline constexpr char kBrdfBinaryMagic[8] = {'\x89', 'C', 'B', 'R', 'D', 'F', '\r', '\n'};
inline constexpr uint32_t kBrdfFileVersion = 1;

// Reads a coray BRDF table file, binary or text (told apart by the first bytes).
BrdfTable read_brdf_file(const std::string& path, BrdfEnergyPolicy energy = BrdfEnergyPolicy::kReject);
// The same for a file's contents in memory; `name` stands for the file in messages.
BrdfTable parse_brdf_table(const std::string& bytes, const std::string& name,
                           BrdfEnergyPolicy energy = BrdfEnergyPolicy::kReject);

// The file contents of a table in either form. The text form writes every value with 9
// significant digits, so it reads back bit-exact too; it is meant for small tables.
std::string brdf_table_to_binary(const BrdfTable& table);
std::string brdf_table_to_text(const BrdfTable& table);
// Writes a file (kIo on failure).
void write_brdf_file(const std::string& path, const BrdfTable& table, BrdfFileFormat format);

// A table built from external data, with what the energy check did to it.
struct ImportedBrdf {
  std::string name;
  std::shared_ptr<const BrdfTable> table;
  BrdfRenormalization energy;
};

// merl_sgd_fits.csv / merl_abc_fits.csv (SOURCES.md section 2a): one fit per row, all
// values finite (1e38 included), names non-empty (other_name may be empty).
std::vector<SgdFit> read_merl_sgd_fits(const std::string& path);
std::vector<AbcFit> read_merl_abc_fits(const std::string& path);
// Isotropic tables (brdf_isotropic_grid(theta_count, phi_count)) of every fit in such
// a CSV (the model is recognised from its header), energy renormalized.
std::vector<ImportedBrdf> load_merl_fit_tables(const std::string& csv_path, int theta_count = 24,
                                               int phi_count = 33);

// The parts of a Mitsuba tensor file (.pbsdf) that make a BRDF: the M00 (unpolarized
// intensity) element of the Mueller matrices, per [phi_d][theta_d][theta_h][wavelength],
// in 1/sr (Mitsuba's measured_polarized returns M cos(theta_o)). Angle grids that the
// file leaves empty (shape (0, N), as spectralon_lowres.pbsdf does) are assumed uniform
// over their domains, phi_d in [-pi, pi], theta_d and theta_h in [0, pi/2];
// grids_stored says whether all three were in the file.
struct PbsdfData {
  std::vector<float> phi_d, theta_d, theta_h;
  std::vector<float> wavelengths;  // nm
  std::vector<float> m00;          // phi_d x theta_d x theta_h x wavelengths, C order
  bool grids_stored = false;
  float m00_at(std::size_t p, std::size_t d, std::size_t h, std::size_t w) const {
    return m00[((p * theta_d.size() + d) * theta_h.size() + h) * wavelengths.size() + w];
  }
};
PbsdfData read_pbsdf_file(const std::string& path);

// The table of a tabulated material, from a file's bytes: a coray table (binary or
// text, energy policy kReject) or a Mitsuba tensor file (pbsdf_table(), renormalized),
// told apart by their first bytes. `name` stands for the file in messages.
std::shared_ptr<const BrdfTable> brdf_material_table(const std::string& bytes, const std::string& name);
// The same from a file (kIo when it cannot be read).
std::shared_ptr<const BrdfTable> read_brdf_material_file(const std::string& path);
// The table of the fit called `fit_name` in a MERL fit CSV (load_merl_fit_tables());
// kParse naming the fit when the file has none of that name.
std::shared_ptr<const BrdfTable> merl_fit_table(const std::string& csv_path, const std::string& fit_name);
PbsdfData parse_pbsdf(const std::string& bytes, const std::string& name);
// A kIsotropicFull table (theta axes denser towards grazing, phi_diff uniform on
// [0, 2 pi]) resampled from the Rusinkiewicz (phi_d, theta_d, theta_h) data by trilinear
// interpolation, RGB from the wavelengths: b = mean of those < 490 nm, g = of
// 490 to 575 nm, r = of those >= 575 nm (a band without one takes the nearest), then
// energy renormalized. NaN entries (Mitsuba's mark for invalid configurations) count 0.
ImportedBrdf pbsdf_table(const PbsdfData& data, const std::string& name, int theta_count = 19, int phi_count = 37);

}  // namespace coray
