#include "tracker/pf/hand_proposals.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "tracker/model/error.h"
#include "tracker/model/kinematics.h"
#include "tracker/pf/depth_flip.h"

namespace qmocap::pf {
namespace {

// The channel bin of a value of `bins` (ImageFeatures::bins).
int BinOf(unsigned char v, int nbins, bool soft) {
  return soft ? v * nbins / 256 : v;
}

}  // namespace

void HandProposalOptions::Check(const std::string& source) const {
  if (peaks < 0 || peaks > 16) {
    throw InputError(source, "filter.search.hand_proposals.peaks",
                     "must be in 0..16, got " + std::to_string(peaks));
  }
  if (!std::isfinite(ratio_cap) || ratio_cap <= 0.0) {
    throw InputError(
        source, "filter.search.hand_proposals.ratio_cap",
        "must be a finite number > 0, got " + std::to_string(ratio_cap));
  }
  if (!std::isfinite(min_score) || min_score <= 0.0 || min_score > ratio_cap) {
    throw InputError(
        source, "filter.search.hand_proposals.min_score",
        "must be in (0, ratio_cap], got " + std::to_string(min_score));
  }
  if (step_px < 1 || step_px > 16) {
    throw InputError(source, "filter.search.hand_proposals.step_px",
                     "must be in 1..16, got " + std::to_string(step_px));
  }
  if (!std::isfinite(swivel_rad) || swivel_rad < 0.0 || swivel_rad > 3.2) {
    throw InputError(source, "filter.search.hand_proposals.swivel_rad",
                     "must be in [0, 3.2], got " + std::to_string(swivel_rad));
  }
  if (!std::isfinite(skip_hand_fraction) || skip_hand_fraction < 0.0) {
    throw InputError(source, "filter.search.hand_proposals.skip_hand_fraction",
                     "must be a finite number >= 0, got " +
                         std::to_string(skip_hand_fraction));
  }
}

std::optional<Eigen::Vector4d> ArmForHandPixel(const Model& model,
                                               const Camera& camera, Side side,
                                               const Eigen::Vector4d& start,
                                               const Eigen::Vector2d& target_px,
                                               const Eigen::Vector4d& pull_rad,
                                               double tolerance_px) {
  const int first = FirstDof(side);
  std::array<bool, 4> free{};
  Eigen::Vector4d lo, hi;
  for (int j = 0; j < 4; ++j) {
    free[j] = !model.fixed[first + j];
    lo[j] = model.limits[first + j].min;
    hi[j] = model.limits[first + j].max;
  }
  const Eigen::Vector4d w_pull = pull_rad.cwiseInverse();
  // Residuals: the image error (2, pixels) and the pull (4).
  using Residual = Eigen::Matrix<double, 6, 1>;
  const auto residual = [&](const Eigen::Vector4d& x, Residual* r) {
    const auto uv = camera.Project(HandCentre(model, side, x));
    if (!uv) return false;
    r->head<2>() = *uv - target_px;
    r->tail<4>() = w_pull.cwiseProduct(x - start);
    return true;
  };
  Eigen::Vector4d x = start.cwiseMax(lo).cwiseMin(hi);
  Residual r;
  if (!residual(x, &r)) return std::nullopt;
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  constexpr double kStep = 1e-6;
  constexpr int kMaxIterations = 40;
  bool converged = false;
  for (int it = 0; it < kMaxIterations && !converged; ++it) {
    Eigen::Matrix<double, 6, 4> jac = Eigen::Matrix<double, 6, 4>::Zero();
    for (int j = 0; j < 4; ++j) {
      if (!free[j]) continue;
      Eigen::Vector4d xp = x;
      xp[j] += kStep;
      Residual rp;
      if (!residual(xp, &rp)) return std::nullopt;
      jac.col(j) = (rp - r) / kStep;
    }
    const Eigen::Matrix4d jtj = jac.transpose() * jac;
    const Eigen::Vector4d jtr = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix4d a = jtj;
      for (int j = 0; j < 4; ++j) {
        a(j, j) = free[j] ? a(j, j) * (1.0 + lambda) + 1e-9 : 1.0;
      }
      Eigen::Vector4d dx = a.ldlt().solve(-jtr);
      for (int j = 0; j < 4; ++j) {
        if (!free[j]) dx[j] = 0.0;
      }
      const Eigen::Vector4d xn = (x + dx).cwiseMax(lo).cwiseMin(hi);
      Residual rn;
      if (residual(xn, &rn) && rn.squaredNorm() < cost) {
        const double drop = cost - rn.squaredNorm();
        x = xn;
        r = rn;
        cost = rn.squaredNorm();
        lambda = std::max(1e-7, lambda * 0.3);
        improved = true;
        converged = drop < 1e-8 * (1.0 + cost);
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  if (!(r.head<2>().norm() <= tolerance_px)) return std::nullopt;
  return x;
}

HandProposer::HandProposer(const Model& model, const Camera& camera,
                           HandProposalOptions options)
    : model_(model), camera_(camera), options_(options) {
  options_.Check();
}

void HandProposer::SetReference(Side side, const ColourHistogram& reference) {
  reference_[static_cast<int>(side)] = reference;
}

void HandProposer::PrepareCells(const cv::Mat& bins, int nbins, bool soft) {
  const int step = options_.step_px;
  const int gw = (bins.cols + step - 1) / step;
  const int gh = (bins.rows + step - 1) / step;
  cells_.create(gh, gw, CV_8UC3);
  for (auto& h : frame_h_) h.fill(0.0);
  for (int gy = 0; gy < gh; ++gy) {
    const unsigned char* row = bins.ptr<unsigned char>(gy * step);
    unsigned char* out = cells_.ptr<unsigned char>(gy);
    for (int gx = 0; gx < gw; ++gx) {
      const unsigned char* px = row + 3 * gx * step;
      for (int c = 0; c < 3; ++c) {
        const int b = BinOf(px[c], nbins, soft);
        out[3 * gx + c] = static_cast<unsigned char>(b);
        frame_h_[c][b] += 1.0;
      }
    }
  }
}

void HandProposer::ScoreMap(int nbins, Side side, int window_cells) {
  const int i = static_cast<int>(side);
  const int gw = cells_.cols;
  const int gh = cells_.rows;
  const double count = static_cast<double>(gw) * gh;
  const ColourHistogram& ref = *reference_[i];
  std::array<std::array<double, kMaxColourBins>, 3> q{};
  for (int c = 0; c < 3; ++c) {
    for (int b = 0; b < nbins; ++b) {
      q[c][b] =
          frame_h_[c][b] > 0.0 ? ref.h[c][b] * count / frame_h_[c][b] : 0.0;
    }
  }
  const auto ratio = [&](const unsigned char* b) {
    const double v = q[0][b[0]] * q[1][b[1]] * q[2][b[2]];
    return static_cast<float>(std::min(options_.ratio_cap, v));
  };
  ratio_.create(gh, gw, CV_32F);
  // Few bins: one table entry per colour.
  constexpr int kMaxTableBins = 16;
  if (nbins <= kMaxTableBins) {
    table_.resize(static_cast<std::size_t>(nbins) * nbins * nbins);
    for (int b0 = 0; b0 < nbins; ++b0) {
      for (int b1 = 0; b1 < nbins; ++b1) {
        for (int b2 = 0; b2 < nbins; ++b2) {
          const unsigned char b[3] = {static_cast<unsigned char>(b0),
                                      static_cast<unsigned char>(b1),
                                      static_cast<unsigned char>(b2)};
          table_[(b0 * nbins + b1) * nbins + b2] = ratio(b);
        }
      }
    }
    for (int gy = 0; gy < gh; ++gy) {
      const unsigned char* row = cells_.ptr<unsigned char>(gy);
      float* out = ratio_.ptr<float>(gy);
      for (int gx = 0; gx < gw; ++gx) {
        const unsigned char* b = row + 3 * gx;
        out[gx] = table_[(b[0] * nbins + b[1]) * nbins + b[2]];
      }
    }
  } else {
    for (int gy = 0; gy < gh; ++gy) {
      const unsigned char* row = cells_.ptr<unsigned char>(gy);
      float* out = ratio_.ptr<float>(gy);
      for (int gx = 0; gx < gw; ++gx) out[gx] = ratio(row + 3 * gx);
    }
  }
  cv::integral(ratio_, integral_, CV_64F);
  score_.create(gh, gw, CV_32F);
  const int h = window_cells;
  for (int gy = 0; gy < gh; ++gy) {
    const int y0 = std::max(0, gy - h);
    const int y1 = std::min(gh, gy + h + 1);
    const double* top = integral_.ptr<double>(y0);
    const double* bottom = integral_.ptr<double>(y1);
    float* out = score_.ptr<float>(gy);
    for (int gx = 0; gx < gw; ++gx) {
      const int x0 = std::max(0, gx - h);
      const int x1 = std::min(gw, gx + h + 1);
      const double sum = bottom[x1] - bottom[x0] - top[x1] + top[x0];
      out[gx] = static_cast<float>(sum / ((y1 - y0) * (x1 - x0)));
    }
  }
}

void HandProposer::Propose(const cv::Mat& bins, int nbins, bool soft,
                           const Pose& from, std::vector<Pose>* poses,
                           std::vector<Side>* sides) {
  poses->clear();
  sides->clear();
  for (auto& p : peaks_) p.clear();
  for (auto& p : side_poses_) p.clear();
  if (!options_.enabled || options_.peaks == 0 || bins.empty()) return;
  PrepareCells(bins, nbins, soft);
  const Kinematics kin = ForwardKinematics(model_, from);
  const double f = camera_.K(0, 0);
  const int step = options_.step_px;
  // The head, skin as well, is left out: its image disc.
  const Eigen::Isometry3d& world_from_head =
      kin.world_from_part[Index(PartId::kHead)];
  const Eigen::Vector3d head_centre =
      world_from_head *
      Eigen::Vector3d(0.0, 0.0, 0.5 * model_.head.body.length);
  const Eigen::Vector3d head_in_camera =
      camera_.camera_from_world * head_centre;
  std::optional<Eigen::Vector2d> head_px;
  double head_radius_px = 0.0;
  if (head_in_camera.z() > 1e-6) {
    head_px = camera_.ProjectInCamera(head_in_camera);
    const double r = std::max(
        0.5 * model_.head.body.length,
        model_.head.body.radius0 * std::max(1.0, model_.head.body.aspect));
    head_radius_px = 1.2 * f * r / head_in_camera.z();
  }
  // Where the estimate puts each hand: a peak there is where the filter
  // already looks, for that arm or the other.
  std::array<std::optional<Eigen::Vector2d>, 2> estimated_hand;
  for (Side side : kSides) {
    estimated_hand[static_cast<int>(side)] = camera_.Project(
        HandCentre(model_, side, from.segment<4>(FirstDof(side))));
  }
  const auto propose_side = [&](Side side) {
    const int i = static_cast<int>(side);
    const int first = FirstDof(side);
    bool any_free = false;
    for (int j = 0; j < kDofsPerArm; ++j) any_free |= !model_.fixed[first + j];
    if (!any_free || !reference_[i] || reference_[i]->count == 0) return;
    const ArmDims& arm = model_.arms[i];
    const Eigen::Vector4d x0 = from.segment<4>(first);
    const Eigen::Vector3d hand_in_camera =
        camera_.camera_from_world * HandCentre(model_, side, x0);
    const Eigen::Vector3d shoulder_in_camera =
        camera_.camera_from_world * kin.arms[i].shoulder;
    if (hand_in_camera.z() <= 1e-6 || shoulder_in_camera.z() <= 1e-6 ||
        !estimated_hand[i]) {
      return;
    }
    // Sizes in the image at the hand's depth (the window) and the
    // shoulder's (the reach).
    const double hand_len_px = f * arm.hand.length / hand_in_camera.z();
    const double hand_width_px =
        f * (arm.hand.radius0 + arm.hand.radius1) / hand_in_camera.z();
    const int window_cells =
        std::max(1, static_cast<int>(std::lround(0.4 * hand_width_px / step)));
    ScoreMap(nbins, side, window_cells);
    const double reach_m =
        arm.upper_arm.length + arm.forearm.length + 0.5 * arm.hand.length;
    const double reach_px = 1.2 * f * reach_m / shoulder_in_camera.z();
    const Eigen::Vector2d shoulder_px =
        camera_.ProjectInCamera(shoulder_in_camera);
    const Eigen::Vector2d& hand_px = *estimated_hand[i];
    // Local maxima (3x3) within reach and off the head, best first.
    std::vector<ColourPeak> found;
    const int gw = score_.cols;
    const int gh = score_.rows;
    for (int gy = 0; gy < gh; ++gy) {
      const float* row = score_.ptr<float>(gy);
      for (int gx = 0; gx < gw; ++gx) {
        const float v = row[gx];
        if (!(v >= options_.min_score)) continue;
        bool top = true;
        for (int dy = -1; dy <= 1 && top; ++dy) {
          const int y = gy + dy;
          if (y < 0 || y >= gh) continue;
          const float* nrow = score_.ptr<float>(y);
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = gx + dx;
            if (x < 0 || x >= gw || (dx == 0 && dy == 0)) continue;
            // Ties go to the first in scan order.
            if (nrow[x] > v ||
                (nrow[x] == v && (dy < 0 || (dy == 0 && dx < 0)))) {
              top = false;
              break;
            }
          }
        }
        if (!top) continue;
        const Eigen::Vector2d px(gx * step, gy * step);
        if ((px - shoulder_px).norm() > reach_px) continue;
        if (head_px && (px - *head_px).norm() < head_radius_px) continue;
        found.push_back({px, v});
      }
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const ColourPeak& a, const ColourPeak& b) {
                       return a.score > b.score;
                     });
    // One peak per hand-sized neighbourhood.
    std::vector<ColourPeak>& kept = peaks_[i];
    for (const ColourPeak& p : found) {
      bool near = false;
      for (const ColourPeak& k : kept) {
        near |= (k.px - p.px).norm() < hand_len_px;
      }
      if (!near) kept.push_back(p);
      if (static_cast<int>(kept.size()) >= 4 * options_.peaks) break;
    }
    // Starts: the estimate's arm turning its forearm about the elbow (the
    // upper arm held), or moving as a whole; then the same with the elbow
    // nearly straight and bent (other depths of the hand).
    const Eigen::Vector4d forearm_pull(0.1, 0.1, 2.0, 2.0);
    const Eigen::Vector4d whole_pull = Eigen::Vector4d::Constant(2.0);
    std::vector<std::pair<Eigen::Vector4d, Eigen::Vector4d>> starts = {
        {x0, forearm_pull},
        {x0, whole_pull},
        {x0, forearm_pull},
        {x0, whole_pull}};
    if (!model_.fixed[first + 3]) {
      starts[2].first[3] = 0.35;
      starts[3].first[3] = 1.6;
    }
    if (initial_) starts.push_back({initial_->segment<4>(first), whole_pull});
    int used = 0;
    for (const ColourPeak& p : kept) {
      if (used >= options_.peaks) break;
      const double skip = options_.skip_hand_fraction * hand_len_px;
      if ((p.px - hand_px).norm() < skip ||
          (estimated_hand[1 - i] &&
           (p.px - *estimated_hand[1 - i]).norm() < skip)) {
        continue;
      }
      ++used;
      std::vector<Eigen::Vector4d> solutions;
      for (const auto& [s, pull] : starts) {
        const auto x = ArmForHandPixel(model_, camera_, side, s, p.px, pull);
        if (!x) continue;
        bool same = false;
        for (const Eigen::Vector4d& o : solutions) {
          same |= (o - *x).cwiseAbs().maxCoeff() < 0.05;
        }
        if (same) continue;
        solutions.push_back(*x);
        Pose pose = from;
        pose.segment<4>(first) = *x;
        side_poses_[i].push_back(pose);
        // The same hand with the elbow swung about the shoulder-hand axis:
        // the one DOF the hand's position leaves free.
        if (options_.swivel_rad > 0.0) {
          const Kinematics at = ForwardKinematics(model_, pose);
          const ArmJoints& j = at.arms[i];
          const Eigen::Vector3d axis =
              (HandCentre(model_, side, *x) - j.shoulder).normalized();
          for (const double angle :
               {-options_.swivel_rad, options_.swivel_rad}) {
            const Eigen::AngleAxisd turn(angle, axis);
            const auto y = ArmInverseKinematics(
                model_, side, j.shoulder + turn * (j.elbow - j.shoulder),
                j.shoulder + turn * (j.wrist - j.shoulder), *x);
            if (!y) continue;
            Pose swung = pose;
            swung.segment<4>(first) = *y;
            side_poses_[i].push_back(swung);
          }
        }
      }
    }
  };
  for (Side side : kSides) propose_side(side);
  for (Side side : kSides) {
    const std::vector<Pose>& mine = side_poses_[static_cast<int>(side)];
    poses->insert(poses->end(), mine.begin(), mine.end());
    sides->insert(sides->end(), mine.size(), side);
  }
}

}  // namespace qmocap::pf
