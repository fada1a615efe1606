#include "recon_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "choice_option.hpp"
#include "imaging_commands.hpp"
#include "recon/recon_pipeline.hpp"

namespace phenorig::app {
namespace {

struct ReconArgs {
  std::string scan, images, poses, out;
  recon::ReconOptions options;
  bool json = false;
  bool check_options = false;
};

int Run(const ReconArgs& a) {
  if (const std::string bad = a.options.Check(); !bad.empty()) {
    std::cerr << "phenorig recon: " << bad << "\n";
    return 2;
  }
  if (a.check_options) return 0;  // the command line parsed and every value is in its range
  if (a.scan.empty() == a.images.empty()) {
    std::cerr << "phenorig recon: give --scan DIR (a turntable scan) or --images DIR --out DIR (photographs from elsewhere)\n";
    return 2;
  }
  if (!a.images.empty() && a.out.empty()) {
    std::cerr << "phenorig recon: --images needs --out (the images' folder is not written to)\n";
    return 2;
  }
  if (!a.poses.empty() && a.images.empty()) {
    std::cerr << "phenorig recon: --poses goes with --images (a scan's poses come from its turntable record)\n";
    return 2;
  }
  const std::string out = a.out.empty() ? (std::filesystem::path(a.scan) / "recon").string() : a.out;
  // One line per stage and per tenth of the way.
  std::string last_stage;
  int last_tenth = -1;
  auto progress = [&](const std::string& stage, double fraction) {
    const int tenth = static_cast<int>(fraction * 10);
    if (stage == last_stage && tenth == last_tenth) return;
    last_stage = stage;
    last_tenth = tenth;
    std::fprintf(stderr, "  %s %3d%%\n", stage.c_str(), tenth * 10);
  };
  auto report = a.images.empty() ? recon::ReconstructScan(a.scan, out, a.options, progress)
                                 : recon::ReconstructImages(a.images, out, a.poses, a.options, progress);
  if (!report) {
    std::cerr << "phenorig recon: " << report.error().message << "\n";
    return 1;
  }
  if (a.json) {
    std::cout << report->dump(2) << "\n";
  } else {
    const auto& r = *report;
    std::printf("%s: %d of %d images registered, %zu %s points\n", r.value("cloud", out + "/colmap").c_str(),
                r["images_registered"].get<int>(), r["images_total"].get<int>(), r["points"].get<size_t>(),
                r.contains("cloud") ? "plant" : "sparse");
    if (r.contains("alignment"))
      std::printf("aligned to the given positions: %d cameras, %.1f mm RMS from where they were said to be\n",
                  r["alignment"]["images"].get<int>(), 1000 * r["alignment"]["rms_m"].get<double>());
    if (r.contains("colmap") && r["colmap"].contains("points"))
      std::printf("COLMAP: %d images with points, %zu sparse points, mean reprojection error %.2f px\n",
                  r["colmap"]["images_registered"].get<int>(), r["colmap"]["points"].get<size_t>(),
                  r["colmap"]["mean_reprojection_error_px"].get<double>());
    else if (r.contains("colmap"))
      std::printf("COLMAP: %s\n", r["colmap"].begin().value().get<std::string>().c_str());
    if (r["scale"].contains("reference_factor"))
      std::printf("scale: %s; the reference object agrees to %.2f%%\n", r["scale"]["source"].get<std::string>().c_str(),
                  100 * r["scale"]["disagreement"].get<double>());
    if (r["scale"].contains("warning")) std::printf("warning: %s\n", r["scale"]["warning"].get<std::string>().c_str());
    if (r.contains("self_check")) {
      const auto& check = r["self_check"];
      std::printf("self-check: the cloud explains %.1f %% of the plant's pixels in its %zu frames; %.1f %% of it falls off them\n",
                  100 * check["coverage"].get<double>(), check["views"].size(), 100 * check["outside_share"].get<double>());
      for (const auto& w : check["warnings"]) std::printf("warning: %s\n", w.get<std::string>().c_str());
    }
  }
  // Whatever the format: a suspect result is said in one line where a person looks.
  if (report->contains("self_check") && (*report)["self_check"]["suspect"].get<bool>())
    std::fprintf(stderr, "phenorig recon: suspect reconstruction: %s\n", (*report)["self_check"]["reason"].get<std::string>().c_str());
  return 0;
}

}  // namespace

void AddReconCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<ReconArgs>();
  CLI::App* c = app.add_subcommand("recon", std::string(ImagingCommandDescription("recon")));
  c->add_option("--scan", a->scan, "Scan folder (images/ and scan.json): the turntable's poses, COLMAP triangulation, carving");
  c->add_option("--images", a->images,
                "A folder of photographs (PNG, JPEG, TIFF) without a turntable record: COLMAP structure from motion");
  c->add_option("--poses", a->poses,
                "With --images: camera centres, lines 'NAME X Y Z' in metres in the table frame (z up, z = 0 at the pot "
                "rim, the plant's axis at x = y = 0); the model is aligned to them and carved. Without: sparse model only");
  c->add_option("--out", a->out, "Output folder (default for --scan: SCAN/recon)");
  c->add_option("--voxel-mm", [a](const CLI::results_t& r) { a->options.carving.voxel_m = std::stod(r[0]) / 1000; return true; },
                "Final carving resolution in mm (default 2; 1 is about 8 times the voxels and twice the carving time)")
      ->check(CLI::Range(0.25, 50.0));
  c->add_option("--photo-consistency",
                [a](const CLI::results_t& r) { a->options.carving.photo.enabled = r[0] == "on"; return true; },
                "Carve the hull's surface further where the views disagree on its texture: on (default) or off "
                "(the silhouettes' visual hull alone)")
      ->check(CLI::IsMember({"on", "off"}));
  c->add_option("--min-empty-views", a->options.carving.min_empty_views,
                "Silhouette carving: views that must see nothing at a voxel for it to go; 0: those in 35 degrees of "
                "arc at the views' spacing, at least 2 (4 of a 36-frame turn). Blades narrower than a pixel vanish "
                "from the views near their plane; more keeps their tips and fattens the hull")
      ->check(CLI::Range(0, 360))
      ->capture_default_str();
  c->add_option("--min-coverage", a->options.self_check.min_coverage,
                "Self-check: below this share of the plant's pixels explained by the cloud (projected back into every "
                "frame) the result is marked suspect")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("--photo-ncc-min", a->options.carving.photo.ncc_min,
                "Photo-consistency: a surface voxel whose views correlate (NCC) less than this goes")
      ->capture_default_str();
  c->add_option("--volume-radius-m", a->options.carving.radius_m,
                "With --scan: the working volume, a cylinder about the table axis, this wide (photographs: from the cameras)")
      ->capture_default_str();
  c->add_option("--volume-z-min-m", a->options.carving.z_min_m, "With --scan: the working volume's bottom (table frame)")->capture_default_str();
  c->add_option("--volume-z-max-m", a->options.carving.z_max_m, "With --scan: the working volume's top (table frame)")->capture_default_str();
  c->add_option("--reference-size-m", a->options.reference_size_m, "The reference sphere's diameter")->capture_default_str();
  c->add_option(
       "--reference-rgb",
       [a](const CLI::results_t& r) {
         if (r.size() != 3) return false;
         for (int k = 0; k < 3; ++k) {
           const double v = std::stod(r[k]);
           if (!(v >= 0 && v <= 255)) return false;
           a->options.segmentation.reference_rgb[k] = v;
         }
         return true;
       },
       "The reference sphere's colour R,G,B (each 0-255), as the rig file's [reference] colour_rgb (default 230,40,40)")
      ->check(CLI::Range(0.0, 255.0))
      ->delimiter(',')
      ->expected(3);
  AddChoiceOption(c, "--sparse", a->options.sparse, recon::kSparseStageNames,
                  "COLMAP's sparse stage with the known poses: auto (when installed), colmap (required), none");
  AddChoiceOption(c, "--dense", a->options.dense, recon::kDenseStepNames,
                  "The dense step: carving (space carving and photo-consistency, on the CPU) or colmap (COLMAP's "
                  "patch_match_stereo and stereo_fusion: needs a COLMAP built with CUDA, which `colmap -h` names)");
  AddChoiceOption(c, "--surface", a->options.surface.mode, recon::kSurfaceModeNames,
                  "After carving: refined (each surface voxel moved onto the surface its neighbours and views give, "
                  "with its normal, its views' colour, and more points where the pixels are finer than the voxels) "
                  "or voxels (the surface voxels' centres)");
  c->add_option("--threads", a->options.colmap.threads, "COLMAP's threads")->capture_default_str();
  c->add_option("--max-features", a->options.colmap.max_features, "SIFT features per image (matching time grows with their square)")
      ->capture_default_str();
  c->add_flag("--keep-scene", a->options.keep_scene, "Also write scene.ply: everything carved, before the plant is picked out");
  c->add_flag("--json", a->json, "Print recon.json");
  c->add_flag("--check-options", a->check_options, "Only check the options (phenorigd does before it queues re-runs)");
  c->callback([a, c, exit_code] {
    // A scan is reconstructed with its own rig's reference object (scan.json keeps it) unless
    // the command line says otherwise.
    if (!a->scan.empty() && c->count("--reference-size-m") == 0 && c->count("--reference-rgb") == 0)
      if (auto reference = recon::ScanReference(a->scan)) recon::UseReference(*reference, a->options);
    *exit_code = Run(*a);
  });
}

}  // namespace phenorig::app
