#include "io/pbrt_curves.h"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

#include "errors.h"
#include "io/input_file.h"

namespace hairvk {

namespace {

namespace fs = std::filesystem;

constexpr int kMaxIncludeDepth = 16;

enum class TokenKind { End, Identifier, Number, String, Open, Close };

struct Token {
  TokenKind kind = TokenKind::End;
  std::string text;
  double number = 0;
  int line = 0;
};

std::string describe(const Token& t) {
  switch (t.kind) {
    case TokenKind::End: return "the end of the file";
    case TokenKind::String: return "\"" + t.text + "\"";
    case TokenKind::Open: return "[";
    case TokenKind::Close: return "]";
    default: return t.text;
  }
}

class Tokenizer {
 public:
  Tokenizer(std::string_view text, std::string name) : text_(text), name_(std::move(name)) {}

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw InputError(name_ + ":" + std::to_string(line) + ": " + what);
  }

  const Token& peek() {
    if (!peeked_) peeked_ = read();
    return *peeked_;
  }

  Token next() {
    Token t = peek();
    peeked_.reset();
    return t;
  }

 private:
  Token read() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == '\n') ++line_;
      if (c == '#') {
        while (at_ < text_.size() && text_[at_] != '\n') ++at_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++at_;
      } else {
        break;
      }
    }
    Token t;
    t.line = line_;
    if (at_ >= text_.size()) return t;
    const char c = text_[at_];
    if (c == '[' || c == ']') {
      ++at_;
      t.kind = c == '[' ? TokenKind::Open : TokenKind::Close;
      return t;
    }
    if (c == '"') {
      ++at_;
      t.kind = TokenKind::String;
      while (true) {
        if (at_ >= text_.size() || text_[at_] == '\n') fail(t.line, "unterminated string");
        char s = text_[at_++];
        if (s == '"') break;
        if (s == '\\' && at_ < text_.size() && text_[at_] != '\n') s = text_[at_++];
        t.text += s;
      }
      return t;
    }
    const size_t start = at_;
    while (at_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[at_])) && text_[at_] != '[' &&
           text_[at_] != ']' && text_[at_] != '"' && text_[at_] != '#')
      ++at_;
    t.text = std::string(text_.substr(start, at_ - start));
    const char* first = t.text.data();
    const char* last = first + t.text.size();
    if (*first == '+') ++first;  // from_chars takes no leading plus
    const auto [end, error] = std::from_chars(first, last, t.number);
    if (error == std::errc::result_out_of_range && end == last) fail(t.line, "number out of range '" + t.text + "'");
    if (error == std::errc() && end == last) {
      t.kind = TokenKind::Number;
    } else if (std::isalpha(static_cast<unsigned char>(t.text[0])) || t.text[0] == '_') {
      t.kind = TokenKind::Identifier;
    } else {
      fail(t.line, "malformed number or name '" + t.text + "'");
    }
    return t;
  }

  std::string_view text_;
  std::string name_;
  size_t at_ = 0;
  int line_ = 1;
  std::optional<Token> peeked_;
};

// One "type name" value list of a parameter list.
struct Parameter {
  std::string type, name;
  std::vector<Token> values;
  int line = 0;
};

bool isBoolWord(const Token& t) { return t.kind == TokenKind::Identifier && (t.text == "true" || t.text == "false"); }

// The state a file and the files it includes share.
struct Reader {
  const PbrtFileReader& readFile;
  PbrtCurves out;
  glm::dmat4 transform{1};
  std::vector<glm::dmat4> stack;
  std::vector<std::string> seen;

  void skip(const std::string& what) {
    if (std::find(seen.begin(), seen.end(), what) != seen.end()) return;
    seen.push_back(what);
    out.skipped.push_back(what);
  }
};

class FileParser {
 public:
  FileParser(std::string_view text, const std::string& name, Reader& reader, int depth)
      : tokens_(text, name), name_(name), reader_(reader), depth_(depth) {}

  void parse() {
    while (true) {
      Token t = tokens_.next();
      if (t.kind == TokenKind::End) return;
      if (t.kind != TokenKind::Identifier) tokens_.fail(t.line, "expected a directive, got " + describe(t));
      directive(t);
    }
  }

 private:
  double number(const std::string& directive) {
    Token t = tokens_.next();
    if (t.kind != TokenKind::Number) tokens_.fail(t.line, "expected a number for " + directive + ", got " + describe(t));
    if (!std::isfinite(t.number)) tokens_.fail(t.line, directive + ": " + t.text + " is not finite");
    return t.number;
  }

  // 16 numbers, with or without brackets, in pbrt's column-major order.
  glm::dmat4 matrix(const std::string& directive) {
    const bool bracketed = tokens_.peek().kind == TokenKind::Open;
    if (bracketed) tokens_.next();
    glm::dmat4 m;
    for (int column = 0; column < 4; ++column)
      for (int row = 0; row < 4; ++row) m[column][row] = number(directive);
    if (bracketed) {
      Token close = tokens_.next();
      if (close.kind != TokenKind::Close)
        tokens_.fail(close.line, "expected ] after the 16 numbers of " + directive + ", got " + describe(close));
    }
    return m;
  }

  std::string string(const std::string& directive) {
    Token t = tokens_.next();
    if (t.kind != TokenKind::String) tokens_.fail(t.line, "expected a string for " + directive + ", got " + describe(t));
    return t.text;
  }

  std::vector<Parameter> parameters() {
    std::vector<Parameter> list;
    while (tokens_.peek().kind == TokenKind::String) {
      Token declaration = tokens_.next();
      std::istringstream words(declaration.text);
      Parameter p;
      p.line = declaration.line;
      std::string extra;
      if (!(words >> p.type >> p.name) || (words >> extra))
        tokens_.fail(declaration.line, "expected a parameter \"type name\", got \"" + declaration.text + "\"");
      if (tokens_.peek().kind == TokenKind::Open) {
        Token open = tokens_.next();
        while (tokens_.peek().kind != TokenKind::Close) {
          Token v = tokens_.next();
          if (v.kind == TokenKind::End) tokens_.fail(open.line, "unclosed [ in parameter \"" + p.name + "\"");
          if (v.kind == TokenKind::Open || (v.kind == TokenKind::Identifier && !isBoolWord(v)))
            tokens_.fail(v.line, "unexpected " + describe(v) + " in the values of \"" + p.name + "\"");
          p.values.push_back(v);
        }
        tokens_.next();
      } else {
        Token v = tokens_.next();
        if (v.kind != TokenKind::Number && v.kind != TokenKind::String && !isBoolWord(v))
          tokens_.fail(v.line, "expected a value for parameter \"" + p.name + "\", got " + describe(v));
        p.values.push_back(v);
      }
      list.push_back(p);
    }
    return list;
  }

  // A directive's arguments other than the ones read: the tokens up to the
  // next directive.
  void skipArguments() {
    while (true) {
      const Token& t = tokens_.peek();
      if (t.kind == TokenKind::End || (t.kind == TokenKind::Identifier && !isBoolWord(t))) return;
      tokens_.next();
    }
  }

  void directive(const Token& t) {
    const std::string& d = t.text;
    glm::dmat4& m = reader_.transform;
    if (d == "Translate") {
      const double x = number(d), y = number(d), z = number(d);
      m = glm::translate(m, glm::dvec3(x, y, z));
    } else if (d == "Scale") {
      const double x = number(d), y = number(d), z = number(d);
      m = glm::scale(m, glm::dvec3(x, y, z));
    } else if (d == "Rotate") {
      const double angle = number(d), x = number(d), y = number(d), z = number(d);
      const glm::dvec3 axis(x, y, z);
      if (!(glm::length(axis) > 0)) tokens_.fail(t.line, "Rotate: the axis is zero");
      m = glm::rotate(m, glm::radians(angle), axis / glm::length(axis));
    } else if (d == "Transform") {
      m = matrix(d);
    } else if (d == "ConcatTransform") {
      m = m * matrix(d);
    } else if (d == "Identity" || d == "WorldBegin") {
      m = glm::dmat4(1);
    } else if (d == "AttributeBegin" || d == "TransformBegin") {
      reader_.stack.push_back(m);
    } else if (d == "AttributeEnd" || d == "TransformEnd") {
      if (reader_.stack.empty()) tokens_.fail(t.line, d + " without a matching Begin");
      m = reader_.stack.back();
      reader_.stack.pop_back();
    } else if (d == "Include" || d == "Import") {
      include(t, string(d));
    } else if (d == "Shape") {
      const std::string shape = string(d);
      std::vector<Parameter> list = parameters();
      if (shape == "curve") {
        curve(t, list);
      } else {
        reader_.skip("Shape \"" + shape + "\"");
      }
    } else if (d == "WorldEnd") {
    } else {
      reader_.skip(d);
      skipArguments();
    }
  }

  void include(const Token& t, const std::string& file) {
    if (depth_ + 1 >= kMaxIncludeDepth)
      tokens_.fail(t.line, t.text + " \"" + file + "\": nested more than " + std::to_string(kMaxIncludeDepth) + " deep");
    fs::path p(file);
    if (p.is_relative()) p = fs::path(name_).parent_path() / p;
    std::string text;
    try {
      text = reader_.readFile(p.string());
    } catch (const InputError& e) {
      tokens_.fail(t.line, t.text + ": " + e.what());
    }
    FileParser(text, p.string(), reader_, depth_ + 1).parse();
  }

  static const Parameter* find(const std::vector<Parameter>& list, const std::string& name) {
    const Parameter* found = nullptr;
    for (const Parameter& p : list)
      if (p.name == name) found = &p;  // the last one wins, as in pbrt
    return found;
  }

  double floatParameter(const std::vector<Parameter>& list, const std::string& name, double fallback) {
    const Parameter* p = find(list, name);
    if (!p) return fallback;
    if (p->values.size() != 1 || p->values[0].kind != TokenKind::Number || !std::isfinite(p->values[0].number) ||
        p->values[0].number < 0)
      tokens_.fail(p->line, "curve: \"" + name + "\" must be one finite number >= 0");
    return p->values[0].number;
  }

  std::string stringParameter(const std::vector<Parameter>& list, const std::string& name, const std::string& fallback,
                              const std::vector<std::string>& choices) {
    const Parameter* p = find(list, name);
    if (!p) return fallback;
    if (p->values.size() == 1 && p->values[0].kind == TokenKind::String)
      for (const std::string& c : choices)
        if (p->values[0].text == c) return c;
    std::string allowed;
    for (const std::string& c : choices) allowed += (allowed.empty() ? "\"" : ", \"") + c + "\"";
    tokens_.fail(p->line, "curve: \"" + name + "\" must be one of " + allowed);
  }

  void curve(const Token& t, const std::vector<Parameter>& list) {
    stringParameter(list, "type", "cylinder", {"cylinder", "ribbon", "flat"});  // all round here
    const bool bezier = stringParameter(list, "basis", "bezier", {"bezier", "bspline"}) == "bezier";
    int degree = 3;
    if (const Parameter* p = find(list, "degree")) {
      if (p->values.size() != 1 || p->values[0].kind != TokenKind::Number ||
          (p->values[0].number != 2 && p->values[0].number != 3))
        tokens_.fail(p->line, "curve: \"degree\" must be 2 or 3");
      degree = int(p->values[0].number);
    }
    const Parameter* positions = find(list, "P");
    if (!positions) tokens_.fail(t.line, "curve: no \"point3 P\"");
    std::vector<glm::dvec3> control;
    if (positions->values.size() % 3 != 0) tokens_.fail(positions->line, "curve: \"P\" must hold triples of numbers");
    for (size_t i = 0; i < positions->values.size(); i += 3) {
      glm::dvec3 v;
      for (int k = 0; k < 3; ++k) {
        const Token& value = positions->values[i + size_t(k)];
        if (value.kind != TokenKind::Number || !std::isfinite(value.number))
          tokens_.fail(value.line, "curve: \"P\" must hold finite numbers, got " + describe(value));
        v[k] = value.number;
      }
      control.push_back(v);
    }
    const size_t n = control.size();
    if (n < size_t(degree) + 1 || (bezier && (n - 1) % size_t(degree) != 0))
      tokens_.fail(positions->line, "curve: " + std::to_string(n) + " points do not make " +
                                        (bezier ? "Bezier" : "B-spline") + " segments of degree " +
                                        std::to_string(degree) +
                                        (bezier ? " (needs 1 + degree x segments)" : " (needs at least degree + 1)"));
    const double width = floatParameter(list, "width", 1);
    const double width0 = floatParameter(list, "width0", width);
    const double width1 = floatParameter(list, "width1", width);
    if (!(width0 > 0 || width1 > 0)) tokens_.fail(t.line, "curve: the width is 0 at both ends");

    const glm::dmat4& m = reader_.transform;
    const double radiusScale = std::cbrt(std::abs(glm::determinant(glm::dmat3(m))));
    const size_t segments = bezier ? (n - 1) / size_t(degree) : n - size_t(degree);
    HairModel& model = reader_.out.model;
    if (model.strandFirstPoint.empty()) model.strandFirstPoint.push_back(0);
    for (size_t s = 0; s < segments; ++s)
      for (int j = s == 0 ? 0 : 1; j <= kPbrtPiecesPerSegment; ++j) {
        const double u = double(j) / kPbrtPiecesPerSegment;
        const glm::dvec3 p = bezier ? bezierPoint(&control[s * size_t(degree)], degree, u)
                                    : bsplinePoint(&control[s], degree, u);
        const glm::dvec3 world = glm::dvec3(m * glm::dvec4(p, 1));
        const double along = (double(s) + u) / double(segments);
        if (!(std::isfinite(world.x) && std::isfinite(world.y) && std::isfinite(world.z)))
          tokens_.fail(t.line, "curve: a point is not finite after the transform");
        model.points.push_back(glm::vec3(world));
        model.radii.push_back(float(0.5 * ((1 - along) * width0 + along * width1) * radiusScale));
      }
    if (model.points.size() >= uint64_t(UINT32_MAX)) tokens_.fail(t.line, "more than 2^32 curve points");
    model.strandFirstPoint.push_back(uint32_t(model.points.size()));
  }

  static glm::dvec3 bezierPoint(const glm::dvec3* p, int degree, double u) {
    const double v = 1 - u;
    if (degree == 2) return v * v * p[0] + 2 * u * v * p[1] + u * u * p[2];
    return v * v * v * p[0] + 3 * u * v * v * p[1] + 3 * u * u * v * p[2] + u * u * u * p[3];
  }

  // Uniform B-spline segment over p[0 .. degree].
  static glm::dvec3 bsplinePoint(const glm::dvec3* p, int degree, double u) {
    const double v = 1 - u;
    if (degree == 2) return 0.5 * (v * v * p[0] + (-2 * u * u + 2 * u + 1) * p[1] + u * u * p[2]);
    return (v * v * v * p[0] + (3 * u * u * u - 6 * u * u + 4) * p[1] + (-3 * u * u * u + 3 * u * u + 3 * u + 1) * p[2] +
            u * u * u * p[3]) /
           6.0;
  }

  Tokenizer tokens_;
  std::string name_;
  Reader& reader_;
  int depth_;
};

// The file and every file it includes or imports (which no scene check has
// seen: a FIFO or /dev/zero there blocked or never ended).
std::string readWholeFile(const std::string& path) {
  return readInputFile(path, "the pbrt file", kMaxPbrtFileBytes);
}

}  // namespace

PbrtCurves parsePbrtCurves(std::string_view text, const std::string& name, const PbrtFileReader& readFile) {
  Reader reader{readFile, {}, glm::dmat4(1), {}, {}};
  FileParser(text, name, reader, 0).parse();
  if (reader.out.model.points.empty()) throw InputError(name + ": no Shape \"curve\" in the file");
  return std::move(reader.out);
}

PbrtCurves loadPbrtCurves(const std::string& path, const PbrtIncludeCheck& beforeInclude) {
  return parsePbrtCurves(readWholeFile(path), path, [&](const std::string& included) {
    if (beforeInclude) {
      struct stat status {};
      beforeInclude(included, ::stat(included.c_str(), &status) == 0 && S_ISREG(status.st_mode) ? uint64_t(status.st_size) : 0);
    }
    return readWholeFile(included);
  });
}

}  // namespace hairvk
