#version 450
#extension GL_GOOGLE_include_directive : require
// Evaluates or samples the hair BSDF for a batch of queries (hairvk bsdf,
// tests, bench bsdf). Records, ids and bindings: bsdf_probe_records.glsl.

#include "common/glsl_prelude.glsl"
#include "shared_math.glsl"
#include "kernels/bsdf_probe_records.glsl"

layout(local_size_x_id = BSDF_PROBE_LOCAL_SIZE_ID) in;
layout(constant_id = BSDF_PROBE_SAMPLE_MODE_ID) const bool SAMPLE_MODE = false;  // sample wi from u instead of evaluating wi

layout(std430, binding = BSDF_PROBE_QUERIES_BINDING) readonly buffer Queries { BsdfQueryRecord queries[]; };
layout(std430, binding = BSDF_PROBE_RESULTS_BINDING) writeonly buffer Results { BsdfResultRecord results[]; };
layout(push_constant) uniform BsdfProbePush { BsdfProbePushRecord push; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    BsdfQueryRecord q = queries[i];

    HairParams params;
    params.h = q.h;
    params.eta = q.eta;
    params.betaM = q.betaM;
    params.betaN = q.betaN;
    params.betaR = q.betaR;
    params.alpha = q.alpha;
    params.sigmaA = vec3(q.sigmaA[0], q.sigmaA[1], q.sigmaA[2]);
    params.explicitLobes = q.explicitLobes;
    HairBsdf bsdf = hairBsdfCreate(params);
    vec3 wo = vec3(q.wo[0], q.wo[1], q.wo[2]);

    vec3 wi, f, weight;
    float pdf;
    int lobe = -1;
    if (SAMPLE_MODE) {
        HairSample s = hairBsdfSample(bsdf, wo, vec4(q.u[0], q.u[1], q.u[2], q.u[3]));
        wi = s.wi; f = s.f; pdf = s.pdf; weight = s.weight; lobe = s.lobe;
    } else {
        wi = vec3(q.wi[0], q.wi[1], q.wi[2]);
        HairEvaluation e = hairBsdfEvaluate(bsdf, wo, wi);
        f = e.f; pdf = e.pdf;
        weight = hairEvaluationWeight(e, wi);
    }

    BsdfResultRecord r;
    r.f = float[3](f.x, f.y, f.z);
    r.pdf = pdf;
    r.wi = float[3](wi.x, wi.y, wi.z);
    r.weight = float[3](weight.x, weight.y, weight.z);
    r.lobe = float(lobe);
    r.pad = 0.0;
    results[i] = r;
}
