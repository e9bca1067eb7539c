// `coray render SCENE -o out.exr [--png out.png] [...]`: loads a scene file through
// the C API, renders it with a progress bar on a terminal, writes EXR (and PNG) and
// prints a summary (time, rays, Mrays/s). The EXR has half channels unless a value
// exceeds half's range (65504), then float ones.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "coray/coray.h"
#include "cli/commands.h"

namespace coray::cli {
namespace {

// Half channels hold at most 65504; physical radiance goes beyond (a lamp's or the sun's
// reflection: the car's softbox highlight reads 263,580 cd/m^2) and a half EXR would
// store inf there. The EXR is written in half unless some value needs float.
uint32_t exr_pixel_type(CorayFramebuffer fb) {
  uint32_t width = 0, height = 0;
  void* data = nullptr;
  size_t stride = 0;
  if (coray_framebuffer_get_size(fb, &width, &height, nullptr) != CORAY_OK ||
      coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride) != CORAY_OK)
    return CORAY_EXR_FLOAT;
  for (uint32_t y = 0; y < height; ++y) {
    const float* row = reinterpret_cast<const float*>(static_cast<const char*>(data) + size_t(y) * stride);
    for (uint32_t i = 0; i < 4 * width; ++i)
      if (std::fabs(row[i]) > 65504.0f) return CORAY_EXR_FLOAT;
  }
  return CORAY_EXR_HALF;
}

struct Options {
  std::string scene, exr, png;
  long width = 0, height = 0, spp = 0, depth = -1, threads = -1;
  std::string isa;
  std::string tonemap;  // reinhard | exposure:EV | clamp
  std::string aa;       // off | uniform | adaptive | adaptive_high; empty: the scene file's
  bool quiet = false;
  bool aovs = false;
};

bool parse_long(const char* s, long min, long max, long& out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (!end || *end || v < min || v > max) return false;
  out = v;
  return true;
}

int usage_error(const char* message, const char* value) {
  std::fprintf(stderr, "coray render: %s%s%s\n", message, value ? " " : "", value ? value : "");
  std::fprintf(stderr,
               "usage: coray render SCENE -o out.exr [--png out.png] [--width W] [--height H] [--spp N]\n"
               "                    [--aa off|uniform|adaptive|adaptive_high] [--depth D] [--threads N] [--isa ISA] [--tonemap reinhard|exposure:EV|clamp]\n"
               "                    [--aovs] [--quiet]\n");
  return 2;
}

int parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)name;
      return argv[++i];
    };
    const char* v = nullptr;
    if (!std::strcmp(a, "-o") || !std::strcmp(a, "--output")) {
      if (!(v = value(a))) return usage_error("missing value after", a);
      o.exr = v;
    } else if (!std::strcmp(a, "--png")) {
      if (!(v = value(a))) return usage_error("missing value after", a);
      o.png = v;
    } else if (!std::strcmp(a, "--width") || !std::strcmp(a, "--height") || !std::strcmp(a, "--spp") ||
               !std::strcmp(a, "--depth") || !std::strcmp(a, "--threads")) {
      if (!(v = value(a))) return usage_error("missing value after", a);
      long n = 0;
      const bool depth = !std::strcmp(a, "--depth"), threads = !std::strcmp(a, "--threads");
      if (!parse_long(v, depth || threads ? 0 : 1, depth ? 64 : 65536, n))
        return usage_error((std::string("bad value for ") + a + ":").c_str(), v);
      if (!std::strcmp(a, "--width")) o.width = n;
      else if (!std::strcmp(a, "--height")) o.height = n;
      else if (!std::strcmp(a, "--spp")) o.spp = n;
      else if (depth) o.depth = n;
      else o.threads = n;
    } else if (!std::strcmp(a, "--aa")) {
      if (!(v = value(a))) return usage_error("missing value after", a);
      o.aa = v;
      if (o.aa != "off" && o.aa != "uniform" && o.aa != "adaptive" && o.aa != "adaptive_high")
        return usage_error("bad value for --aa (off, uniform, adaptive, adaptive_high):", v);
    } else if (!std::strcmp(a, "--isa")) {
      if (!(v = value(a))) return usage_error("missing value after", a);
      o.isa = v;
    } else if (!std::strcmp(a, "--tonemap")) {
      if (!(v = value(a))) return usage_error("missing value after", a);
      o.tonemap = v;
    } else if (!std::strcmp(a, "--quiet") || !std::strcmp(a, "-q")) {
      o.quiet = true;
    } else if (!std::strcmp(a, "--aovs")) {
      o.aovs = true;
    } else if (a[0] == '-') {
      return usage_error("unknown option", a);
    } else if (o.scene.empty()) {
      o.scene = a;
    } else {
      return usage_error("more than one scene file:", a);
    }
  }
  if (o.scene.empty()) return usage_error("no scene file given", nullptr);
  if (o.exr.empty() && o.png.empty()) return usage_error("give -o out.exr and/or --png out.png", nullptr);
  return 0;
}

bool apply_tonemap_option(const std::string& spec, CorayTonemapDesc& tm) {
  if (spec.empty()) return true;
  if (spec == "reinhard") {
    tm.op = CORAY_TONEMAP_REINHARD;
  } else if (spec == "clamp") {
    tm.op = CORAY_TONEMAP_CLAMP;
  } else if (spec.rfind("exposure", 0) == 0) {
    tm.op = CORAY_TONEMAP_EXPOSURE;
    if (spec.size() > 8) {
      if (spec[8] != ':') return false;
      char* end = nullptr;
      tm.exposure_ev = std::strtof(spec.c_str() + 9, &end);
      if (!end || *end) return false;
    }
  } else {
    return false;
  }
  return true;
}

// The progress bar: redrawn in place on a terminal, silent otherwise.
struct ProgressBar {
  bool enabled;
  int last = -1;
  static int callback(void* user, float fraction) {
    auto* self = static_cast<ProgressBar*>(user);
    if (!self->enabled) return 0;
    const int percent = int(fraction * 100.0f + 0.5f);
    if (percent == self->last) return 0;
    self->last = percent;
    const int filled = percent * 40 / 100;
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%", filled, "########################################", 40 - filled, "",
                 percent);
    if (percent >= 100) std::fputc('\n', stderr);
    std::fflush(stderr);
    return 0;
  }
};

int fail(const char* what) {
  std::fprintf(stderr, "coray render: %s: %s\n", what, coray_last_error());
  return 1;
}

}  // namespace

int run_render(int argc, char** argv) {
  Options o;
  if (const int rc = parse(argc, argv, o)) return rc;
  std::string config = "verbose=0";
  if (!o.isa.empty()) config += ",isa=" + o.isa;
  if (o.threads >= 0) config += ",threads=" + std::to_string(o.threads);
  CorayDevice device = nullptr;
  if (coray_device_create(config.c_str(), &device) != CORAY_OK) return fail("device");

  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CorayRenderSettings settings{};
  coray_render_settings_init(&settings);
  CorayTonemapDesc tonemap{};
  coray_tonemap_desc_init(&tonemap);
  int rc = 0;
  CorayFramebuffer fb = nullptr;
  CorayRenderStats stats = {sizeof(CorayRenderStats), 0.0, 0, 0, 0, 0, 0};
  if (coray_scene_load(device, o.scene.c_str(), &scene, &camera, &settings, &tonemap) != CORAY_OK) {
    rc = fail("cannot load the scene");
  } else if (!apply_tonemap_option(o.tonemap, tonemap)) {
    rc = usage_error("bad --tonemap value:", o.tonemap.c_str());
  } else {
    if (o.width) settings.width = uint32_t(o.width);
    if (o.height) settings.height = uint32_t(o.height);
    if (o.spp) settings.samples_per_pixel = uint32_t(o.spp);
    if (o.aa == "uniform") settings.aa_mode = CORAY_AA_UNIFORM;
    if (o.aa == "off") settings.aa_mode = CORAY_AA_OFF;
    if (o.aa == "adaptive") settings.aa_mode = CORAY_AA_ADAPTIVE;
    if (o.aa == "adaptive_high") settings.aa_mode = CORAY_AA_ADAPTIVE_HIGH;
    if (o.depth >= 0) settings.max_depth = uint32_t(o.depth);
    const uint32_t aovs = o.aovs ? (CORAY_PLANE_DEPTH | CORAY_PLANE_NORMAL | CORAY_PLANE_ALBEDO | CORAY_PLANE_PRIMITIVE_ID) : 0u;
    ProgressBar bar{!o.quiet && isatty(fileno(stderr)) != 0};
    if (coray_framebuffer_create(device, settings.width, settings.height, aovs, &fb) != CORAY_OK) {
      rc = fail("framebuffer");
    } else if (coray_render(scene, camera, fb, &settings, &ProgressBar::callback, &bar, &stats) != CORAY_OK) {
      rc = fail("render");
    } else if (!o.exr.empty() &&
               coray_framebuffer_write_exr(fb, o.exr.c_str(), exr_pixel_type(fb) | (o.aovs ? CORAY_EXR_AOVS : 0)) !=
                   CORAY_OK) {
      rc = fail("cannot write the EXR");
    } else if (!o.png.empty() && coray_framebuffer_write_png(fb, o.png.c_str(), &tonemap) != CORAY_OK) {
      rc = fail("cannot write the PNG");
    }
  }
  if (rc == 0 && !o.quiet) {
    const uint64_t rays = stats.primary_rays + stats.shadow_rays + stats.secondary_rays;
    std::printf("%s: %ux%u, %u spp, depth %u: %.3f s, %llu rays (%llu primary, %llu shadow, %llu secondary), "
                "%.2f Mrays/s\n",
                o.scene.c_str(), settings.width, settings.height, settings.samples_per_pixel, settings.max_depth,
                stats.seconds, (unsigned long long)rays, (unsigned long long)stats.primary_rays,
                (unsigned long long)stats.shadow_rays, (unsigned long long)stats.secondary_rays,
                stats.seconds > 0 ? double(rays) / stats.seconds * 1e-6 : 0.0);
    if (settings.aa_mode == CORAY_AA_ADAPTIVE || settings.aa_mode == CORAY_AA_ADAPTIVE_HIGH)
      std::printf("adaptive AA: %.3f shaded rays per pixel, %.2f visibility-map samples per pixel, %.1f%% pixels refined\n",
                  double(stats.primary_rays) / (double(settings.width) * settings.height),
                  double(stats.visibility_rays) / (double(settings.width) * settings.height),
                  100.0 * double(stats.refined_pixels) / (double(settings.width) * settings.height));
    if (!o.exr.empty()) std::printf("wrote %s\n", o.exr.c_str());
    if (!o.png.empty()) std::printf("wrote %s\n", o.png.c_str());
  }
  coray_release(fb);
  coray_release(camera);
  coray_release(scene);
  coray_release(device);
  return rc;
}

}  // namespace coray::cli
