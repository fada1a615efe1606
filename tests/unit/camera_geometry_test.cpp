// The rig camera's geometry, shared by the renderer and by carving (host/rig/camera_geometry.hpp).
#include <gtest/gtest.h>

#include "rig/camera_geometry.hpp"
#include "rig/rig_file.hpp"

namespace phenorig::rig {
namespace {

CameraRig TestRig() {
  CameraRig c;
  c.intrinsics = {1280, 1024, 1500, 1500, 639.5, 511.5};
  c.world_to_camera = LookAtAxis(1.4, 30, 0.12);
  return c;
}

TEST(CameraGeometry, TheLookAtPointProjectsToThePrincipalPoint) {
  const CameraRig c = TestRig();
  const Eigen::Vector3d p = c.TableToCamera(0) * Eigen::Vector3d(0, 0, 0.12);
  EXPECT_NEAR(p.z(), 1.4, 1e-12);
  const Eigen::Vector2d uv = c.intrinsics.Project(p);
  EXPECT_NEAR(uv.x(), 639.5, 1e-9);
  EXPECT_NEAR(uv.y(), 511.5, 1e-9);
  // It stays there at any table angle: it is on the axis.
  EXPECT_NEAR(c.intrinsics.Project(c.TableToCamera(137) * Eigen::Vector3d(0, 0, 0.12)).x(), 639.5, 1e-9);
}

TEST(CameraGeometry, CameraSitsAtItsElevationAndUpIsUpInTheImage) {
  const CameraRig c = TestRig();
  const Eigen::Vector3d centre = c.CentreInTable(0);
  EXPECT_NEAR(centre.z() - 0.12, 1.4 * std::sin(M_PI / 6), 1e-12);
  EXPECT_NEAR(centre.y(), -1.4 * std::cos(M_PI / 6), 1e-12);
  // A point higher on the axis appears higher in the image (smaller row).
  EXPECT_LT(c.intrinsics.Project(c.TableToCamera(0) * Eigen::Vector3d(0, 0, 0.3)).y(), 511.5);
  // +x of the world is to the right.
  EXPECT_GT(c.intrinsics.Project(c.TableToCamera(0) * Eigen::Vector3d(0.1, 0, 0.12)).x(), 639.5);
}

TEST(CameraGeometry, TurningTheTableBy90DegreesMovesTheCameraTheOtherWayInTheTableFrame) {
  const CameraRig c = TestRig();
  // The table turns +90 deg (counter-clockwise from above). In the table's own frame the camera
  // turned -90 deg: Rz(-90) * (0, -d, h) = (-d, 0, h).
  const Eigen::Vector3d centre = c.CentreInTable(90);
  EXPECT_NEAR(centre.x(), -1.4 * std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(centre.y(), 0, 1e-12);
}

TEST(CameraGeometry, ResizingScalesTheIntrinsicsAboutThePixelGrid) {
  const Pinhole full{1280, 1024, 1500, 1500, 639.5, 511.5};
  const Pinhole quarter = full.Resized(320, 256);
  EXPECT_DOUBLE_EQ(quarter.fx, 375);
  EXPECT_DOUBLE_EQ(quarter.cx, 159.5);  // still the centre of a 320-pixel row
  EXPECT_DOUBLE_EQ(quarter.cy, 127.5);
}

TEST(CameraGeometry, ComesFromTheRigFile) {
  const RigFile rig = LoadRigFile(PHENORIG_SOURCE_DIR "/rigs/sim.toml");
  const CameraRig c = CameraRigFromFile(rig);
  EXPECT_EQ(c.intrinsics.width, rig.camera.width);
  EXPECT_DOUBLE_EQ(c.intrinsics.fx, rig.camera.focal_px);
  EXPECT_NEAR((c.CentreInTable(0) - Eigen::Vector3d(0, 0, rig.camera.look_at_height_m)).norm(), rig.camera.distance_m, 1e-12);
}

}  // namespace
}  // namespace phenorig::rig
