#include "plot_map.hpp"

#include <cpl_error.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

namespace phenorig::geo {

namespace {

void RegisterOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    // GDAL's own messages go nowhere: each failure is reported once, in our words, with its text.
    CPLSetErrorHandler(CPLQuietErrorHandler);
  });
}

std::string LastGdalError() {
  const std::string m = CPLGetLastErrorMsg();
  return m.empty() ? "no reason given" : m;
}

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};

// A CRS from the text a cloud or --crs gives (WKT, "EPSG:n", PROJ strings), in x = easting order.
Result<OGRSpatialReference> ParseCrs(const std::string& text, const std::string& what) {
  OGRSpatialReference s;
  if (s.SetFromUserInput(text.c_str(), OGRSpatialReference::SET_FROM_USER_INPUT_LIMITATIONS) != OGRERR_NONE)
    return Fail(ErrorCode::kInvalidArgument, what + " '" + (text.size() > 60 ? text.substr(0, 60) + "..." : text) +
                                                 "' is not a CRS GDAL knows (give one as EPSG:32614, say)");
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return s;
}

std::string NameOf(const OGRSpatialReference& s) {
  const char* authority = s.GetAuthorityName(nullptr);
  const char* code = s.GetAuthorityCode(nullptr);
  const char* name = s.GetName();
  std::string out = authority && code ? std::string(authority) + ":" + code : "";
  if (name) out += out.empty() ? std::string(name) : " (" + std::string(name) + ")";
  return out.empty() ? "an unnamed CRS" : out;
}

std::string Wkt(const OGRSpatialReference& s) {
  char* text = nullptr;
  s.exportToWkt(&text);
  std::string out = text ? text : "";
  CPLFree(text);
  return out;
}

Ring RingOf(const OGRLinearRing& r) {
  Ring out;
  out.reserve(static_cast<size_t>(r.getNumPoints()));
  for (int i = 0; i < r.getNumPoints(); ++i) out.emplace_back(r.getX(i), r.getY(i));
  if (!out.empty() && out.front() != out.back()) out.push_back(out.front());
  return out;
}

Polygon PolygonOf(const OGRPolygon& p) {
  Polygon out;
  if (const OGRLinearRing* outer = p.getExteriorRing()) out.outer = RingOf(*outer);
  for (int i = 0; i < p.getNumInteriorRings(); ++i) out.holes.push_back(RingOf(*p.getInteriorRing(i)));
  return out;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Which field names a plot: the first of these a map has.
std::string PlotIdOf(const std::vector<std::pair<std::string, std::string>>& attributes, int feature) {
  for (const char* name : {"plot_id", "plot", "id", "name"})
    for (const auto& [key, value] : attributes)
      if (Lower(key) == name && !value.empty()) return value;
  return std::to_string(feature);
}

bool InRing(const Ring& ring, double x, double y) {
  bool inside = false;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Eigen::Vector2d &a = ring[i], &b = ring[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) inside = !inside;
  }
  return inside;
}

}  // namespace

bool Contains(const Polygon& polygon, double x, double y) {
  if (polygon.outer.size() < 4 || !InRing(polygon.outer, x, y)) return false;
  for (const Ring& hole : polygon.holes)
    if (hole.size() >= 4 && InRing(hole, x, y)) return false;
  return true;
}

std::string CrsName(const std::string& crs) {
  RegisterOnce();
  auto s = ParseCrs(crs, "CRS");
  return s ? NameOf(*s) : crs;
}

Result<PlotMap> ReadPlotMap(const std::string& path, const CrsChoice& choice) {
  RegisterOnce();
  if (!std::filesystem::exists(path)) return Fail(ErrorCode::kIo, path + ": no such file");
  std::unique_ptr<GDALDataset, DatasetCloser> ds(
      static_cast<GDALDataset*>(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
  if (!ds) return Fail(ErrorCode::kInvalidArgument, path + ": not a plot map GDAL can read (" + LastGdalError() + ")");
  if (ds->GetLayerCount() == 0) return Fail(ErrorCode::kInvalidArgument, path + ": has no layer of features");
  OGRLayer* layer = ds->GetLayer(0);

  // The two CRSs, and --crs for whichever names none (the cloud's first).
  std::optional<OGRSpatialReference> map_crs, cloud_crs;
  if (const OGRSpatialReference* s = layer->GetSpatialRef()) {
    map_crs = *s;
    map_crs->SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  }
  if (!choice.cloud_crs.empty()) {
    auto s = ParseCrs(choice.cloud_crs, "the cloud's CRS");
    if (!s) return tl::unexpected(s.error());
    cloud_crs = *s;
  }
  if (!choice.stated_crs.empty()) {
    auto s = ParseCrs(choice.stated_crs, "--crs");
    if (!s) return tl::unexpected(s.error());
    if (!cloud_crs) cloud_crs = *s;
    if (!map_crs) map_crs = *s;
  }
  if (map_crs.has_value() != cloud_crs.has_value())
    return Fail(ErrorCode::kInvalidArgument,
                map_crs ? path + " is in " + NameOf(*map_crs) + " but the cloud names no CRS: state the cloud's with --crs EPSG:N"
                        : path + " names no CRS but the cloud is in " + NameOf(*cloud_crs) + ": state the map's with --crs EPSG:N");
  if (cloud_crs && cloud_crs->IsGeographic())
    return Fail(ErrorCode::kInvalidArgument, "the cloud is in " + NameOf(*cloud_crs) +
                                                 ", in degrees: roughness and heights need metres (reproject the cloud to a projected CRS such as UTM)");
  PlotMap out;
  out.path = path;
  std::unique_ptr<OGRCoordinateTransformation> transform;
  if (cloud_crs) {
    out.crs = Wkt(*cloud_crs);
    if (!map_crs->IsSame(&*cloud_crs)) {
      transform.reset(OGRCreateCoordinateTransformation(&*map_crs, &*cloud_crs));
      if (!transform)
        return Fail(ErrorCode::kInvalidArgument, path + ": cannot be reprojected from " + NameOf(*map_crs) + " to the cloud's " +
                                                     NameOf(*cloud_crs) + " (" + LastGdalError() + ")");
      out.reprojected_from = NameOf(*map_crs);
    }
  }
  OGRFeatureDefn* fields = layer->GetLayerDefn();
  for (int i = 0; i < fields->GetFieldCount(); ++i) out.attribute_names.push_back(fields->GetFieldDefn(i)->GetNameRef());
  layer->ResetReading();
  for (OGRFeature* raw; (raw = layer->GetNextFeature()) != nullptr;) {
    std::unique_ptr<OGRFeature, void (*)(OGRFeature*)> f(raw, OGRFeature::DestroyFeature);
    Plot p;
    p.feature = static_cast<int>(f->GetFID());
    for (int i = 0; i < fields->GetFieldCount(); ++i)
      p.attributes.emplace_back(out.attribute_names[static_cast<size_t>(i)], f->IsFieldSetAndNotNull(i) ? f->GetFieldAsString(i) : "");
    p.id = PlotIdOf(p.attributes, p.feature);
    const OGRGeometry* g = f->GetGeometryRef();
    const OGRwkbGeometryType type = g ? wkbFlatten(g->getGeometryType()) : wkbUnknown;
    if (!g) {
      p.problem = "has no geometry";
    } else if (type != wkbPolygon && type != wkbMultiPolygon) {
      p.problem = std::string("is a ") + OGRGeometryTypeToName(g->getGeometryType()) + ", not a polygon";
    } else {
      std::unique_ptr<OGRGeometry> shape(g->clone());
      if (transform && shape->transform(transform.get()) != OGRERR_NONE) {
        p.problem = "cannot be reprojected to the cloud's CRS (" + LastGdalError() + ")";
      } else if (!shape->IsValid()) {
        p.problem = "is not a valid polygon (a ring crosses itself, or a hole lies outside its ring)";
      } else if (type == wkbPolygon) {
        p.polygons.push_back(PolygonOf(*shape->toPolygon()));
        p.area_m2 = shape->toPolygon()->get_Area();
      } else {
        for (const OGRPolygon* part : *shape->toMultiPolygon()) p.polygons.push_back(PolygonOf(*part));
        p.area_m2 = shape->toMultiPolygon()->get_Area();
      }
    }
    out.plots.push_back(std::move(p));
  }
  if (out.plots.empty()) return Fail(ErrorCode::kInvalidArgument, path + ": has no features (no plots)");
  return out;
}

}  // namespace phenorig::geo
