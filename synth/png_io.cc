#include "synth/png_io.h"

#include <spng.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "tracker/model/error.h"

namespace qmocap::synth {

void PngOptions::Check() const {
  if (compression_level < 0 || compression_level > 9) {
    throw InputError(
        "", "png.compression_level",
        "must be in [0, 9], got " + std::to_string(compression_level));
  }
}

std::vector<unsigned char> EncodePng(const void* pixels, int width, int height,
                                     PngFormat format,
                                     const PngOptions& options) {
  struct CtxFree {
    void operator()(spng_ctx* c) const { spng_ctx_free(c); }
  };
  std::unique_ptr<spng_ctx, CtxFree> ctx(spng_ctx_new(SPNG_CTX_ENCODER));
  if (!ctx) throw std::runtime_error("spng_ctx_new failed");
  spng_set_option(ctx.get(), SPNG_ENCODE_TO_BUFFER, 1);
  spng_set_option(ctx.get(), SPNG_IMG_COMPRESSION_LEVEL,
                  options.compression_level);
  // No row filter: measured on suite frames it is the fastest choice for
  // all three images (colour frames come out about 10 % larger than with the
  // "up" filter, labels and depth about as small).
  spng_set_option(ctx.get(), SPNG_FILTER_CHOICE, SPNG_FILTER_CHOICE_NONE);
  spng_ihdr ihdr{};
  ihdr.width = static_cast<std::uint32_t>(width);
  ihdr.height = static_cast<std::uint32_t>(height);
  std::size_t bytes_per_pixel = 1;
  switch (format) {
    case PngFormat::kRgb8:
      ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR;
      ihdr.bit_depth = 8;
      bytes_per_pixel = 3;
      break;
    case PngFormat::kGray8:
      ihdr.color_type = SPNG_COLOR_TYPE_GRAYSCALE;
      ihdr.bit_depth = 8;
      break;
    case PngFormat::kGray16:
      ihdr.color_type = SPNG_COLOR_TYPE_GRAYSCALE;
      ihdr.bit_depth = 16;
      bytes_per_pixel = 2;
      break;
  }
  spng_set_ihdr(ctx.get(), &ihdr);
  const std::size_t size = bytes_per_pixel * static_cast<std::size_t>(width) *
                           static_cast<std::size_t>(height);
  int err = spng_encode_image(ctx.get(), pixels, size, SPNG_FMT_PNG,
                              SPNG_ENCODE_FINALIZE);
  if (err != 0) {
    throw std::runtime_error(std::string("PNG encoding failed: ") +
                             spng_strerror(err));
  }
  std::size_t len = 0;
  void* buffer = spng_get_png_buffer(ctx.get(), &len, &err);
  if (buffer == nullptr || err != 0) {
    throw std::runtime_error("PNG encoding returned no buffer");
  }
  const auto* bytes = static_cast<const unsigned char*>(buffer);
  std::vector<unsigned char> out(bytes, bytes + len);
  std::free(buffer);
  return out;
}

void WritePng(const std::filesystem::path& path, const void* pixels, int width,
              int height, PngFormat format, const PngOptions& options) {
  const std::vector<unsigned char> png =
      EncodePng(pixels, width, height, format, options);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr)
    throw InputError(path.string(), "", "cannot open for writing");
  const std::size_t written = std::fwrite(png.data(), 1, png.size(), f);
  const int closed = std::fclose(f);
  if (written != png.size() || closed != 0) {
    throw InputError(path.string(), "", "write failed (disk full?)");
  }
}

}  // namespace qmocap::synth
