// qmocap-synth SCENE.yaml -o SEQ_DIR [--frames N] [--size WxH]
//              [--backend osmesa|egl] [--seed S] [--force] [--quiet]
// Renders a scene into a benchmark sequence folder (docs/sequence-format.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <regex>
#include <string>

#include "synth/synth.h"
#include "tracker/model/error.h"
#include "tracker/model/version.h"

namespace {

int Run(int argc, char** argv) {
  using namespace qmocap;
  CLI::App app{
      "Renders a scene file into a benchmark sequence: frames, ground-truth "
      "poses, joints, part masks and depth (docs/sequence-format.md)."};
  app.set_version_flag("--version", std::string("qmocap-synth ") + kVersion);
  synth::SynthOptions options;
  std::string size, backend;
  int frames = 0;
  std::uint64_t seed = 0;
  app.add_option("SCENE", options.scene_path, "scene file (scenes/README.md)")
      ->required();
  app.add_option("-o,--output", options.out_dir, "sequence folder to create")
      ->required();
  auto* frames_opt = app.add_option("--frames", frames,
                                    "number of frames (overrides the scene)");
  auto* size_opt =
      app.add_option("--size", size, "image size WxH; K is rescaled");
  auto* backend_opt =
      app.add_option("--backend", backend, "osmesa (default) or egl")
          ->check(CLI::IsMember({"osmesa", "egl"}));
  auto* seed_opt =
      app.add_option("--seed", seed, "random seed (overrides the scene)");
  app.add_option("--threads", options.threads,
                 "writer threads (0 = hardware); output does not depend on it");
  app.add_option("--png-level", options.png_compression,
                 "PNG compression level 0-9");
  app.add_flag("--force", options.force, "replace an existing SEQ_DIR");
  app.add_flag("--quiet", options.quiet, "no progress or log lines");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return e.get_exit_code() == 0 ? 0 : (code == 0 ? 0 : kExitBadInput);
  }
  if (*frames_opt) options.overrides.frames = frames;
  if (*seed_opt) options.overrides.seed = seed;
  if (*backend_opt) options.backend = synth::ParseBackend(backend);
  if (*size_opt) {
    std::smatch m;
    if (!std::regex_match(size, m, std::regex(R"((\d{1,5})x(\d{1,5}))"))) {
      throw InputError("", "--size",
                       "must be WxH, e.g. 640x480; got '" + size + "'");
    }
    options.overrides.width = std::stoi(m[1]);
    options.overrides.height = std::stoi(m[2]);
  }
  const synth::SynthSummary s = synth::RunSynth(options);
  if (!options.quiet) {
    std::fprintf(
        stderr,
        "qmocap-synth: wrote %d frames to %s in %.2f s (%.1f frames/s, "
        "render %.1f frames/s)\n",
        s.frames, s.out_dir.c_str(), s.seconds, s.FramesPerSecond(),
        s.render_seconds > 0 ? s.frames / s.render_seconds : 0.0);
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const qmocap::InputError& e) {
    std::fprintf(stderr, "qmocap-synth: error: %s\n", e.what());
    return qmocap::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qmocap-synth: error: %s\n", e.what());
    return qmocap::kExitBadInput;
  }
}
