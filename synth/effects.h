// Camera effects applied to a rendered frame after readback. Exposure and
// gamma are applied by the renderer's shader, motion blur by averaging
// sub-frames (SequenceRenderer); this file holds the sensor-side ones:
// Gaussian noise, then JPEG re-encoding. Each is seeded by (seed, frame) only,
// so the result does not depend on which thread applies it.
#ifndef QMOCAP_SYNTH_EFFECTS_H_
#define QMOCAP_SYNTH_EFFECTS_H_

#include <cstdint>
#include <vector>

#include "synth/scene.h"

namespace qmocap::synth {

// True when ApplySensorEffects would change anything.
bool HasSensorEffects(const Effects& effects);

// `rgb` is width*height*3, top row first.
void ApplySensorEffects(const Effects& effects, std::uint64_t seed, int frame,
                        int width, int height, std::vector<std::uint8_t>* rgb);

// A 64-bit mix of a seed and counters (splitmix64 steps): per-item seeds.
std::uint64_t MixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0);

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_EFFECTS_H_
