#include "calibration.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "util/parallel.hpp"

namespace phenorig::recon {
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = M_PI / 180;

double Wrap180(double deg) { return std::remainder(deg, 360.0); }

Eigen::Isometry3d Pose(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.linear()(i, j) = r(i, j);
    t.translation()(i) = tvec[i];
  }
  return t;
}

void ToRvecTvec(const Eigen::Isometry3d& t, cv::Vec3d& rvec, cv::Vec3d& tvec) {
  cv::Matx33d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = t.linear()(i, j);
    tvec[i] = t.translation()(i);
  }
  cv::Rodrigues(r, rvec);
}

// The signed angle of rotation `r` about the direction `n` (degrees).
double SignedAngleAbout(const Eigen::Matrix3d& r, const Eigen::Vector3d& n) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() / kDeg * (aa.axis().dot(n) >= 0 ? 1 : -1);
}

struct Detected {
  std::string file;
  double angle_deg = 0;
  std::vector<cv::Point2f> corners;
};

}  // namespace

Result<CameraCalibration> CalibrateFromScan(const store::ScanFolder& scan, const Chessboard& b) {
  const cv::Size pattern(b.inner_cols, b.inner_rows);
  std::vector<cv::Point3f> object;
  for (int j = 0; j < b.inner_rows; ++j)
    for (int i = 0; i < b.inner_cols; ++i) object.emplace_back(static_cast<float>(i * b.square_m), static_cast<float>(j * b.square_m), 0.f);

  // Corners in every frame, on all cores.
  CameraCalibration out;
  std::vector<Detected> found(scan.frames.size());
  std::vector<std::string> why(scan.frames.size());
  std::vector<cv::Size> sizes(scan.frames.size());
  ParallelDynamic(scan.frames.size(), 1, [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      const std::string path = (fs::path(scan.dir) / scan.frames[k].file).string();
      const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
      if (gray.empty()) {
        why[k] = path + ": cannot read the image";
        continue;
      }
      std::vector<cv::Point2f> corners;
      if (!cv::findChessboardCorners(gray, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
        why[k] = scan.frames[k].file + ": no " + std::to_string(b.inner_cols) + "x" + std::to_string(b.inner_rows) + " board found";
        continue;
      }
      cv::cornerSubPix(gray, corners, cv::Size(7, 7), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.001));
      found[k] = {scan.frames[k].file, scan.frames[k].angle_deg, corners};
      sizes[k] = gray.size();  // per frame: the threads share nothing they write
    }
  });
  std::vector<Detected> views;
  cv::Size size;
  for (size_t k = 0; k < found.size(); ++k) {
    if (found[k].corners.empty()) {
      out.views_rejected.push_back(why[k]);
      continue;
    }
    views.push_back(found[k]);
    if (size.width == 0) size = sizes[k];
  }
  if (views.size() < 4)
    return Fail(ErrorCode::kInvalidArgument, scan.dir + ": the board was found in " + std::to_string(views.size()) + " of " +
                                                 std::to_string(scan.frames.size()) +
                                                 " frames; calibration needs 4 (is --board COLSxROWS its inner corners?)");

  // Intrinsics. First with the principal point at the image centre and square pixels, which
  // a flat board allows; freed below if the board's tilt varied enough to measure them.
  std::vector<std::vector<cv::Point3f>> objects(views.size(), object);
  std::vector<std::vector<cv::Point2f>> images;
  for (const auto& v : views) images.push_back(v.corners);
  const double f_guess = scan.camera.intrinsics.fx > 0 ? scan.camera.intrinsics.fx * size.width / std::max(1, scan.camera.intrinsics.width)
                                                        : size.width;
  cv::Mat k = (cv::Mat_<double>(3, 3) << f_guess, 0, (size.width - 1) / 2.0, 0, f_guess, (size.height - 1) / 2.0, 0, 0, 1);
  cv::Mat d = cv::Mat::zeros(1, 5, CV_64F);
  std::vector<cv::Vec3d> rvecs, tvecs;
  // Lens distortion shows towards the image's edges: corners that stay near the centre cannot
  // measure it (k2 wanders freely), so it is held at zero unless they reach 60 % of the way out.
  double reach = 0;
  const cv::Point2f centre((size.width - 1) / 2.f, (size.height - 1) / 2.f);
  for (const auto& v : views)
    for (const auto& p : v.corners) reach = std::max(reach, static_cast<double>(cv::norm(p - centre)));
  out.edge_reach = reach / (0.5 * std::hypot(size.width, size.height));
  out.distortion_fixed = out.edge_reach < 0.6;
  const int lens = out.distortion_fixed ? cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3 | cv::CALIB_ZERO_TANGENT_DIST
                                        : cv::CALIB_FIX_K3;
  const int fixed = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_PRINCIPAL_POINT | cv::CALIB_FIX_ASPECT_RATIO | lens;
  double rms = cv::calibrateCamera(objects, images, size, k, d, rvecs, tvecs, fixed);
  double max_tilt_deg = 0;
  const Eigen::Vector3d n0 = Pose(rvecs[0], tvecs[0]).linear().col(2);
  for (size_t i = 1; i < views.size(); ++i)
    max_tilt_deg = std::max(max_tilt_deg, std::acos(std::clamp(Pose(rvecs[i], tvecs[i]).linear().col(2).dot(n0), -1.0, 1.0)) / kDeg);
  out.principal_point_fixed = max_tilt_deg < 10;
  if (!out.principal_point_fixed)
    rms = cv::calibrateCamera(objects, images, size, k, d, rvecs, tvecs, cv::CALIB_USE_INTRINSIC_GUESS | lens);

  // The board's pose in each view. OpenCV orders a board's corners up to a half turn; a view
  // whose order turned over shows the board rotated by 180 deg more than the table turned:
  // such views are turned back, and views that fit neither way are left out.
  const double w = (b.inner_cols - 1) * b.square_m, h = (b.inner_rows - 1) * b.square_m;
  Eigen::Isometry3d half_turn = Eigen::Isometry3d::Identity();
  half_turn.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  half_turn.translation() = Eigen::Vector3d(w, h, 0);
  std::vector<Eigen::Isometry3d> poses;
  for (size_t i = 0; i < views.size(); ++i) poses.push_back(Pose(rvecs[i], tvecs[i]));
  std::vector<int> best_flip;
  size_t best_count = 0;
  for (int sign : {1, -1}) {
    std::vector<int> flip(views.size(), -1);
    flip[0] = 0;
    size_t count = 1;
    for (size_t i = 1; i < views.size(); ++i) {
      const double phi = SignedAngleAbout(poses[i].linear() * poses[0].linear().transpose(), n0);
      const double expected = sign * Wrap180(views[i].angle_deg - views[0].angle_deg);
      if (std::abs(Wrap180(phi - expected)) < 15) flip[i] = 0;
      else if (std::abs(Wrap180(phi + 180 - expected)) < 15) flip[i] = 1;
      if (flip[i] >= 0) ++count;
    }
    if (count > best_count) best_count = count, best_flip = flip;
  }
  std::vector<Detected> kept_views;
  std::vector<Eigen::Isometry3d> kept;
  for (size_t i = 0; i < views.size(); ++i) {
    if (best_flip[i] < 0) {
      out.views_rejected.push_back(views[i].file + ": the board's pose does not follow the table's angle");
      continue;
    }
    kept_views.push_back(views[i]);
    kept.push_back(best_flip[i] == 1 ? poses[i] * half_turn : poses[i]);
    if (best_flip[i] == 1) std::reverse(kept_views.back().corners.begin(), kept_views.back().corners.end());
  }
  if (kept.size() < 4) return Fail(ErrorCode::kInvalidArgument, scan.dir + ": only " + std::to_string(kept.size()) + " views agree with the table's angles");

  // The axis (camera frame): the direction of the relative rotations, signed so that the table's
  // angle grows about it; its point, where the board's origin circles round.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  for (size_t i = 1; i < kept.size(); ++i) {
    const Eigen::AngleAxisd aa(kept[i].linear() * kept[0].linear().transpose());
    const double da = Wrap180(kept_views[i].angle_deg - kept_views[0].angle_deg);
    axis += (da >= 0 ? 1.0 : -1.0) * std::pow(std::sin(aa.angle()), 2) * aa.axis();
  }
  if (axis.norm() < 1e-6)
    return Fail(ErrorCode::kInvalidArgument, scan.dir + ": the table did not turn between the board's views (take them at several angles)");
  axis.normalize();
  Eigen::MatrixXd a(3 * (kept.size() - 1) + 1, 3);
  Eigen::VectorXd rhs(a.rows());
  const Eigen::Vector3d t0 = kept[0].translation();
  for (size_t i = 1; i < kept.size(); ++i) {
    const Eigen::Matrix3d r = kept[i].linear() * kept[0].linear().transpose();
    a.block<3, 3>(3 * (i - 1), 0) = Eigen::Matrix3d::Identity() - r;
    rhs.segment<3>(3 * (i - 1)) = kept[i].translation() - r * t0;
  }
  a.row(a.rows() - 1) = axis.transpose();  // where along the axis: level with the first origin
  rhs(a.rows() - 1) = axis.dot(t0);
  const Eigen::Vector3d p = a.colPivHouseholderQr().solve(rhs);
  const Eigen::Vector3d normal = kept[0].linear().col(2);
  const double lambda = normal.dot(t0 - p) / normal.dot(axis);
  const Eigen::Vector3d origin = p + lambda * axis - b.height_m * axis;  // on the axis, at the pot rim
  const Eigen::Vector3d to_camera = -origin;
  if (to_camera.dot(axis) <= 0)
    return Fail(ErrorCode::kInvalidArgument, scan.dir + ": the table turns clockwise (seen from above) as its angle grows; "
                                             "phenorig expects counter-clockwise (check the motor's direction setting)");

  // The table frame at angle 0: z up the axis, the camera on its -y side.
  const Eigen::Vector3d z = axis;
  const Eigen::Vector3d horizontal = to_camera - to_camera.dot(z) * z;
  const Eigen::Vector3d y = -horizontal.normalized(), x = y.cross(z);
  Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
  world_to_camera.linear().col(0) = x;
  world_to_camera.linear().col(1) = y;
  world_to_camera.linear().col(2) = z;
  world_to_camera.translation() = origin;
  out.distance_m = to_camera.norm();
  out.elevation_deg = std::asin(to_camera.dot(z) / to_camera.norm()) / kDeg;

  // The board on the table (averaged over the views), and every corner reprojected through the
  // turntable model: what carving will rely on.
  const auto rz = [](double deg) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return t;
  };
  Eigen::Vector3d board_t = Eigen::Vector3d::Zero();
  Eigen::Vector4d board_q = Eigen::Vector4d::Zero();
  Eigen::Quaterniond q_ref;
  for (size_t i = 0; i < kept.size(); ++i) {
    const Eigen::Isometry3d board = rz(-kept_views[i].angle_deg) * world_to_camera.inverse() * kept[i];
    Eigen::Quaterniond q(board.linear());
    if (i == 0) q_ref = q;
    if (q.coeffs().dot(q_ref.coeffs()) < 0) q.coeffs() *= -1;
    board_q += q.coeffs();
    board_t += board.translation();
  }
  Eigen::Isometry3d board = Eigen::Isometry3d::Identity();
  board.linear() = Eigen::Quaterniond(board_q.normalized()).toRotationMatrix();
  board.translation() = board_t / static_cast<double>(kept.size());
  double sum2 = 0;
  size_t n = 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    cv::Vec3d rvec, tvec;
    ToRvecTvec(world_to_camera * rz(kept_views[i].angle_deg) * board, rvec, tvec);
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object, rvec, tvec, k, d, projected);
    for (size_t c = 0; c < projected.size(); ++c, ++n) {
      const cv::Point2f e = projected[c] - kept_views[i].corners[c];
      sum2 += e.dot(e);
    }
  }
  out.turntable_rms_px = std::sqrt(sum2 / std::max<size_t>(1, n));
  out.views_used = static_cast<int>(kept.size());

  rig::Calibration& c = out.calibration;
  c.width = size.width;
  c.height = size.height;
  c.fx = k.at<double>(0, 0);
  c.fy = k.at<double>(1, 1);
  c.cx = k.at<double>(0, 2);
  c.cy = k.at<double>(1, 2);
  c.distortion = {d.at<double>(0), d.at<double>(1), d.at<double>(2), d.at<double>(3)};
  c.world_to_camera.clear();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) c.world_to_camera.push_back(world_to_camera.matrix()(i, j));
  c.rms_px = rms;
  std::ostringstream source;
  source << scan.dir << ": " << out.views_used << " views of a " << b.inner_cols << "x" << b.inner_rows << " board of "
         << b.square_m * 1000 << " mm squares" << (out.principal_point_fixed ? ", principal point held at the centre" : "")
         << (out.distortion_fixed ? ", no lens distortion (the board stayed near the image centre)" : "");
  c.source = source.str();
  return out;
}

}  // namespace phenorig::recon
