// The property names every cloud reader maps onto Cloud's own fields (positions, colours,
// normals); any other property becomes a named scalar field. One list, so the PCL path and our
// binary PLY reader cannot disagree about what a file means.
#pragma once
#include <array>
#include <string_view>

namespace phenorig::traits::names {

inline constexpr std::array<const char*, 1> kX{"x"}, kY{"y"}, kZ{"z"};
inline constexpr std::array<const char*, 2> kRed{"red", "diffuse_red"}, kGreen{"green", "diffuse_green"},
    kBlue{"blue", "diffuse_blue"};
inline constexpr std::array<const char*, 2> kPackedColour{"rgb", "rgba"};  // PCL's packed form
inline constexpr std::array<const char*, 2> kNormalX{"nx", "normal_x"}, kNormalY{"ny", "normal_y"},
    kNormalZ{"nz", "normal_z"};

// True for the names above, alpha (dropped) and PCL's padding field "_".
inline bool IsMapped(std::string_view name) {
  for (const auto* list : {&kRed, &kGreen, &kBlue, &kPackedColour, &kNormalX, &kNormalY, &kNormalZ})
    for (const char* n : *list)
      if (name == n) return true;
  return name == "x" || name == "y" || name == "z" || name == "alpha" || name == "_";
}

}  // namespace phenorig::traits::names
