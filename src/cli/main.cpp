// The `coray` command-line program: `coray render`, `coray info`, `coray brdf`.
#include <cstdio>
#include <cstring>

#include "coray/coray.h"
#include "cli/commands.h"

static void usage(FILE* out) {
  std::fprintf(out,
               "usage: coray <command> [options]\n"
               "  render SCENE -o out.exr [--png out.png] [--width W] [--height H] [--spp N] [--depth D]\n"
               "         [--threads N] [--isa ISA] [--tonemap reinhard|exposure:EV|clamp] [--aovs] [--quiet]\n"
               "                                       render a scene file (.json, .gltf, .glb, .obj)\n"
               "  info [SCENE] [--isa ISA]             version, ISAs, device choice, scene statistics\n"
               "  brdf (--merl-fit CSV --name FIT | --pbsdf FILE) -o OUT.cbrdf [--text]\n"
               "                                       convert BRDF data into a coray BRDF table file\n");
}

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("coray %s\n", coray_version());
    return 0;
  }
  if (!std::strcmp(argv[1], "info")) return coray::cli::run_info(argc - 1, argv + 1);
  if (!std::strcmp(argv[1], "render")) return coray::cli::run_render(argc - 1, argv + 1);
  if (!std::strcmp(argv[1], "brdf")) return coray::cli::run_brdf(argc - 1, argv + 1);
  std::fprintf(stderr, "coray: unknown command '%s'\n", argv[1]);
  usage(stderr);
  return 2;
}
