#include "tracker/model/pose_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "tracker/model/error.h"
#include "tracker/model/output.h"

namespace qmocap {

std::string FormatDouble(double value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

std::optional<double> ParseDouble(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) {
    text.remove_prefix(1);
  }
  while (!text.empty() &&
         (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) {
    text.remove_suffix(1);
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double v = 0.0;
  const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size() ||
      !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

namespace {

std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string Trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' '))
    s.remove_suffix(1);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  return std::string(s);
}

}  // namespace

PoseTable ReadPoseCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open file");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path, "", "file is empty");
  const auto header = Split(line);
  if (header.size() != kNumDofs + 1 || Trim(header[0]) != "frame") {
    throw InputError(path + ":1", "header",
                     "expected 'frame' and the " + std::to_string(kNumDofs) +
                         " DOF columns, got " + std::to_string(header.size()) +
                         " columns");
  }
  for (int i = 0; i < kNumDofs; ++i) {
    if (Trim(header[i + 1]) != kDofNames[i]) {
      throw InputError(path + ":1", "column " + std::to_string(i + 2),
                       "expected '" + std::string(kDofNames[i]) + "', got '" +
                           Trim(header[i + 1]) + "'");
    }
  }
  PoseTable table;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const auto cells = Split(line);
    const std::string where = path + ":" + std::to_string(line_no);
    if (cells.size() != kNumDofs + 1) {
      throw InputError(where, "",
                       "expected " + std::to_string(kNumDofs + 1) +
                           " values, got " + std::to_string(cells.size()));
    }
    const std::string frame_text = Trim(cells[0]);
    int frame = -1;
    const auto res = std::from_chars(
        frame_text.data(), frame_text.data() + frame_text.size(), frame);
    if (res.ec != std::errc() ||
        res.ptr != frame_text.data() + frame_text.size() || frame < 0) {
      throw InputError(
          where, "frame",
          "must be a non-negative integer, got '" + frame_text + "'");
    }
    if (!table.frames.empty() && frame <= table.frames.back()) {
      throw InputError(where, "frame",
                       "frames must be strictly increasing, got " +
                           std::to_string(frame) + " after " +
                           std::to_string(table.frames.back()));
    }
    Pose pose;
    for (int i = 0; i < kNumDofs; ++i) {
      const auto v = ParseDouble(cells[i + 1]);
      if (!v) {
        throw InputError(
            where, std::string(kDofNames[i]),
            "must be a finite number, got '" + Trim(cells[i + 1]) + "'");
      }
      pose[i] = *v;
    }
    table.frames.push_back(frame);
    table.poses.push_back(pose);
  }
  return table;
}

void WritePoseCsv(const std::string& path, const PoseTable& table) {
  std::string out = "frame";
  for (auto name : kDofNames) {
    out += ',';
    out += name;
  }
  out += '\n';
  for (std::size_t r = 0; r < table.frames.size(); ++r) {
    out += std::to_string(table.frames[r]);
    for (int i = 0; i < kNumDofs; ++i) {
      out += ',';
      out += FormatDouble(table.poses[r][i]);
    }
    out += '\n';
  }
  WriteFileAtomic(path, out);
}

}  // namespace qmocap
