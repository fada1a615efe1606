#include "field.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "traits/measure/cgal_geometry.hpp"

namespace phenorig::synth {

namespace {

constexpr double kSoilCellM = 0.02;  // the soil mesh's step: finer than the relief's waves by far
constexpr double kSinkM = 0.005;     // each stem starts this far below the soil, as a real one does

double MarginM(const FieldSpec& s) { return std::max(0.3, s.row_spacing_m / 2); }

Eigen::Vector2d FieldSize(const FieldSpec& s) {
  const double plot_x = (s.plants_per_row - 1) * s.plant_spacing_m + 2 * MarginM(s);
  return {s.plots * plot_x + (s.plots - 1) * s.plot_gap_m, (s.rows - 1) * s.row_spacing_m + 2 * MarginM(s)};
}

Result<void> CheckSpec(const FieldSpec& s) {
  if (s.plots < 1 || s.rows < 1 || s.plants_per_row < 1)
    return Fail(ErrorCode::kInvalidArgument, "a field needs at least one plot, one row and one plant per row");
  if (!(s.row_spacing_m > 0) || !(s.plant_spacing_m > 0))
    return Fail(ErrorCode::kInvalidArgument, "row and plant spacing must be positive");
  if (!(s.jitter_m >= 0) || s.jitter_m >= s.plant_spacing_m / 2)
    return Fail(ErrorCode::kInvalidArgument, "the planting jitter must be under half the plant spacing");
  if (!(std::abs(s.slope_deg) < 30)) return Fail(ErrorCode::kInvalidArgument, "the slope must be under 30 degrees");
  if (!(s.relief_m >= 0)) return Fail(ErrorCode::kInvalidArgument, "the relief must not be negative");
  return {};
}

}  // namespace

double Field::SoilHeight(double x, double y) const {
  const double slope = std::tan(spec.slope_deg * M_PI / 180);
  const double r = spec.relief_m;
  return slope * x + r * (0.6 * std::sin(2 * M_PI * x / 0.9 + 0.4) * std::cos(2 * M_PI * y / 0.7) +
                          0.4 * std::sin(2 * M_PI * (x + y) / 0.35));
}

Result<Field> GenerateField(const FieldSpec& spec) {
  if (auto ok = CheckSpec(spec); !ok) return tl::unexpected(ok.error());
  Field field;
  field.spec = spec;
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> jitter(-spec.jitter_m, spec.jitter_m), turn(0, 2 * M_PI);
  std::normal_distribution<double> biomass_noise(0, spec.biomass_noise);
  const double margin = MarginM(spec);
  const double plot_x = (spec.plants_per_row - 1) * spec.plant_spacing_m + 2 * margin;
  const Eigen::Vector2d size = FieldSize(spec);

  for (int plot = 0; plot < spec.plots; ++plot) {
    FieldPlot fp;
    fp.id = "P" + std::to_string(plot + 1);
    const double x0 = plot * (plot_x + spec.plot_gap_m);
    // The polygon: half a row spacing beyond the outer rows, half a plant spacing beyond the ends.
    const double lo_x = x0 + margin - spec.plant_spacing_m / 2, hi_x = x0 + plot_x - margin + spec.plant_spacing_m / 2;
    const double lo_y = margin - spec.row_spacing_m / 2, hi_y = size.y() - margin + spec.row_spacing_m / 2;
    fp.corners = {Eigen::Vector2d(lo_x, lo_y), {hi_x, lo_y}, {hi_x, hi_y}, {lo_x, hi_y}};
    for (int row = 0; row < spec.rows; ++row)
      for (int k = 0; k < spec.plants_per_row; ++k) {
        PlantSpec ps;
        ps.species = spec.species;
        ps.stage = spec.stage;
        ps.seed = spec.seed * 7919 + field.plants.size() + 1;
        ps.setting = "soil";
        ps.reference = false;
        auto plant = GeneratePlant(ps);
        if (!plant) return tl::unexpected(plant.error());
        const Eigen::Vector2d at(x0 + margin + k * spec.plant_spacing_m + jitter(rng), margin + row * spec.row_spacing_m + jitter(rng));
        const double base_z = field.SoilHeight(at.x(), at.y()) - kSinkM;
        const Eigen::Matrix3d spin = Eigen::AngleAxisd(turn(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
        Mesh mesh = plant->plant;
        for (auto& v : mesh.vertices) v = spin * v + Eigen::Vector3d(at.x(), at.y(), base_z);
        FieldPlantTruth t;
        t.instance = static_cast<int>(field.plants.size());
        t.plot = plot;
        t.position = at;
        const std::vector<Eigen::Vector3d> used = mesh.UsedVertices();
        for (const auto& v : used) t.height_m = std::max(t.height_m, v.z() - field.SoilHeight(v.x(), v.y()));
        double lowest = std::numeric_limits<double>::infinity();
        for (const LeafTruth& l : plant->leaves) {
          t.leaf_area_m2 += l.area_m2;
          lowest = std::min(lowest, l.insertion_height_m);
        }
        t.leaf_count = static_cast<int>(plant->leaves.size());
        // Insertions are above the plant's own base, which sits kSinkM below the soil.
        t.cotyledon_node_height_m = std::isfinite(lowest) ? lowest - kSinkM : std::numeric_limits<double>::quiet_NaN();
        t.volume_m3 = traits::ConvexHull3d(used, traits::SpanOf(used)).measures.volume_m3;
        t.biomass_kg = t.volume_m3 * spec.biomass_kg_per_m3 * std::max(0.0, 1 + biomass_noise(rng));
        fp.plants.push_back(t.instance);
        field.truth.push_back(t);
        field.plants.push_back(std::move(mesh));
      }
    field.plot_map.push_back(fp);
  }

  // Soil: a grid over the whole field, each cell's colour the soil hue with a little variation.
  const int nx = static_cast<int>(std::ceil(size.x() / kSoilCellM)), ny = static_cast<int>(std::ceil(size.y() / kSoilCellM));
  std::uniform_int_distribution<int> shade(-12, 12);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = std::min(i * kSoilCellM, size.x()), y = std::min(j * kSoilCellM, size.y());
      field.soil.vertices.emplace_back(x, y, field.SoilHeight(x, y));
    }
  auto vertex = [&](int i, int j) { return static_cast<uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int s = shade(rng);
      std::array<uint8_t, 3> rgb;
      for (int c = 0; c < 3; ++c) rgb[c] = static_cast<uint8_t>(std::clamp(spec.soil_rgb[c] + s, 0, 255));
      field.soil.faces.push_back({{vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1)}, Organ::kSoil, -1, rgb});
      field.soil.faces.push_back({{vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1)}, Organ::kSoil, -1, rgb});
    }
  return field;
}

traits::Cloud SampleField(const Field& field, const SampleOptions& options) {
  traits::Cloud cloud;
  auto append = [&](const Mesh& mesh, int instance, bool ground, uint64_t seed) {
    SampleOptions o = options;
    o.seed = seed;
    o.outlier_fraction = 0;  // outliers are added once, over the whole field, below
    traits::Cloud part = SampleMesh(mesh, o);
    cloud.xyz.insert(cloud.xyz.end(), part.xyz.begin(), part.xyz.end());
    cloud.rgb.insert(cloud.rgb.end(), part.rgb.begin(), part.rgb.end());
    auto& organ = cloud.scalars["organ"];
    organ.insert(organ.end(), part.scalars["organ"].begin(), part.scalars["organ"].end());
    cloud.scalars["instance"].resize(cloud.size(), static_cast<float>(instance));
    cloud.scalars["ground"].resize(cloud.size(), ground ? 1.0f : 0.0f);
    cloud.scalars["classification"].resize(cloud.size(), ground ? 2.0f : 1.0f);
  };
  append(field.soil, -1, true, options.seed);
  for (size_t p = 0; p < field.plants.size(); ++p) append(field.plants[p], static_cast<int>(p), false, options.seed + 1 + p);
  std::mt19937_64 rng(options.seed ^ 0x5eed);
  if (options.outlier_fraction > 0 && AddUniformOutliers(cloud, options.outlier_fraction, rng) > 0) {
    cloud.scalars["organ"].resize(cloud.size(), -1);
    cloud.scalars["instance"].resize(cloud.size(), -1);
    cloud.scalars["ground"].resize(cloud.size(), 0);
    cloud.scalars["classification"].resize(cloud.size(), 7);  // LAS: low noise
  }
  cloud.origin = field.spec.origin;
  cloud.crs = "EPSG:" + std::to_string(field.spec.epsg);
  return cloud;
}

nlohmann::ordered_json FieldPlotMap(const Field& field) {
  const Eigen::Vector3d& o = field.spec.origin;
  nlohmann::ordered_json features = nlohmann::json::array();
  for (size_t p = 0; p < field.plot_map.size(); ++p) {
    const FieldPlot& plot = field.plot_map[p];
    nlohmann::ordered_json ring = nlohmann::json::array();
    for (int c = 0; c <= 4; ++c) {
      const Eigen::Vector2d& v = plot.corners[c % 4];
      ring.push_back({o.x() + v.x(), o.y() + v.y()});
    }
    features.push_back({{"type", "Feature"},
                        {"properties", {{"plot_id", plot.id}, {"genotype", field.spec.species + "-G" + std::to_string(p % 3 + 1)},
                                        {"replicate", static_cast<int>(p / 3) + 1}}},
                        {"geometry", {{"type", "Polygon"}, {"coordinates", {ring}}}}});
  }
  return {{"type", "FeatureCollection"},
          {"crs", {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + std::to_string(field.spec.epsg)}}}}},
          {"features", features}};
}

nlohmann::ordered_json FieldTruth(const Field& field) {
  const Eigen::Vector3d& o = field.spec.origin;
  nlohmann::ordered_json plants = nlohmann::json::array(), plots = nlohmann::json::array();
  for (const FieldPlantTruth& t : field.truth)
    plants.push_back({{"instance", t.instance}, {"plot_id", field.plot_map[t.plot].id},
                      {"x", o.x() + t.position.x()}, {"y", o.y() + t.position.y()}, {"height_m", t.height_m},
                      {"cotyledon_node_height_m", t.cotyledon_node_height_m}, {"leaf_count", t.leaf_count},
                      {"leaf_area_m2", t.leaf_area_m2}, {"volume_m3", t.volume_m3}, {"biomass_kg", t.biomass_kg}});
  for (const FieldPlot& plot : field.plot_map) {
    double height = 0, area = 0, biomass = 0;
    for (int i : plot.plants) {
      height += field.truth[i].height_m;
      area += field.truth[i].leaf_area_m2;
      biomass += field.truth[i].biomass_kg;
    }
    const double n = static_cast<double>(plot.plants.size());
    plots.push_back({{"plot_id", plot.id}, {"plant_count", plot.plants.size()}, {"mean_height_m", height / n},
                     {"leaf_area_m2", area}, {"biomass_kg", biomass}});
  }
  const FieldSpec& s = field.spec;
  return {{"species", s.species}, {"stage", s.stage}, {"crs", "EPSG:" + std::to_string(s.epsg)},
          {"row_spacing_m", s.row_spacing_m}, {"plant_spacing_m", s.plant_spacing_m}, {"slope_deg", s.slope_deg},
          {"relief_m", s.relief_m}, {"biomass_kg_per_m3", s.biomass_kg_per_m3}, {"biomass_noise", s.biomass_noise},
          {"plots", plots}, {"plants", plants}};
}

}  // namespace phenorig::synth
