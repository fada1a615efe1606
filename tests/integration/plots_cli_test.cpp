// `phenorig plots` on a synthetic field whose every answer is known: two plots of five hedge
// rows (0.76 m apart) on soil sloping 1.7 degrees with micro-relief, in UTM zone 14N; one plot's
// hedges smooth, the other's bumpy. The map comes as GeoJSON in the cloud's CRS, reprojected by
// ogr2ogr (GDAL's own tool, a writer other than ours) to longitude/latitude and to a Shapefile,
// and with plots no tool could measure (a polygon crossing itself, one outside the cloud).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "shell.hpp"
#include "traits/io/cloud_io.hpp"

namespace {

using phenorig::testing::Output;
using phenorig::testing::Shell;
namespace traits = phenorig::traits;
namespace fs = std::filesystem;

const std::string kCli = PHENORIG_BIN_DIR "/phenorig";
constexpr double kEast = 712000, kNorth = 4934000;

double Soil(double x, double y) { return 0.03 * x + 0.01 * std::sin(3 * x) * std::cos(2 * y); }

struct Field {
  traits::Cloud cloud;
  std::vector<double> height;  // per point: its true height above the soil
  std::vector<int> plot;       // per point: 0 (A), 1 (B) or -1
};

// Hedges along x from 0.5 to 3.5 m (plot A) and 4.5 to 7.5 m (plot B), 0.4 m wide (0.36 m of
// soil between them: more than two 0.15 m cells, so the rows stay apart), rows at y = 0.5 +
// 0.76 k; A's top a smooth dome 0.45 m high falling 10 % to its sides, B's 0.6 m with 5 cm bumps
// every 10 cm. Soil points on a jittered 2 cm grid everywhere else.
Field MakeField() {
  Field f;
  f.cloud.origin = {kEast, kNorth, 300};
  f.cloud.crs = "EPSG:32614";
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> jitter(-0.004, 0.004);
  auto add = [&](double x, double y, double h, int plot) {
    f.cloud.xyz.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(Soil(x, y) + h));
    f.height.push_back(h);
    f.plot.push_back(plot);
  };
  for (double x = 0; x < 8; x += 0.02)
    for (double y = 0; y < 4; y += 0.02) {
      const double px = x + jitter(random), py = y + jitter(random);
      const int plot = px > 0.5 && px < 3.5 && py > 0.2 && py < 3.8 ? 0 : px > 4.5 && px < 7.5 && py > 0.2 && py < 3.8 ? 1 : -1;
      bool under_hedge = false;
      for (int k = 0; k < 5; ++k) under_hedge |= plot >= 0 && std::abs(py - (0.5 + 0.76 * k)) < 0.2;
      if (!under_hedge) add(px, py, 0, plot);
    }
  for (int plot = 0; plot < 2; ++plot)
    for (int k = 0; k < 5; ++k)
      for (double x = 0.52 + 4.0 * plot; x < 3.48 + 4.0 * plot; x += 0.02)
        for (double u = -0.19; u <= 0.19 + 1e-9; u += 0.02) {
          const double profile = 1 - 0.1 * (u / 0.2) * (u / 0.2);
          const double h = plot == 0 ? 0.45 * profile : 0.6 * profile + 0.05 * std::sin(2 * M_PI * x / 0.1) * std::cos(2 * M_PI * u / 0.1);
          add(x + jitter(random), 0.5 + 0.76 * k + u + jitter(random), h, plot);
        }
  return f;
}

std::string Polygon(double x0, double y0, double x1, double y1) {
  std::ostringstream s;
  s.precision(10);
  s << "[[[" << kEast + x0 << "," << kNorth + y0 << "],[" << kEast + x1 << "," << kNorth + y0 << "],[" << kEast + x1 << ","
    << kNorth + y1 << "],[" << kEast + x0 << "," << kNorth + y1 << "],[" << kEast + x0 << "," << kNorth + y0 << "]]]";
  return s.str();
}

std::string Feature(const std::string& plot, const std::string& genotype, const std::string& coordinates) {
  return R"({"type":"Feature","properties":{"plot":")" + plot + R"(","genotype":")" + genotype +
         R"(","replicate":1},"geometry":{"type":"Polygon","coordinates":)" + coordinates + "}}";
}

// A command whose standard error goes elsewhere: braces, so that Shell's own 2>&1 after it
// does not undo the redirection.
std::string Quiet(const std::string& command) { return "{ " + command + " 2>/dev/null; }"; }
std::string ErrorsOnly(const std::string& command) { return "{ " + command + " 2>&1 >/dev/null; }"; }

// The CSV's rows by plot, each a map of column to cell.
std::map<std::string, std::map<std::string, std::string>> ReadTable(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  std::map<std::string, std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream cells(line);
    std::string cell;
    for (size_t c = 0; c < header.size() && std::getline(cells, cell, ','); ++c) row[header[c]] = cell;
    rows[row["plot"]] = row;
  }
  return rows;
}

class PlotsCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("phenorig-plots-" + std::to_string(getpid()))).string();
    fs::create_directories(dir_);
    field_ = new Field(MakeField());
    ASSERT_TRUE(traits::WriteCloud(dir_ + "/field.las", field_->cloud));
    std::ofstream(dir_ + "/plots.geojson")
        << R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32614"}},"features":[)"
        << Feature("A", "W82", Polygon(0.5, 0.2, 3.5, 3.8)) << "," << Feature("B", "Dwight", Polygon(4.5, 0.2, 7.5, 3.8)) << ","
        << Feature("C", "bowtie",
                   "[[[712000.5,4934000.5],[712001.5,4934001.5],[712001.5,4934000.5],[712000.5,4934001.5],[712000.5,4934000.5]]]")
        << "," << Feature("D", "elsewhere", Polygon(50, 50, 53, 53)) << "]}\n";
  }
  static void TearDownTestSuite() {
    if (!std::getenv("PHENORIG_KEEP")) fs::remove_all(dir_);  // PHENORIG_KEEP=1: look at the field and its results
    delete field_;
  }
  static std::string dir_;
  static Field* field_;
};
std::string PlotsCli::dir_;
Field* PlotsCli::field_ = nullptr;

TEST_F(PlotsCli, EachPlotGetsItsRowsHeightCoverAndRoughnessAndTheUnmeasurableAreNamed) {
  const Output r = Shell(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/plots.geojson --drop-border-rows --voxel 0.04 --out " + dir_ + "/out");
  ASSERT_EQ(r.status, 0) << r.text;
  // The plots no one can measure: one line each, naming the map, the feature and the plot.
  EXPECT_NE(r.text.find("plots.geojson: feature 2 (plot C): is not a valid polygon"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("plots.geojson: feature 3 (plot D): no point of the cloud inside"), std::string::npos) << r.text;
  std::ifstream in(dir_ + "/out/plots.csv");
  const std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(csv.rfind("plot,genotype,replicate,canopy_roughness,point_roughness_median_m,point_roughness_iqr_m,height_m,cover,lai,"
                      "inclination,plant_count,points,rows,area_m2,note\n",
                      0),
            0u)
      << csv;
  auto rows = ReadTable(csv);
  ASSERT_EQ(rows.size(), 4u) << csv;
  for (const std::string plot : {"A", "B"}) {
    const int p = plot == "A" ? 0 : 1;
    auto& row = rows[plot];
    // Every point inside the polygon, none outside (the jittered grid keeps points off the edges
    // by at least a few millimetres, except by chance: 0.1 %).
    const size_t truth = static_cast<size_t>(std::count(field_->plot.begin(), field_->plot.end(), p));
    EXPECT_NEAR(std::stod(row["points"]), static_cast<double>(truth), 0.001 * truth) << plot;
    EXPECT_EQ(row["rows"], "3") << plot << ": five hedges, the two border ones dropped";
    EXPECT_NEAR(std::stod(row["area_m2"]), 3.0 * 3.6, 1e-6);
    // Height: the top 10 % of the true heights above the soil; within 1 cm (the cloth's grid
    // follows the micro-relief to a few millimetres).
    std::vector<double> h;
    for (size_t i = 0; i < field_->height.size(); ++i)
      if (field_->plot[i] == p && field_->height[i] > 0.05) h.push_back(field_->height[i]);
    std::sort(h.rbegin(), h.rend());
    const size_t top = static_cast<size_t>(std::ceil(0.1 * static_cast<double>(h.size())));
    double mean = 0;
    for (size_t i = 0; i < top; ++i) mean += h[i] / static_cast<double>(top);
    EXPECT_NEAR(std::stod(row["height_m"]), mean, 0.01) << plot;
    // Cover: five 0.4 m hedges over 3 m in 3 x 3.6 m, 0.556. Cells of 4 cm (twice the points'
    // spacing, so none inside a hedge is empty) along a hedge's edges reach up to a cell beyond
    // it: from the hedges' area to a cell more on each side (0.48 m wide, 0.667).
    EXPECT_GE(std::stod(row["cover"]), 5 * 0.4 * 3.0 / 10.8 - 0.01) << plot;
    EXPECT_LE(std::stod(row["cover"]), 5 * 0.48 * 3.0 / 10.8) << plot;
    EXPECT_EQ(row["genotype"], plot == "A" ? "W82" : "Dwight") << "the map's attributes go with their plot";
    EXPECT_EQ(row["plant_count"], "");
  }
  // The bumpy hedges are rougher than the smooth ones, by far (5 cm bumps against a gentle
  // dome), and CR is IQR^median of each plot's own values (in metres: below 1, so a rougher
  // canopy's CR is the lower).
  EXPECT_GT(std::stod(rows["B"]["point_roughness_median_m"]), 3 * std::stod(rows["A"]["point_roughness_median_m"]));
  for (const std::string plot : {"A", "B"})
    EXPECT_NEAR(std::stod(rows[plot]["canopy_roughness"]),
                std::pow(std::stod(rows[plot]["point_roughness_iqr_m"]), std::stod(rows[plot]["point_roughness_median_m"])), 1e-6);
  EXPECT_EQ(rows["C"]["canopy_roughness"], "");
  // The labelled cloud: each point's plot and row, the ground, the roughness of the kept rows.
  auto labelled = traits::ReadCloud(dir_ + "/out/plots.ply");
  ASSERT_TRUE(labelled) << labelled.error().message;
  for (const char* field : {"plot", "row", "ground", "height_above_ground_m", "point_roughness"})
    EXPECT_TRUE(labelled->scalars.count(field)) << field;
  size_t in_a = 0, ground_right = 0;
  for (size_t i = 0; i < labelled->size(); ++i) in_a += labelled->scalars["plot"][i] == 0;
  EXPECT_NEAR(static_cast<double>(in_a), static_cast<double>(std::count(field_->plot.begin(), field_->plot.end(), 0)), 0.001 * in_a);
  // Ground by the cloth on this gentle slope: 99 % of points right against the truth, which
  // the labelled cloud holds in another order (it is sorted): matched by height above the soil.
  for (size_t i = 0; i < labelled->size(); ++i) {
    const Eigen::Vector3d w = labelled->World(i) - field_->cloud.origin;
    const bool soil = w.z() - Soil(w.x(), w.y()) < 0.02;
    ground_right += (labelled->scalars["ground"][i] == 1) == soil;
  }
  EXPECT_GT(static_cast<double>(ground_right) / labelled->size(), 0.99);
}

TEST_F(PlotsCli, APlotByPlotReadingGivesThePlotsOfTheWholeOne) {
  // The same field read plot by plot (as a LAS larger than memory is): each plot's ground is
  // found on it and a metre around it, not on the whole field.
  const std::string args = dir_ + "/field.las --plots " + dir_ + "/plots.geojson --drop-border-rows --voxel 0.04";
  const Output whole = Shell(Quiet(kCli + " plots " + args));
  const Output parts = Shell(kCli + " plots " + args + " --plot-by-plot --out " + dir_ + "/parts");
  ASSERT_EQ(whole.status, 0) << whole.text;
  ASSERT_EQ(parts.status, 0) << parts.text;
  EXPECT_NE(parts.text.find("plot by plot: " + std::to_string(field_->cloud.size()) + " points"), std::string::npos) << parts.text;
  EXPECT_NE(parts.text.find("plots.geojson: feature 2 (plot C): is not a valid polygon"), std::string::npos) << parts.text;
  EXPECT_NE(parts.text.find("plot B (2 of 4)"), std::string::npos) << "progress per plot\n" << parts.text;
  std::ifstream in(dir_ + "/parts/plots.csv");
  auto a = ReadTable(whole.text), b = ReadTable(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  ASSERT_EQ(b.size(), 4u);
  for (const std::string plot : {"A", "B"}) {
    // The polygon test is the same, so the points and rows are.
    EXPECT_EQ(b[plot]["points"], a[plot]["points"]) << plot;
    EXPECT_EQ(b[plot]["rows"], a[plot]["rows"]) << plot;
    // The heights rest on a cloth of its own, which differs from the field's by the relief's
    // few millimetres at most: 5 mm; the roughness, which is about the points' own neighbours,
    // by less than 1 %; cover and LAI by a few of the 4 cm cells a height threshold decides.
    // Measured: all the same but plot B's height, 0.2 mm lower.
    EXPECT_NEAR(std::stod(b[plot]["height_m"]), std::stod(a[plot]["height_m"]), 0.005) << plot;
    EXPECT_NEAR(std::stod(b[plot]["canopy_roughness"]), std::stod(a[plot]["canopy_roughness"]), 0.01 * std::stod(a[plot]["canopy_roughness"]))
        << plot;
    EXPECT_NEAR(std::stod(b[plot]["cover"]), std::stod(a[plot]["cover"]), 0.01) << plot;
  }
  EXPECT_EQ(b["C"]["canopy_roughness"], "");
  // plots.ply: the points inside the plots, plot after plot, at their places to the LAS's 1 mm.
  auto labelled = traits::ReadCloud(dir_ + "/parts/plots.ply");
  ASSERT_TRUE(labelled) << labelled.error().message;
  EXPECT_EQ(labelled->size(), std::stoul(a["A"]["points"]) + std::stoul(a["B"]["points"]));
  size_t ground_right = 0, in_order = 1;
  for (size_t i = 0; i < labelled->size(); ++i) {
    const Eigen::Vector3d w = labelled->World(i) - field_->cloud.origin;
    ground_right += (labelled->scalars["ground"][i] == 1) == (w.z() - Soil(w.x(), w.y()) < 0.02);
    in_order += i > 0 && labelled->scalars["plot"][i] != labelled->scalars["plot"][i - 1];
  }
  EXPECT_GT(static_cast<double>(ground_right) / labelled->size(), 0.99);
  EXPECT_EQ(in_order, 2u) << "plot A's points, then plot B's";
  // A LAS past --max-points-whole is read plot by plot, and says so; another format cannot be.
  const Output big = Shell(ErrorsOnly(kCli + " plots " + args + " --max-points-whole 1000"));
  EXPECT_NE(big.text.find("more than --max-points-whole: read plot by plot"), std::string::npos) << big.text;
  ASSERT_TRUE(traits::WriteCloud(dir_ + "/field.ply", field_->cloud));
  const Output ply = Shell(kCli + " plots " + dir_ + "/field.ply --plots " + dir_ + "/plots.geojson --plot-by-plot");
  EXPECT_NE(ply.status, 0);
  EXPECT_NE(ply.text.find("field.ply: --plot-by-plot reads LAS files"), std::string::npos) << ply.text;
}

TEST_F(PlotsCli, AMapInAnotherCrsIsReprojectedAndOneWithoutACrsIsRefusedUnlessStated) {
  // ogr2ogr's longitude/latitude copy of the map gives the same plots: the same points to a few
  // at the edges (its straight edges in degrees bow by micrometres in metres) and the same CR.
  Output r = Shell("ogr2ogr -f GeoJSON -t_srs EPSG:4326 " + dir_ + "/plots4326.geojson " + dir_ + "/plots.geojson");
  ASSERT_EQ(r.status, 0) << r.text;
  const Output utm = Shell(Quiet(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/plots.geojson"));
  const Output wgs = Shell(ErrorsOnly(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/plots4326.geojson"));
  ASSERT_EQ(utm.status, 0);
  ASSERT_EQ(wgs.status, 0) << wgs.text;
  EXPECT_NE(wgs.text.find("reprojected from EPSG:4326"), std::string::npos) << wgs.text;
  const Output wgs_table = Shell(Quiet(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/plots4326.geojson"));
  auto a = ReadTable(utm.text), b = ReadTable(wgs_table.text);
  for (const std::string plot : {"A", "B"}) {
    EXPECT_NEAR(std::stod(b[plot]["points"]), std::stod(a[plot]["points"]), 5) << plot;
    EXPECT_NEAR(std::stod(b[plot]["canopy_roughness"]), std::stod(a[plot]["canopy_roughness"]), 1e-3) << plot;
    EXPECT_NEAR(std::stod(b[plot]["area_m2"]), std::stod(a[plot]["area_m2"]), 1e-3) << plot;
  }
  // A Shapefile without its .prj names no CRS: refused in one line, then accepted with --crs.
  r = Shell("ogr2ogr -f 'ESRI Shapefile' " + dir_ + "/shp " + dir_ + "/plots.geojson && rm " + dir_ + "/shp/*.prj");
  ASSERT_EQ(r.status, 0) << r.text;
  const std::string shp = dir_ + "/shp/plots.shp";
  r = Shell(kCli + " plots " + dir_ + "/field.las --plots " + shp);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.text.find(shp + " names no CRS but the cloud is in EPSG:32614"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("--crs EPSG:N"), std::string::npos) << r.text;
  r = Shell(Quiet(kCli + " plots " + dir_ + "/field.las --plots " + shp + " --crs EPSG:32614"));
  ASSERT_EQ(r.status, 0) << r.text;
  EXPECT_EQ(ReadTable(r.text)["A"]["points"], a["A"]["points"]) << "the Shapefile's plot A is the GeoJSON's";
}

TEST_F(PlotsCli, TheGeoJsonKeepsEachPolygonWithItsResultsForAGis) {
  const Output r = Shell(Quiet(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/plots.geojson --format geojson"));
  ASSERT_EQ(r.status, 0);
  std::ofstream(dir_ + "/results.geojson") << r.text;
  // GDAL's own reader opens it: four features in EPSG:32614, with our keys beside the map's.
  const Output info = Shell("ogrinfo -ro -al -so " + dir_ + "/results.geojson");
  ASSERT_EQ(info.status, 0) << info.text;
  EXPECT_NE(info.text.find("Feature Count: 4"), std::string::npos) << info.text;
  EXPECT_NE(info.text.find("UTM zone 14N"), std::string::npos) << info.text;
  for (const char* key : {"genotype:", "canopy_roughness:", "height_m:", "cover:", "lai:", "inclination:", "plant_count:"})
    EXPECT_NE(info.text.find(key), std::string::npos) << key << "\n" << info.text;
}

// The paper's order: the field's density regularised first, then the plots. The regularised
// field keeps its CRS and its metres in UTM, and its plots measure as the raw field's do: the
// same rows, B still the rougher (its 10 cm bumps barely resolved at 500 points per m^2, 4.5 cm
// apart), heights within 3 cm (the sampled points lie on the triangles between B's bumps' tops,
// up to half their 5 cm below them).
TEST_F(PlotsCli, ARegularisedFieldKeepsItsPlaceAndItsPlotsTheirTraits) {
  Output r = Shell(Quiet(kCli + " regularise " + dir_ + "/field.las " + dir_ + "/regular.las"));
  ASSERT_EQ(r.status, 0) << r.text;
  const auto report = nlohmann::json::parse(r.text);
  EXPECT_GT(report["kept"].get<int>(), 10000);
  EXPECT_LE(report["kept"].get<int>(), report["sampled"].get<int>());
  auto regular = traits::ReadCloud(dir_ + "/regular.las");
  ASSERT_TRUE(regular) << regular.error().message;
  EXPECT_EQ(regular->crs, "EPSG:32614");
  EXPECT_NEAR(regular->World(0).x(), kEast + 4, 4.1) << "still in the field, east of 712 km";
  const Output raw = Shell(Quiet(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/plots.geojson --drop-border-rows --voxel 0.06"));
  const Output reg = Shell(Quiet(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/plots.geojson --drop-border-rows --voxel 0.06 --regularise"));
  ASSERT_EQ(raw.status, 0);
  ASSERT_EQ(reg.status, 0) << reg.text;
  auto a = ReadTable(raw.text), b = ReadTable(reg.text);
  for (const std::string plot : {"A", "B"}) {
    EXPECT_EQ(b[plot]["rows"], "3") << plot;
    EXPECT_NEAR(std::stod(b[plot]["height_m"]), std::stod(a[plot]["height_m"]), 0.03) << plot;
  }
  EXPECT_GT(std::stod(b["B"]["point_roughness_median_m"]), std::stod(b["A"]["point_roughness_median_m"]));
}

TEST_F(PlotsCli, BadMapsAndCloudsAreOneLineEach) {
  Output r = Shell(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/none.geojson");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.text.substr(r.text.find("phenorig plots:")), "phenorig plots: " + dir_ + "/none.geojson: no such file\n");
  std::ofstream(dir_ + "/broken.geojson") << "{\"type\": \"FeatureCollection\", \"features\": [";
  r = Shell(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/broken.geojson");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.text.find("broken.geojson: not a plot map GDAL can read"), std::string::npos) << r.text;
  r = Shell(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/plots.geojson --crs EPSG:999999");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.text.find("--crs 'EPSG:999999' is not a CRS GDAL knows"), std::string::npos) << r.text;
  // Only unmeasurable plots: the command fails, after naming each.
  std::ofstream(dir_ + "/outside.geojson") << R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"EPSG:32614"}},"features":[)"
                                           << Feature("D", "elsewhere", Polygon(50, 50, 53, 53)) << "]}\n";
  r = Shell(kCli + " plots " + dir_ + "/field.las --plots " + dir_ + "/outside.geojson");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.text.find("(plot D): no point of the cloud inside"), std::string::npos) << r.text;
  EXPECT_NE(r.text.find("no plot of " + dir_ + "/outside.geojson could be measured"), std::string::npos) << r.text;
}

}  // namespace
