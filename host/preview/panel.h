// The preview's Dear ImGui panel: progress, the look-development
// parameters, plots of the hair BSDF's lobes and the controls' help.
#pragma once

#include <string>

#include "preview/look_dev.h"
#include "io/scene.h"

namespace hairvk {

struct PanelStatus {
  std::string device;
  uint32_t spp = 0;
  double samplesPerSecond = 0;
  double framesPerSecond = 0;
  // The view direction against a fibre along the scene's up: the lobe
  // plots' sin(theta_o).
  double viewSinTheta = 0;
  std::string message;  // the last save, or why the last change was refused
};

// Draws the panel for `scene` (the scene as edited so far; with a hair
// material and a light, as lookDevOf requires) inside the
// current ImGui frame. A parameter changed by the user is written into
// `lookDev` and the result is true: the caller applies it (applyLookDev).
// Picking another material or light reloads `lookDev` from `scene` and
// returns false: nothing changed.
bool drawPanel(const Scene& scene, LookDev& lookDev, const PanelStatus& status);

}  // namespace hairvk
