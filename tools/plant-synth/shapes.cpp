#include "shapes.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace phenorig::synth {

namespace {

void AddQuad(Mesh& m, uint32_t a, uint32_t b, uint32_t c, uint32_t d, Organ organ, int instance, std::array<uint8_t, 3> rgb) {
  m.faces.push_back({{a, b, c}, organ, instance, rgb});
  m.faces.push_back({{a, c, d}, organ, instance, rgb});
}

// Any unit vector perpendicular to t.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& t) {
  const Eigen::Vector3d other = std::abs(t.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  return t.cross(other).normalized();
}

}  // namespace

Mesh Tube(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& radius, Organ organ, int instance,
          std::array<uint8_t, 3> rgb, int sides) {
  Mesh m;
  Eigen::Vector3d normal = Perpendicular((path[1] - path[0]).normalized());
  for (size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector3d t = (path[std::min(i + 1, path.size() - 1)] - path[i == 0 ? 0 : i - 1]).normalized();
    normal = (normal - normal.dot(t) * t).normalized();  // parallel transport: no twisting of the rings
    const Eigen::Vector3d binormal = t.cross(normal);
    for (int s = 0; s < sides; ++s) {
      const double a = 2 * M_PI * s / sides;
      m.vertices.push_back(path[i] + radius[i] * (std::cos(a) * normal + std::sin(a) * binormal));
    }
  }
  for (size_t i = 0; i + 1 < path.size(); ++i)
    for (int s = 0; s < sides; ++s) {
      const auto a = static_cast<uint32_t>(i * sides + s), b = static_cast<uint32_t>(i * sides + (s + 1) % sides);
      AddQuad(m, a, b, b + sides, a + sides, organ, instance, rgb);
    }
  return m;
}

Leaf MakeLeaf(const LeafSpec& s, int segments, int across) {
  Leaf leaf;
  const Eigen::Vector3d heading(std::cos(s.azimuth_rad), std::sin(s.azimuth_rad), 0);
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(heading);  // horizontal, across the blade
  const double step = s.length_m / segments;
  Eigen::Vector3d p = s.base;
  std::vector<Eigen::Vector3d> across_dir;
  for (int i = 0; i <= segments; ++i) {
    const double t = static_cast<double>(i) / segments;
    leaf.midrib.push_back(p);
    const double elevation = s.elevation_rad - s.droop_rad * t;
    const Eigen::Vector3d tangent = std::cos(elevation) * heading + std::sin(elevation) * Eigen::Vector3d::UnitZ();
    // The blade's across direction: horizontal at the base, turned about the midrib by the twist.
    across_dir.push_back(Eigen::AngleAxisd(s.twist_rad * t, tangent) * side);
    p += step * (std::cos(s.elevation_rad - s.droop_rad * (t + 0.5 / segments)) * heading +
                 std::sin(s.elevation_rad - s.droop_rad * (t + 0.5 / segments)) * Eigen::Vector3d::UnitZ());
  }
  // Half-width along the midrib: ovate (widest near a third) or strap-like (tapering to the tip).
  auto half_width = [&](double t) {
    const double ovate = std::pow(std::sin(M_PI * std::pow(t, 0.8)), 0.9);
    const double strap = std::min(1.0, 6 * t) * std::pow(1 - t, 0.6);
    return 0.5 * s.width_m * (s.shape * ovate + (1 - s.shape) * strap);
  };
  for (int i = 0; i <= segments; ++i) {
    const double t = static_cast<double>(i) / segments, w = half_width(t);
    leaf.half_width_max_m = std::max(leaf.half_width_max_m, w);
    for (int j = -across; j <= across; ++j)
      leaf.mesh.vertices.push_back(leaf.midrib[static_cast<size_t>(i)] + across_dir[static_cast<size_t>(i)] * (w * j / across));
  }
  const int row = 2 * across + 1;
  for (int i = 0; i < segments; ++i)
    for (int j = 0; j < 2 * across; ++j) {
      const auto a = static_cast<uint32_t>(i * row + j);
      AddQuad(leaf.mesh, a, a + 1, a + 1 + row, a + row, Organ::kLeaf, s.instance, s.rgb);
    }
  // Drop the degenerate triangles where the half-width is zero (base and tip).
  std::vector<Face> kept;
  for (size_t f = 0; f < leaf.mesh.faces.size(); ++f)
    if (leaf.mesh.FaceArea(f) > 1e-14) kept.push_back(leaf.mesh.faces[f]);
  leaf.mesh.faces = kept;
  return leaf;
}

Mesh Sphere(const Eigen::Vector3d& c, double r, Organ organ, std::array<uint8_t, 3> rgb, int rings) {
  Mesh m;
  const int segments = 2 * rings;
  for (int i = 0; i <= rings; ++i) {
    const double theta = M_PI * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * M_PI * j / segments;
      m.vertices.push_back(c + r * Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const auto a = static_cast<uint32_t>(i * segments + j), b = static_cast<uint32_t>(i * segments + (j + 1) % segments);
      AddQuad(m, a, a + segments, b + segments, b, organ, -1, rgb);
    }
  std::vector<Face> kept;
  for (size_t f = 0; f < m.faces.size(); ++f)
    if (m.FaceArea(f) > 1e-14) kept.push_back(m.faces[f]);
  m.faces = kept;
  return m;
}

Mesh Pot(double r_top, double r_bottom, double height, int sides) {
  Mesh m;
  const std::array<uint8_t, 3> pot_rgb = {150, 80, 40}, soil_rgb = {90, 60, 40};
  for (int s = 0; s < sides; ++s) {
    const double a = 2 * M_PI * s / sides;
    m.vertices.emplace_back(r_top * std::cos(a), r_top * std::sin(a), 0);
    m.vertices.emplace_back(r_bottom * std::cos(a), r_bottom * std::sin(a), -height);
  }
  for (int s = 0; s < sides; ++s) {
    const auto a = static_cast<uint32_t>(2 * s), b = static_cast<uint32_t>(2 * ((s + 1) % sides));
    AddQuad(m, a, a + 1, b + 1, b, Organ::kPot, -1, pot_rgb);
  }
  const auto centre = static_cast<uint32_t>(m.vertices.size());
  m.vertices.emplace_back(0, 0, 0);
  for (int s = 0; s < sides; ++s)
    m.faces.push_back({{centre, static_cast<uint32_t>(2 * s), static_cast<uint32_t>(2 * ((s + 1) % sides))}, Organ::kSoil, -1, soil_rgb});
  return m;
}

Mesh Square(double size, double z, Organ organ, std::array<uint8_t, 3> rgb, int cells) {
  Mesh m;
  for (int i = 0; i <= cells; ++i)
    for (int j = 0; j <= cells; ++j) m.vertices.emplace_back(size * (i / double(cells) - 0.5), size * (j / double(cells) - 0.5), z);
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j) {
      const auto a = static_cast<uint32_t>(i * (cells + 1) + j);
      AddQuad(m, a, a + static_cast<uint32_t>(cells + 1), a + static_cast<uint32_t>(cells + 2), a + 1, organ, -1, rgb);
    }
  return m;
}

}  // namespace phenorig::synth
