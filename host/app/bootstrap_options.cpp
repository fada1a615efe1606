#include "bootstrap_options.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace phenorig::app {

namespace {

// What a reconstruction's report says of the cloud's errors: the scale's disagreement with the
// reference object, and the carving voxel (a surface anywhere within a voxel: edge / sqrt(12)).
struct ReconErrors {
  double scale_sd = 0, quantisation_m = 0;
};

Result<ReconErrors> ReadReconErrors(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Fail(ErrorCode::kIo, path + ": cannot be read");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Fail(ErrorCode::kInvalidArgument, path + ": not a reconstruction report (JSON)");
  ReconErrors e;
  if (const auto d = j.value("/scale/disagreement"_json_pointer, nlohmann::json()); d.is_number()) e.scale_sd = std::abs(d.get<double>());
  if (const auto v = j.value("/carving/voxel_m"_json_pointer, nlohmann::json()); v.is_number())
    e.quantisation_m = v.get<double>() / std::sqrt(12.0);
  return e;
}

}  // namespace

void AddBootstrapOptions(CLI::App* c, BootstrapArgs& args, const std::string& what, const std::string& outputs) {
  c->add_option("--bootstrap", args.draws,
                "Each " + what +
                    "'s uncertainty (one standard deviation) from N draws of a parametric bootstrap: the cloud scaled by "
                    "1 + e (e normal with --scale-sd) and every point moved by normal noise of --point-sd-m per axis, "
                    "measured again each time (" + outputs + "); 0: none")
      ->check(CLI::Range(0, 10000));
  c->add_option("--scale-sd", args.scale_sd,
                "With --bootstrap: the scale's relative standard deviation (default: the --recon report's disagreement "
                "between its poses and the reference object, else 0)");
  c->add_option("--point-sd-m", args.point_sd_m,
                "With --bootstrap: the points' noise per axis in metres (default: the cloud's own surface noise about "
                "local planes, at least the --recon report's voxel edge / sqrt(12))");
  c->add_option("--recon", args.recon, "With --bootstrap: the recon.json of the reconstruction that made the cloud");
}

Result<traits::PerturbationModel> BootstrapModel(const BootstrapArgs& a, const traits::Cloud& cloud) {
  traits::PerturbationModel m;
  m.draws = a.draws;
  ReconErrors from_recon;
  if (!a.recon.empty()) {
    auto e = ReadReconErrors(a.recon);
    if (!e) return tl::unexpected(e.error());
    from_recon = *e;
  }
  m.scale_sd = a.scale_sd >= 0 ? a.scale_sd : from_recon.scale_sd;
  if (a.point_sd_m >= 0) {
    m.point_sd_m = a.point_sd_m;
  } else {
    const double noise = traits::EstimateSurfaceNoise(cloud);
    m.point_sd_m = std::max(std::isfinite(noise) ? noise : 0.0, from_recon.quantisation_m);
  }
  return m;
}

}  // namespace phenorig::app
