// Pixel classes by colour (host/recon/silhouette.hpp) on the colours of real plants and rigs: a
// glaucous stem, yellowing pods and yellow flowers are plant, though their excess green is small
// and their saturation the grey table's range; the table, the blue-grey cloth, a dark backdrop,
// soil, the pot and the red reference are not.
#include <gtest/gtest.h>

#include "recon/silhouette.hpp"

namespace phenorig::recon {
namespace {

PixelClass ClassOf(uint8_t r, uint8_t g, uint8_t b) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(r, g, b));
  return static_cast<PixelClass>(ClassifyPixels(px, {}).at<uint8_t>(0, 0));
}

TEST(Silhouette, PalePlantColoursArePlant) {
  EXPECT_EQ(ClassOf(60, 140, 50), kPlant) << "a leaf";
  EXPECT_EQ(ClassOf(126, 138, 120), kPlant) << "a glaucous stem (saturation 0.13, excess green 0.07)";
  EXPECT_EQ(ClassOf(63, 69, 60), kPlant) << "the same stem in shade";
  EXPECT_EQ(ClassOf(160, 165, 118), kPlant) << "a yellowing pod";
  EXPECT_EQ(ClassOf(215, 200, 60), kPlant) << "a yellow flower";
  EXPECT_EQ(ClassOf(100, 125, 125), kPlant) << "a blue-green (cyan-hued) stem";
}

TEST(Silhouette, TheRigAndItsBackdropsAreNotPlant) {
  EXPECT_EQ(ClassOf(170, 170, 175), kBackground) << "the grey table";
  EXPECT_EQ(ClassOf(172, 176, 170), kBackground) << "the table with a green cast (saturation 0.03)";
  EXPECT_EQ(ClassOf(70, 80, 120), kBackground) << "the blue-grey cloth";
  EXPECT_EQ(ClassOf(12, 14, 12), kBackground) << "a dark backdrop";
  EXPECT_EQ(ClassOf(14, 19, 13), kBackground) << "a dark backdrop's noise (brighter speckles are plant-coloured: the self-check drops them)";
  EXPECT_EQ(ClassOf(230, 40, 40), kReference);
  EXPECT_EQ(ClassOf(95, 70, 50), kUnknown) << "soil";
  EXPECT_EQ(ClassOf(150, 75, 45), kUnknown) << "a terracotta pot";
}

}  // namespace
}  // namespace phenorig::recon
