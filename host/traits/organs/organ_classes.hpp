// The organ classes of a labelled plant cloud (the integer `organ` field of organs.ply). The
// codes are those of plant-synth's meshes for the classes both have, so a synthetic plant's
// sampled cloud and a segmentation of it compare code for code.
#pragma once
#include <string>

namespace phenorig::traits {

enum class OrganClass : int { kStem = 2, kPetiole = 3, kLeaf = 4, kOther = 7 };

inline const char* OrganClassName(OrganClass c) {
  switch (c) {
    case OrganClass::kStem: return "stem";
    case OrganClass::kPetiole: return "petiole";
    case OrganClass::kLeaf: return "leaf";
    case OrganClass::kOther: return "other";
  }
  return "other";
}

// The PLY header comment that names the codes.
inline std::string OrganCodesComment() { return "organ codes: 2 stem, 3 petiole, 4 leaf, 7 other; instance -1 none"; }

}  // namespace phenorig::traits
