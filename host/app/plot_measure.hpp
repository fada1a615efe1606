// What `phenorig plots` does to each plot, whether the field is read whole or plot by plot: the
// arguments, where each point falls in the map, one plot measured into its table row, the table.
#pragma once
#include <Eigen/Core>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "geo/plot_map.hpp"
#include "traits/cloud.hpp"
#include "traits/field/cloth_ground.hpp"
#include "traits/field/plot_traits.hpp"

namespace phenorig::app {

struct PlotsArgs {
  std::string cloud, map, crs, out, format = "csv", columns;
  traits::ClothOptions cloth;
  traits::PlotTraitOptions traits;
  bool regularise = false;
  bool count_plants = false;
  std::string species = "generic";  // the plant-instance settings of --count-plants
  bool plot_by_plot = false;        // read a LAS a plot at a time (also past max_points_whole points)
  double max_points_whole = 20e6;
};

// The results' keys, after the map's attributes (a contract: scripts read them by name).
extern const std::vector<std::string> kResultKeys;

// Where points fall in a plot map: a coarse grid over the polygons' boxes, so a point is tested
// only against the polygons near it.
class PlotLocator {
 public:
  // `margin_m` grows each plot's box for Near (the context a plot's ground needs).
  PlotLocator(const geo::PlotMap& map, double margin_m);
  // The plot (its index in the map) whose polygon holds (x, y), the earliest in map order; -1.
  int PlotOf(double x, double y) const;
  // The plots whose box, grown by the margin, holds (x, y), each once, in map order.
  void Near(double x, double y, std::vector<int>& plots) const;

 private:
  struct Candidate {
    int plot;
    const geo::Polygon* polygon;
    Eigen::Vector2d low, high;  // the polygon's box, grown by the margin
  };
  int CellOf(double v, int axis) const;
  const std::vector<Candidate>& CellAt(double x, double y) const;
  static constexpr int kCells = 256;  // per side; a plot of a 100-plot map spans a few
  Eigen::Vector2d low_, high_, cell_;
  std::vector<std::vector<Candidate>> grid_;
  std::vector<Candidate> none_;
};

// A plot's results as `plots` reports them, and its points' rows and roughness.
struct PlotOutcome {
  nlohmann::ordered_json result;
  std::vector<int> row;          // per point of the plot: its row, -1 none
  std::vector<float> roughness;  // per point: its point roughness, NaN none
  bool measured = false;
};

// The plot map in the cloud's CRS (`cloud_crs`), saying on stderr what was assumed or reprojected.
Result<geo::PlotMap> ReadPlotsMap(const PlotsArgs& a, const std::string& cloud_crs);
// Why a plot cannot be measured (an invalid polygon, no point inside), or "" where it can.
std::string WhyUnmeasurable(const geo::Plot& plot, size_t points_inside);
// "MAP: feature F (plot ID)": how a plot is named in what is said of it.
std::string PlotName(const PlotsArgs& a, const geo::Plot& plot);
// Says `message` on stderr as the command's own line; returns the exit status 1.
int PlotsFailed(const std::string& message);
// The points `inside` of `from` as a plot's cloud: positions, their heights above the ground
// (`height`, per point of `from`) as height_above_ground_m, and colours where asked and present.
traits::Cloud PlotPart(const traits::Cloud& from, const std::vector<uint32_t>& inside, const std::vector<float>& height, bool colours);
// A row of nulls with the reason in `note`.
nlohmann::ordered_json Unmeasured(const std::string& why);
// `part`: the plot's points with their height_above_ground_m (and colours for --count-plants).
// Says on stderr what a user must know, naming the plot `name`; `k` of `plots` for progress.
PlotOutcome MeasureOnePlot(const traits::Cloud& part, const geo::Plot& plot, const std::string& name, size_t k, size_t plots,
                           const PlotsArgs& a);
// The table (CSV or GeoJSON) to standard output, or to the --out folder. False when it failed
// (said on stderr).
bool WritePlotsTable(const PlotsArgs& a, const geo::PlotMap& map, const std::vector<nlohmann::ordered_json>& results,
                     std::string* written);

}  // namespace phenorig::app
