// The groom generator: strands grown from a scalp (a triangle mesh or an
// ellipsoid) that fall under gravity, clump, curl, wave and frizz, with a
// parting and an optional tie (a ponytail). Deterministic for a seed.
// docs/grooms.md "The groom generator" describes it, docs/scene-format.md its fields.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "geometry/hair_model.h"

namespace hairvk {

// A scalp mesh as the generator takes it (an OBJ read by io/, transformed).
// It must be star-shaped about its centre (every ray from there leaves it
// once: heads, spheres, blobs), which is how strands are kept outside it.
struct ScalpMesh {
  std::vector<glm::dvec3> positions;
  std::vector<glm::uvec3> triangles;
  std::optional<glm::dvec3> centre;  // default: the centre of its bounding box
};

struct GroomParams {
  // The scalp: a mesh (set by the caller from "scalp": {"mesh": FILE}) or,
  // when the mesh is empty, the ellipsoid (center, radii).
  ScalpMesh mesh;
  glm::vec3 ellipsoidCenter{0.0f};
  glm::vec3 ellipsoidRadii{1.0f};
  // Roots only where the scalp lies inside this box (default: everywhere).
  glm::vec3 regionMin{-1e30f};
  glm::vec3 regionMax{1e30f};

  uint32_t strandCount = 1000;    // the roots, spread uniformly by area over the region; [1, 10^7]
  uint32_t pointsPerStrand = 24;  // [2, 1000]
  float length = 0.5f;            // mean strand length, > 0
  float lengthVariation = 0.0f;   // [0, 1): each strand's length is length (1 +- variation)
  float rootRadius = 0.004f;      // >= 0, falling linearly to tipRadius
  float tipRadius = 0.002f;       // >= 0

  glm::vec3 gravityDirection{0.0f, -1.0f, 0.0f};  // unit
  float gravity = 1.0f;    // >= 0: how strongly strands bend towards gravityDirection
  float stiffness = 0.5f;  // [0, 1]: 1 keeps each strand along its root normal
  float lift = 0.2f;       // >= 0: the root direction's share of the scalp normal against the comb (0 = flat on the scalp)

  // The parting: a plane (normal, offset from the scalp centre along it).
  // Roots within partingWidth / 2 of it are left out, and strands are combed
  // away from it.
  bool hasParting = false;
  glm::vec3 partingNormal{1.0f, 0.0f, 0.0f};  // unit
  float partingOffset = 0.0f;
  float partingWidth = 0.0f;  // >= 0

  // Clumping: clumpCount guide strands (roots drawn like the others); each
  // strand whose root is within clumpRadius of its nearest guide's root is
  // drawn towards that guide, by clumpStrength at the tip (linearly from 0 at
  // the root).
  uint32_t clumpCount = 0;  // [0, strandCount]
  float clumpRadius = 0.0f;  // >= 0
  float clumpStrength = 0.0f;  // [0, 1]

  // Curl: a helix about the strand (radius, turns per unit length); wave: a
  // planar sine (amplitude, waves per unit length). Both with a per-strand
  // phase and growing in over the first tenth of the strand.
  float curlRadius = 0.0f;      // >= 0
  float curlFrequency = 0.0f;   // >= 0
  float waveAmplitude = 0.0f;   // >= 0
  float waveFrequency = 0.0f;   // >= 0
  float frizz = 0.0f;           // >= 0: random displacement per point, growing to this at the tip

  // A tie (ponytail): strands run over the scalp to the tie point, then hang
  // from it, spread over tieRadius.
  std::optional<glm::vec3> tiePoint;
  float tieRadius = 0.02f;  // >= 0

  uint32_t seed = 1;
};

// Throws InputError ("groom generator: FIELD is ... (must be ...)") for a
// parameter out of range, NaN or infinite, or a mesh index out of range.
void checkGroomParams(const GroomParams& params);

// strandCount strands of pointsPerStrand points (both known from the fields
// alone, before generating). Throws InputError for bad parameters, a mesh
// without area or not star-shaped about its centre, and when the region and
// parting leave no scalp to grow from.
HairModel generateGroom(const GroomParams& params);

// Whether p is outside the scalp's solid exactly (the ellipsoid, or the mesh
// along the ray from its centre through p), as every strand point but the
// root is (the generator pushes points out by a margin over a table of the
// mesh's distances from its centre, not by this exact test).
bool outsideScalp(const GroomParams& params, glm::vec3 p);

}  // namespace hairvk
