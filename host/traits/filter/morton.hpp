// Spatially coherent point order: sorting by Morton (Z-order) code puts points that are close in
// space close in memory, which makes k-nearest-neighbour work 2-4x faster on shuffled clouds.
#pragma once
#include "traits/cloud.hpp"

namespace phenorig::traits {

// Reorders every field of the cloud alike.
void SortMorton(Cloud& cloud);

}  // namespace phenorig::traits
