#include "plot_geojson.hpp"

#include <ogr_spatialref.h>

#include <cmath>
#include <cstdio>

namespace phenorig::geo {

namespace {

// Coordinates to the millimetre in a projected CRS (a ninth decimal of a degree otherwise).
nlohmann::ordered_json Position(const Eigen::Vector2d& p, bool degrees) {
  auto round = [&](double v) { return degrees ? std::round(v * 1e9) / 1e9 : std::round(v * 1e3) / 1e3; };
  return {round(p.x()), round(p.y())};
}

nlohmann::ordered_json Rings(const Polygon& polygon, bool degrees) {
  nlohmann::ordered_json rings = nlohmann::ordered_json::array();
  auto ring = [&](const Ring& r) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const auto& p : r) out.push_back(Position(p, degrees));
    return out;
  };
  rings.push_back(ring(polygon.outer));
  for (const Ring& hole : polygon.holes) rings.push_back(ring(hole));
  return rings;
}

}  // namespace

std::string CrsUrn(const std::string& crs) {
  if (crs.empty()) return "";
  OGRSpatialReference s;
  if (s.SetFromUserInput(crs.c_str()) != OGRERR_NONE) return "";
  s.AutoIdentifyEPSG();
  const char* authority = s.GetAuthorityName(nullptr);
  const char* code = s.GetAuthorityCode(nullptr);
  if (!authority || !code || std::string(authority) != "EPSG") return "";
  return std::string("urn:ogc:def:crs:EPSG::") + code;
}

std::string PlotsGeoJson(const PlotMap& map, const std::vector<nlohmann::ordered_json>& results) {
  nlohmann::ordered_json fc = {{"type", "FeatureCollection"}, {"name", "plots"}};
  bool degrees = false;
  if (!map.crs.empty()) {
    OGRSpatialReference s;
    degrees = s.SetFromUserInput(map.crs.c_str()) == OGRERR_NONE && s.IsGeographic();
    if (const std::string urn = CrsUrn(map.crs); !urn.empty()) fc["crs"] = {{"type", "name"}, {"properties", {{"name", urn}}}};
  }
  nlohmann::ordered_json features = nlohmann::ordered_json::array();
  for (size_t i = 0; i < map.plots.size(); ++i) {
    const Plot& plot = map.plots[i];
    nlohmann::ordered_json properties = nlohmann::ordered_json::object();
    for (const auto& [name, value] : plot.attributes) properties[name] = value;
    if (i < results.size())
      for (const auto& [name, value] : results[i].items()) properties[name] = value;
    nlohmann::ordered_json geometry = nullptr;
    if (plot.polygons.size() == 1) {
      geometry = {{"type", "Polygon"}, {"coordinates", Rings(plot.polygons[0], degrees)}};
    } else if (plot.polygons.size() > 1) {
      nlohmann::ordered_json parts = nlohmann::ordered_json::array();
      for (const Polygon& p : plot.polygons) parts.push_back(Rings(p, degrees));
      geometry = {{"type", "MultiPolygon"}, {"coordinates", parts}};
    }
    features.push_back({{"type", "Feature"}, {"id", plot.feature}, {"properties", properties}, {"geometry", geometry}});
  }
  fc["features"] = features;
  return fc.dump(1) + "\n";
}

}  // namespace phenorig::geo
