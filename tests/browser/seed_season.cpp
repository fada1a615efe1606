// Seeds a data folder with a short season for the dashboard's tests: three plants of two
// genotypes, each scanned on days 14, 21 and 28 after sowing with known trait values, as the
// daemon's jobs would have stored them. With --cloud NAME=PLY ..., also a plant NAME per cloud
// with one scan whose measurement (a finished job's folder) holds that cloud as plant.ply, for
// the dashboard's benchmark. Run before phenorigd opens the folder.
//   browser-seed DATA_DIR [--cloud NAME=PLY ...]
#include <SQLiteCpp/SQLiteCpp.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "store/database.hpp"

int main(int argc, char** argv) {
  using namespace phenorig;
  if (argc < 2 || (argc > 2 && std::string(argv[2]) != "--cloud")) {
    std::cerr << "usage: browser-seed DATA_DIR [--cloud NAME=PLY ...]\n";
    return 2;
  }
  const std::string data = argv[1];
  std::filesystem::create_directories(data);
  auto db = store::Database::Open(data + "/database.sqlite");
  if (!db) return std::cerr << db.error().message << "\n", 1;
  struct SeedPlant {
    const char* id;
    const char* genotype;
    double scale;  // this plant's heights relative to its genotype's
  };
  const SeedPlant plants[] = {{"S-W82-1", "Williams 82", 1.0}, {"S-W82-2", "Williams 82", 1.1}, {"S-PI-1", "PI 416937", 0.8}};
  SQLite::Database raw(data + "/database.sqlite", SQLite::OPEN_READWRITE);
  for (const SeedPlant& p : plants) {
    if (auto ok = (*db)->AddPlant({p.id, "", p.genotype, "well-watered", "", "2026-11-02", "V3", "season-a", ""}); !ok)
      return std::cerr << ok.error().message << "\n", 1;
    for (int week = 2; week <= 4; ++week) {
      auto scan = (*db)->CreateScan(p.id, "V3", "", 36, store::ScanState::kStored);
      if (!scan) return std::cerr << scan.error().message << "\n", 1;
      const double height = p.scale * 0.05 * week, volume = p.scale * 0.001 * week * week;
      // Each height with its bootstrap uncertainty, as the daemon's job stores it: 2 % of it.
      if (auto ok = (*db)->StoreTraits(*scan, {}, {{"plant_height_m", {height, "m"}}, {"convex_hull_volume_m3", {volume, "m3"}}}, {},
                                       {{"plant_height_m", {0.02 * height, "bootstrap"}}});
          !ok)
        return std::cerr << ok.error().message << "\n", 1;
      char date[32];
      std::snprintf(date, sizeof date, "2026-11-%02dT10:00:00Z", 2 + 7 * week);
      SQLite::Statement q(raw, "UPDATE scans SET created_utc = ?, updated_utc = ? WHERE id = ?");
      q.bind(1, date);
      q.bind(2, date);
      q.bind(3, static_cast<int64_t>(*scan));
      q.exec();
    }
  }
  int clouds = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--cloud") continue;
    ++clouds;
    const auto eq = arg.find('=');
    if (eq == std::string::npos) return std::cerr << "--cloud takes NAME=PLY, not " << arg << "\n", 2;
    const std::string name = arg.substr(0, eq), ply = arg.substr(eq + 1);
    const std::string workdir = data + "/seeded/" + name;
    std::filesystem::create_directories(workdir);
    std::error_code ec;
    std::filesystem::copy_file(ply, workdir + "/plant.ply", std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) return std::cerr << ply << ": " << ec.message() << "\n", 1;
    if (auto ok = (*db)->AddPlant({name, "", "benchmark", "", "", "2026-11-02", "V5", "", ""}); !ok) return std::cerr << ok.error().message << "\n", 1;
    auto scan = (*db)->CreateScan(name, "V5", "", 36, store::ScanState::kStored);
    if (!scan) return std::cerr << scan.error().message << "\n", 1;
    auto job = (*db)->EnqueueJob("recon", *scan, nlohmann::json{{"workdir", std::filesystem::absolute(workdir).string()}}.dump());
    auto claimed = (*db)->ClaimJob();  // the only queued job: this one, as a runner would take it
    if (!job || !claimed || !*claimed || (*claimed)->id != *job || !(*db)->FinishJob(*job, true))
      return std::cerr << "cannot record the job of " << name << "\n", 1;
    if (auto ok = (*db)->StoreTraits(*scan, {*job, "seeded", "", ""}, {{"plant_height_m", {0.3, "m"}}}); !ok)
      return std::cerr << ok.error().message << "\n", 1;
  }
  std::printf("seeded %s: 3 plants, 9 scans, %d clouds\n", data.c_str(), clouds);
  return 0;
}
