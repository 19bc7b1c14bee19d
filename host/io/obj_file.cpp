#include "io/obj_file.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "errors.h"
#include "io/input_file.h"

namespace hairvk {

namespace {

[[noreturn]] void fail(const std::string& path, size_t line, const std::string& what) {
  throw InputError(path + ":" + std::to_string(line) + ": " + what);
}

double parseNumber(const std::string& token, const std::string& path, size_t line) {
  double value = 0;
  auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size() || !std::isfinite(value))
    fail(path, line, "expected a number, got '" + token + "'");
  return value;
}

// The position index of a face corner "a", "a/t", "a//n" or "a/t/n".
uint32_t parseCorner(const std::string& token, size_t positionCount, const std::string& path, size_t line) {
  std::string index = token.substr(0, token.find('/'));
  long long value = 0;
  auto [end, error] = std::from_chars(index.data(), index.data() + index.size(), value);
  if (error != std::errc() || end != index.data() + index.size() || value == 0)
    fail(path, line, "expected a vertex index (1-based, or negative from the end), got '" + token + "'");
  long long resolved = value > 0 ? value - 1 : (long long)positionCount + value;
  if (resolved < 0 || resolved >= (long long)positionCount)
    fail(path, line, "vertex index " + index + " is outside the " + std::to_string(positionCount) +
                         " vertices defined so far");
  return uint32_t(resolved);
}

}  // namespace

TriangleMesh loadObjFile(const std::string& path) {
  std::istringstream in(readInputFile(path, "the mesh file", kMaxObjFileBytes));
  return parseObjFile(in, path);
}

TriangleMesh parseObjFile(std::istream& in, const std::string& path) {
  TriangleMesh mesh;
  std::string text;
  size_t lineNumber = 0;
  while (std::getline(in, text)) {
    ++lineNumber;
    std::istringstream line(text.substr(0, text.find('#')));
    std::string keyword;
    if (!(line >> keyword)) continue;
    std::vector<std::string> tokens;
    for (std::string token; line >> token;) tokens.push_back(token);
    if (keyword == "v") {
      if (tokens.size() != 3 && tokens.size() != 4) fail(path, lineNumber, "expected 'v x y z [w]'");
      mesh.positions.emplace_back(parseNumber(tokens[0], path, lineNumber), parseNumber(tokens[1], path, lineNumber),
                                  parseNumber(tokens[2], path, lineNumber));
    } else if (keyword == "f") {
      if (tokens.size() < 3) fail(path, lineNumber, "expected a face with at least 3 vertices");
      std::vector<uint32_t> corners;
      for (const std::string& token : tokens)
        corners.push_back(parseCorner(token, mesh.positions.size(), path, lineNumber));
      for (size_t k = 1; k + 1 < corners.size(); ++k) mesh.triangles.emplace_back(corners[0], corners[k], corners[k + 1]);
    }
  }
  if (mesh.triangles.empty()) throw InputError(path + ": no faces");
  return mesh;
}

}  // namespace hairvk
