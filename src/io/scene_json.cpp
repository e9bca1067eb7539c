#include "io/scene_json.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "io/brdf_file.h"
#include "light/daylight.h"
#include "io/ies_file.h"
#include "io/json_reader.h"
#include "io/scene_json_geometry.h"
#include "io/scene_path.h"
#include "io/scene_validate.h"
#include "io/texture_file.h"

namespace coray {
namespace {

float json_degrees_to_radians(float degrees) { return float(double(degrees) * std::numbers::pi / 180.0); }

// Names of one kind of object (textures, materials, meshes) to their indices; -1
// marks an optional mesh that was skipped.
class NameTable {
 public:
  explicit NameTable(const char* kind) : kind_(kind) {}

  void add(const JsonValue& name_value, int32_t index) {
    const std::string& name = name_value.string();
    if (name.empty()) name_value.fail(std::string("a ") + kind_ + " name must not be empty");
    if (!indices_.emplace(name, index).second)
      name_value.fail(std::string("duplicate ") + kind_ + " name \"" + name + "\"");
  }

  // The index `reference` names; fails naming the dangling name otherwise.
  int32_t resolve(const JsonValue& reference) const {
    const std::string& name = reference.string();
    auto it = indices_.find(name);
    if (it != indices_.end()) return it->second;
    std::string known;
    int listed = 0;
    for (const auto& [n, i] : indices_) {
      if (++listed > 8) {
        known += ", ...";
        break;
      }
      known += (known.empty() ? "" : ", ") + ("\"" + n + "\"");
    }
    reference.fail(std::string("no ") + kind_ + " named \"" + name + "\"" +
                   (known.empty() ? std::string(" (the scene has none)") : " (known: " + known + ")"));
  }

 private:
  const char* kind_;
  std::map<std::string, int32_t> indices_;
};

class SceneJsonReader {
 public:
  SceneJsonReader(const std::string& file_name, const std::string& folder) : file_name_(file_name), folder_(folder) {}

  SceneDescription read(const nlohmann::json& document) {
    const JsonValue root_value(document, file_name_, "");
    const JsonObject root(root_value,
                          {"format", "version", "camera", "render", "textures", "materials", "meshes", "instances", "lights",
                           "environment", "daylight", "build_quality"},
                          "a coray scene");
    if (auto format = root.find("format"))
      if (format->string() != "coray-scene") format->fail("expected \"coray-scene\", got " + format->json().dump());
    if (auto version = root.find("version")) {
      const int64_t v = version->integer(1, INT32_MAX);
      if (v != kSceneJsonVersion)
        version->fail("version " + std::to_string(v) + " is newer than this loader (it reads version " +
                      std::to_string(kSceneJsonVersion) + ")");
    }
    // The top level's build quality, and the default of meshes without their own.
    if (auto quality = root.find("build_quality")) scene_.build_quality = read_build_quality(*quality);
    if (auto render = root.find("render")) read_render(*render);
    if (auto textures = root.find("textures"))
      for (const JsonValue& t : textures->elements()) read_texture(t);
    if (auto materials = root.find("materials"))
      for (const JsonValue& m : materials->elements()) read_material(m);
    if (auto meshes = root.find("meshes"))
      for (const JsonValue& m : meshes->elements()) read_mesh(m);
    if (auto instances = root.find("instances"))
      for (const JsonValue& i : instances->elements()) read_instance(i);
    add_implicit_instances();
    if (auto lights = root.find("lights"))
      for (const JsonValue& l : lights->elements()) read_light(l);
    if (auto camera = root.find("camera")) read_camera(*camera);
    if (auto environment = root.find("environment")) read_environment(*environment);
    if (auto daylight = root.find("daylight")) {
      if (root.has("environment")) daylight->fail("a scene takes an environment or a daylight sky, not both");
      read_daylight(*daylight);
    }
    validate_scene_description(scene_, file_name_);  // every rule once more, as the C API applies them
    return std::move(scene_);
  }

 private:
  void read_render(const JsonValue& value) {
    const JsonObject o(value, {"width", "height", "spp", "aa", "max_depth", "seed", "background", "ambient", "tonemap"},
                       "render settings");
    RenderParams& r = scene_.render;
    // The documented ranges (check_render_params'), so that a message names the
    // setting and the range that matters, not the range of an int.
    const auto read_int = [](const JsonValue& v, const char* name, int lo, int hi) {
      if (!v.json().is_number()) v.fail(std::string("expected an integer, got ") + v.type_description());
      const double d = v.number();
      if (d != std::floor(d)) v.fail("expected an integer, got " + v.json().dump());
      if (!(d >= lo && d <= hi))
        v.fail(std::string(name) + " = " + v.json().dump() + " is outside [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
      return int(d);
    };
    if (auto v = o.find("width")) r.width = read_int(*v, "width", 1, 65536);
    if (auto v = o.find("height")) r.height = read_int(*v, "height", 1, 65536);
    if (auto v = o.find("spp")) r.samples_per_pixel = read_int(*v, "samples_per_pixel", 1, 65536);
    // The choice's index is the AaMode value.
    if (auto v = o.find("aa")) r.aa_mode = AaMode(v->choice({"uniform", "off", "adaptive", "adaptive_high"}));
    if (auto v = o.find("max_depth")) r.max_depth = read_int(*v, "max_depth", 0, 64);
    if (auto v = o.find("seed")) r.seed = uint32_t(v->integer(0, UINT32_MAX));
    o.get_rgb("background", r.background);
    o.get_rgb("ambient", r.ambient);
    if (std::string problem = check_render_params(r); !problem.empty())
      o.fail_check(problem, {{"samples_per_pixel", "spp"}});
    if (auto tonemap = o.find("tonemap")) read_tonemap(*tonemap);
    if (std::string problem = check_tonemap_settings(scene_.tonemap); !problem.empty())
      o.fail_check(problem, {{"tonemap.op", "tonemap.operator"}});
  }

  void read_tonemap(const JsonValue& value) {
    const JsonObject o(value, {"operator", "key", "white", "log_average", "exposure_ev", "encoding", "gamma", "dither"},
                       "tone-mapping settings");
    TonemapSettings& t = scene_.tonemap;
    if (auto v = o.find("operator")) t.op = TonemapOperator(v->choice({"reinhard", "exposure", "clamp"}));
    if (auto v = o.find("encoding")) t.encoding = TonemapEncoding(v->choice({"srgb", "gamma", "linear"}));
    t.key = o.get_float("key", t.key);
    t.white = o.get_float("white", t.white);
    t.log_average = o.get_float("log_average", t.log_average);
    t.exposure_ev = o.get_float("exposure_ev", t.exposure_ev);
    t.gamma = o.get_float("gamma", t.gamma);
    t.dither = o.get_bool("dither", t.dither);
  }

  void read_texture(const JsonValue& value) {
    const JsonObject o(value, {"name", "file", "encoding", "wrap"}, "a texture");
    const JsonValue file = o.at("file");
    TextureData texture;
    texture.name = file.string();
    if (auto v = o.find("encoding")) texture.encoding = TextureEncoding(v->choice({"srgb", "linear"}));
    if (auto wrap = o.find("wrap")) {
      if (wrap->json().is_array()) {
        const std::vector<JsonValue> axes = wrap->elements();
        if (axes.size() != 2) wrap->fail("expected \"repeat\", \"clamp\" or an array of two of them [u, v]");
        texture.wrap_u = WrapMode(axes[0].choice({"repeat", "clamp"}));
        texture.wrap_v = WrapMode(axes[1].choice({"repeat", "clamp"}));
      } else {
        texture.wrap_u = texture.wrap_v = WrapMode(wrap->choice({"repeat", "clamp"}));
      }
    }
    const int32_t index = int32_t(scene_.textures.size());
    if (auto name = o.find("name")) textures_.add(*name, index);
    else textures_.add(file, index);  // unnamed: materials refer to it by its file
    try {
      texture.image = read_scene_image(resolve_scene_path(folder_, file.string()));
    } catch (const SceneFileError& e) {
      throw SceneFileError(e.kind(), file_name_ + ": " + file.pointer() + ": " + e.what());
    }
    scene_.textures.push_back(std::move(texture));
  }

  void read_environment(const JsonValue& value) {
    const JsonObject o(value, {"file", "scale", "rotation_deg", "up", "samples"}, "an environment");
    const JsonValue file = o.at("file");
    EnvironmentData& env = scene_.environment;
    env.texture.name = file.string();
    env.texture.encoding = TextureEncoding::kLinear;
    env.scale = o.get_float("scale", env.scale);
    env.rotation_degrees = o.get_float("rotation_deg", env.rotation_degrees);
    if (auto up = o.find("up")) {
      up->floats(env.up, 3);
      if (env.up[0] == 0.0f && env.up[1] == 0.0f && env.up[2] == 0.0f) up->fail("up must be non-zero");
    }
    const float samples = o.get_float("samples", float(env.samples));
    if (!(samples >= 1.0f && samples <= 4096.0f && samples == std::floor(samples)))
      o.at("samples").fail("samples must be a whole number in [1, 4096]");
    env.samples = uint32_t(samples);
    if (!(std::isfinite(env.scale) && env.scale >= 0.0f)) o.at("scale").fail("scale must be finite and >= 0");
    if (!std::isfinite(env.rotation_degrees)) o.at("rotation_deg").fail("rotation_deg must be finite");
    try {
      env.texture.image = read_scene_image(resolve_scene_path(folder_, file.string()));
    } catch (const SceneFileError& e) {
      throw SceneFileError(e.kind(), file_name_ + ": " + file.pointer() + ": " + e.what());
    }
    for (float v : env.texture.image.rgba)
      if (!std::isfinite(v) || v < 0.0f) file.fail("the panorama has a negative or non-finite texel");
    scene_.has_environment = true;
  }

  // "daylight": the sun (a parallel light) and the Preetham sky (the environment)
  // for a place and a local time (light/daylight.h).
  void read_daylight(const JsonValue& value) {
    const JsonObject o(value,
                       {"date", "time", "timezone", "latitude", "longitude", "elevation", "pressure", "temperature",
                        "turbidity", "ground_albedo", "up", "north", "sky_size", "samples", "sun", "sky",
                        "sun_angular_radius_deg", "sun_limb_darkening", "sun_samples"},
                       "daylight");
    DaylightParams p;
    SunPositionInput& w = p.when;
    const JsonValue date = o.at("date");
    char tail = 0;
    if (std::sscanf(date.string().c_str(), "%d-%d-%d%c", &w.year, &w.month, &w.day, &tail) != 3)
      date.fail("expected a date \"YYYY-MM-DD\", got \"" + date.string() + "\"");
    const JsonValue time = o.at("time");
    double second = 0.0;
    const int fields = std::sscanf(time.string().c_str(), "%d:%d:%lf%c", &w.hour, &w.minute, &second, &tail);
    if (fields != 2 && fields != 3) time.fail("expected a local time \"HH:MM\" or \"HH:MM:SS\", got \"" + time.string() + "\"");
    w.second = second;
    w.timezone_hours = o.at("timezone").number();
    w.latitude = o.at("latitude").number();
    w.longitude = o.at("longitude").number();
    if (auto v = o.find("elevation")) w.elevation_m = v->number();
    if (auto v = o.find("pressure")) w.pressure_mbar = v->number();
    if (auto v = o.find("temperature")) w.temperature_c = v->number();
    if (auto v = o.find("turbidity")) p.turbidity = v->number();
    if (auto v = o.find("ground_albedo")) p.ground_albedo = v->number();
    if (auto v = o.find("up")) v->floats(p.up, 3);
    if (auto v = o.find("north")) v->floats(p.north, 3);
    if (auto v = o.find("sky_size")) {
      const std::vector<JsonValue> wh = v->elements();
      if (wh.size() != 2) v->fail("expected [width, height]");
      p.sky_width = int(wh[0].integer(8, 8192));
      p.sky_height = int(wh[1].integer(4, 4096));
    }
    if (auto v = o.find("samples")) p.sky_samples = uint32_t(v->integer(1, 4096));
    if (auto v = o.find("sun_angular_radius_deg")) p.sun_angular_radius_degrees = v->number();
    if (auto v = o.find("sun_limb_darkening")) p.sun_limb_darkening = v->number();
    if (std::string problem = check_daylight(p); !problem.empty())
      o.fail_check(problem, {{"sun_angular_radius_degrees", "sun_angular_radius_deg"}});
    Daylight d = make_daylight(p);
    if (auto v = o.find("sun_samples")) d.sun.samples = uint32_t(v->integer(1, 4096));
    if (o.get_bool("sun", true)) scene_.lights.push_back(d.sun);
    if (o.get_bool("sky", true) && d.sky) {
      EnvironmentData& env = scene_.environment;
      env.texture.name = "daylight sky";
      env.texture.encoding = TextureEncoding::kLinear;
      env.samples = p.sky_samples;
      env.sky = d.sky;
      scene_.has_environment = true;
    }
    scene_.notes.push_back(file_name_ + ": " + value.pointer() + ": sun at zenith " + std::to_string(d.position.zenith) +
                           " deg, azimuth " + std::to_string(d.position.azimuth) + " deg, " +
                           std::to_string(int(d.sun_normal_lux + 0.5)) + " lux normal to the beam, sky " +
                           std::to_string(int(d.sky_horizontal_lux + 0.5)) + " lux on the horizontal");
  }

  void read_material(const JsonValue& value) {
    const JsonObject o(value,
                       {"name", "type", "diffuse", "specular", "exponent", "ior", "transmission", "opacity", "emission",
                        "diffuse_texture", "texture_alpha_is_opacity", "uv_scale", "uv_offset", "brdf"},
                       "a material");
    const JsonValue name = o.at("name");
    MaterialParams m;
    if (auto type = o.find("type"))
      m.type = MaterialType(type->choice({"phong", "mirror", "dielectric", "tabulated"}));
    if (m.type == MaterialType::kTabulated) {
      for (const char* key : {"specular", "diffuse_texture", "texture_alpha_is_opacity", "uv_scale", "uv_offset"})
        o.forbid(key, "does not apply to tabulated materials (the table is the BRDF)");
      m.brdf = read_brdf(o.at("brdf"));
    } else {
      o.forbid("brdf", "applies to tabulated materials only");
    }
    if (m.type != MaterialType::kPhong) {
      o.forbid("diffuse", "applies to phong materials only");
      o.forbid("exponent", "applies to phong materials only");
    }
    if (m.type == MaterialType::kDielectric) o.forbid("specular", "applies to phong and mirror materials only");
    if (m.type != MaterialType::kDielectric) {
      o.forbid("ior", "applies to dielectric materials only");
      o.forbid("transmission", "applies to dielectric materials only");
    }
    if (m.type == MaterialType::kMirror) m.specular[0] = m.specular[1] = m.specular[2] = 0.9f;  // a black mirror is no default
    o.get_rgb("diffuse", m.diffuse);
    o.get_rgb("specular", m.specular);
    m.exponent = o.get_float("exponent", m.exponent);
    m.ior = o.get_float("ior", m.ior);
    o.get_rgb("transmission", m.transmission);
    m.opacity = o.get_float("opacity", m.opacity);
    o.get_rgb("emission", m.emission);
    if (auto texture = o.find("diffuse_texture")) m.diffuse_texture = textures_.resolve(*texture);
    m.texture_alpha_is_opacity = o.get_bool("texture_alpha_is_opacity", false);
    if (m.texture_alpha_is_opacity && m.diffuse_texture < 0)
      o.at("texture_alpha_is_opacity").fail("texture_alpha_is_opacity needs a diffuse_texture");
    read_pair(o, "uv_scale", m.uv_scale);
    read_pair(o, "uv_offset", m.uv_offset);
    if (std::string problem = check_material(m, int64_t(scene_.textures.size())); !problem.empty()) o.fail_check(problem);
    materials_.add(name, int32_t(scene_.materials.size()));
    scene_.material_names.push_back(name.string());
    scene_.materials.push_back(m);
  }

  // "brdf": a table file (coray's formats or a Mitsuba .pbsdf), or {"merl_fit": CSV,
  // "name": fit}; each table is read once per scene file.
  std::shared_ptr<const BrdfTable> read_brdf(const JsonValue& value) {
    std::string key, path, fit;
    if (value.json().is_string()) {
      path = resolve_scene_path(folder_, value.string());
      key = path;
    } else {
      const JsonObject b(value, {"merl_fit", "name"}, "a BRDF");
      path = resolve_scene_path(folder_, b.at("merl_fit").string());
      fit = b.at("name").string();
      key = path + "#" + fit;
    }
    if (auto found = brdfs_.find(key); found != brdfs_.end()) return found->second;
    std::shared_ptr<const BrdfTable> table;
    try {
      table = fit.empty() ? read_brdf_material_file(path) : merl_fit_table(path, fit);
    } catch (const SceneFileError& e) {
      throw SceneFileError(e.kind(), file_name_ + ": " + value.pointer() + ": " + e.what());
    }
    brdfs_.emplace(key, table);
    return table;
  }

  static void read_pair(const JsonObject& o, const char* key, float out[2]) {
    if (auto v = o.find(key)) {
      if (v->json().is_number()) out[0] = out[1] = v->to_float();
      else v->floats(out, 2);
    }
  }

  // The choice's index is the BuildQuality value.
  static BuildQuality read_build_quality(const JsonValue& value) {
    return BuildQuality(value.choice({"low", "medium", "high"}));
  }

  void read_mesh(const JsonValue& value) {
    const JsonObject o(value,
                       {"name", "material", "optional", "file", "inline", "sphere", "box", "quad", "transform",
                        "build_quality"},
                       "a mesh");
    MeshSlot slot{value};
    MeshData mesh;
    const JsonValue name = o.at("name");
    mesh.name = name.string();
    if (auto material = o.find("material")) mesh.material = materials_.resolve(*material);
    mesh.build_quality = scene_.build_quality;
    if (auto quality = o.find("build_quality")) mesh.build_quality = read_build_quality(*quality);
    if (auto transform = o.find("transform")) {
      read_json_transform(*transform, slot.world_from_object);
      slot.has_transform = true;
    }
    if (read_json_mesh_geometry(o, folder_, mesh, scene_.notes)) {
      slot.mesh = int32_t(scene_.meshes.size());
      scene_.meshes.push_back(std::move(mesh));
      slot_of_mesh_.push_back(mesh_slots_.size());
    }
    meshes_.add(name, slot.mesh);  // -1 when skipped (optional and missing): its instances are skipped too
    mesh_slots_.push_back(slot);
  }

  void read_instance(const JsonValue& value) {
    const JsonObject o(value, {"name", "mesh", "transform", "material"}, "an instance");
    const int32_t mesh = meshes_.resolve(o.at("mesh"));
    InstanceData instance;
    if (auto transform = o.find("transform")) read_json_transform(*transform, instance.world_from_object);
    if (auto material = o.find("material")) instance.material = materials_.resolve(*material);
    if (mesh < 0) {
      scene_.notes.push_back(file_name_ + ": " + value.pointer() + ": instance of the skipped mesh \"" +
                             o.at("mesh").string() + "\" skipped");
      return;
    }
    instance.mesh = uint32_t(mesh);
    mesh_slots_[slot_of_mesh_[std::size_t(mesh)]].instanced = true;
    scene_.instances.push_back(instance);
  }

  // A mesh that no instance names is placed once, by its own "transform" (identity
  // when absent); a mesh that instances name is placed only by them.
  void add_implicit_instances() {
    for (const MeshSlot& slot : mesh_slots_) {
      if (slot.mesh < 0) continue;
      if (slot.instanced) {
        if (slot.has_transform)
          JsonValue(slot.value.json()["transform"], file_name_, json_pointer_child(slot.value.pointer(), "transform"))
              .fail("this mesh is placed by instances, which would ignore its own transform (move it to the instances)");
        continue;
      }
      InstanceData instance;
      instance.mesh = uint32_t(slot.mesh);
      std::copy(slot.world_from_object, slot.world_from_object + 12, instance.world_from_object);
      scene_.instances.push_back(instance);
    }
  }

  void read_light(const JsonValue& value) {
    const JsonObject o(value,
                       {"name", "type", "position", "direction", "look_at", "color", "intensity", "inner_angle_deg",
                        "outer_angle_deg", "exponent", "edge_u", "edge_v", "radius", "samples", "ies", "up",
                        "angular_radius_deg", "limb_darkening"},
                       "a light");
    const LightType type = LightType(o.at("type").choice(
        {"omni", "spot", "parallel", "directed", "linear", "disk", "rectangle", "goniometric"}));
    LightParams light = default_light(type);
    const char* type_name = light_type_name(type);
    const bool goniometric = type == LightType::kGoniometric;
    const std::string not_for = std::string("does not apply to ") + type_name + " lights";
    if (type != LightType::kSpot) {
      o.forbid("inner_angle_deg", not_for);
      o.forbid("outer_angle_deg", not_for);
    }
    if (type != LightType::kDirected) o.forbid("exponent", not_for);
    if (type != LightType::kLinear && type != LightType::kRectangle && !goniometric) o.forbid("edge_u", not_for);
    if (type != LightType::kRectangle) o.forbid("edge_v", not_for);
    if (type != LightType::kDisk) o.forbid("radius", not_for);
    if (!light_is_area(type) && type != LightType::kParallel) o.forbid("samples", not_for);
    if (type != LightType::kParallel) {
      o.forbid("angular_radius_deg", not_for);
      o.forbid("limb_darkening", not_for);
    }
    if (!goniometric) {
      o.forbid("ies", not_for);
      o.forbid("up", not_for);
    }
    if (type == LightType::kOmni || type == LightType::kLinear || type == LightType::kRectangle) {
      o.forbid("direction", not_for);
      o.forbid("look_at", not_for);
    }
    if (type == LightType::kParallel) {
      o.forbid("position", std::string(not_for) + " (they are infinitely far away; give a direction)");
      o.forbid("look_at", std::string(not_for) + " (they are infinitely far away; give a direction)");
      o.at("direction").floats(light.direction, 3);
    } else {
      o.at("position").floats(light.position, 3);
    }
    if (type == LightType::kSpot || type == LightType::kDirected || type == LightType::kDisk || goniometric) {
      // A goniometric luminaire points its nadir straight down (-y) unless aimed.
      if (o.has("direction") && o.has("look_at"))
        o.fail(std::string("a ") + type_name + " light takes one of direction and look_at, not both");
      if (!goniometric && !o.has("direction") && !o.has("look_at"))
        o.fail(std::string("a ") + type_name + " light needs exactly one of direction and look_at");
      if (auto direction = o.find("direction")) direction->floats(light.direction, 3);
      if (auto look_at = o.find("look_at")) {
        float target[3];
        look_at->floats(target, 3);
        for (int i = 0; i < 3; ++i) light.direction[i] = float(double(target[i]) - double(light.position[i]));
        if (light.direction[0] == 0.0f && light.direction[1] == 0.0f && light.direction[2] == 0.0f)
          look_at->fail("look_at equals position: the light has no direction");
      }
    }
    o.get_rgb("color", light.color);
    // A goniometric light's intensity multiplies its file's candela (1: as measured).
    if (goniometric) light.intensity = o.get_float("intensity", light.intensity);
    else light.intensity = o.at("intensity").to_float();
    // Defaults in degrees: a 30 degree cone with full intensity inside 24 degrees.
    const float outer_deg = o.get_float("outer_angle_deg", 30.0f);
    light.outer_angle = json_degrees_to_radians(outer_deg);
    light.inner_angle = json_degrees_to_radians(o.get_float("inner_angle_deg", std::fmin(24.0f, outer_deg)));
    light.exponent = o.get_float("exponent", light.exponent);
    if (auto u = o.find("edge_u")) u->floats(light.edge_u, 3);
    else if (type == LightType::kLinear || type == LightType::kRectangle)
      o.fail(std::string("a ") + type_name + " light needs edge_u");
    if (auto v = o.find("edge_v")) v->floats(light.edge_v, 3);
    else if (type == LightType::kRectangle) o.fail("a rectangle light needs edge_v");
    if (auto up = o.find("up")) up->floats(light.up, 3);
    light.radius = o.get_float("radius", light.radius);
    // A parallel light's disk (the sun: 0.2666 degrees); 0, the default, a point.
    light.angular_radius = json_degrees_to_radians(o.get_float("angular_radius_deg", 0.0f));
    light.limb_darkening = o.get_float("limb_darkening", light.limb_darkening);
    const float samples = o.get_float("samples", float(light.samples));
    if (!(samples >= 1.0f && samples <= 4096.0f && samples == std::floor(samples)))
      o.at("samples").fail("samples must be a whole number in [1, 4096]");
    light.samples = uint32_t(samples);
    if (goniometric) {
      const JsonValue file = o.at("ies");
      try {
        light.photometry = ies_photometry(read_ies_file(resolve_scene_path(folder_, file.string())));
      } catch (const SceneFileError& e) {
        throw SceneFileError(e.kind(), file_name_ + ": " + file.pointer() + ": " + e.what());
      }
    }
    if (std::string problem = check_light(light); !problem.empty())
      o.fail_check(problem, {{"inner_angle", "inner_angle_deg"},
                             {"outer_angle", "outer_angle_deg"},
                             {"angular_radius", "angular_radius_deg"}});
    scene_.lights.push_back(light);
  }

  void read_camera(const JsonValue& value) {
    const JsonObject o(value, {"type", "position", "look_at", "up", "fov", "aperture_radius", "focus_distance"},
                       "a camera");
    CameraParams& c = scene_.camera;
    if (auto type = o.find("type")) c.type = CameraType(type->choice({"pinhole", "thin_lens"}));
    if (c.type == CameraType::kPinhole) {
      o.forbid("aperture_radius", "applies to thin_lens cameras only");
      o.forbid("focus_distance", "applies to thin_lens cameras only");
    }
    o.at("position").floats(c.position, 3);
    o.at("look_at").floats(c.look_at, 3);
    o.get_rgb("up", c.up, /*scalar_ok=*/false);
    c.vertical_fov_degrees = o.get_float("fov", c.vertical_fov_degrees);
    c.aperture_radius = o.get_float("aperture_radius", c.aperture_radius);
    c.focus_distance = o.get_float("focus_distance", c.focus_distance);
    if (std::string problem = check_camera(c); !problem.empty())
      o.fail_check(problem, {{"vertical_fov_degrees", "fov"}});
    scene_.has_camera = true;
  }

  // One entry of "meshes", loaded or skipped, and how it is placed.
  struct MeshSlot {
    JsonValue value;
    int32_t mesh = -1;  // index into scene_.meshes, -1: skipped
    bool has_transform = false, instanced = false;
    float world_from_object[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  };

  const std::string& file_name_;
  const std::string& folder_;
  std::map<std::string, std::shared_ptr<const BrdfTable>> brdfs_;
  SceneDescription scene_;
  NameTable textures_{"texture"}, materials_{"material"}, meshes_{"mesh"};
  std::vector<MeshSlot> mesh_slots_;
  std::vector<std::size_t> slot_of_mesh_;  // per loaded mesh, its entry in mesh_slots_
};

}  // namespace

SceneDescription parse_scene_json(const std::string& text, const std::string& file_name, const std::string& folder) {
  const nlohmann::json document = parse_json_text(text, file_name);
  return SceneJsonReader(file_name, folder).read(document);
}

SceneDescription load_scene_json(const std::string& path) {
  const std::vector<uint8_t> bytes = read_file_bytes(path, "scene file");
  return parse_scene_json(std::string(bytes.begin(), bytes.end()), path, folder_of(path));
}

}  // namespace coray
