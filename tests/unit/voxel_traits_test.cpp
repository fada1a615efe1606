// Voxel volume and area on shapes whose cells can be counted by hand.
#include <gtest/gtest.h>

#include "traits/measure/voxel_traits.hpp"

namespace phenorig::traits {
namespace {

constexpr double kA = 0.015;

// Points near the centres of an nx x ny x nz block of cells (several per cell, as a dense scan
// has), plus one at the origin, which anchors the grid there: no point sits on a cell boundary,
// where float rounding could pick either side.
Cloud Block(int nx, int ny, int nz, int z0 = 0) {
  Cloud c;
  c.xyz.emplace_back(0.f, 0.f, 0.f);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = z0; k < z0 + nz; ++k)
        for (double f : {0.4, 0.5, 0.6})
          c.xyz.emplace_back(static_cast<float>((i + f) * kA), static_cast<float>((j + f) * kA), static_cast<float>((k + f) * kA));
  return c;
}

TEST(VoxelTraits, SolidCubeCountsCellsAndOuterFaces) {
  const VoxelTraits v = MeasureVoxels(Block(20, 20, 20), kA);
  EXPECT_EQ(v.occupied_voxels, 8000u);
  EXPECT_NEAR(v.voxel_volume_m3, 8000 * kA * kA * kA, 1e-12);
  EXPECT_NEAR(v.voxel_area_m2, 6 * 400 * kA * kA, 1e-12);
  EXPECT_NEAR(v.voxel_area_ratio_top_bottom, 1.0, 1e-12) << "a cube is the same above and below";
}

TEST(VoxelTraits, WideBaseUnderANarrowTopHasARatioBelowOne) {
  // A 10x10x5 slab under a 2x2x5 column: 500 + 20 cells.
  Cloud c = Block(10, 10, 5);
  const Cloud top = Block(2, 2, 5, 5);  // its origin point falls in a slab cell
  c.xyz.insert(c.xyz.end(), top.xyz.begin(), top.xyz.end());
  const VoxelTraits v = MeasureVoxels(c, kA);
  EXPECT_EQ(v.occupied_voxels, 520u);
  // Slab faces: 2 x 100 + 4 x 50 = 400, less the 4 cells the column covers; column: 4 x 10 + 4 = 44.
  EXPECT_NEAR(v.voxel_area_m2, (400 - 4 + 44) * kA * kA, 1e-12);
  // Split at half the height (z 0 to 9.6 cells: at 4.8, between cells 4 and 5): upper = the column's 44, lower = 396.
  EXPECT_NEAR(v.voxel_area_ratio_top_bottom, 44.0 / 396, 1e-12);
}

}  // namespace
}  // namespace phenorig::traits
