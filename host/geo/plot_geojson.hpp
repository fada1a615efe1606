// Plots and their results as GeoJSON that any GIS opens: one Feature per plot with its polygon
// (in the map's coordinates as read: the cloud's CRS) and properties (the map's attributes, then
// the results), and the CRS named as GDAL and QGIS read it (a "crs" member with its EPSG URN) when
// it is not longitude/latitude.
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "plot_map.hpp"

namespace phenorig::geo {

// results[i]: the properties of map.plots[i] after its attributes (numbers, text or null).
std::string PlotsGeoJson(const PlotMap& map, const std::vector<nlohmann::ordered_json>& results);

// "urn:ogc:def:crs:EPSG::32614" for a CRS with an EPSG code; empty otherwise.
std::string CrsUrn(const std::string& crs);

}  // namespace phenorig::geo
