// Wavefront OBJ meshes: positions and faces only.
#pragma once

#include <istream>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace hairvk {

struct TriangleMesh {
  std::vector<glm::dvec3> positions;
  std::vector<glm::uvec3> triangles;  // indices into positions
};

// Reads `v x y z [w]` and `f a b c ...` lines (indices 1-based or negative,
// relative to the end; `a/t/n` forms use the position index); faces with
// more than three corners become fans. Other statements (vt, vn, o, g, s,
// usemtl, mtllib, ...) are ignored. Throws InputError "<file>:<line>: ..."
// for malformed numbers, out-of-range indices, faces with fewer than three
// corners and files without faces.
TriangleMesh loadObjFile(const std::string& path);

// The same for OBJ text from a stream; `path` is the file named in messages.
TriangleMesh parseObjFile(std::istream& in, const std::string& path);

}  // namespace hairvk
