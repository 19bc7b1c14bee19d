#include "io/scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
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

double largest(glm::dvec3 v) { return std::max({v.x, v.y, v.z}); }

std::string formatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// Where a scene's problems gather while it is read: every field is read
// even after another failed, so one run names all of them.
struct SceneReading {
  std::string file;
  std::vector<std::string> errors;
  std::set<std::string> unreadMaterials;  // materials whose fields failed: references to them are not errors too
};

// Runs `read`; an InputError it throws is recorded and reading goes on.
// False when it threw.
template <class Read>
bool attempt(SceneReading& reading, Read read) {
  try {
    read();
    return true;
  } catch (const InputError& e) {
    reading.errors.push_back(e.what());
    return false;
  }
}

// Edits (insert, delete, substitute, swap two neighbours) between a and b,
// ignoring case.
size_t editDistance(const std::string& a, const std::string& b) {
  auto lower = [](char c) { return char(std::tolower(static_cast<unsigned char>(c))); };
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = lower(a[i - 1]) == lower(b[j - 1]);
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (same ? 0 : 1)});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) && lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// How far `word` is from `candidate`, doubled: twice the edit distance, or
// one more than twice that to a word of the candidate plus one ("fov" is
// near "vfov_deg"; "strand" nearer "strands" than "points_per_strand").
size_t nameDistance(const std::string& word, const std::string& candidate) {
  size_t best = 2 * editDistance(word, candidate);
  size_t begin = 0;
  while (begin < candidate.size()) {
    size_t end = candidate.find_first_of("_-", begin);
    if (end == std::string::npos) end = candidate.size();
    if (end - begin >= 3) best = std::min(best, 2 * (1 + editDistance(word, candidate.substr(begin, end - begin))) + 1);
    begin = end + 1;
  }
  return best;
}

// "; did you mean \"vfov_deg\"?" for the nearest of `candidates` close
// enough to be a typo of `word` (2 edits, or a third of its letters), else "".
std::string didYouMean(const std::string& word, const std::set<std::string>& candidates) {
  if (word.size() > 64) return "";  // no field name is this long, and the distance costs its length squared
  const size_t threshold = 2 * std::max<size_t>(2, word.size() / 3) + 1;
  size_t best = threshold + 1;
  std::string nearest;
  for (const std::string& c : candidates) {
    const size_t distance = nameDistance(word, c);
    if (distance < best) best = distance, nearest = c;
  }
  return nearest.empty() ? "" : "; did you mean \"" + nearest + "\"?";
}

// One JSON value and where it is: file and path ("lights[1].irradiance").
struct Field {
  const json& value;
  std::string path;
  SceneReading& reading;

  // "FILE: PATH", what messages about this field start with.
  std::string where() const { return reading.file + (path.empty() ? "" : ": " + path); }

  [[noreturn]] void fail(const std::string& what) const { throw InputError(where() + ": " + what); }
  void record(const std::string& what) const { reading.errors.push_back(where() + ": " + what); }

  std::string got() const {
    if (value.is_number()) return "got " + formatNumber(value.get<double>());
    if (value.is_string()) return "got \"" + value.get<std::string>() + "\"";
    if (value.is_null()) return "got null";
    return std::string(value.is_object() || value.is_array() ? "got an " : "got a ") + value.type_name();
  }

  Field element(size_t i) const { return Field{value[i], path + "[" + std::to_string(i) + "]", reading}; }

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

  // A colour of light: RGB >= 0 whose components the float renderer can
  // carry through a path (kMaxEmission, scene.h).
  glm::dvec3 emission() const {
    const glm::dvec3 c = color();
    for (int i = 0; i < 3; ++i)
      if (c[i] > kMaxEmission)
        element(size_t(i)).fail("expected at most " + formatNumber(kMaxEmission) +
                                " (the float renderer's limit for light), " + element(size_t(i)).got());
    return c;
  }

  // A point the float renderer can place, measure from and square the
  // distances of (kMaxCoordinate, scene.h): an eye at 1e300 was refused
  // as "up parallel to target - eye", its distance overflowing.
  glm::dvec3 position() const {
    const glm::dvec3 p = vec3();
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(p[i]) <= kMaxCoordinate))
        element(size_t(i)).fail("expected a number in [-" + formatNumber(kMaxCoordinate) + ", " +
                                formatNumber(kMaxCoordinate) + "] (the float renderer's limit for positions), " +
                                element(size_t(i)).got());
    return p;
  }

  glm::dvec3 direction() const {
    glm::dvec3 d = vec3();
    double len = glm::length(d);
    if (!(len > 0) || !std::isfinite(len)) fail("expected a non-zero direction, got [0, 0, 0]");
    return d / len;
  }
};

// A JSON object whose fields are taken one by one; finish() reports the
// rest as unknown, each with the nearest field it knows.
class ObjectReader {
 public:
  explicit ObjectReader(const Field& field) : field_(field), errorsBefore_(field.reading.errors.size()) {
    if (!field.value.is_object()) field.fail("expected an object, " + field.got());
  }

  // Whether the field is there; either way, `key` is a field this object knows.
  bool has(const std::string& key) {
    known_.insert(key);
    return field_.value.contains(key);
  }

  Field take(const std::string& key) {
    known_.insert(key);
    taken_.insert(key);
    return Field{field_.value.at(key), childPath(key), field_.reading};
  }

  // Reads the field with `read` when it is there; a problem in it is
  // recorded. True when it was there and read.
  template <class Read>
  bool optional(const std::string& key, Read read) {
    if (!has(key)) return false;
    const Field f = take(key);
    return attempt(field_.reading, [&] { read(f); });
  }

  // The same for a field that must be there.
  template <class Read>
  bool required(const std::string& key, Read read) {
    if (!has(key)) {
      record("missing field \"" + key + "\"");
      return false;
    }
    return optional(key, read);
  }

  // A problem of the object as a whole, recorded.
  void record(const std::string& what) const { field_.record(what); }

  // No problem recorded since the object was opened (in it or its fields).
  bool clean() const { return field_.reading.errors.size() == errorsBefore_; }

  void finish() const {
    for (auto it = field_.value.begin(); it != field_.value.end(); ++it)
      if (!taken_.count(it.key()))
        field_.reading.errors.push_back(field_.reading.file + ": " + childPath(it.key()) + ": unknown field" +
                                        didYouMean(it.key(), known_));
  }

  const Field& field() const { return field_; }

 private:
  std::string childPath(const std::string& key) const { return field_.path.empty() ? key : field_.path + "." + key; }

  Field field_;
  size_t errorsBefore_;
  std::set<std::string> known_;
  std::set<std::string> taken_;
};

std::string choice(const Field& f, const std::vector<std::string>& choices) {
  std::string value = f.value.is_string() ? f.value.get<std::string>() : "";
  for (const std::string& c : choices)
    if (f.value.is_string() && value == c) return value;
  std::string list;
  for (const std::string& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
  f.fail("expected one of " + list + ", " + f.got() +
         (f.value.is_string() ? didYouMean(value, std::set<std::string>(choices.begin(), choices.end())) : ""));
}

CameraDesc readCamera(const Field& f) {
  CameraDesc c;
  ObjectReader r(f);
  r.required("look_at", [&](const Field& v) {
    ObjectReader look(v);
    look.required("eye", [&](const Field& e) { c.eye = e.position(); });
    look.required("target", [&](const Field& t) { c.target = t.position(); });
    look.required("up", [&](const Field& up) {
      c.up = up.direction();
      if (look.clean() && glm::length(c.target - c.eye) > 0 &&
          !(glm::length(glm::cross(glm::normalize(c.target - c.eye), c.up)) > 1e-6))
        up.fail("expected a direction not parallel to target - eye");
    });
    if (look.clean() && !(glm::length(c.target - c.eye) > 0)) look.record("expected target != eye");
    look.finish();
  });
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
  r.optional("aovs", [&](const Field& v) {
    if (!v.value.is_array()) v.fail("expected an array of AOV names such as [\"alpha\", \"depth\"], " + v.got());
    for (size_t i = 0; i < v.value.size(); ++i) {
      const Field name = v.element(i);
      if (!name.value.is_string()) name.fail("expected an AOV name, " + name.got());
      const AovSet one = parseAovList(name.value.get<std::string>(), name.where());
      if (one.empty()) name.fail("expected an AOV name; \"none\" is for --aovs (an empty array asks for none)");
      film.aovs.mask |= one.mask;
    }
  });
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
    filter.required("type", [&](const Field& t) {
      sampling.filter = pixelFilterNamed(t);
      sampling.filterWidth = sampling.filter == PixelFilterKind::Box ? 1.0 : 1.5;
    });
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
  r.optional("sample_constant_environment", [&](const Field& v) { d.sampleConstantEnvironment = v.boolean(); });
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

// A directional light's radiance over its cone, E / (pi sin^2(d / 2)), must
// stay within kMaxEmission, and the cone's 1 - cos must be a normal float.
void checkSunCone(const ObjectReader& r, const LightDesc& l) {
  if (!(l.angularDiameterDeg > 0)) return;
  const double halfAngle = 0.5 * glm::radians(l.angularDiameterDeg);
  const double oneMinusCos = 2 * std::pow(std::sin(0.5 * halfAngle), 2);
  const double radiance = largest(l.irradiance) / (M_PI * std::pow(std::sin(halfAngle), 2));
  if (!(oneMinusCos >= std::numeric_limits<float>::min()))
    r.record("angular_diameter_deg " + formatNumber(l.angularDiameterDeg) +
             " is too small for the float renderer's cone (expected 0 for a delta light, or at least 1e-16)");
  else if (!(radiance <= kMaxEmission))
    r.record("irradiance " + formatNumber(largest(l.irradiance)) + " over angular_diameter_deg " +
             formatNumber(l.angularDiameterDeg) + " is a radiance of " + formatNumber(radiance) + ", more than " +
             formatNumber(kMaxEmission) + ", the float renderer's limit for light");
}

// An environment map's "transform": a rotation matrix, row-major, as 9 or
// 16 numbers or as 3 or 4 rows (a 4x4's translation is ignored: the map is
// at infinity). Scales, shears, reflections and projections are refused.
glm::dmat3 readEnvironmentRotation(const Field& f) {
  std::vector<Field> numbers;
  if (f.value.is_array())
    for (size_t i = 0; i < f.value.size(); ++i) {
      const Field e = f.element(i);
      if (!e.value.is_array()) numbers.push_back(e);
      else
        for (size_t j = 0; j < e.value.size(); ++j) numbers.push_back(e.element(j));
    }
  if (numbers.size() != 9 && numbers.size() != 16)
    f.fail("expected a rotation matrix, row-major: 9 or 16 numbers, or 3 or 4 rows of them, " + f.got());
  const size_t side = numbers.size() == 9 ? 3 : 4;
  glm::dmat4 m(1);
  for (size_t row = 0; row < side; ++row)
    for (size_t column = 0; column < side; ++column) {
      const Field& e = numbers[row * side + column];
      m[column][row] = e.numberIn("(-inf, inf)", [](double) { return true; });
    }
  if (side == 4 && (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1))
    f.fail("expected a 4x4 matrix whose last row is 0 0 0 1 (no projection)");
  const glm::dmat3 rotation(m);
  const glm::dmat3 gram = glm::transpose(rotation) * rotation;
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(gram[i][j] - (i == j ? 1.0 : 0.0)));
  if (!(worst <= 1e-5))
    f.fail("expected a rotation: its columns are not orthonormal (off by " + formatNumber(worst) +
           "), as a scale or shear makes them");
  if (glm::determinant(rotation) < 0) f.fail("expected a rotation, got a reflection (determinant -1)");
  return rotation;
}

LightDesc readLight(const Field& f, const fs::path& sceneDir) {
  LightDesc l;
  l.where = f.where();
  ObjectReader r(f);
  std::string type;
  if (!r.required("type", [&](const Field& v) { type = choice(v, {"directional", "sphere", "environment"}); })) return l;
  if (type == "directional") {
    l.type = LightType::Directional;
    r.required("direction", [&](const Field& v) { l.direction = v.direction(); });
    r.required("irradiance", [&](const Field& v) { l.irradiance = v.emission(); });
    r.optional("angular_diameter_deg", [&](const Field& v) {
      l.angularDiameterDeg = v.numberIn("[0, 180)", [](double x) { return x >= 0 && x < 180; });
    });
    if (r.clean()) checkSunCone(r, l);
  } else if (type == "sphere") {
    l.type = LightType::Sphere;
    r.required("center", [&](const Field& v) { l.center = v.position(); });
    r.required("radius", [&](const Field& v) { l.radius = v.positive(); });
    r.required("radiance", [&](const Field& v) { l.radiance = v.emission(); });
  } else {
    l.type = LightType::Environment;
    if (r.has("radiance") == r.has("map")) {
      r.record("expected exactly one of \"radiance\", \"map\"");
    } else if (r.has("radiance")) {
      r.optional("radiance", [&](const Field& v) { l.radiance = v.emission(); });
    } else {
      r.optional("map", [&](const Field& map) {
        l.mapFile = resolveFile(map, sceneDir);
        const std::string extension = fs::path(l.mapFile).extension().string();
        if (extension != ".exr" && extension != ".hdr") map.fail("expected an .exr or .hdr file, " + map.got());
      });
      r.optional("scale", [&](const Field& v) {
        l.radiance = v.value.is_number() ? glm::dvec3(v.nonNegative()) : v.color();
        if (largest(l.radiance) > kMaxEmission)
          v.fail("expected at most " + formatNumber(kMaxEmission) + " (the float renderer's limit for light), " +
                 v.got());
      });
      if (r.has("rotation_deg") && r.has("transform"))
        r.take("transform").record("expected either \"rotation_deg\" or \"transform\", not both");
      r.optional("rotation_deg", [&](const Field& v) {
        // Right-handed about +y: seen from above, counter-clockwise.
        const double angle = glm::radians(v.numberIn("(-inf, inf)", [](double) { return true; }));
        const double c = std::cos(angle), s = std::sin(angle);
        l.mapRotation = glm::dmat3(c, 0, -s, 0, 1, 0, s, 0, c);
      });
      r.optional("transform", [&](const Field& v) { l.mapRotation = readEnvironmentRotation(v); });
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
  r.finish();
  if (!r.clean()) return;
  checkPrincipledHair(p, r.field().where());
  const ChiangHair c = chiangFromPrincipled(p, 0.5);
  m.eta = c.eta;
  m.betaM = c.betaM;
  m.betaN = c.betaN;
  m.alphaDeg = c.alphaDeg;
  m.sigmaA = c.sigmaA;
  m.principled = p;
}

// A hair material's absorption: exactly one of sigma_a, melanin, color and
// use_strand_color true (the strands' own colours, turned into sigma_a per
// strand when the geometry is built).
void readHairAbsorption(ObjectReader& r, MaterialDesc& m) {
  const std::string where = r.field().where();
  r.optional("use_strand_color", [&](const Field& v) { m.useStrandColor = v.boolean(); });
  const int sources = int(r.has("sigma_a")) + int(r.has("melanin")) + int(r.has("color")) + int(m.useStrandColor);
  if (sources != 1) {
    r.record(std::string("expected exactly one of \"sigma_a\", \"melanin\", \"color\" or \"use_strand_color\": true") +
             (sources > 1 && m.useStrandColor ? " (use_strand_color takes the absorption from the hair's colours)" : ""));
    for (const char* key : {"sigma_a", "melanin", "color"})
      if (r.has(key)) r.take(key);
    return;
  }
  r.optional("sigma_a", [&](const Field& v) {
    m.sigmaA = sigmaAFromSource(AbsorptionSource::SigmaA, v.vec3(), m.betaN, where + ".sigma_a");
  });
  r.optional("melanin", [&](const Field& v) {
    ObjectReader melanin(v);
    glm::dvec3 values(0);
    melanin.optional("eumelanin", [&](const Field& e) { values.x = e.number(); });
    melanin.optional("pheomelanin", [&](const Field& p) { values.y = p.number(); });
    melanin.finish();
    if (melanin.clean()) m.sigmaA = sigmaAFromSource(AbsorptionSource::Melanin, values, m.betaN, where + ".melanin");
  });
  r.optional("color", [&](const Field& v) {
    m.sigmaA = sigmaAFromSource(AbsorptionSource::Color, v.vec3(), m.betaN, where + ".color");
  });
}

MaterialDesc readMaterial(const Field& f, const std::string& name) {
  MaterialDesc m;
  m.name = name;
  ObjectReader r(f);
  std::string type;
  if (!r.required("type", [&](const Field& v) { type = choice(v, {"hair", "principled_hair", "diffuse"}); }))
    return m;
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
  if (r.clean() && attempt(f.reading, [&] { checkHairParams(params, f.where()); })) {
    m.eta = params.eta;
    m.betaM = params.betaM;
    m.betaN = params.betaN;
    m.alphaDeg = params.alphaDeg;
    readHairAbsorption(r, m);
  } else {
    // The absorption depends on beta_n; its fields are not read, but they are known.
    for (const char* key : {"sigma_a", "melanin", "color", "use_strand_color"})
      if (r.has(key)) r.take(key);
  }
  r.finish();
  return m;
}

// translate, scale (a number or 3), rotate {axis, angle_deg}, applied as
// translate * rotate * scale; or matrix: 16 numbers, row-major.
glm::dmat4 readTransform(const Field& f) {
  ObjectReader r(f);
  glm::dmat4 m(1);
  if (r.has("matrix")) {
    r.optional("matrix", [&](const Field& v) {
      if (!v.value.is_array() || v.value.size() != 16) v.fail("expected an array of 16 numbers (row-major), " + v.got());
      for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) m[col][row] = v.element(size_t(row * 4 + col)).number();
    });
    for (const char* other : {"translate", "scale", "rotate"})
      if (r.has(other)) r.take(other).record("expected either \"matrix\" or translate/rotate/scale, not both");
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
      glm::dvec3 axis(0, 0, 1);
      double angle = 0;
      rot.required("axis", [&](const Field& a) { axis = a.direction(); });
      rot.required("angle_deg", [&](const Field& a) { angle = glm::radians(a.number()); });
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
  if (r.clean() && (!(std::abs(det) > 0) || !std::isfinite(det))) f.fail("expected an invertible transform");
  return m;
}

// The groom generator's fields (docs/scene-format.md "The groom generator").
void readGroom(ObjectReader& r, ObjectDesc& o, const fs::path& sceneDir) {
  GroomParams& g = o.groom;
  auto unit = [](const Field& v) { return glm::vec3(v.direction()); };
  auto fraction = [](const Field& v) { return float(v.numberIn("[0, 1]", [](double x) { return x >= 0 && x <= 1; })); };
  // Sizes, offsets and rates, far from float's overflow; an extent (a length, a radius) is > 0 too.
  auto amount = [](const Field& v) {
    return float(v.numberIn("[0, 1e6]", [](double x) { return x >= 0 && x <= 1e6; }));
  };
  auto extent = [](const Field& v) { return float(v.numberIn("(0, 1e6]", [](double x) { return x > 0 && x <= 1e6; })); };
  auto position = [](const Field& v) {
    if (!v.value.is_array() || v.value.size() != 3) v.fail("expected an array of 3 numbers, " + v.got());
    glm::vec3 p;
    for (int i = 0; i < 3; ++i)
      p[i] = float(v.element(size_t(i)).numberIn("[-1e6, 1e6]", [](double x) { return std::abs(x) <= 1e6; }));
    return p;
  };
  r.required("scalp", [&](const Field& v) {
    ObjectReader scalp(v);
    if (scalp.has("mesh") == scalp.has("ellipsoid")) scalp.record("expected exactly one of \"mesh\", \"ellipsoid\"");
    scalp.optional("mesh", [&](const Field& m) { o.scalpMeshFile = resolveFile(m, sceneDir); });
    scalp.optional("center", [&](const Field& c) {
      if (!scalp.has("mesh")) c.fail("expected \"center\" only with \"mesh\" (an ellipsoid's is its own)");
      g.mesh.centre = glm::dvec3(position(c));
    });
    scalp.optional("ellipsoid", [&](const Field& e) {
      ObjectReader ellipsoid(e);
      ellipsoid.optional("center", [&](const Field& c) { g.ellipsoidCenter = position(c); });
      ellipsoid.required("radii", [&](const Field& radii) {
        if (!radii.value.is_array() || radii.value.size() != 3)
          radii.fail("expected an array of 3 numbers in (0, 1e6], " + radii.got());
        for (int i = 0; i < 3; ++i) g.ellipsoidRadii[i] = extent(radii.element(size_t(i)));
      });
      ellipsoid.finish();
    });
    scalp.finish();
  });
  r.optional("region", [&](const Field& v) {
    ObjectReader box(v);
    box.optional("min", [&](const Field& x) { g.regionMin = position(x); });
    box.optional("max", [&](const Field& x) { g.regionMax = position(x); });
    if (box.clean() && glm::any(glm::greaterThan(g.regionMin, g.regionMax))) box.record("expected min <= max in every axis");
    box.finish();
  });
  r.optional("strands", [&](const Field& v) { g.strandCount = v.integer(1, 10'000'000); });
  r.optional("points_per_strand", [&](const Field& v) { g.pointsPerStrand = v.integer(2, 1000); });
  r.optional("length", [&](const Field& v) { g.length = extent(v); });
  r.optional("length_variation", [&](const Field& v) {
    g.lengthVariation = float(v.numberIn("[0, 0.99]", [](double x) { return x >= 0 && x <= 0.99; }));
  });
  r.optional("root_radius", [&](const Field& v) { g.rootRadius = amount(v); });
  r.optional("tip_radius", [&](const Field& v) { g.tipRadius = amount(v); });
  if (r.clean() && !(g.rootRadius > 0 || g.tipRadius > 0)) r.record("expected root_radius or tip_radius > 0");
  r.optional("gravity", [&](const Field& v) { g.gravity = amount(v); });
  r.optional("gravity_direction", [&](const Field& v) { g.gravityDirection = unit(v); });
  r.optional("stiffness", [&](const Field& v) { g.stiffness = fraction(v); });
  r.optional("lift", [&](const Field& v) { g.lift = amount(v); });
  r.optional("parting", [&](const Field& v) {
    ObjectReader part(v);
    g.hasParting = true;
    part.required("normal", [&](const Field& n) { g.partingNormal = unit(n); });
    part.optional("offset", [&](const Field& x) {
      g.partingOffset = float(x.numberIn("[-1e6, 1e6]", [](double d) { return std::abs(d) <= 1e6; }));
    });
    part.optional("width", [&](const Field& x) { g.partingWidth = amount(x); });
    part.finish();
  });
  r.optional("clumps", [&](const Field& v) {
    ObjectReader clumps(v);
    clumps.required("count", [&](const Field& x) { g.clumpCount = x.integer(0, 4096); });
    clumps.required("radius", [&](const Field& x) { g.clumpRadius = amount(x); });
    clumps.required("strength", [&](const Field& x) { g.clumpStrength = fraction(x); });
    clumps.finish();
  });
  r.optional("curl", [&](const Field& v) {
    ObjectReader curl(v);
    curl.required("radius", [&](const Field& x) { g.curlRadius = amount(x); });
    curl.required("frequency", [&](const Field& x) { g.curlFrequency = amount(x); });
    curl.finish();
  });
  r.optional("wave", [&](const Field& v) {
    ObjectReader wave(v);
    wave.required("amplitude", [&](const Field& x) { g.waveAmplitude = amount(x); });
    wave.required("frequency", [&](const Field& x) { g.waveFrequency = amount(x); });
    wave.finish();
  });
  r.optional("frizz", [&](const Field& v) { g.frizz = amount(v); });
  r.optional("tie", [&](const Field& v) {
    ObjectReader tie(v);
    tie.required("point", [&](const Field& x) { g.tiePoint = position(x); });
    tie.optional("radius", [&](const Field& x) { g.tieRadius = amount(x); });
    tie.finish();
  });
  r.optional("seed", [&](const Field& v) { g.seed = v.integer(0, 0xFFFFFFFFu); });
  if (r.clean() && g.clumpCount > g.strandCount)
    r.record("expected clumps.count (" + std::to_string(g.clumpCount) + ") <= strands (" +
             std::to_string(g.strandCount) + ")");
  r.finish();
}

// A generator's fields: "groom"'s own (readGroom), or the three simple ones'.
void readGenerator(const Field& f, ObjectDesc& o, const fs::path& sceneDir) {
  ObjectReader r(f);
  std::string name;
  if (!r.required("type", [&](const Field& v) { name = choice(v, {"furball", "straight", "curly", "groom"}); })) return;
  if (name == "groom") {
    o.generator = HairGenerator::Groom;
    readGroom(r, o, sceneDir);
    return;
  }
  o.generator = name == "furball" ? HairGenerator::FurBall : name == "straight" ? HairGenerator::Straight : HairGenerator::Curly;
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
  if (r.clean() && !(p.rootRadius > 0 || p.tipRadius > 0)) r.record("expected root_radius or tip_radius > 0");
  r.finish();
  o.generatorParams = p;
}

uint32_t materialIndex(const Field& f, const std::vector<MaterialDesc>& materials, MaterialType wanted) {
  std::string name = f.string();
  if (f.reading.unreadMaterials.count(name)) return 0;  // its own errors are reported
  for (size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name != name) continue;
    if (materials[i].type != wanted)
      f.fail(std::string("expected a ") + (wanted == MaterialType::Hair ? "hair" : "diffuse") + " material, \"" +
             name + "\" is " + (wanted == MaterialType::Hair ? "diffuse" : "hair"));
    return uint32_t(i);
  }
  std::set<std::string> names;
  for (const MaterialDesc& m : materials) names.insert(m.name);
  f.fail("expected the name of a material in \"materials\", got \"" + name + "\"" + didYouMean(name, names));
}

ObjectDesc readObject(const Field& f, const std::vector<MaterialDesc>& materials, const fs::path& sceneDir) {
  ObjectDesc o;
  o.where = f.where();
  ObjectReader r(f);
  std::string type;
  if (!r.required("type", [&](const Field& v) { type = choice(v, {"hair", "sphere", "mesh"}); })) return o;
  if (type == "sphere") {
    o.type = ObjectType::Sphere;
    r.required("center", [&](const Field& v) { o.center = v.position(); });
    r.required("radius", [&](const Field& v) { o.radius = v.positive(); });
    r.required("material", [&](const Field& v) { o.material = materialIndex(v, materials, MaterialType::Diffuse); });
    r.finish();
    return o;
  }
  r.optional("transform", [&](const Field& v) { o.transform = readTransform(v); });
  if (type == "mesh") {
    o.type = ObjectType::Mesh;
    r.required("file", [&](const Field& v) { o.file = resolveFile(v, sceneDir); });
    r.required("material", [&](const Field& v) { o.material = materialIndex(v, materials, MaterialType::Diffuse); });
    r.finish();
    return o;
  }
  o.type = ObjectType::Hair;
  if (r.has("file") == r.has("generator")) r.record("expected exactly one of \"file\", \"generator\"");
  else if (r.has("file")) r.optional("file", [&](const Field& v) { o.file = resolveFile(v, sceneDir); });
  else r.optional("generator", [&](const Field& v) { readGenerator(v, o, sceneDir); });
  for (const char* key : {"file", "generator"})
    if (r.has(key)) r.take(key);
  r.optional("curve_mode", [&](const Field& v) {
    const std::string mode = choice(v, {"linear", "cubic", "catmull-rom", "bspline"});
    o.curveMode = mode == "linear" ? CurveMode::Linear : mode == "bspline" ? CurveMode::BSpline : CurveMode::CatmullRom;
  });
  r.optional("split_segments", [&](const Field& v) {
    o.maxSegmentLengthRadii = v.numberIn("[1, inf)", [](double x) { return x >= 1 && std::isfinite(x); });
  });
  if (o.maxSegmentLengthRadii > 0 && o.curveMode != CurveMode::Linear)
    r.record("expected \"split_segments\" only with curve_mode \"linear\" (cubic curves are flattened adaptively)");
  r.optional("radius_scale", [&](const Field& v) { o.radiusScale = v.positive(); });
  r.optional("radius", [&](const Field& v) { o.radiusOverride = v.positive(); });
  r.required("material", [&](const Field& v) { o.material = materialIndex(v, materials, MaterialType::Hair); });
  r.finish();
  return o;
}

json parseJson(std::string_view text, const std::string& path) {
  try {
    // Comments (// and /* */) are allowed: scenes are written by hand.
    return json::parse(text, nullptr, true, true);
  } catch (const json::exception& e) {
    // A syntax error (e.what() names the line and column) or a number out of
    // double's range (out_of_range).
    throw InputError(path + ": malformed JSON: " + e.what());
  }
}

// One message of every problem, one a line; past kMaxReportedErrors the
// rest are counted.
constexpr size_t kMaxReportedErrors = 50;

std::string joinErrors(const std::vector<std::string>& errors) {
  std::string message;
  for (size_t i = 0; i < errors.size() && i < kMaxReportedErrors; ++i) message += (i ? "\n" : "") + errors[i];
  if (errors.size() > kMaxReportedErrors)
    message += "\n... and " + std::to_string(errors.size() - kMaxReportedErrors) + " more errors";
  return message;
}

void readLights(const Field& v, const fs::path& sceneDir, Scene& scene) {
  if (!v.value.is_array()) v.fail("expected an array, " + v.got());
  bool haveEnvironment = false;
  for (size_t i = 0; i < v.value.size(); ++i) {
    LightDesc light;
    if (!attempt(v.reading, [&] { light = readLight(v.element(i), sceneDir); })) continue;
    scene.lights.push_back(light);
    if (light.type != LightType::Environment) continue;
    if (haveEnvironment) v.element(i).record("expected at most one environment light");
    haveEnvironment = true;
  }
}

void readMaterials(const Field& v, Scene& scene) {
  if (!v.value.is_object()) v.fail("expected an object of named materials, " + v.got());
  for (auto it = v.value.begin(); it != v.value.end(); ++it) {
    const size_t errorsBefore = v.reading.errors.size();
    MaterialDesc material;
    material.name = it.key();
    attempt(v.reading, [&] { material = readMaterial(Field{it.value(), v.path + "." + it.key(), v.reading}, it.key()); });
    if (v.reading.errors.size() != errorsBefore) v.reading.unreadMaterials.insert(it.key());
    scene.materials.push_back(material);
  }
}

void readObjects(const Field& v, const fs::path& sceneDir, Scene& scene) {
  if (!v.value.is_array()) v.fail("expected an array, " + v.got());
  std::vector<bool> read;  // without errors, so that its curve mode is known
  for (size_t i = 0; i < v.value.size(); ++i) {
    const size_t errorsBefore = v.reading.errors.size();
    ObjectDesc object;
    attempt(v.reading, [&] { object = readObject(v.element(i), scene.materials, sceneDir); });
    read.push_back(v.reading.errors.size() == errorsBefore);
    scene.objects.push_back(object);
  }
  // All hair shares one BVH, whose leaves are of one curve mode.
  const size_t none = scene.objects.size();
  size_t firstHair = none;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (!read[i] || scene.objects[i].type != ObjectType::Hair) continue;
    if (firstHair == none) firstHair = i;
    else if (scene.objects[i].curveMode != scene.objects[firstHair].curveMode)
      v.element(i).record("expected the curve_mode of " + v.element(firstHair).path + " (\"" +
                          curveModeName(scene.objects[firstHair].curveMode) + "\"): every hair object uses the same one");
  }
}

// Scenes that render but not as their writer likely meant.
std::vector<std::string> sceneWarnings(const Scene& scene) {
  std::vector<std::string> warnings;
  const bool lit = std::any_of(scene.lights.begin(), scene.lights.end(), [](const LightDesc& l) {
    return largest(l.type == LightType::Directional ? l.irradiance : l.radiance) > 0;
  });
  if (!lit)
    warnings.push_back(scene.path + ": " +
                       (scene.lights.empty() ? std::string("the scene has no light") : "every light of the scene is black") +
                       ": the image will be black (add one to \"lights\", docs/scene-format.md)");
  return warnings;
}

}  // namespace

Scene loadScene(const std::string& path) {
  return parseScene(readInputFile(path, "the scene file", kMaxSceneFileBytes), path);
}

const char* lightSelectionName(LightSelection selection) {
  return selection == LightSelection::Uniform ? "uniform" : "power";
}

const char* aovName(Aov aov) {
  switch (aov) {
    case Aov::Alpha: return "alpha";
    case Aov::Depth: return "depth";
    case Aov::Normal: return "normal";
    case Aov::Tangent: return "tangent";
    case Aov::Variance: return "variance";
    case Aov::Samples: return "samples";
  }
  return "unknown";
}

std::string aovListText(AovSet aovs) {
  std::string text;
  for (Aov aov : kAllAovs)
    if (aovs.has(aov)) text += (text.empty() ? "" : ",") + std::string(aovName(aov));
  return text;
}

std::vector<std::string> aovChannelNames(AovSet aovs) {
  static const std::vector<std::string> kChannels[] = {
      {"A"}, {"Z"}, {"N.X", "N.Y", "N.Z"}, {"T.X", "T.Y", "T.Z"}, {"variance.R", "variance.G", "variance.B"}, {"samples"}};
  std::vector<std::string> names;
  for (size_t i = 0; i < std::size(kAllAovs); ++i)
    if (aovs.has(kAllAovs[i])) names.insert(names.end(), kChannels[i].begin(), kChannels[i].end());
  return names;
}

AovSet parseAovList(std::string_view list, const std::string& where) {
  AovSet aovs;
  if (list.empty() || list == "none") return aovs;
  std::set<std::string> names;
  std::string expected;
  for (Aov aov : kAllAovs) {
    names.insert(aovName(aov));
    expected += (expected.empty() ? "" : ", ") + std::string(aovName(aov));
  }
  for (size_t at = 0; at <= list.size();) {
    const size_t comma = std::min(list.find(',', at), list.size());
    const std::string name(list.substr(at, comma - at));
    at = comma + 1;
    const Aov* found = std::find_if(std::begin(kAllAovs), std::end(kAllAovs), [&](Aov a) { return name == aovName(a); });
    if (found == std::end(kAllAovs))
      throw InputError(where + ": " + (name.empty() ? std::string("an empty AOV name") : "unknown AOV \"" + name + "\"") +
                       didYouMean(name, names) + " (expected a comma-separated list of " + expected + ", or none)");
    aovs.add(*found);
  }
  return aovs;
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
  SceneReading reading{path, {}, {}};
  attempt(reading, [&] {
    ObjectReader r(Field{root, "", reading});
    r.optional("comment", [](const Field& v) { v.string(); });
    // Where editors find the scene's JSON Schema (docs/scene.schema.json).
    r.optional("$schema", [](const Field& v) { v.string(); });
    r.required("camera", [&](const Field& v) { scene.camera = readCamera(v); });
    r.optional("film", [&](const Field& v) { scene.film = readFilm(v, scene.camera.sampling); });
    r.optional("integrator", [&](const Field& v) { scene.integrator = readIntegrator(v); });
    r.optional("lights", [&](const Field& v) { readLights(v, sceneDir, scene); });
    r.optional("materials", [&](const Field& v) { readMaterials(v, scene); });
    r.optional("objects", [&](const Field& v) { readObjects(v, sceneDir, scene); });
    r.finish();
  });
  if (!reading.errors.empty()) throw InputError(joinErrors(reading.errors));
  scene.warnings = sceneWarnings(scene);
  return scene;
}

}  // namespace hairvk
