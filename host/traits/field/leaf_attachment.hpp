// Plant instances by attachment: what a plant's leaves hang from decides whose they are, not
// how near they come to its stem. Our method, beside the region growing of Liu et al. (2026):
//  1. Lines (stems, petioles: voxels too thin to have a normal) go to the plant nearest along
//     the lines from its stem, within its constraint.
//  2. Surfaces (leaf blades) are the voxels with normals, joined where close neighbours' normals
//     agree; two leaves that touch or pass through each other meet at an angle and stay apart.
//  3. A surface goes to the plant whose line enters it: each contact between a surface and a
//     plant's line counts by how nearly the line lies in the surface's plane (a petiole runs
//     into its blade along it; a neighbour's stem or petiole that pierces a blade crosses it).
//  4. A surface no line enters (a piece of a blade that another leaf cut off) goes to the
//     surface it continues smoothly (neighbours with agreeing normals), repeatedly; one that
//     several plants' lines enter is shared out from where each enters, along the surface.
//  5. Whatever is left goes to the plant nearest along the cloud (the shortest-path competition).
#pragma once
#include <vector>

#include "growth_grid.hpp"
#include "plant_instances.hpp"

namespace phenorig::traits {

struct AttachmentReport {
  size_t surfaces = 0;           // smooth surfaces found
  size_t attached = 0;           // of those, entered by a plant's line
  size_t continued = 0;          // settled by the surface they continue
  size_t shared = 0;             // entered by several plants' lines, and shared out among them
  size_t settled_by_path = 0;    // voxels left to the shortest-path competition
};

// label: per voxel, the seeds' plants set (every other voxel -1); filled in. leaf: per voxel,
// the leaf it is part of (a surface a line enters, with the pieces that continue it), -1 for
// lines and what no surface holds.
void AssignByAttachment(const GrowthGrid& g, const std::vector<PlantInstance>& plants, const InstanceOptions& options,
                        std::vector<int>& label, std::vector<int>& leaf, AttachmentReport* report);

}  // namespace phenorig::traits
