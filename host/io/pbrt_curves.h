// Reader for the hair in pbrt scene files: their `Shape "curve"` statements
// (pbrt-v3 and v4 syntax), as the public hair scenes distribute grooms.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/hair_model.h"

namespace hairvk {

struct PbrtCurves {
  HairModel model;
  // Directives read past without effect (other shapes as `Shape "name"`),
  // once each, in the order first met: what the caller warns about.
  std::vector<std::string> skipped;
};

// Each `Shape "curve"` becomes one strand: its Bezier or uniform B-spline
// segments ("string basis", "integer degree" 2 or 3, "point3 P" or v3's
// "point P") sampled at kPbrtPiecesPerSegment linear pieces each, radius
// half the width ("float width", or "width0" to "width1" linearly along
// the curve; default 1). "string type" cylinder, ribbon or flat are all read
// as round fibres (hairvk's only kind). Positions go through the current
// transform: Transform and ConcatTransform (16 numbers, pbrt's column-major
// order), Translate, Scale, Rotate (degrees about an axis), Identity,
// restored by AttributeEnd / TransformEnd, reset by WorldBegin; radii scale
// by cbrt |det|. Include (and v4's Import) reads another file, relative to
// the including file's directory. Everything else is skipped. Throws
// InputError "<file>:<line>: ..." for malformed text, a curve with a wrong
// number of points, bad parameter values, unbalanced Begin/End, an Include
// nested too deep or a file with no curves.
// `beforeInclude`, when set, is called with each file Include or Import
// names (as resolved) and its size, before it is read (0 when it has none
// to give: the read then names the problem); what it throws ends the read,
// as "<file>:<line>: Include: <its message>". The host memory plan counts
// the files there (render/render_scene.cpp).
using PbrtIncludeCheck = std::function<void(const std::string& path, uint64_t bytes)>;
PbrtCurves loadPbrtCurves(const std::string& path, const PbrtIncludeCheck& beforeInclude = {});

// Reads the files that Include names (path as resolved); throws InputError
// when it cannot.
using PbrtFileReader = std::function<std::string(const std::string& path)>;

// The same for a file's text already in memory; `name` is the file named in
// messages and the base for relative Include paths.
PbrtCurves parsePbrtCurves(std::string_view text, const std::string& name, const PbrtFileReader& readFile);

constexpr int kPbrtPiecesPerSegment = 4;

}  // namespace hairvk
