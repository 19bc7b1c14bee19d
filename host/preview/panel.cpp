#include "preview/panel.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/constants.hpp>
#include <imgui.h>

#include "shading/bsdf_probe.h"

namespace hairvk {

namespace {

// A double parameter edited through ImGui's float slider.
bool sliderDouble(const char* label, double& value, float lo, float hi, const char* format = "%.3f") {
  float v = float(value);
  if (!ImGui::SliderFloat(label, &v, lo, hi, format)) return false;
  value = v;
  return true;
}

bool dragVector(const char* label, glm::dvec3& value, float speed, float lo, float hi, int components = 3) {
  float v[3] = {float(value.x), float(value.y), float(value.z)};
  const bool changed = components == 2 ? ImGui::DragFloat2(label, v, speed, lo, hi, "%.3f")
                                       : ImGui::DragFloat3(label, v, speed, lo, hi, "%.3f");
  if (changed) value = glm::dvec3(v[0], v[1], v[2]);
  return changed;
}

std::string lightName(const LightDesc& light, size_t index) {
  const char* type = light.type == LightType::Directional ? "directional"
                     : light.type == LightType::Sphere    ? "sphere"
                                                          : "environment";
  return std::to_string(index) + ": " + type;
}

// What switching the absorption's parametrization starts from: the present
// sigma_a as it is, else a mid brown or a mid grey.
glm::dvec3 startingValues(AbsorptionSource source, const MaterialDesc& material) {
  switch (source) {
    case AbsorptionSource::SigmaA: return material.sigmaA;
    case AbsorptionSource::Melanin: return {1.3, 0.2, 0};
    case AbsorptionSource::Color: return glm::dvec3(0.5);
  }
  return material.sigmaA;
}

bool drawMaterial(const Scene& scene, LookDev& lookDev) {
  std::string names;  // ImGui's combo items: zero-separated
  std::vector<uint32_t> hairMaterials;
  int current = 0;
  for (uint32_t i = 0; i < scene.materials.size(); ++i) {
    if (scene.materials[i].type != MaterialType::Hair) continue;
    if (i == lookDev.material) current = int(hairMaterials.size());
    hairMaterials.push_back(i);
    names += scene.materials[i].name + '\0';
  }
  if (ImGui::Combo("material", &current, names.c_str())) {
    lookDev = lookDevOf(scene, hairMaterials[size_t(current)], lookDev.light);
    return false;
  }
  bool changed = false;
  int source = int(lookDev.absorption);
  if (ImGui::Combo("absorption", &source, "sigma_a\0melanin\0color\0")) {
    lookDev.absorption = AbsorptionSource(source);
    lookDev.absorptionValues = startingValues(lookDev.absorption, scene.materials[lookDev.material]);
    changed = true;
  }
  switch (lookDev.absorption) {
    case AbsorptionSource::SigmaA:
      changed |= dragVector("sigma_a", lookDev.absorptionValues, 0.01f, 0, 100);
      break;
    case AbsorptionSource::Melanin:
      changed |= dragVector("eu-, pheomelanin", lookDev.absorptionValues, 0.01f, 0, 10, 2);
      break;
    case AbsorptionSource::Color: {
      float c[3] = {float(lookDev.absorptionValues.x), float(lookDev.absorptionValues.y),
                    float(lookDev.absorptionValues.z)};
      if (ImGui::ColorEdit3("color", c)) {
        // The colour inversion takes (0, 1].
        lookDev.absorptionValues = glm::max(glm::dvec3(c[0], c[1], c[2]), glm::dvec3(1e-3));
        changed = true;
      }
      break;
    }
  }
  changed |= sliderDouble("beta_m", lookDev.betaM, 0.01f, 1);
  changed |= sliderDouble("beta_n", lookDev.betaN, 0.01f, 1);
  changed |= sliderDouble("alpha_deg", lookDev.alphaDeg, -10, 10);
  changed |= sliderDouble("eta", lookDev.eta, 1.01f, 3);
  return changed;
}

bool drawLight(const Scene& scene, LookDev& lookDev) {
  std::string names;
  for (size_t i = 0; i < scene.lights.size(); ++i) names += lightName(scene.lights[i], i) + '\0';
  int current = int(lookDev.light);
  if (ImGui::Combo("light", &current, names.c_str())) {
    lookDev = lookDevOf(scene, lookDev.material, uint32_t(current));
    return false;
  }
  float intensity = float(lookDev.lightIntensity);
  bool changed = false;
  if (ImGui::DragFloat("intensity", &intensity, 0.01f * std::max(1.0f, intensity), 0, 1e4f, "%.3f")) {
    lookDev.lightIntensity = intensity;
    changed = true;
  }
  if (!lightHasDirection(scene.lights[lookDev.light])) return changed;
  // Azimuth about +y from +z, elevation above the x-z plane, in degrees.
  const glm::dvec3 d = lookDev.lightDirection;
  double azimuth = glm::degrees(std::atan2(d.x, d.z));
  double elevation = glm::degrees(std::asin(std::clamp(d.y, -1.0, 1.0)));
  const bool turned = sliderDouble("azimuth_deg", azimuth, -180, 180, "%.1f") |
                      sliderDouble("elevation_deg", elevation, -90, 90, "%.1f");
  if (turned) {
    const double a = glm::radians(azimuth), e = glm::radians(elevation);
    lookDev.lightDirection = {std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a)};
  }
  return changed || turned;
}

glm::dvec3 fibreDirection(double theta, double phi) {
  return {std::sin(theta), std::cos(theta) * std::cos(phi), std::cos(theta) * std::sin(phi)};
}

// The hair BSDF's f |wi.z| (luminance, averaged over h; the scene's pMax)
// for wo facing the fibre (phi_o = 90 degrees) at sin(theta_o) = sinThetaO:
// along theta_i in the plane of wo (R and TRT), or along phi_i on wo's cone
// (TT opposite).
std::vector<float> lobeCurve(const MaterialDesc& m, uint32_t explicitLobes, double sinThetaO, bool alongPhi) {
  constexpr int kPoints = 91, kOffsets = 16;
  const double thetaO = std::asin(std::clamp(sinThetaO, -1.0, 1.0)), phiO = glm::half_pi<double>();
  std::vector<BsdfQuery> queries;
  for (int i = 0; i < kPoints; ++i) {
    const double t = -1 + 2.0 * i / (kPoints - 1);
    const double thetaI = alongPhi ? -thetaO : t * glm::half_pi<double>() * 0.999;  // short of the poles
    const double phiI = alongPhi ? phiO + t * glm::pi<double>() : phiO;
    for (int k = 0; k < kOffsets; ++k) {
      BsdfQuery q;
      q.h = -1 + (2 * k + 1.0) / kOffsets;
      q.betaM = m.betaM;
      q.betaN = m.betaN;
      q.alpha = glm::radians(m.alphaDeg);
      q.eta = m.eta;
      q.sigmaA = m.sigmaA;
      q.explicitLobes = int(explicitLobes);
      q.wo = fibreDirection(thetaO, phiO);
      q.wi = fibreDirection(thetaI, phiI);
      queries.push_back(q);
    }
  }
  const std::vector<BsdfResult> results = probeBsdfCpu(queries, ProbeMode::Evaluate, Precision::Float);
  std::vector<float> curve(kPoints, 0.0f);
  for (size_t j = 0; j < results.size(); ++j) {
    const glm::dvec3 f = results[j].f;
    curve[j / kOffsets] += float((0.2126 * f.x + 0.7152 * f.y + 0.0722 * f.z) * std::abs(queries[j].wi.z) / kOffsets);
  }
  return curve;
}

void drawLobes(const MaterialDesc& material, uint32_t explicitLobes, double sinThetaO) {
  ImGui::Text("lobes, f |cos theta_i|, theta_o = %.1f deg", glm::degrees(std::asin(sinThetaO)));
  for (bool alongPhi : {false, true}) {
    const std::vector<float> curve = lobeCurve(material, explicitLobes, sinThetaO, alongPhi);
    ImGui::PlotLines(alongPhi ? "phi_i -180..180" : "theta_i -90..90", curve.data(), int(curve.size()), 0, nullptr,
                     0.0f, FLT_MAX, ImVec2(180, 50));
  }
}

}  // namespace

bool drawPanel(const Scene& scene, LookDev& lookDev, const PanelStatus& status) {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("hairvk preview", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  ImGui::Text("%u spp, %.2f Msamples/s, %.1f frames/s", status.spp, status.samplesPerSecond * 1e-6,
              status.framesPerSecond);
  ImGui::TextDisabled("%s", status.device.c_str());
  bool changed = false;
  ImGui::PushItemWidth(180);
  ImGui::Separator();
  changed |= drawMaterial(scene, lookDev);
  drawLobes(scene.materials[lookDev.material], scene.integrator.hairExplicitLobes, status.viewSinTheta);
  ImGui::Separator();
  changed |= drawLight(scene, lookDev);
  ImGui::PopItemWidth();
  if (!status.message.empty()) {
    ImGui::Separator();
    ImGui::PushTextWrapPos(360);
    ImGui::TextUnformatted(status.message.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::Separator();
  ImGui::TextDisabled("drag: orbit; middle or shift drag: pan; wheel: dolly\nR: reset view, S: save, Esc: quit");
  ImGui::End();
  return changed;
}

}  // namespace hairvk
