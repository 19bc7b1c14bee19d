#include "io/scene.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "errors.h"
#include "io/input_file.h"
#include "shading/hair_params.h"

namespace hairvk {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

std::string formatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// One JSON value and where it is: file and path ("lights[1].irradiance").
struct Field {
  const json& value;
  std::string path;
  const std::string& file;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file + ": " + (path.empty() ? "" : path + ": ") + what);
  }

  std::string got() const {
    if (value.is_number()) return "got " + formatNumber(value.get<double>());
    if (value.is_string()) return "got \"" + value.get<std::string>() + "\"";
    if (value.is_null()) return "got null";
    return std::string(value.is_object() || value.is_array() ? "got an " : "got a ") + value.type_name();
  }

  Field element(size_t i) const { return Field{value[i], path + "[" + std::to_string(i) + "]", file}; }

  double number() const {
    if (!value.is_number()) fail("expected a number, " + got());
    return value.get<double>();
  }

  // A number in a range given as text ("(0, 180)") with its test.
  template <class Test>
  double numberIn(const std::string& range, Test inRange) const {
    if (!value.is_number() || !inRange(value.get<double>()) || !std::isfinite(value.get<double>()))
      fail("expected a number in " + range + ", " + got());
    return value.get<double>();
  }
  double positive() const { return numberIn("(0, inf)", [](double x) { return x > 0; }); }
  double nonNegative() const { return numberIn("[0, inf)", [](double x) { return x >= 0; }); }

  uint32_t integer(uint64_t lo, uint64_t hi) const {
    if (value.is_number_unsigned()) {
      uint64_t x = value.get<uint64_t>();
      if (x >= lo && x <= hi) return uint32_t(x);
    }
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], " + got());
  }

  std::string string() const {
    if (!value.is_string()) fail("expected a string, " + got());
    return value.get<std::string>();
  }

  bool boolean() const {
    if (!value.is_boolean()) fail("expected true or false, " + got());
    return value.get<bool>();
  }

  glm::dvec3 vec3() const {
    if (!value.is_array() || value.size() != 3) fail("expected an array of 3 numbers, " + got());
    return glm::dvec3(element(0).number(), element(1).number(), element(2).number());
  }

  // RGB with every component >= 0 and finite.
  glm::dvec3 color() const {
    if (!value.is_array() || value.size() != 3) fail("expected an array of 3 numbers >= 0 (RGB), " + got());
    return glm::dvec3(element(0).nonNegative(), element(1).nonNegative(), element(2).nonNegative());
  }

  glm::dvec3 direction() const {
    glm::dvec3 d = vec3();
    double len = glm::length(d);
    if (!(len > 0) || !std::isfinite(len)) fail("expected a non-zero direction, got [0, 0, 0]");
    return d / len;
  }
};

// A JSON object whose fields are taken one by one; finish() rejects the rest.
class ObjectReader {
 public:
  explicit ObjectReader(const Field& field) : field_(field) {
    if (!field.value.is_object()) field.fail("expected an object, " + field.got());
  }

  bool has(const std::string& key) const { return field_.value.contains(key); }

  // The field, which must be present.
  Field required(const std::string& key) {
    if (!has(key)) field_.fail("missing field \"" + key + "\"");
    return take(key);
  }

  Field take(const std::string& key) {
    taken_.insert(key);
    return Field{field_.value.at(key), childPath(key), field_.file};
  }

  template <class Read>
  void optional(const std::string& key, Read read) {
    if (has(key)) read(take(key));
  }

  void finish() const {
    for (auto it = field_.value.begin(); it != field_.value.end(); ++it)
      if (!taken_.count(it.key())) throw InputError(field_.file + ": " + childPath(it.key()) + ": unknown field");
  }

  const Field& field() const { return field_; }

 private:
  std::string childPath(const std::string& key) const { return field_.path.empty() ? key : field_.path + "." + key; }

  Field field_;
  std::set<std::string> taken_;
};

std::string choice(const Field& f, const std::vector<std::string>& choices) {
  std::string value = f.value.is_string() ? f.value.get<std::string>() : "";
  for (const std::string& c : choices)
    if (f.value.is_string() && value == c) return value;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  f.fail("expected one of " + list + ", " + f.got());
}

CameraDesc readCamera(const Field& f) {
  CameraDesc c;
  ObjectReader r(f);
  {
    ObjectReader look(r.required("look_at"));
    c.eye = look.required("eye").vec3();
    c.target = look.required("target").vec3();
    Field up = look.required("up");
    c.up = up.direction();
    if (!(glm::length(c.target - c.eye) > 0)) look.field().fail("expected target != eye");
    if (!(glm::length(glm::cross(glm::normalize(c.target - c.eye), c.up)) > 1e-6))
      up.fail("expected a direction not parallel to target - eye");
    look.finish();
  }
  r.optional("vfov_deg", [&](const Field& v) { c.vfovDeg = v.numberIn("(0, 180)", [](double x) { return x > 0 && x < 180; }); });
  r.optional("resolution", [&](const Field& v) {
    if (!v.value.is_array() || v.value.size() != 2) v.fail("expected [width, height], " + v.got());
    c.width = v.element(0).integer(1, 16384);
    c.height = v.element(1).integer(1, 16384);
  });
  r.finish();
  return c;
}

PixelFilterKind pixelFilterNamed(const Field& f) {
  const std::string name = choice(f, {"box", "gaussian", "blackman-harris"});
  return name == "box" ? PixelFilterKind::Box : name == "gaussian" ? PixelFilterKind::Gaussian
                                                                   : PixelFilterKind::BlackmanHarris;
}

// The film's sampling lands in the camera's PixelSampling (scene.h says why).
FilmDesc readFilm(const Field& f, PixelSampling& sampling) {
  FilmDesc film;
  ObjectReader r(f);
  r.optional("output", [&](const Field& v) {
    film.output = v.string();
    std::string ext = fs::path(film.output).extension().string();
    if (ext != ".exr" && ext != ".png") v.fail("expected a file name ending in .exr or .png, " + v.got());
  });
  r.optional("spp", [&](const Field& v) { film.spp = v.integer(1, 1u << 24); });
  r.optional("seed", [&](const Field& v) { film.seed = v.integer(0, 0xFFFFFFFFu); });
  r.optional("sampler", [&](const Field& v) {
    sampling.sampler = choice(v, {"sobol", "independent"}) == "sobol" ? SamplerKind::Sobol : SamplerKind::Independent;
  });
  r.optional("filter", [&](const Field& v) {
    // A name alone takes its default width: 1 pixel for the box, 1.5 for the others.
    if (v.value.is_string()) {
      sampling.filter = pixelFilterNamed(v);
      sampling.filterWidth = sampling.filter == PixelFilterKind::Box ? 1.0 : 1.5;
      return;
    }
    ObjectReader filter(v);
    sampling.filter = pixelFilterNamed(filter.required("type"));
    sampling.filterWidth = sampling.filter == PixelFilterKind::Box ? 1.0 : 1.5;
    filter.optional("width", [&](const Field& w) {
      sampling.filterWidth = w.numberIn("(0, 16] pixels", [](double x) { return x > 0 && x <= 16; });
    });
    filter.finish();
  });
  r.finish();
  return film;
}

IntegratorDesc readIntegrator(const Field& f) {
  IntegratorDesc d;
  ObjectReader r(f);
  r.optional("max_depth", [&](const Field& v) { d.maxDepth = v.integer(0, 1024); });
  r.optional("rr_start", [&](const Field& v) { d.rouletteStartDepth = v.integer(0, 1024); });
  r.optional("clamp", [&](const Field& v) { d.clamp = v.nonNegative(); });
  r.optional("cubic_max_depth", [&](const Field& v) { d.curveFlattening.maxDepth = v.integer(0, 8); });
  r.optional("cubic_tolerance", [&](const Field& v) { d.curveFlattening.tolerance = float(v.positive()); });
  r.optional("hair_lobes", [&](const Field& v) { d.hairExplicitLobes = v.integer(1, 4); });
  r.optional("light_sampling", [&](const Field& v) {
    const std::string strategy = choice(v, {"mis", "light", "bsdf"});
    d.lightStrategy = strategy == "mis"     ? LightStrategy::Mis
                      : strategy == "light" ? LightStrategy::LightOnly
                                            : LightStrategy::BsdfOnly;
  });
  r.optional("light_selection", [&](const Field& v) {
    d.lightSelection = choice(v, {"uniform", "power"}) == "uniform" ? LightSelection::Uniform : LightSelection::Power;
  });
  r.finish();
  return d;
}

std::string resolveFile(const Field& f, const fs::path& sceneDir) {
  const std::string name = f.string();
  // A JSON string may hold "\u0000"; the system would read the name up to it.
  if (name.find('\0') != std::string::npos) f.fail("the file name contains a NUL byte");
  fs::path p(name);
  if (p.is_relative()) p = sceneDir / p;
  if (const std::string problem = regularFileProblem(p.string()); !problem.empty()) f.fail(problem + ": " + p.string());
  return p.string();
}

LightDesc readLight(const Field& f, const fs::path& sceneDir) {
  LightDesc l;
  ObjectReader r(f);
  std::string type = choice(r.required("type"), {"directional", "sphere", "environment"});
  if (type == "directional") {
    l.type = LightType::Directional;
    l.direction = r.required("direction").direction();
    l.irradiance = r.required("irradiance").color();
    r.optional("angular_diameter_deg", [&](const Field& v) {
      l.angularDiameterDeg = v.numberIn("[0, 180)", [](double x) { return x >= 0 && x < 180; });
    });
  } else if (type == "sphere") {
    l.type = LightType::Sphere;
    l.center = r.required("center").vec3();
    l.radius = r.required("radius").positive();
    l.radiance = r.required("radiance").color();
  } else {
    l.type = LightType::Environment;
    if (r.has("radiance") == r.has("map")) f.fail("expected exactly one of \"radiance\", \"map\"");
    if (r.has("radiance")) {
      l.radiance = r.take("radiance").color();
    } else {
      Field map = r.take("map");
      l.mapFile = resolveFile(map, sceneDir);
      if (fs::path(l.mapFile).extension() != ".exr") map.fail("expected an .exr file, " + map.got());
      r.optional("scale", [&](const Field& v) {
        l.radiance = v.value.is_number() ? glm::dvec3(v.nonNegative()) : v.color();
      });
    }
  }
  r.finish();
  return l;
}

// Blender's Principled Hair BSDF under its input names in snake_case; every
// input may be given whatever the parametrization, as Blender keeps them all.
void readPrincipledHair(ObjectReader& r, MaterialDesc& m) {
  PrincipledHair p;
  r.optional("parametrization", [&](const Field& v) {
    const std::string name = choice(v, {"melanin", "absorption", "color"});
    p.parametrization = name == "melanin"      ? HairParametrization::Melanin
                        : name == "absorption" ? HairParametrization::Absorption
                                               : HairParametrization::Color;
  });
  auto number = [&](const char* key, double& to) { r.optional(key, [&](const Field& v) { to = v.number(); }); };
  auto triple = [&](const char* key, glm::dvec3& to) { r.optional(key, [&](const Field& v) { to = v.vec3(); }); };
  triple("color", p.color);
  number("melanin", p.melanin);
  number("melanin_redness", p.melaninRedness);
  triple("tint", p.tint);
  triple("absorption_coefficient", p.absorptionCoefficient);
  number("roughness", p.roughness);
  number("radial_roughness", p.radialRoughness);
  number("coat", p.coat);
  number("ior", p.ior);
  number("offset_deg", p.offsetDeg);
  number("random_color", p.randomColor);
  number("random_roughness", p.randomRoughness);
  r.optional("random", [&](const Field& v) { p.random = v.number(); });
  checkPrincipledHair(p, r.field().file + ": " + r.field().path);
  r.finish();
  const ChiangHair c = chiangFromPrincipled(p, 0.5);
  m.eta = c.eta;
  m.betaM = c.betaM;
  m.betaN = c.betaN;
  m.alphaDeg = c.alphaDeg;
  m.sigmaA = c.sigmaA;
  m.principled = p;
}

MaterialDesc readMaterial(const Field& f, const std::string& name) {
  MaterialDesc m;
  m.name = name;
  ObjectReader r(f);
  std::string type = choice(r.required("type"), {"hair", "principled_hair", "diffuse"});
  if (type == "principled_hair") {
    m.type = MaterialType::Hair;
    readPrincipledHair(r, m);
    return m;
  }
  if (type == "diffuse") {
    m.type = MaterialType::Diffuse;
    r.optional("reflectance", [&](const Field& v) {
      m.reflectance = v.color();
      for (int i = 0; i < 3; ++i)
        if (m.reflectance[i] > 1) v.element(i).fail("expected a number in [0, 1], " + v.element(i).got());
    });
    r.finish();
    return m;
  }
  m.type = MaterialType::Hair;
  HairParamInput params;
  r.optional("eta", [&](const Field& v) { params.eta = v.number(); });
  r.optional("beta_m", [&](const Field& v) { params.betaM = v.number(); });
  r.optional("beta_n", [&](const Field& v) { params.betaN = v.number(); });
  r.optional("alpha_deg", [&](const Field& v) { params.alphaDeg = v.number(); });
  const std::string where = f.file + ": " + f.path;
  checkHairParams(params, where);
  m.eta = params.eta;
  m.betaM = params.betaM;
  m.betaN = params.betaN;
  m.alphaDeg = params.alphaDeg;

  int sources = int(r.has("sigma_a")) + int(r.has("melanin")) + int(r.has("color"));
  if (sources != 1) f.fail("expected exactly one of \"sigma_a\", \"melanin\", \"color\"");
  if (r.has("sigma_a")) {
    Field v = r.take("sigma_a");
    m.sigmaA = sigmaAFromSource(AbsorptionSource::SigmaA, v.vec3(), m.betaN, where + ".sigma_a");
  } else if (r.has("melanin")) {
    ObjectReader melanin(r.take("melanin"));
    glm::dvec3 values(0);
    melanin.optional("eumelanin", [&](const Field& v) { values.x = v.number(); });
    melanin.optional("pheomelanin", [&](const Field& v) { values.y = v.number(); });
    melanin.finish();
    m.sigmaA = sigmaAFromSource(AbsorptionSource::Melanin, values, m.betaN, where + ".melanin");
  } else {
    Field v = r.take("color");
    m.sigmaA = sigmaAFromSource(AbsorptionSource::Color, v.vec3(), m.betaN, where + ".color");
  }
  r.optional("use_strand_color", [&](const Field& v) { m.useStrandColor = v.boolean(); });
  r.finish();
  return m;
}

// translate, scale (a number or 3), rotate {axis, angle_deg}, applied as
// translate * rotate * scale; or matrix: 16 numbers, row-major.
glm::dmat4 readTransform(const Field& f) {
  ObjectReader r(f);
  glm::dmat4 m(1);
  if (r.has("matrix")) {
    Field v = r.take("matrix");
    if (!v.value.is_array() || v.value.size() != 16) v.fail("expected an array of 16 numbers (row-major), " + v.got());
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col) m[col][row] = v.element(size_t(row * 4 + col)).number();
    for (const char* other : {"translate", "scale", "rotate"})
      if (r.has(other)) r.take(other).fail("expected either \"matrix\" or translate/rotate/scale, not both");
  } else {
    glm::dvec3 translate(0), scale(1);
    glm::dmat4 rotate(1);
    r.optional("translate", [&](const Field& v) { translate = v.vec3(); });
    r.optional("scale", [&](const Field& v) {
      if (v.value.is_number()) {
        scale = glm::dvec3(v.positive());
      } else {
        if (!v.value.is_array() || v.value.size() != 3) v.fail("expected a number > 0 or an array of 3, " + v.got());
        scale = glm::dvec3(v.element(0).positive(), v.element(1).positive(), v.element(2).positive());
      }
    });
    r.optional("rotate", [&](const Field& v) {
      ObjectReader rot(v);
      glm::dvec3 axis = rot.required("axis").direction();
      double angle = glm::radians(rot.required("angle_deg").number());
      rot.finish();
      double c = std::cos(angle), s = std::sin(angle);
      glm::dmat3 k(0, axis.z, -axis.y, -axis.z, 0, axis.x, axis.y, -axis.x, 0);  // cross-product matrix
      rotate = glm::dmat4(glm::dmat3(1) + s * k + (1 - c) * (k * k));  // Rodrigues
    });
    m = glm::dmat4(1);
    m[3] = glm::dvec4(translate, 1);
    m = m * rotate * glm::dmat4(glm::dmat3(scale.x, 0, 0, 0, scale.y, 0, 0, 0, scale.z));
  }
  r.finish();
  double det = glm::determinant(glm::dmat3(m));
  if (!(std::abs(det) > 0) || !std::isfinite(det)) f.fail("expected an invertible transform");
  return m;
}

// The groom generator's fields (docs/grooms.md "The groom generator").
void readGroom(ObjectReader& r, ObjectDesc& o, const fs::path& sceneDir) {
  GroomParams& g = o.groom;
  auto vec3f = [](const Field& v) { return glm::vec3(v.vec3()); };
  auto unit = [](const Field& v) { return glm::vec3(v.direction()); };
  auto fraction = [](const Field& v) { return float(v.numberIn("[0, 1]", [](double x) { return x >= 0 && x <= 1; })); };
  ObjectReader scalp(r.required("scalp"));
  if (scalp.has("mesh") == scalp.has("ellipsoid")) scalp.field().fail("expected exactly one of \"mesh\", \"ellipsoid\"");
  scalp.optional("mesh", [&](const Field& v) { o.scalpMeshFile = resolveFile(v, sceneDir); });
  scalp.optional("center", [&](const Field& v) {
    if (!scalp.has("mesh")) v.fail("expected \"center\" only with \"mesh\" (an ellipsoid's is its own)");
    g.mesh.centre = v.vec3();
  });
  scalp.optional("ellipsoid", [&](const Field& v) {
    ObjectReader e(v);
    e.optional("center", [&](const Field& c) { g.ellipsoidCenter = vec3f(c); });
    const Field radii = e.required("radii");
    if (!radii.value.is_array() || radii.value.size() != 3) radii.fail("expected an array of 3 numbers > 0, " + radii.got());
    g.ellipsoidRadii = glm::vec3(radii.element(0).positive(), radii.element(1).positive(), radii.element(2).positive());
    e.finish();
  });
  scalp.finish();
  r.optional("region", [&](const Field& v) {
    ObjectReader b(v);
    b.optional("min", [&](const Field& x) { g.regionMin = vec3f(x); });
    b.optional("max", [&](const Field& x) { g.regionMax = vec3f(x); });
    if (glm::any(glm::greaterThan(g.regionMin, g.regionMax))) v.fail("expected min <= max in every axis");
    b.finish();
  });
  r.optional("strands", [&](const Field& v) { g.strandCount = v.integer(1, 10'000'000); });
  r.optional("points_per_strand", [&](const Field& v) { g.pointsPerStrand = v.integer(2, 1000); });
  r.optional("length", [&](const Field& v) { g.length = float(v.positive()); });
  r.optional("length_variation", [&](const Field& v) {
    g.lengthVariation = float(v.numberIn("[0, 0.99]", [](double x) { return x >= 0 && x <= 0.99; }));
  });
  r.optional("root_radius", [&](const Field& v) { g.rootRadius = float(v.nonNegative()); });
  r.optional("tip_radius", [&](const Field& v) { g.tipRadius = float(v.nonNegative()); });
  if (!(g.rootRadius > 0 || g.tipRadius > 0)) r.field().fail("expected root_radius or tip_radius > 0");
  r.optional("gravity", [&](const Field& v) { g.gravity = float(v.nonNegative()); });
  r.optional("gravity_direction", [&](const Field& v) { g.gravityDirection = unit(v); });
  r.optional("stiffness", [&](const Field& v) { g.stiffness = fraction(v); });
  r.optional("lift", [&](const Field& v) { g.lift = float(v.nonNegative()); });
  r.optional("parting", [&](const Field& v) {
    ObjectReader part(v);
    g.hasParting = true;
    g.partingNormal = unit(part.required("normal"));
    part.optional("offset", [&](const Field& x) { g.partingOffset = float(x.number()); });
    part.optional("width", [&](const Field& x) { g.partingWidth = float(x.nonNegative()); });
    part.finish();
  });
  r.optional("clumps", [&](const Field& v) {
    ObjectReader c(v);
    g.clumpCount = c.required("count").integer(0, 4096);
    g.clumpRadius = float(c.required("radius").nonNegative());
    g.clumpStrength = fraction(c.required("strength"));
    c.finish();
  });
  r.optional("curl", [&](const Field& v) {
    ObjectReader c(v);
    g.curlRadius = float(c.required("radius").nonNegative());
    g.curlFrequency = float(c.required("frequency").nonNegative());
    c.finish();
  });
  r.optional("wave", [&](const Field& v) {
    ObjectReader w(v);
    g.waveAmplitude = float(w.required("amplitude").nonNegative());
    g.waveFrequency = float(w.required("frequency").nonNegative());
    w.finish();
  });
  r.optional("frizz", [&](const Field& v) { g.frizz = float(v.nonNegative()); });
  r.optional("tie", [&](const Field& v) {
    ObjectReader t(v);
    g.tiePoint = vec3f(t.required("point"));
    t.optional("radius", [&](const Field& x) { g.tieRadius = float(x.nonNegative()); });
    t.finish();
  });
  r.optional("seed", [&](const Field& v) { g.seed = v.integer(0, 0xFFFFFFFFu); });
  if (g.clumpCount > g.strandCount) r.field().fail("expected clumps.count <= strands");
  r.finish();
}

void readGenerator(const Field& f, ObjectDesc& o, const fs::path& sceneDir) {
  ObjectReader r(f);
  std::string name = choice(r.required("type"), {"furball", "straight", "curly", "groom"});
  if (name == "groom") {
    o.generator = HairGenerator::Groom;
    readGroom(r, o, sceneDir);
    return;
  }
  HairGenerator& type = o.generator;
  type = name == "furball" ? HairGenerator::FurBall : name == "straight" ? HairGenerator::Straight : HairGenerator::Curly;
  HairGeneratorParams p;
  r.optional("strands", [&](const Field& v) { p.strandCount = v.integer(1, 10'000'000); });
  r.optional("points_per_strand", [&](const Field& v) { p.pointsPerStrand = v.integer(2, 1000); });
  r.optional("length", [&](const Field& v) { p.length = float(v.positive()); });
  r.optional("root_radius", [&](const Field& v) { p.rootRadius = float(v.nonNegative()); });
  r.optional("tip_radius", [&](const Field& v) { p.tipRadius = float(v.nonNegative()); });
  r.optional("randomness", [&](const Field& v) {
    p.randomness = float(v.numberIn("[0, 1]", [](double x) { return x >= 0 && x <= 1; }));
  });
  r.optional("seed", [&](const Field& v) { p.seed = v.integer(0, 0xFFFFFFFFu); });
  if (!(p.rootRadius > 0 || p.tipRadius > 0)) f.fail("expected root_radius or tip_radius > 0");
  r.finish();
  o.generatorParams = p;
}

uint32_t materialIndex(const Field& f, const std::vector<MaterialDesc>& materials, MaterialType wanted) {
  std::string name = f.string();
  for (size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name != name) continue;
    if (materials[i].type != wanted)
      f.fail(std::string("expected a ") + (wanted == MaterialType::Hair ? "hair" : "diffuse") + " material, \"" +
             name + "\" is " + (wanted == MaterialType::Hair ? "diffuse" : "hair"));
    return uint32_t(i);
  }
  f.fail("expected the name of a material in \"materials\", got \"" + name + "\"");
}


ObjectDesc readObject(const Field& f, const std::vector<MaterialDesc>& materials, const fs::path& sceneDir) {
  ObjectDesc o;
  o.where = f.file + ": " + f.path;
  ObjectReader r(f);
  std::string type = choice(r.required("type"), {"hair", "sphere", "mesh"});
  if (type == "sphere") {
    o.type = ObjectType::Sphere;
    o.center = r.required("center").vec3();
    o.radius = r.required("radius").positive();
    o.material = materialIndex(r.required("material"), materials, MaterialType::Diffuse);
    r.finish();
    return o;
  }
  r.optional("transform", [&](const Field& v) { o.transform = readTransform(v); });
  if (type == "mesh") {
    o.type = ObjectType::Mesh;
    o.file = resolveFile(r.required("file"), sceneDir);
    o.material = materialIndex(r.required("material"), materials, MaterialType::Diffuse);
    r.finish();
    return o;
  }
  o.type = ObjectType::Hair;
  if (r.has("file") == r.has("generator")) f.fail("expected exactly one of \"file\", \"generator\"");
  if (r.has("file")) o.file = resolveFile(r.take("file"), sceneDir);
  r.optional("generator", [&](const Field& v) { readGenerator(v, o, sceneDir); });
  r.optional("curve_mode", [&](const Field& v) {
    const std::string mode = choice(v, {"linear", "cubic", "catmull-rom", "bspline"});
    o.curveMode = mode == "linear" ? CurveMode::Linear : mode == "bspline" ? CurveMode::BSpline : CurveMode::CatmullRom;
  });
  r.optional("split_segments", [&](const Field& v) {
    o.maxSegmentLengthRadii = v.numberIn("[1, inf)", [](double x) { return x >= 1 && std::isfinite(x); });
  });
  if (o.maxSegmentLengthRadii > 0 && o.curveMode != CurveMode::Linear)
    f.fail("expected \"split_segments\" only with curve_mode \"linear\" (cubic curves are flattened adaptively)");
  r.optional("radius_scale", [&](const Field& v) { o.radiusScale = v.positive(); });
  r.optional("radius", [&](const Field& v) { o.radiusOverride = v.positive(); });
  o.material = materialIndex(r.required("material"), materials, MaterialType::Hair);
  r.finish();
  return o;
}

json parseJson(std::string_view text, const std::string& path) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // A syntax error (e.what() names the line and column) or a number out of
    // double's range (out_of_range).
    throw InputError(path + ": malformed JSON: " + e.what());
  }
}

}  // namespace

Scene loadScene(const std::string& path) {
  return parseScene(readInputFile(path, "the scene file", kMaxSceneFileBytes), path);
}

const char* lightSelectionName(LightSelection selection) {
  return selection == LightSelection::Uniform ? "uniform" : "power";
}

const char* samplerName(SamplerKind sampler) { return sampler == SamplerKind::Sobol ? "sobol" : "independent"; }

const char* pixelFilterName(PixelFilterKind filter) {
  return filter == PixelFilterKind::Box ? "box" : filter == PixelFilterKind::Gaussian ? "gaussian" : "blackman-harris";
}

std::string pixelFilterDescription(const PixelSampling& sampling) {
  char width[32];
  std::snprintf(width, sizeof width, " %g", sampling.filterWidth);
  return pixelFilterName(sampling.filter) + std::string(width);
}

Scene parseScene(std::string_view text, const std::string& path) {
  json root = parseJson(text, path);
  Scene scene;
  scene.path = path;
  const fs::path sceneDir = fs::path(path).parent_path();
  ObjectReader r(Field{root, "", path});
  r.optional("comment", [](const Field& v) { v.string(); });
  scene.camera = readCamera(r.required("camera"));
  r.optional("film", [&](const Field& v) { scene.film = readFilm(v, scene.camera.sampling); });
  r.optional("integrator", [&](const Field& v) { scene.integrator = readIntegrator(v); });
  r.optional("lights", [&](const Field& v) {
    if (!v.value.is_array()) v.fail("expected an array, " + v.got());
    bool haveEnvironment = false;
    for (size_t i = 0; i < v.value.size(); ++i) {
      scene.lights.push_back(readLight(v.element(i), sceneDir));
      if (scene.lights.back().type != LightType::Environment) continue;
      if (haveEnvironment) v.element(i).fail("expected at most one environment light");
      haveEnvironment = true;
    }
  });
  r.optional("materials", [&](const Field& v) {
    if (!v.value.is_object()) v.fail("expected an object of named materials, " + v.got());
    for (auto it = v.value.begin(); it != v.value.end(); ++it)
      scene.materials.push_back(readMaterial(Field{it.value(), v.path + "." + it.key(), path}, it.key()));
  });
  r.optional("objects", [&](const Field& v) {
    if (!v.value.is_array()) v.fail("expected an array, " + v.got());
    for (size_t i = 0; i < v.value.size(); ++i)
      scene.objects.push_back(readObject(v.element(i), scene.materials, sceneDir));
    // All hair shares one BVH, whose leaves are of one curve mode.
    const size_t none = scene.objects.size();
    size_t firstHair = none;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      if (scene.objects[i].type != ObjectType::Hair) continue;
      if (firstHair == none) firstHair = i;
      else if (scene.objects[i].curveMode != scene.objects[firstHair].curveMode)
        v.element(i).fail("expected the curve_mode of " + v.element(firstHair).path + " (\"" +
                          curveModeName(scene.objects[firstHair].curveMode) + "\"): every hair object uses the same one");
    }
  });
  r.finish();
  return scene;
}

}  // namespace hairvk
