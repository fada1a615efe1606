#include "patch_agreement.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "silhouette.hpp"
#include "util/parallel.hpp"

namespace phenorig::recon {
namespace {

// The patch's grey values where its samples project in one view; false when the view cannot
// judge it (see PlaneAgreement).
bool SamplePatch(const CarveView& view, const cv::Mat& grey, const ViewGeometry& g, const std::vector<Eigen::Vector3d>& points,
                 double texture_min, std::vector<float>& values) {
  values.resize(points.size());
  size_t plant = 0;
  double sum = 0, sq = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d c = g.ToCamera(points[i]);
    if (c.z() <= 1e-3) return false;
    const double u = view.camera.fx * c.x() / c.z() + view.camera.cx, v = view.camera.fy * c.y() / c.z() + view.camera.cy;
    const float value = SampleBilinear(grey, u, v);
    if (std::isnan(value)) return false;
    values[i] = value;
    sum += value;
    sq += double(value) * value;
    plant += view.classes.at<uint8_t>(static_cast<int>(std::lround(v)), static_cast<int>(std::lround(u))) == kPlant;
  }
  const double n = static_cast<double>(points.size());
  return plant * 4 >= points.size() * 3 && sq / n - (sum / n) * (sum / n) >= texture_min * texture_min;
}

}  // namespace

ViewGeometry ViewGeometry::Of(const CarveView& view) {
  return {view.table_to_camera.linear(), view.table_to_camera.translation(), view.table_to_camera.inverse().translation()};
}

cv::Mat HighPassedGrey(const CarveView& view, double sigma_px) {
  cv::Mat g, smooth, out;
  cv::cvtColor(view.rgb, g, cv::COLOR_RGB2GRAY);
  g.convertTo(g, CV_16S);
  cv::GaussianBlur(g, smooth, cv::Size(0, 0), sigma_px);
  cv::Mat(g - smooth + 128).convertTo(out, CV_8U);
  return out;
}

PreparedViews PrepareViews(const std::vector<CarveView>& views, double high_pass_sigma_px) {
  PreparedViews out{std::vector<cv::Mat>(views.size()), std::vector<ViewGeometry>(views.size())};
  ParallelDynamic(views.size(), 1, [&](size_t b, size_t e) {
    for (size_t v = b; v < e; ++v) {
      out.grey[v] = HighPassedGrey(views[v], high_pass_sigma_px);
      out.geometry[v] = ViewGeometry::Of(views[v]);
    }
  });
  return out;
}

float SampleBilinear(const cv::Mat& grey, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= grey.cols || y0 + 1 >= grey.rows) return std::nanf("");
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const uint8_t* r0 = grey.ptr<uint8_t>(y0) + x0;
  const uint8_t* r1 = grey.ptr<uint8_t>(y0 + 1) + x0;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

double Ncc(const std::vector<float>& a, const std::vector<float>& b) {
  const double n = static_cast<double>(a.size());
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sa += a[i], sb += b[i];
    saa += double(a[i]) * a[i], sbb += double(b[i]) * b[i], sab += double(a[i]) * b[i];
  }
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  if (va <= 0 || vb <= 0) return 0;
  return (sab - sa * sb / n) / std::sqrt(va * vb);
}

std::vector<std::vector<size_t>> Partners(const std::vector<ViewGeometry>& g, double angle_deg) {
  std::vector<std::vector<size_t>> out(g.size());
  for (size_t r = 0; r < g.size(); ++r) {
    const Eigen::Vector2d a = g[r].centre.head<2>();
    double best[2] = {1e9, 1e9};
    size_t pick[2] = {g.size(), g.size()};
    for (size_t v = 0; v < g.size(); ++v) {
      if (v == r) continue;
      const Eigen::Vector2d b = g[v].centre.head<2>();
      const double angle = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)) * 180 / M_PI;  // signed, about +z
      const int side = angle > 0;
      const double off = std::abs(std::abs(angle) - angle_deg);
      if (std::abs(angle) < angle_deg / 2 || std::abs(angle) > 2 * angle_deg || off >= best[side]) continue;
      best[side] = off, pick[side] = v;
    }
    for (size_t p : pick)
      if (p < g.size()) out[r].push_back(p);
  }
  return out;
}

double PlaneAgreement(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b, int r, size_t ref,
                      const std::vector<size_t>& partners, const PatchViews& pv, PatchScratch& s) {
  s.points.clear();
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) s.points.push_back(x + dx * a + dy * b);
  if (partners.empty() || !SamplePatch(pv.views[ref], pv.grey[ref], pv.geometry[ref], s.points, pv.texture_min, s.reference))
    return -1;
  double sum = 0;
  for (size_t p : partners) {
    if (!SamplePatch(pv.views[p], pv.grey[p], pv.geometry[p], s.points, pv.texture_min, s.other)) return -1;
    sum += Ncc(s.reference, s.other);
  }
  return sum / static_cast<double>(partners.size());
}

}  // namespace phenorig::recon
