// Labelled truth for `organs evaluate`, from what labelling tools and synthetic plants write:
// a cloud with organ and instance fields (plant-synth, phenorig organs), a cloud with one
// integer per organ and no class (a `label` or `instance` field, or a text cloud's label
// column), or a PLY mesh with one colour per organ (or face organ/instance fields). A mesh's
// surface is sampled on a regular barycentric grid of each triangle, so a prediction made of
// many more points than the mesh has vertices still finds a truth point beside each of its own.
#pragma once
#include <string>

#include "traits/organs/organ_evaluation.hpp"
#include "util/result.hpp"

namespace phenorig::traits {

struct TruthOptions {
  std::string columns;             // column spec of a text cloud, e.g. "x,y,z,label"
  double mesh_spacing_m = 0.001;   // grid step on a mesh's triangles
  size_t max_mesh_points = 4000000;  // the step grows so a huge mesh stays within this
};

// What the truth is, in words (for notes): "mesh, 1 colour per organ", "cloud, organ and instance", ...
struct LabelledTruth {
  LabelledPoints points;
  std::string source;
};

Result<LabelledTruth> ReadLabelledTruth(const std::string& path, const TruthOptions& options = {});

}  // namespace phenorig::traits
