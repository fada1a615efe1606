#include "organs_report.hpp"

#include <cmath>
#include <sstream>

namespace phenorig::app {

namespace {

nlohmann::ordered_json Point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
// NaN (a trait the cloud does not resolve) as null.
nlohmann::ordered_json Value(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

std::string UnitOf(const std::string& name) {
  if (name.size() > 2 && name.compare(name.size() - 2, 2, "_m") == 0) return "m";
  return "1";
}

}  // namespace

nlohmann::ordered_json OrgansJson(const traits::OrganTraits& t, const traits::OrganSegmentation& s,
                                  const traits::OrganOptions& options, const std::string& species) {
  nlohmann::ordered_json j;
  j["species"] = species;
  const traits::PlantOrganTraits& p = t.plant;
  j["plant"] = {{"leaf_count", p.leaf_count},
                {"tiller_count", p.tiller_count},
                {"stem_height_m", p.stem_height_m},
                {"plant_height_pulled_m", p.plant_height_pulled_m},
                {"cotyledon_node_height_m", Value(p.cotyledon_node_height_m)},
                {"haun_stage", Value(p.haun_stage)}};
  nlohmann::ordered_json leaves = nlohmann::ordered_json::array();
  for (const traits::LeafTraits& l : t.leaves) {
    const traits::LeafGeometry& g = l.geometry;
    nlohmann::ordered_json midrib = nlohmann::ordered_json::array();
    for (const Eigen::Vector3d& m : g.midrib) midrib.push_back(Point(m));
    leaves.push_back({{"instance", l.instance},
                      {"rank", l.rank},
                      {"stem", l.stem},
                      {"length_m", g.length_m},
                      {"width_m", g.width_m},
                      {"area_m2", g.area_m2},
                      {"mesh_area_m2", g.mesh_area_m2},
                      {"angle_deg", g.angle_deg},
                      {"insertion_height_m", l.insertion_height_m},
                      {"azimuth_deg", g.azimuth_deg},
                      {"points", g.points},
                      {"base", Point(g.base)},
                      {"tip", Point(g.tip)},
                      {"midrib", midrib}});
  }
  j["leaves"] = leaves;
  nlohmann::ordered_json stems = nlohmann::ordered_json::array();
  for (const traits::StemTraits& st : t.stems)
    stems.push_back({{"instance", st.instance},
                     {"kind", st.tiller ? "tiller" : "main"},
                     {"height_m", st.height_m},
                     {"base_diameter_m", Value(st.base_diameter_m)}});
  j["stems"] = stems;
  nlohmann::ordered_json petioles = nlohmann::ordered_json::array();
  for (const traits::OrganRecord& r : s.organs)
    if (r.organ == traits::OrganClass::kPetiole && !r.nodes.empty()) petioles.push_back({{"instance", r.instance}, {"stem", r.stem}});
  j["petioles"] = petioles;
  nlohmann::ordered_json parameters;
  for (const auto& [name, value] : options.Echo()) parameters[name] = {{"value", value}, {"unit", UnitOf(name)}};
  j["parameters"] = parameters;
  j["segmentation"] = {{"method", "geodesic level sets"},
                       {"nodes", s.graph.nodes.size()},
                       {"slices", s.tree.slices.size()},
                       {"bridges", s.graph.bridges},
                       {"unreached_nodes", s.graph.unreached_nodes}};
  j["notes"] = t.notes;
  return j;
}

std::string LeavesCsv(const traits::OrganTraits& t) {
  std::ostringstream out;
  out.precision(9);
  out << "instance,rank,stem,length_m,width_m,area_m2,mesh_area_m2,angle_deg,insertion_height_m,azimuth_deg\n";
  for (const traits::LeafTraits& l : t.leaves) {
    const traits::LeafGeometry& g = l.geometry;
    out << l.instance << ',' << l.rank << ',' << l.stem << ',' << g.length_m << ',' << g.width_m << ',' << g.area_m2 << ','
        << g.mesh_area_m2 << ',' << g.angle_deg << ',' << l.insertion_height_m << ',' << g.azimuth_deg << '\n';
  }
  return out.str();
}

}  // namespace phenorig::app
