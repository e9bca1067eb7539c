// `coray brdf`: converts measured or fitted BRDF data into a coray BRDF table file
// (docs/brdf_format.md) that scene files and coray_material_create_from_brdf read:
//   coray brdf --merl-fit merl_abc_fits.csv --name blue-metallic-paint -o paint.cbrdf
//   coray brdf --pbsdf spectralon_lowres.pbsdf -o spectralon.cbrdf [--text]
// The tables are energy-renormalized on import (io/brdf_file.h) and the report says
// by how much.
#include <cstdio>
#include <cstring>
#include <string>

#include "cli/commands.h"
#include "io/brdf_file.h"

namespace coray::cli {
namespace {

void brdf_usage(FILE* out) {
  std::fprintf(out,
               "usage: coray brdf (--merl-fit CSV --name FIT | --pbsdf FILE) -o OUT.cbrdf [--text]\n"
               "  --merl-fit CSV --name FIT  a table (24 x 24 x 33, isotropic) from a MERL SGD or ABC fit\n"
               "  --pbsdf FILE               a table resampled from a Mitsuba measured tensor file\n"
               "  --text                     write the text form (small tables) instead of binary\n");
}

}  // namespace

int run_brdf(int argc, char** argv) {
  std::string merl, name, pbsdf, out;
  bool text = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& v) {
      if (i + 1 >= argc) return false;
      v = argv[++i];
      return true;
    };
    bool ok = true;
    if (a == "--merl-fit") ok = value(merl);
    else if (a == "--name") ok = value(name);
    else if (a == "--pbsdf") ok = value(pbsdf);
    else if (a == "-o") ok = value(out);
    else if (a == "--text") text = true;
    else if (a == "--help" || a == "-h") return brdf_usage(stdout), 0;
    else ok = false;
    if (!ok) {
      std::fprintf(stderr, "coray brdf: bad argument '%s'\n", a.c_str());
      brdf_usage(stderr);
      return 2;
    }
  }
  if (out.empty() || (merl.empty() == pbsdf.empty()) || (!merl.empty() && name.empty())) {
    brdf_usage(stderr);
    return 2;
  }
  try {
    ImportedBrdf imported;
    if (!merl.empty()) {
      bool found = false;
      for (ImportedBrdf& b : load_merl_fit_tables(merl))
        if (b.name == name) imported = std::move(b), found = true;
      if (!found) {
        std::fprintf(stderr, "coray brdf: %s has no fit named \"%s\"\n", merl.c_str(), name.c_str());
        return 1;
      }
    } else {
      imported = pbsdf_table(read_pbsdf_file(pbsdf), pbsdf);
    }
    write_brdf_file(out, *imported.table, text ? BrdfFileFormat::kText : BrdfFileFormat::kBinary);
    const BrdfTable::MaxAlbedo a = imported.table->max_albedo();
    std::printf("wrote %s: %s table, %lld nodes, max directional albedo %.4f (%lld incident slices scaled down "
                "from albedo %.4f)\n",
                out.c_str(), brdf_kind_name(imported.table->kind()), (long long)imported.table->node_count(), a.value,
                (long long)imported.energy.slices_scaled, imported.energy.largest_albedo);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coray brdf: %s\n", e.what());
    return 1;
  }
}

}  // namespace coray::cli
