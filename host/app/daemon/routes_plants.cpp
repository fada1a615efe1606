// The plants: list, add, edit, import a CSV, and the barcode reader's "this plant is on the table".
#include "http_routes.hpp"
#include "http_util.hpp"

#include "store/plant_fields.hpp"

namespace phenorig::daemon {
using namespace http;

void InstallPlantRoutes(httplib::Server& server, RigService& service) {
  server.Get("/api/plants", [&](const httplib::Request&, httplib::Response& res) {
    auto plants = service.db().ListPlants();
    if (!plants) return SendError(res, 500, plants.error().message);
    json out = json::array();
    for (const auto& p : *plants) out.push_back(PlantJson(p));
    Reply(res, 200, out);
  });
  server.Post("/api/plants", [&](const httplib::Request& req, httplib::Response& res) {
    auto body = Body(req, res);
    if (!body) return;
    store::Plant p;
    try {
      p = {Field(*body, "id"), Field(*body, "barcode"), Field(*body, "genotype"), Field(*body, "treatment"),
           Field(*body, "pot"), Field(*body, "sowing_date"), Field(*body, "stage"), Field(*body, "group"), Field(*body, "species")};
    } catch (const json::exception& e) {
      return SendError(res, 400, e.what());
    }
    if (auto ok = service.db().AddPlant(p); !ok) return SendError(res, StatusFor(ok.error()), ok.error().message);
    Reply(res, 201, PlantJson(p));
  });
  // Edit a plant: the fields the body names change, the others keep their values.
  server.Patch(R"(/api/plants/([^/]+))", [&](const httplib::Request& req, httplib::Response& res) {
    auto body = Body(req, res);
    if (!body) return;
    const std::string id = req.matches[1];
    auto found = service.db().FindPlant(id);
    if (!found) return SendError(res, 500, found.error().message);
    if (!*found || (*found)->id != id) return SendError(res, 404, "no plant " + id + " is registered");
    store::Plant p = **found;
    try {
      if (body->contains("id") && Field(*body, "id") != id) return SendError(res, 400, "a plant's id cannot change (register a new plant)");
      for (auto [key, field] : {std::pair{"barcode", &p.barcode}, {"genotype", &p.genotype}, {"treatment", &p.treatment},
                                {"pot", &p.pot}, {"sowing_date", &p.sowing_date}, {"stage", &p.stage}, {"group", &p.group},
                                {"species", &p.species}})
        if (body->contains(key)) *field = Field(*body, key);
    } catch (const json::exception& e) {
      return SendError(res, 400, e.what());
    }
    if (auto ok = service.db().UpdatePlant(p); !ok) return SendError(res, StatusFor(ok.error()), ok.error().message);
    Reply(res, 200, PlantJson(p));
  });
  server.Post("/api/plants/import", [&](const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > store::kMaxImportBytes)
      return SendError(res, 413, "the upload is " + std::to_string(req.body.size()) + " bytes; an import takes at most " +
                                     std::to_string(store::kMaxImportBytes >> 20) + " MiB (split it)");
    auto plants = store::ParsePlantsCsv("upload", req.body);
    if (!plants) return SendError(res, 400, plants.error().message);
    auto n = service.db().ImportPlants(*plants, "upload");
    if (!n) return SendError(res, StatusFor(n.error()), n.error().message);
    Reply(res, 201, {{"imported", *n}});
  });

  // The barcode reader's message: this plant is on the table now.
  server.Post("/api/barcode", [&](const httplib::Request& req, httplib::Response& res) {
    auto body = Body(req, res);
    if (!body) return;
    std::string code;
    try {
      code = Field(*body, "code");
    } catch (const json::exception& e) {
      return SendError(res, 400, e.what());
    }
    auto id = service.PlantPlaced(code);
    if (!id) return SendError(res, StatusFor(id.error()), id.error().message);
    Reply(res, 202, {{"id", *id}, {"state", "queued"}});
  });
}

}  // namespace phenorig::daemon
