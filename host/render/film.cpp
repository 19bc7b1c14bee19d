#include "render/film.h"

namespace hairvk {

RgbImage Film::mean() const {
  RgbImage image;
  image.width = width;
  image.height = height;
  image.pixels.resize(sum.size());
  for (size_t i = 0; i < sum.size(); ++i)
    image.pixels[i] = samplesPerPixel > 0 ? glm::vec3(sum[i] / double(samplesPerPixel)) : glm::vec3(0);
  return image;
}

}  // namespace hairvk
