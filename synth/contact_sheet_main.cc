// qmocap-synth-sheet SEQ_DIR... -o SHEET.png [--frame K] [--columns C]
// A contact sheet: frame K of each sequence, scaled to 320 px wide and
// captioned with the scene name, in a grid. Used for docs/suite.png.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tracker/model/error.h"
#include "tracker/model/output.h"
#include "tracker/model/sequence.h"

int main(int argc, char** argv) {
  using namespace qmocap;
  CLI::App app{"Contact sheet of frame K of each sequence folder."};
  std::vector<std::string> dirs;
  std::string out;
  int frame = 0, columns = 4;
  bool force = false, quiet = false;
  std::uint64_t seed = 0;  // accepted for uniformity; the sheet is not random
  app.add_option("SEQ_DIR", dirs, "sequence folders")->required();
  app.add_option("-o,--output", out, "PNG to write")->required();
  app.add_option("--frame", frame, "frame index to show");
  app.add_option("--columns", columns, "images per row")
      ->check(CLI::Range(1, 16));
  app.add_flag("--force", force, "overwrite the output");
  app.add_flag("--quiet", quiet, "no log line");
  app.add_option("--seed", seed, "unused");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }
  try {
    CheckOverwrite(out, force);
    constexpr int kW = 320, kH = 240, kCaption = 22;
    const int rows = (static_cast<int>(dirs.size()) + columns - 1) / columns;
    cv::Mat sheet(rows * (kH + kCaption),
                  std::min<int>(columns, dirs.size()) * kW, CV_8UC3,
                  cv::Scalar(255, 255, 255));
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const std::string path = FramePath(dirs[i], frame).string();
      cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
      if (img.empty()) throw InputError(path, "", "cannot read the frame");
      cv::resize(img, img, cv::Size(kW, kH), 0, 0, cv::INTER_AREA);
      const int x = static_cast<int>(i % columns) * kW;
      const int y = static_cast<int>(i / columns) * (kH + kCaption);
      img.copyTo(sheet(cv::Rect(x, y + kCaption, kW, kH)));
      cv::putText(sheet, std::filesystem::path(dirs[i]).filename().string(),
                  cv::Point(x + 6, y + 16), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
    std::vector<unsigned char> png;
    cv::imencode(".png", sheet, png);
    WriteFileAtomic(out,
                    std::string_view(reinterpret_cast<const char*>(png.data()),
                                     png.size()));
    if (!quiet)
      std::fprintf(stderr, "qmocap-synth-sheet: wrote %s\n", out.c_str());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "qmocap-synth-sheet: error: %s\n", e.what());
    return kExitBadInput;
  }
}
