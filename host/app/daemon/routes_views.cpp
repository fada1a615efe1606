// What the dashboard shows of a scan: its frames (each whole, or as a thumbnail) and its cloud,
// thinned on the server to what a browser draws smoothly.
#include "http_routes.hpp"
#include "http_util.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <memory>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "store/scan_folder.hpp"
#include "traits/filter/crop.hpp"
#include "traits/io/cloud_io.hpp"

namespace phenorig::daemon {
using namespace http;
namespace fs = std::filesystem;

namespace {

constexpr int kMaxThumbnailWidth = 2048;
constexpr size_t kDefaultCloudPoints = 200000;
constexpr size_t kMaxCloudPoints = 5000000;

// The scan's folder, or a 404 saying there is none yet.
std::optional<fs::path> ScanFolderOf(RigService& service, int64_t id, httplib::Response& res) {
  auto scan = service.db().GetScan(id);
  if (!scan) return SendError(res, 500, scan.error().message), std::nullopt;
  if (!*scan) return SendError(res, 404, "no scan " + std::to_string(id)), std::nullopt;
  if ((*scan)->folder.empty()) return SendError(res, 404, "scan " + std::to_string(id) + " has no frames yet"), std::nullopt;
  return fs::path(service.options().data_dir) / (*scan)->folder;
}

// A positive integer query parameter within [1, max], the default when absent, or a 400.
std::optional<size_t> CountParam(const httplib::Request& req, httplib::Response& res, const char* name, size_t fallback,
                                 size_t max) {
  if (!req.has_param(name)) return fallback;
  const std::string text = req.get_param_value(name);
  size_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < 1 || value > max)
    return SendError(res, 400, std::string(name) + " must be a whole number from 1 to " + std::to_string(max) + ", not '" + text + "'"),
           std::nullopt;
  return value;
}

}  // namespace

void InstallViewRoutes(httplib::Server& server, RigService& service) {
  // The frames in angle order: from scan.json once the scan is stored, else those on disk so far.
  server.Get(R"(/api/scans/(\d+)/frames)", [&](const httplib::Request& req, httplib::Response& res) {
    const auto id = PathId(req, res, 1, "scan");
    if (!id) return;
    const auto folder = ScanFolderOf(service, *id, res);
    if (!folder) return;
    json frames = json::array();
    if (auto scan = store::ReadScanFolder(folder->string(), true)) {
      for (const auto& f : scan->frames)
        frames.push_back({{"name", fs::path(f.file).filename().string()}, {"index", f.index}, {"angle_deg", f.angle_deg}, {"reshot", f.reshot}});
    } else {
      std::vector<std::string> names;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(*folder / "images", ec))
        if (e.path().extension() == ".png") names.push_back(e.path().filename().string());
      std::sort(names.begin(), names.end());
      for (const auto& n : names) frames.push_back({{"name", n}});
    }
    Reply(res, 200, {{"scan", *id}, {"frames", frames}});
  });

  // One frame: the PNG as stored, or with ?width=W a JPEG that wide (the aspect kept).
  server.Get(R"(/api/scans/(\d+)/frames/([^/]*))", [&](const httplib::Request& req, httplib::Response& res) {
    const auto id = PathId(req, res, 1, "scan");
    if (!id) return;
    const std::string name = req.matches[2];
    if (!IsSafeName(name)) return SendError(res, 400, "frame name '" + name + "' is not a file name in the scan's images/");
    const auto width = CountParam(req, res, "width", 0, kMaxThumbnailWidth);
    if (!width) return;
    const auto folder = ScanFolderOf(service, *id, res);
    if (!folder) return;
    const fs::path file = *folder / "images" / name;
    if (*width == 0) {
      // Streamed from the file a block at a time: a full frame is megabytes.
      auto in = std::make_shared<std::ifstream>(file, std::ios::binary);
      if (!*in) return SendError(res, 404, "scan " + std::to_string(*id) + " has no frame " + name);
      std::error_code ec;
      const auto size = fs::file_size(file, ec);
      if (ec) return SendError(res, 404, "scan " + std::to_string(*id) + " has no frame " + name);
      return res.set_content_provider(static_cast<size_t>(size), "image/png", [in](size_t offset, size_t length, httplib::DataSink& sink) {
        std::vector<char> block(std::min<size_t>(length, 1 << 16));
        in->seekg(static_cast<std::streamoff>(offset));
        in->read(block.data(), static_cast<std::streamsize>(block.size()));
        return in->gcount() > 0 && sink.write(block.data(), static_cast<size_t>(in->gcount()));
      });
    }
    const cv::Mat image = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (image.empty()) return SendError(res, 404, "scan " + std::to_string(*id) + " has no readable frame " + name);
    cv::Mat small = image;
    if (static_cast<int>(*width) < image.cols) {
      const int height = std::max(1, static_cast<int>(std::lround(image.rows * static_cast<double>(*width) / image.cols)));
      cv::resize(image, small, cv::Size(static_cast<int>(*width), height), 0, 0, cv::INTER_AREA);
    }
    std::vector<uchar> jpeg;
    cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
    res.set_header("Cache-Control", "max-age=3600");  // a stored frame never changes
    res.set_content(std::string(jpeg.begin(), jpeg.end()), "image/jpeg");
  });

  // The latest measurement's cloud for a viewer: organs.ply where organs were measured (its
  // organ and instance labels with the colours), else plant.ply; thinned to ?max_points (one
  // real point per voxel). The headers say what was served.
  server.Get(R"(/api/scans/(\d+)/cloud)", [&](const httplib::Request& req, httplib::Response& res) {
    const auto id = PathId(req, res, 1, "scan");
    if (!id) return;
    const auto max_points = CountParam(req, res, "max_points", kDefaultCloudPoints, kMaxCloudPoints);
    if (!max_points) return;
    const std::string workdir = LatestWorkdir(service, *id);
    if (workdir.empty()) return SendError(res, 404, "scan " + std::to_string(*id) + " has no measured cloud yet");
    fs::path file = fs::path(workdir) / "organs.ply";
    if (!fs::exists(file)) file = fs::path(workdir) / "plant.ply";
    auto cloud = traits::ReadCloud(file.string());
    if (!cloud) return SendError(res, 404, "scan " + std::to_string(*id) + ": " + cloud.error().message);
    const size_t total = cloud->size();
    double voxel_m = 0;
    cloud->Filter(traits::ThinToAtMost(*cloud, *max_points, &voxel_m));
    traits::PlyExtras extras;
    for (const char* label : {"organ", "instance"})
      if (cloud->scalars.count(label)) extras.integer_fields.insert(label);
    res.set_header("X-Phenorig-Source", file.filename().string());
    res.set_header("X-Phenorig-Points", std::to_string(cloud->size()) + " of " + std::to_string(total));
    res.set_header("X-Phenorig-Voxel-M", std::to_string(voxel_m));
    // Written straight into the reply (chunked), a block of records at a time.
    auto shared = std::make_shared<traits::Cloud>(std::move(*cloud));
    res.set_chunked_content_provider("application/octet-stream", [shared, extras](size_t, httplib::DataSink& sink) {
      traits::WritePly(sink.os, *shared, extras);
      sink.done();
      return true;
    });
  });
}

}  // namespace phenorig::daemon
