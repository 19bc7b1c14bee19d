// The render scene's records as the GPU stores them (std430) and the CPU
// renderer reads them: declared once here, in the shared GLSL subset. The
// render kernels bind arrays of them (kernels/render_kernel_records.glsl);
// host/math/scene_records.h compiles this file as C++ and checks that the
// C++ layout is the std430 one. Every vec3 starts at a multiple of 16 bytes
// and every record is a multiple of 16 bytes long, so both layouts agree.
// scene_intersect.glsl turns each record into the shading math's struct.
#ifndef SCENE_RECORDS_GLSL
#define SCENE_RECORDS_GLSL

struct MaterialRecord {
  int type;     // MATERIAL_HAIR or MATERIAL_DIFFUSE
  float eta;
  float betaM;
  float betaN;
  vec3 color;   // hair: sigma_a per unit radius; diffuse: reflectance
  float alpha;  // hair: cuticle tilt, radians
  float betaR;  // hair: lobe R's longitudinal roughness (Cycles' coat; betaM otherwise)
  float reserved[3];
};

// One per hair segment: its strand's sigma_a and its material.
struct HairShadingRecord {
  vec3 sigmaA;
  uint material;
};

struct SphereRecord {
  vec3 center;
  float radius;
  uint material;
  uint light;  // NO_LIGHT, or the sphere light this sphere is
  uint reserved[2];
};

struct TriangleRecord {
  vec3 p0;
  uint material;
  vec3 p1;
  float reserved0;
  vec3 p2;
  float reserved1;
};

struct LightRecord {
  vec3 radiance;
  int type;  // LIGHT_DIRECTIONAL, LIGHT_SPHERE, LIGHT_ENVIRONMENT, LIGHT_ENVIRONMENT_MAP (radiance = scale)
  vec3 direction;
  float oneMinusCosMax;
  vec3 center;
  float radius;
  float selectionProbability;  // next-event estimation's choice (lights.glsl)
  float selectionCdf;
  float reserved[2];
  vec4 mapRotation;  // LIGHT_ENVIRONMENT_MAP: unit quaternion (x, y, z, w) from world directions to the map's frame
};

#endif
