// The shapes plants and scenes are built from: tubes along a path (stems, petioles, tillers),
// leaf blades along a bent, twisted midrib, and closed solids (pot, reference sphere, table).
#pragma once
#include "mesh.hpp"

namespace phenorig::synth {

// A tube of `sides` facets around the polyline, with radius per path point.
Mesh Tube(const std::vector<Eigen::Vector3d>& path, const std::vector<double>& radius, Organ organ, int instance,
          std::array<uint8_t, 3> rgb, int sides = 8);

struct LeafSpec {
  Eigen::Vector3d base{0, 0, 0};
  double azimuth_rad = 0;      // direction of the midrib's start in the top view
  double elevation_rad = 0.5;  // angle of the midrib's start above the horizontal
  double droop_rad = 0.4;      // how much the midrib bends down from base to tip
  double twist_rad = 0;        // rotation of the blade about the midrib from base to tip
  double length_m = 0.06;      // midrib arc length
  double width_m = 0.04;       // widest extent across the midrib
  double shape = 1;            // 1 ovate (soybean, cotton), 0 strap-like (wheat)
  int instance = 0;
  std::array<uint8_t, 3> rgb = {60, 140, 50};
};

struct Leaf {
  Mesh mesh;
  std::vector<Eigen::Vector3d> midrib;  // base first; the mesh's centre line, exactly
  double half_width_max_m = 0;
};

Leaf MakeLeaf(const LeafSpec& spec, int segments = 24, int across = 6);

Mesh Sphere(const Eigen::Vector3d& centre, double radius, Organ organ, std::array<uint8_t, 3> rgb, int rings = 16);
// A pot: a frustum from its rim (radius r_top at z = 0) down to z = -height (radius r_bottom),
// with the soil surface as a disc at z = 0.
Mesh Pot(double r_top, double r_bottom, double height, int sides = 32);
// A flat square of side `size` centred at (0, 0, z).
Mesh Square(double size, double z, Organ organ, std::array<uint8_t, 3> rgb, int cells = 8);

}  // namespace phenorig::synth
