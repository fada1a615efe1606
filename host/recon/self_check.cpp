#include "self_check.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "silhouette.hpp"
#include "util/parallel.hpp"

namespace phenorig::recon {

namespace {

std::string Percent(double share) {
  char text[16];
  std::snprintf(text, sizeof text, "%.1f %%", 100 * share);
  return text;
}

// The mask less its connected pieces under `min_px` pixels: sensor noise on a dark backdrop
// puts single plant-coloured pixels everywhere, which no reconstruction should explain. A stem a
// pixel wide is one long piece, and stays.
cv::Mat WithoutSpeckles(const cv::Mat& mask, int min_px) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<uint8_t> keep(static_cast<size_t>(n), 0);
  for (int k = 1; k < n; ++k) keep[static_cast<size_t>(k)] = stats.at<int>(k, cv::CC_STAT_AREA) >= min_px ? 255 : 0;
  cv::Mat out(mask.size(), CV_8UC1);
  for (int y = 0; y < mask.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) o[x] = keep[static_cast<size_t>(l[x])];
  }
  return out;
}

}  // namespace

nlohmann::ordered_json SelfCheck::ToJson() const {
  nlohmann::ordered_json per_view = nlohmann::ordered_json::array();
  for (const ViewCheck& v : views)
    per_view.push_back({{"view", v.view}, {"plant_pixels", v.plant_pixels}, {"coverage", v.coverage}, {"outside", v.outside},
                        {"touches_edge", v.touches_edge}});
  nlohmann::ordered_json j = {{"coverage", coverage},
                              {"outside_share", outside_share},
                              {"views_touching_edge", views_touching_edge},
                              {"touches_volume", touches_volume},
                              {"suspect", suspect}};
  if (!reason.empty()) j["reason"] = reason;
  j["warnings"] = warnings;
  j["views"] = per_view;
  return j;
}

Silhouettes::Silhouettes(const std::vector<CarveView>& views, const SelfCheckOptions& o)
    : views_(views), options_(o), plant_(views.size()), near_plant_(views.size()) {
  const int grow = static_cast<int>(std::ceil(o.slack_px));
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * grow + 1, 2 * grow + 1});
  ParallelDynamic(views.size(), 1, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      plant_[i] = WithoutSpeckles(views[i].classes == kPlant, o.min_blob_px);
      cv::dilate(plant_[i], near_plant_[i], disc);
    }
  });
}

double Silhouettes::Support(const std::vector<Eigen::Vector3f>& points) const {
  size_t in_frame = 0, on = 0;
  for (size_t i = 0; i < views_.size(); ++i)
    for (const Eigen::Vector3f& p : points) {
      const Eigen::Vector3d c = views_[i].table_to_camera * p.cast<double>();
      if (c.z() <= 0) continue;
      const Eigen::Vector2d uv = views_[i].camera.Project(c);
      if (uv.x() < 0 || uv.y() < 0 || uv.x() >= near_plant_[i].cols || uv.y() >= near_plant_[i].rows) continue;
      ++in_frame;
      on += near_plant_[i].at<uint8_t>(static_cast<int>(uv.y()), static_cast<int>(uv.x())) != 0;
    }
  return in_frame > 0 ? static_cast<double>(on) / in_frame : 0.0;
}

SelfCheck Silhouettes::Check(const traits::Cloud& plant, double voxel_m, double volume_radius_m, double volume_z_min_m,
                             double volume_z_max_m) const {
  const std::vector<CarveView>& views = views_;
  const SelfCheckOptions& o = options_;
  SelfCheck out;
  out.views.resize(views.size());
  std::vector<size_t> covered(views.size(), 0), in_frame(views.size(), 0), off(views.size(), 0);
  ParallelDynamic(views.size(), 1, [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      const CarveView& v = views[i];
      const cv::Mat& plant_mask = plant_[i];
      const cv::Mat& near_plant = near_plant_[i];  // a projection inside it is on the silhouette
      cv::Mat splat = cv::Mat::zeros(plant_mask.size(), CV_8UC1);
      for (const Eigen::Vector3f& p : plant.xyz) {
        const Eigen::Vector3d c = v.table_to_camera * p.cast<double>();
        if (c.z() <= 0) continue;
        const Eigen::Vector2d uv = v.camera.Project(c);
        if (uv.x() < 0 || uv.y() < 0 || uv.x() >= plant_mask.cols || uv.y() >= plant_mask.rows) continue;
        ++in_frame[i];
        const int x = static_cast<int>(uv.x()), y = static_cast<int>(uv.y());
        if (near_plant.at<uint8_t>(y, x) == 0) ++off[i];
        // Each point stands for its voxel: a disc of the voxel's half side, at least a pixel across.
        const double r = std::max(0.7, v.camera.fx * voxel_m * 0.5 / c.z() + 0.5);
        cv::circle(splat, cv::Point2d(uv.x(), uv.y()), static_cast<int>(std::lround(r)), 255, cv::FILLED);
      }
      ViewCheck& check = out.views[i];
      check.view = static_cast<int>(i);
      check.plant_pixels = static_cast<size_t>(cv::countNonZero(plant_mask));
      covered[i] = static_cast<size_t>(cv::countNonZero(plant_mask & splat));
      check.coverage = check.plant_pixels > 0 ? static_cast<double>(covered[i]) / check.plant_pixels : 1.0;
      check.outside = in_frame[i] > 0 ? static_cast<double>(off[i]) / in_frame[i] : 0.0;
      const int w = plant_mask.cols, h = plant_mask.rows;
      check.touches_edge = cv::countNonZero(plant_mask.row(0)) + cv::countNonZero(plant_mask.row(h - 1)) +
                               cv::countNonZero(plant_mask.col(0)) + cv::countNonZero(plant_mask.col(w - 1)) > 0;
    }
  });
  size_t plant_pixels = 0, covered_pixels = 0, projections = 0, outside = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    plant_pixels += out.views[i].plant_pixels;
    covered_pixels += covered[i];
    projections += in_frame[i];
    outside += off[i];
    out.views_touching_edge += out.views[i].touches_edge;
  }
  out.coverage = plant_pixels > 0 ? static_cast<double>(covered_pixels) / plant_pixels : 0.0;
  out.outside_share = projections > 0 ? static_cast<double>(outside) / projections : 0.0;
  const double margin = 2 * voxel_m;
  for (const Eigen::Vector3f& p : plant.xyz)
    if (p.head<2>().norm() > volume_radius_m - margin || p.z() < volume_z_min_m + margin || p.z() > volume_z_max_m - margin) {
      out.touches_volume = true;
      break;
    }
  if (plant_pixels == 0) {
    out.suspect = true;
    out.reason = "no view shows plant-coloured pixels to check the cloud against";
  } else if (out.coverage < o.min_coverage) {
    std::vector<const ViewCheck*> worst;
    for (const ViewCheck& v : out.views) worst.push_back(&v);
    std::sort(worst.begin(), worst.end(), [](const ViewCheck* a, const ViewCheck* b) { return a->coverage < b->coverage; });
    std::string views_text;
    for (size_t k = 0; k < std::min<size_t>(3, worst.size()); ++k)
      views_text += (k ? ", " : "") + std::to_string(worst[k]->view) + " (" + Percent(worst[k]->coverage) + ")";
    out.suspect = true;
    out.reason = "the cloud explains " + Percent(out.coverage) + " of the plant's pixels in its frames (below " +
                 Percent(o.min_coverage) + "); worst views " + views_text;
  }
  if (out.touches_volume) out.warnings.push_back("the plant reaches the working volume's bounds (part of it may be cut off)");
  if (out.views_touching_edge > 0)
    out.warnings.push_back("the plant touches the frame's edge in " + std::to_string(out.views_touching_edge) + " of " +
                           std::to_string(views.size()) + " views (part of it may be out of view)");
  return out;
}

}  // namespace phenorig::recon
