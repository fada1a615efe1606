#include "scene_renderer.hpp"

#include <opencv2/imgproc.hpp>

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "util/parallel.hpp"

namespace phenorig::rigsim {
namespace {

uint32_t Hash(int x, int y, int z) {
  uint32_t h = static_cast<uint32_t>(x) * 73856093u ^ static_cast<uint32_t>(y) * 19349663u ^ static_cast<uint32_t>(z) * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  return h ^ (h >> 15);
}

// Trilinear value noise in [0, 1] at a point given in cells.
double ValueNoise(const Eigen::Vector3d& p) {
  const Eigen::Vector3d f = p.array().floor();
  const int x = static_cast<int>(f.x()), y = static_cast<int>(f.y()), z = static_cast<int>(f.z());
  const Eigen::Vector3d t = p - f;
  auto v = [&](int dx, int dy, int dz) { return (Hash(x + dx, y + dy, z + dz) & 0xffff) / 65535.0; };
  auto lerp = [](double a, double b, double s) { return a + (b - a) * s; };
  const double x00 = lerp(v(0, 0, 0), v(1, 0, 0), t.x()), x10 = lerp(v(0, 1, 0), v(1, 1, 0), t.x());
  const double x01 = lerp(v(0, 0, 1), v(1, 0, 1), t.x()), x11 = lerp(v(0, 1, 1), v(1, 1, 1), t.x());
  return lerp(lerp(x00, x10, t.y()), lerp(x01, x11, t.y()), t.z());
}

// Surface texture on the table frame's point: blotches at 2.5 mm and 8 mm, enough contrast for
// SIFT and smooth enough to survive the 2x2 supersampling.
double Texture(const Eigen::Vector3d& p_table) {
  return 0.65 + 0.7 * (0.55 * ValueNoise(p_table / 0.0025) + 0.45 * ValueNoise(p_table / 0.008));
}

}  // namespace

struct SceneRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  synth::Mesh mesh;  // plant then scene, face index = Embree primitive id
  RenderOptions options;
};

SceneRenderer::SceneRenderer(const synth::Plant& plant, RenderOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->mesh = plant.plant;
  impl_->mesh.Append(plant.scene);
  impl_->device = rtcNewDevice(nullptr);
  if (impl_->device == nullptr) throw std::runtime_error("Embree: cannot create a device");
  impl_->scene = rtcNewScene(impl_->device);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  const synth::Mesh& m = impl_->mesh;
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.vertices.size()));
  for (size_t i = 0; i < m.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(m.vertices[i][k]);
  auto* idx = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), m.faces.size()));
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) idx[3 * f + k] = m.faces[f].v[k];
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);
  rtcCommitScene(impl_->scene);
}

SceneRenderer::~SceneRenderer() {
  if (impl_->scene != nullptr) rtcReleaseScene(impl_->scene);
  if (impl_->device != nullptr) rtcReleaseDevice(impl_->device);
}

void SceneRenderer::Render(const rig::Pinhole& cam, const Eigen::Isometry3d& table_to_camera, double angle_deg,
                           uint32_t frame_seed, uint8_t* out, std::vector<uint8_t>* labels) const {
  const Impl& s = *impl_;
  const Eigen::Isometry3d camera_to_table = table_to_camera.inverse();
  const Eigen::Vector3d origin = camera_to_table.translation();
  const Eigen::Matrix3d rot = camera_to_table.linear();
  // The light hangs in the world above and in front of the table; in the table frame it turns back.
  const Eigen::Vector3d light_world = Eigen::Vector3d(0.3, -0.6, 1.0).normalized();
  const Eigen::Vector3d light = Eigen::AngleAxisd(-angle_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) * light_world;
  if (labels != nullptr) labels->assign(static_cast<size_t>(cam.width) * cam.height, kBackdrop);
  const double half_diag2 = 0.25 * (double(cam.width) * cam.width + double(cam.height) * cam.height);
  // This frame's exposure: the set one, varied per frame (deterministically) when asked.
  double exposure = s.options.exposure_gain;
  if (s.options.exposure_jitter > 0) {
    std::mt19937 jitter_rng(frame_seed * 2654435761u + 17u);
    exposure *= 1.0 + s.options.exposure_jitter * std::uniform_real_distribution<double>(-1, 1)(jitter_rng);
  }

  ParallelDynamic(static_cast<size_t>(cam.height), 8, [&](size_t row_begin, size_t row_end) {
    RTCIntersectContext context;
    for (size_t row = row_begin; row < row_end; ++row) {
      for (int col = 0; col < cam.width; ++col) {
        Eigen::Vector3d sum(0, 0, 0);
        int plant_hits = 0;
        uint8_t first_label = kBackdrop, plant_label = kBackdrop;
        for (int sy = 0; sy < 2; ++sy) {
          for (int sx = 0; sx < 2; ++sx) {
            const double u = col + 0.25 + 0.5 * sx - 0.5, v = row + 0.25 + 0.5 * sy - 0.5;  // pixel centre at index
            const Eigen::Vector3d dir = (rot * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1)).normalized();
            RTCRayHit rh;
            rh.ray.org_x = static_cast<float>(origin.x());
            rh.ray.org_y = static_cast<float>(origin.y());
            rh.ray.org_z = static_cast<float>(origin.z());
            rh.ray.dir_x = static_cast<float>(dir.x());
            rh.ray.dir_y = static_cast<float>(dir.y());
            rh.ray.dir_z = static_cast<float>(dir.z());
            rh.ray.tnear = 0;
            rh.ray.tfar = INFINITY;
            rh.ray.mask = 0xffffffffu;
            rh.ray.flags = 0;
            rh.ray.time = 0;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcInitIntersectContext(&context);
            rtcIntersect1(s.scene, &context, &rh);
            uint8_t label = kBackdrop;
            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
              // The backdrop, a little lighter towards the top.
              const double lift = 1.0 + 0.15 * (1.0 - v / cam.height);
              for (int k = 0; k < 3; ++k) sum[k] += s.options.backdrop_rgb[k] * lift;
            } else {
              const synth::Face& f = s.mesh.faces[rh.hit.primID];
              const Eigen::Vector3d n = Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
              const Eigen::Vector3d p = origin + dir * rh.ray.tfar;
              const double shade = (0.35 + 0.65 * std::abs(n.dot(light))) * Texture(p);
              for (int k = 0; k < 3; ++k) sum[k] += f.rgb[k] * shade;
              label = static_cast<uint8_t>(f.organ);
              if (synth::IsPlant(f.organ)) {
                ++plant_hits;
                plant_label = label;
              }
            }
            if (sx == 0 && sy == 0) first_label = label;
          }
        }
        const double r2 = (col - cam.cx) * (col - cam.cx) + (row - cam.cy) * (row - cam.cy);
        const double gain = exposure * (1.0 - s.options.vignetting * r2 / half_diag2);
        uint8_t* px = out + 3 * (row * cam.width + col);
        for (int k = 0; k < 3; ++k) px[k] = static_cast<uint8_t>(std::clamp(std::lround(sum[k] / 4 * gain), 0L, 255L));
        if (labels != nullptr) (*labels)[row * cam.width + col] = plant_hits >= 2 ? plant_label : first_label;
      }
    }
  });
  // The optics blur the image the sensor then adds its noise to.
  cv::Mat image(cam.height, cam.width, CV_8UC3, out);
  if (s.options.blur_px > 0) cv::GaussianBlur(image, image, cv::Size(0, 0), s.options.blur_px);
  if (s.options.noise_sigma > 0) {
    ParallelDynamic(static_cast<size_t>(cam.height), 8, [&](size_t row_begin, size_t row_end) {
      std::mt19937 noise_rng(frame_seed * 7919u + static_cast<uint32_t>(row_begin));
      std::normal_distribution<double> noise(0, s.options.noise_sigma);
      for (size_t i = row_begin * cam.width * 3; i < row_end * cam.width * 3; ++i)
        out[i] = static_cast<uint8_t>(std::clamp(std::lround(out[i] + noise(noise_rng)), 0L, 255L));
    });
  }
}

RenderedFrame SceneRenderer::Render(const rig::CameraRig& rig, double angle_deg, uint32_t frame_seed) const {
  RenderedFrame f;
  f.width = rig.intrinsics.width;
  f.height = rig.intrinsics.height;
  f.rgb.resize(static_cast<size_t>(f.width) * f.height * 3);
  Render(rig.intrinsics, rig.TableToCamera(angle_deg), angle_deg, frame_seed, f.rgb.data(), &f.labels);
  return f;
}

}  // namespace phenorig::rigsim
