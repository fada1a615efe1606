// Whether views agree on a small piece of surface: a planar patch of sample points in the table
// frame, projected into a reference view and its partners, compared by the normalised cross-
// correlation (NCC) of their high-passed grey values. Photo-consistency carving asks it along
// rays into the hull; surface refinement asks it along a surface point's best view's ray.
//
// NCC ignores the gain and offset between views, which change with the light as the table
// turns; high-passing takes out the shading and a texture's coarse blotches, which change slowly
// across a patch and correlate under any small shift, so what is left moves with the surface.
#pragma once
#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <vector>

#include "carve_view.hpp"

namespace phenorig::recon {

struct ViewGeometry {
  Eigen::Matrix3d rotation;             // table to camera
  Eigen::Vector3d translation, centre;  // centre: the camera's, in the table frame

  static ViewGeometry Of(const CarveView& view);
  Eigen::Vector3d ToCamera(const Eigen::Vector3d& table) const { return rotation * table + translation; }
};

// The view's grey image less its Gaussian blur of sigma_px, offset to 128 (CV_8U).
cv::Mat HighPassedGrey(const CarveView& view, double sigma_px);

// The views made ready for comparing patches, in parallel: each one's HighPassedGrey and geometry.
struct PreparedViews {
  std::vector<cv::Mat> grey;
  std::vector<ViewGeometry> geometry;
};
PreparedViews PrepareViews(const std::vector<CarveView>& views, double high_pass_sigma_px);

// For each view, the two views nearest `angle_deg` round the table axis from it, one either side
// (none on a side with no view between half and twice that angle).
std::vector<std::vector<size_t>> Partners(const std::vector<ViewGeometry>& geometry, double angle_deg);

double Ncc(const std::vector<float>& a, const std::vector<float>& b);

struct PatchScratch {
  std::vector<Eigen::Vector3d> points;
  std::vector<float> reference, other;
};

// The patch a (2r+1)^2 grid centred at x with steps `a` and `b` (table frame). Its mean NCC
// between the reference view and each partner, or -1 when one of them cannot judge it: the patch
// leaves the image, a quarter of it lies off the plant (across a leaf's edge), or its grey values'
// standard deviation is under texture_min (nothing to correlate).
struct PatchViews {
  const std::vector<CarveView>& views;
  const std::vector<cv::Mat>& grey;  // HighPassedGrey of each view
  const std::vector<ViewGeometry>& geometry;
  double texture_min = 3;
};
double PlaneAgreement(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b, int r, size_t ref,
                      const std::vector<size_t>& partners, const PatchViews& pv, PatchScratch& scratch);

// Bilinear value of a CV_8U image at (x, y), or NaN outside it.
float SampleBilinear(const cv::Mat& grey, double x, double y);

}  // namespace phenorig::recon
