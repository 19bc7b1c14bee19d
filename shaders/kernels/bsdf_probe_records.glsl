// What bsdf_probe.comp and its host (host/shading/bsdf_probe.cpp) agree
// on, declared once in the shared GLSL subset that both compile:
// specialization-constant ids, bindings and the query and result records
// (std430, scalars only, so C++ lays them out the same).
#ifndef BSDF_PROBE_RECORDS_GLSL
#define BSDF_PROBE_RECORDS_GLSL

const uint BSDF_PROBE_LOCAL_SIZE_ID = 0u;
const uint BSDF_PROBE_SAMPLE_MODE_ID = 1u;

const uint BSDF_PROBE_QUERIES_BINDING = 0u;
const uint BSDF_PROBE_RESULTS_BINDING = 1u;
const uint BSDF_PROBE_BINDING_COUNT = 2u;

struct BsdfQueryRecord {
  float h, betaM, betaN, alpha, eta, betaR;
  float sigmaA[3];
  float wo[3];
  float wi[3];
  float u[4];
  int explicitLobes;
};

struct BsdfResultRecord {
  float f[3];
  float pdf;
  float wi[3];
  float weight[3];
  float lobe;  // the sampled lobe, -1 when evaluating
  float pad;
};

struct BsdfProbePushRecord {
  uint count;
};

#endif
