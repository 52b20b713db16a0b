// Lossless PNG encoding with libspng: 8-bit RGB frames, 8-bit label masks and
// 16-bit depth maps. The compression level trades file size against time;
// level 1 without row filters is the fastest that still compresses (a
// cluttered 640x480 frame: about 200 kB in 5 ms).
#ifndef QMOCAP_SYNTH_PNG_IO_H_
#define QMOCAP_SYNTH_PNG_IO_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace qmocap::synth {

enum class PngFormat { kRgb8, kGray8, kGray16 };

struct PngOptions {
  int compression_level = 1;  // zlib level 0..9
  void Check() const;
};

// Encodes a tightly packed, top-row-first image into PNG bytes.
// `pixels` holds width*height*channels samples (uint16 host order for kGray16).
std::vector<unsigned char> EncodePng(const void* pixels, int width, int height,
                                     PngFormat format,
                                     const PngOptions& options = {});

// Encodes and writes `path` (not atomically: the caller stages the folder).
// Throws InputError naming the file when the write fails.
void WritePng(const std::filesystem::path& path, const void* pixels, int width,
              int height, PngFormat format, const PngOptions& options = {});

}  // namespace qmocap::synth

#endif  // QMOCAP_SYNTH_PNG_IO_H_
