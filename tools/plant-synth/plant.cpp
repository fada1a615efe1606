#include "plant.hpp"

#include <cmath>
#include <optional>

#include "shapes.hpp"

namespace phenorig::synth {

namespace {

struct Builder {
  Plant& p;
  std::mt19937_64 rng;
  int next_leaf = 0;

  double Jitter(double spread) { return std::uniform_real_distribution<double>(-spread, spread)(rng); }
  std::array<uint8_t, 3> Green() {
    const int g = 120 + static_cast<int>(Jitter(25)), r = 50 + static_cast<int>(Jitter(15));
    return {static_cast<uint8_t>(r), static_cast<uint8_t>(g), static_cast<uint8_t>(40 + Jitter(10))};
  }
  // rank: the leaf's node on its stem, 1 the lowest; insertion: where it (or its petiole) leaves the stem.
  void AddLeaf(LeafSpec s, int tiller, int rank, const Eigen::Vector3d& insertion) {
    s.instance = next_leaf++;
    s.rgb = Green();
    Leaf leaf = MakeLeaf(s);
    LeafTruth t;
    t.instance = s.instance;
    t.tiller = tiller;
    t.rank = rank;
    t.insertion_height_m = insertion.z();
    for (size_t i = 1; i < leaf.midrib.size(); ++i) t.length_m += (leaf.midrib[i] - leaf.midrib[i - 1]).norm();
    t.width_m = 2 * leaf.half_width_max_m;
    for (size_t f = 0; f < leaf.mesh.faces.size(); ++f) t.area_m2 += leaf.mesh.FaceArea(f);
    t.base = leaf.midrib.front();
    t.tip = leaf.midrib.back();
    // The midrib's midpoint by arc length.
    double half = t.length_m / 2, walked = 0;
    Eigen::Vector3d mid = leaf.midrib.back();
    for (size_t i = 1; i < leaf.midrib.size(); ++i) {
      const double seg = (leaf.midrib[i] - leaf.midrib[i - 1]).norm();
      if (walked + seg >= half) {
        mid = leaf.midrib[i - 1] + (leaf.midrib[i] - leaf.midrib[i - 1]) * ((half - walked) / seg);
        break;
      }
      walked += seg;
    }
    const Eigen::Vector3d d = mid - t.base;
    t.angle_deg = std::atan2(d.z(), d.head<2>().norm()) * 180 / M_PI;
    p.leaves.push_back(t);
    p.plant.Append(leaf.mesh);
  }
  // A straight-ish stem from `from` to `to` with a slight bow, as a tube (its colour: the
  // species' stem colour, else a grey-green).
  void AddStem(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double r0, double r1, Organ organ, int instance,
               std::optional<std::array<uint8_t, 3>> rgb = std::nullopt) {
    std::vector<Eigen::Vector3d> path;
    std::vector<double> radius;
    const Eigen::Vector3d bow(Jitter(0.004), Jitter(0.004), 0);
    for (int i = 0; i <= 12; ++i) {
      const double t = i / 12.0;
      path.push_back(from + (to - from) * t + bow * std::sin(M_PI * t));
      radius.push_back(r0 + (r1 - r0) * t);
    }
    const std::array<uint8_t, 3> colour = rgb ? *rgb : organ == Organ::kStem ? std::array<uint8_t, 3>{110, 130, 60}
                                                                              : std::array<uint8_t, 3>{100, 150, 60};
    p.plant.Append(Tube(path, radius, organ, instance, colour, organ == Organ::kPod ? 6 : 8));
  }
};

Result<int> StageNumber(const PlantSpec& s, bool* reproductive) {
  const std::string& st = s.stage;
  *reproductive = false;
  const bool has_r = s.species == "soybean" || s.species == "brassica";
  if (st.size() >= 2 && (st[0] == 'V' || (st[0] == 'R' && has_r))) {
    try {
      size_t used = 0;
      const int n = std::stoi(st.substr(1), &used);
      if (used == st.size() - 1 && n >= 1 && n <= (st[0] == 'V' ? 12 : 6)) {
        *reproductive = st[0] == 'R';
        return n;
      }
    } catch (const std::exception&) {
    }
  }
  return Fail(ErrorCode::kInvalidArgument, "stage '" + st + "' for " + s.species +
                                               ": use V1 to V12" + (has_r ? " or R1 to R6" : ""));
}

void Soybean(Builder& b, int n_nodes) {
  const double internode = 0.035;
  const double height = 0.03 + internode * n_nodes;
  b.AddStem({0, 0, 0}, {0, 0, height}, 0.0025 + 0.0001 * n_nodes, 0.0015, Organ::kStem, 0);
  // The unifoliate pair, opposite, at the first node.
  for (int side = 0; side < 2; ++side) {
    LeafSpec s;
    s.base = {0, 0, 0.03};
    s.azimuth_rad = M_PI / 2 + side * M_PI + b.Jitter(0.2);
    s.elevation_rad = 0.3;
    s.droop_rad = 0.5;
    s.length_m = 0.035;
    s.width_m = 0.025;
    b.AddLeaf(s, 0, 1, s.base);
  }
  // Alternate trifoliates: a petiole rising at about 45 degrees, three leaflets at its tip.
  for (int k = 1; k <= n_nodes; ++k) {
    const double z = 0.03 + internode * k;
    const double azimuth = (k % 2) * M_PI + b.Jitter(0.35);
    const double petiole = std::min(0.12, 0.04 + 0.01 * k), rise = 0.8 + b.Jitter(0.15);
    const Eigen::Vector3d dir(std::cos(azimuth) * std::cos(rise), std::sin(azimuth) * std::cos(rise), std::sin(rise));
    const Eigen::Vector3d start(0, 0, z), tip = start + petiole * dir;
    b.AddStem(start, tip, 0.0012, 0.0009, Organ::kPetiole, -1);
    const double leaflet = std::min(0.09, 0.035 + 0.005 * k);
    for (double offset : {0.0, 1.2, -1.2}) {
      LeafSpec s;
      s.base = tip;
      s.azimuth_rad = azimuth + offset + b.Jitter(0.1);
      s.elevation_rad = 0.25 + b.Jitter(0.1);
      s.droop_rad = 0.6 + b.Jitter(0.15);
      s.twist_rad = b.Jitter(0.2);
      s.length_m = leaflet * (offset == 0.0 ? 1.0 : 0.85);
      s.width_m = 0.6 * s.length_m;
      b.AddLeaf(s, 0, k + 1, start);
    }
  }
}

void Cotton(Builder& b, int n_leaves) {
  const double height = 0.05 + 0.04 * n_leaves;
  b.AddStem({0, 0, 0}, {0, 0, height}, 0.003, 0.0015, Organ::kStem, 0);
  for (int side = 0; side < 2; ++side) {  // cotyledons: opposite, kidney-round
    LeafSpec s;
    s.base = {0, 0, 0.04};
    s.azimuth_rad = side * M_PI + b.Jitter(0.2);
    s.elevation_rad = 0.15;
    s.droop_rad = 0.3;
    s.length_m = 0.03;
    s.width_m = 0.035;
    b.AddLeaf(s, 0, 1, s.base);
  }
  for (int k = 1; k <= n_leaves; ++k) {  // true leaves on a 3/8 spiral (135 degrees apart)
    const double z = 0.05 + 0.04 * k, azimuth = k * 3 * M_PI / 4 + b.Jitter(0.2);
    const double petiole = std::min(0.1, 0.04 + 0.008 * k), rise = 0.7;
    const Eigen::Vector3d dir(std::cos(azimuth) * std::cos(rise), std::sin(azimuth) * std::cos(rise), std::sin(rise));
    const Eigen::Vector3d start(0, 0, z), tip = start + petiole * dir;
    b.AddStem(start, tip, 0.0013, 0.001, Organ::kPetiole, -1);
    LeafSpec s;
    s.base = tip;
    s.azimuth_rad = azimuth + b.Jitter(0.1);
    s.elevation_rad = 0.2;
    s.droop_rad = 0.5;
    s.length_m = std::min(0.12, 0.05 + 0.008 * k);
    s.width_m = s.length_m;
    b.AddLeaf(s, 0, k + 1, start);
  }
}

// newest: how far the main stem's last leaf has grown, as a share of the one below it (1: a
// stage's plant, its last leaf full grown).
void Wheat(Builder& b, int n_leaves, double newest = 1) {
  const int tillers = 1 + std::min(4, std::max(0, n_leaves - 3));
  b.p.tiller_count = tillers;
  for (int t = 0; t < tillers; ++t) {
    const double lean = t == 0 ? 0 : 0.25 + b.Jitter(0.08), heading = 2 * M_PI * t / tillers + b.Jitter(0.3);
    const double culm = 0.04 + 0.015 * (n_leaves - t);
    const Eigen::Vector3d dir(std::sin(lean) * std::cos(heading), std::sin(lean) * std::sin(heading), std::cos(lean));
    b.AddStem({0, 0, 0}, culm * dir, 0.0018, 0.0012, Organ::kStem, t);
    const int leaves = std::max(1, n_leaves - t);
    for (int k = 1; k <= leaves; ++k) {
      LeafSpec s;
      s.base = culm * dir * (static_cast<double>(k) / (leaves + 1));
      s.azimuth_rad = heading + (k % 2) * M_PI + b.Jitter(0.3);
      s.elevation_rad = 1.0 + b.Jitter(0.15);
      s.droop_rad = 1.5 + b.Jitter(0.3);
      s.twist_rad = 1.2 + b.Jitter(0.5);
      s.length_m = std::min(0.25, 0.08 + 0.02 * k);
      s.width_m = 0.008 + 0.001 * k;
      if (t == 0 && k == leaves && newest < 1)
        s.length_m = newest * (k > 1 ? std::min(0.25, 0.08 + 0.02 * (k - 1)) : s.length_m), s.width_m *= std::max(0.3, newest);
      s.shape = 0;
      b.AddLeaf(s, t, k, s.base);
    }
  }
}

// Maize and sorghum: one stem, leaves alternating 180 degrees apart up it (distichous), each a
// sheath wrapped round the stem from its node to the ligule, then a long strap-like blade that
// arches out and down from the ligule. Blades lengthen up the plant; maize's are broader and
// droop more, sorghum's narrower and more upright. The sheaths are the stem's (they are what a
// scan sees as stem); a leaf's insertion is its ligule, where the blade leaves the stem.
struct GrassForm {
  double first_length_m, length_step_m, max_length_m;
  double width_ratio;  // width / length
  double elevation_rad, droop_rad;
};
void Grass(Builder& b, int n_leaves, const GrassForm& form, double newest = 1) {
  const double node_step = 0.018, sheath = 0.035;
  const double top = 0.01 + node_step * n_leaves + sheath + 0.01;
  const double r_stem = 0.003 + 0.0004 * n_leaves;
  b.AddStem({0, 0, 0}, {0, 0, top}, r_stem, 0.6 * r_stem, Organ::kStem, 0);
  for (int k = 1; k <= n_leaves; ++k) {
    const double node = 0.01 + node_step * (k - 1), ligule = node + sheath;
    const double azimuth = (k % 2) * M_PI + b.Jitter(0.15);
    // The sheath: a thin tube just outside the stem from the node to the ligule.
    std::vector<Eigen::Vector3d> path;
    std::vector<double> radius;
    for (int i = 0; i <= 6; ++i) {
      path.emplace_back(0, 0, node + (ligule - node) * i / 6.0);
      radius.push_back(r_stem * (1 - 0.4 * path.back().z() / top) + 0.0006);
    }
    b.p.plant.Append(Tube(path, radius, Organ::kStem, 0, {105, 140, 70}, 10));
    LeafSpec s;
    const double r_here = radius.back();
    s.base = {r_here * std::cos(azimuth), r_here * std::sin(azimuth), ligule};
    s.azimuth_rad = azimuth;
    s.elevation_rad = form.elevation_rad + b.Jitter(0.1);
    s.droop_rad = form.droop_rad + b.Jitter(0.2);
    s.twist_rad = b.Jitter(0.3);
    s.length_m = std::min(form.max_length_m, form.first_length_m + form.length_step_m * (k - 1)) * (1 + b.Jitter(0.05));
    if (k == n_leaves && newest < 1 && !b.p.leaves.empty()) s.length_m = newest * b.p.leaves.back().length_m;
    s.width_m = form.width_ratio * s.length_m;
    s.shape = 0;
    b.AddLeaf(s, 0, k, {0, 0, ligule});
  }
}

// A rosette plant that has bolted (rapeseed, Arabidopsis, other brassicas): broad leaves flat on
// the soil, then (R stages) a thin flowering stem with side branches carrying pods. The hard case
// for reconstruction from photographs: a stem 2.5 mm thick and pods 1 mm wide, some 35 cm tall
// above a rosette of leaves twenty times as wide; colours a renderer's greens do not have (a
// glaucous stem, pods turning yellow).
void Brassica(Builder& b, int rosette_leaves, int flowering) {
  for (int k = 0; k < rosette_leaves; ++k) {  // a 137.5 degree spiral, older leaves longer and flatter
    LeafSpec s;
    s.base = {0, 0, 0.004 + 0.001 * k};
    s.azimuth_rad = k * 2.39996 + b.Jitter(0.15);
    s.elevation_rad = 0.25 + 0.03 * k + b.Jitter(0.05);
    s.droop_rad = 0.45 + b.Jitter(0.1);
    s.twist_rad = b.Jitter(0.15);
    s.length_m = std::max(0.035, 0.11 - 0.006 * k) + b.Jitter(0.005);
    s.width_m = 0.45 * s.length_m;
    b.AddLeaf(s, 0, k + 1, s.base);
  }
  if (flowering == 0) return;
  const std::array<uint8_t, 3> stem_rgb = {126, 138, 120}, pod_rgb = {160, 165, 118};
  const double height = 0.08 + 0.05 * flowering;  // R6: 0.38 m
  const Eigen::Vector3d top(b.Jitter(0.01), b.Jitter(0.01), height);
  b.AddStem({0, 0, 0.005}, top, 0.00135, 0.0009, Organ::kStem, 0, stem_rgb);
  // Pods: slender cylinders on short stalks, rising from a stem's upper part.
  auto pods = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, int count) {
    for (int i = 0; i < count; ++i) {
      const double t = 0.45 + 0.5 * (i + 0.5) / count, azimuth = i * 2.39996 + b.Jitter(0.3);
      const Eigen::Vector3d base = from + (to - from) * t, axis = (to - from).normalized();
      const Eigen::Vector3d out(std::cos(azimuth), std::sin(azimuth), 0);
      const Eigen::Vector3d dir = (0.55 * axis + 0.45 * out).normalized();
      const double length = 0.03 + 0.015 * (1 - t) + b.Jitter(0.005);
      b.AddStem(base, base + length * dir, 0.0005, 0.0004, Organ::kPod, -1, pod_rgb);
    }
  };
  const int branches = std::min(4, 1 + flowering / 2);
  for (int k = 0; k < branches; ++k) {
    const double z = height * (0.4 + 0.12 * k), azimuth = k * 2.39996 + 0.7 + b.Jitter(0.3);
    const Eigen::Vector3d start = top * (z / height);
    const double length = 0.07 + 0.02 * (branches - k) + b.Jitter(0.01), rise = 0.7 + b.Jitter(0.1);
    const Eigen::Vector3d end = start + length * Eigen::Vector3d(std::cos(azimuth) * std::cos(rise), std::sin(azimuth) * std::cos(rise), std::sin(rise));
    b.AddStem(start, end, 0.0009, 0.0006, Organ::kStem, k + 1, stem_rgb);
    if (flowering >= 3) pods(start, end, 2 + flowering);
  }
  if (flowering >= 3) pods({0, 0, 0.005}, top, 3 + 2 * flowering);
}

// Scales the plant (not its scene) about its base so that it is `height` tall (top to bottom, as
// the ground truth's plant_height_m measures it): lengths by the factor, areas by its square;
// angles stay.
void ScaleToHeight(Plant& p, double height) {
  double top = -INFINITY, bottom = INFINITY;
  for (const auto& v : p.plant.vertices) top = std::max(top, v.z()), bottom = std::min(bottom, v.z());
  const double k = height / (top - bottom);
  for (auto& v : p.plant.vertices) v *= k;
  for (LeafTruth& l : p.leaves) {
    l.insertion_height_m *= k, l.length_m *= k, l.width_m *= k, l.area_m2 *= k * k;
    l.base *= k, l.tip *= k;
  }
}

}  // namespace

double GrowthLaw::HeightAt(double tt_cd) const { return height_max_m / (1 + std::exp(-height_rate_per_cd * (tt_cd - height_mid_cd))); }

Result<Plant> GeneratePlant(const PlantSpec& spec) {
  if (spec.species != "soybean" && spec.species != "cotton" && spec.species != "wheat" && spec.species != "maize" &&
      spec.species != "sorghum" && spec.species != "brassica")
    return Fail(ErrorCode::kInvalidArgument,
                "species must be soybean, cotton, wheat, maize, sorghum or brassica, not '" + spec.species + "'");
  if (spec.setting != "table" && spec.setting != "soil")
    return Fail(ErrorCode::kInvalidArgument, "setting must be table or soil, not '" + spec.setting + "'");
  const GrowthLaw& law = spec.growth;
  const bool grass = spec.species == "wheat" || spec.species == "maize" || spec.species == "sorghum";
  if (law.active() && !grass) return Fail(ErrorCode::kInvalidArgument, "a growth law is for wheat, maize or sorghum, not " + spec.species);
  if (law.active() && !(law.phyllochron_cd > 0 && law.height_max_m > 0 && law.height_rate_per_cd > 0))
    return Fail(ErrorCode::kInvalidArgument, "the growth law needs a phyllochron, a height and a rate above 0");
  // Under the law: the leaves appeared so far (the newest one counted once it shows), and how far
  // the newest has grown.
  int leaves_by_law = 0;
  double newest = 1;
  if (law.active()) {
    const double haun = law.HaunAt(law.thermal_time_cd);
    leaves_by_law = static_cast<int>(std::floor(haun)) + 1;
    newest = haun - std::floor(haun);
    if (newest < 0.05) --leaves_by_law, newest = 1;  // the next leaf has not yet shown
    if (leaves_by_law < 2 || leaves_by_law > 12)
      return Fail(ErrorCode::kInvalidArgument, "the growth law gives a Haun stage of " + std::to_string(haun) +
                                                   ": the plant needs from 2 to 12 leaves (between 1 and 12 phyllochrons)");
  }
  bool reproductive = false;
  auto stage = law.active() ? Result<int>(leaves_by_law) : StageNumber(spec, &reproductive);
  if (!stage) return tl::unexpected(stage.error());
  Plant p;
  p.spec = spec;
  if (law.active()) p.spec.stage = "V" + std::to_string(*stage);
  Builder b{p, std::mt19937_64(spec.seed)};
  if (spec.species == "soybean") Soybean(b, reproductive ? 6 + *stage + (*stage + 1) / 2 : *stage);
  else if (spec.species == "cotton") Cotton(b, *stage);
  else if (spec.species == "brassica") Brassica(b, reproductive ? 12 : *stage, reproductive ? *stage : 0);
  else if (spec.species == "maize") Grass(b, *stage, {0.12, 0.07, 0.6, 0.09, 0.8, 1.4}, newest);
  else if (spec.species == "sorghum") Grass(b, *stage, {0.10, 0.06, 0.5, 0.07, 1.0, 1.0}, newest);
  else Wheat(b, *stage, newest);
  if (law.active()) ScaleToHeight(p, law.HeightAt(law.thermal_time_cd));

  const double pot_height = 0.15;
  if (spec.setting == "table") {
    p.scene.Append(Pot(0.09, 0.07, pot_height));
    p.scene.Append(Square(0.8, -pot_height, Organ::kTable, {170, 170, 175}));
  } else {
    p.scene.Append(Square(0.8, 0, Organ::kSoil, {95, 70, 50}, 16));
  }
  if (spec.reference) {
    const double r = spec.reference_diameter_m / 2;
    const double floor = spec.setting == "table" ? -pot_height : 0;
    p.reference_centre = {0.2, -0.15, floor + r};
    // Finely tessellated: the scale check measures this sphere's image to 0.1 %, and a 32-sided
    // outline would be 0.3-0.6 % smaller than the sphere it stands for.
    p.scene.Append(Sphere(p.reference_centre, r, Organ::kReference, spec.reference_rgb, 64));
  }
  return p;
}

}  // namespace phenorig::synth
