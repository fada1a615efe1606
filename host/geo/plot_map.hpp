// A field's plot map: the polygons of its plots with their attributes (plot id, genotype,
// treatment, replicate...), read with GDAL/OGR from GeoJSON, Shapefile, GeoPackage or any
// vector format GDAL reads, and brought into the cloud's coordinate reference system.
//
// The CRSs are compared as OGR sees them: the same, or reprojected when both are known; when one
// is unknown and they might differ, refused in one line unless the caller states it (--crs).
// GDAL stays in this library: the trait engine below it does not link it.
#pragma once
#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

#include "util/result.hpp"

namespace phenorig::geo {

// A ring of world x, y (easting, northing) in the cloud's CRS, closed (last point = first).
using Ring = std::vector<Eigen::Vector2d>;

struct Polygon {
  Ring outer;
  std::vector<Ring> holes;
};

struct Plot {
  int feature = 0;                // the map's feature id, for messages
  std::string id;                 // its plot id (an id / plot / name attribute, else the feature id)
  std::vector<std::pair<std::string, std::string>> attributes;  // every field, in the map's order
  std::vector<Polygon> polygons;  // a MultiPolygon's parts; empty when it could not be used
  std::string problem;            // why it cannot be used (self-intersecting, no polygon); empty if fine
  double area_m2 = 0;
};

struct PlotMap {
  std::string path;
  std::string crs;                      // the CRS it is now in (the cloud's), as WKT; empty if unknown
  std::vector<std::string> attribute_names;
  std::vector<Plot> plots;
  std::string reprojected_from;         // the map's own CRS where it was reprojected, else empty
};

struct CrsChoice {
  std::string cloud_crs;   // the cloud's (WKT or EPSG:n), empty when it names none
  std::string stated_crs;  // --crs: the CRS of whichever of the two names none
};

// Reads every feature of the map's first layer. A feature whose geometry is no polygon, or is
// invalid (a ring crossing itself), is kept with its problem so the caller can name it and go
// on with the others; an unreadable map, or CRSs that cannot be reconciled, is an error.
Result<PlotMap> ReadPlotMap(const std::string& path, const CrsChoice& crs);

// Whether world (x, y) lies inside the polygon (even-odd: inside the outer ring, outside every
// hole).
bool Contains(const Polygon& polygon, double x, double y);

// The CRS's name for messages ("EPSG:32614 (WGS 84 / UTM zone 14N)"), or the text as given.
std::string CrsName(const std::string& crs);

}  // namespace phenorig::geo
