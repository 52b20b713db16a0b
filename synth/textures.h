// Procedural images: the clothing and skin textures of the parts and the
// cluttered backgrounds. All are display-referred 8-bit RGB (cv::Mat CV_8UC3
// in R, G, B order) and fully determined by their inputs and seed.
#ifndef QMOCAP_SYNTH_TEXTURES_H_
#define QMOCAP_SYNTH_TEXTURES_H_

#include <cstdint>
#include <opencv2/core.hpp>

#include "synth/scene.h"
#include "tracker/model/model.h"

namespace qmocap::synth {

// The texture of one part, u around the axis (columns), v along it (rows, row
// 0 at z = 0). Pattern sizes follow the material's scale in metres on the
// part's surface.
cv::Mat MakePartTexture(const Material& material, const PartShape& shape,
                        std::uint64_t seed);

// The background as seen by the camera, width x height, before lighting,
// exposure and gamma. Throws InputError when an image file cannot be read.
cv::Mat MakeBackground(const Background& background, int width, int height,
                       std::uint64_t seed);

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_TEXTURES_H_
