// Point clouds sampled from a mesh, with the imperfections of a real scan on demand.
#pragma once
#include <cstdint>
#include <random>

#include "mesh.hpp"
#include "traits/cloud.hpp"

namespace phenorig::synth {

struct SampleOptions {
  double density_per_m2 = 200000;  // points per square metre of surface (one side)
  double noise_m = 0;              // Gaussian noise, standard deviation per axis
  double outlier_fraction = 0;     // extra points uniform in the bounding box
  int holes = 0;                   // spheres of radius hole_radius_m emptied (occlusion)
  double hole_radius_m = 0.01;
  uint64_t seed = 1;
};

// Area-weighted uniform sampling; every point keeps its face's colour, organ (scalar "organ",
// outliers -1) and instance (scalar "instance").
traits::Cloud SampleMesh(const Mesh& mesh, const SampleOptions& options);

// Appends fraction x its size points uniform in the cloud's bounding box, with random colours,
// and returns how many; the caller gives them their labels.
size_t AddUniformOutliers(traits::Cloud& cloud, double fraction, std::mt19937_64& rng);

}  // namespace phenorig::synth
