#include "learning/run_dir.h"

#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_file.h"

namespace fs = std::filesystem;

namespace pg::learning {

TrainedRun LoadTrainedRun(const std::string& dir, const PolicyOptions& options) {
  const std::string path = dir + "/config.json";
  // Size and depth capped, and sealed by pg-train (content_hash): an edited config.json is refused.
  const nlohmann::ordered_json j = CheckJsonSeal(ReadJsonFile(path), path);
  TrainedRun r;
  r.dir = dir;
  try {
    r.method = j.at("method").get<std::string>();
    r.obs = j.at("obs").get<std::string>();
    r.train_seed = j.at("seed").get<uint64_t>();
    if (j.contains("image_size")) r.image_size = j.at("image_size").get<int>();
  } catch (const nlohmann::json::exception& e) {
    Fail(path, std::string("not a pg-train run (") + e.what() + ")");
  }
  if (r.method != "lmp" && r.method != "gcbc" && r.method != "bc" && r.method != "mtbc")
    Fail(path, "key 'method': unknown method '" + r.method + "'");
  if (r.obs == "rgb" && r.image_size <= 0) {
    // The image size travels with the model (model.json's img_h / img_w; bc: its task directories'):
    // a 64x64 model used to be refused for "needing a 64x64 camera image" against an assumed 128.
    std::vector<std::string> specs = {dir + "/model.json"};
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_directory() && fs::exists(e.path() / "model.json")) specs.push_back((e.path() / "model.json").string());
    for (const auto& sp : specs) {
      if (!fs::exists(sp)) continue;
      const auto mj = ReadJsonFile(sp);
      auto size = [&](const char* k) -> int64_t {
        return mj.contains(k) && mj.at(k).is_number_integer() ? mj.at(k).get<int64_t>() : -1;
      };
      const int64_t h = size("img_h"), w = size("img_w");
      if (h != w || h <= 0 || h > 4096) Fail(sp, "keys 'img_h'/'img_w': expected a square image size in [1, 4096]");
      if (r.image_size > 0 && r.image_size != h) Fail(sp, "key 'img_h': another image size than " + specs[0]);
      r.image_size = static_cast<int>(h);
    }
    if (r.image_size <= 0) r.image_size = 128;
  }
  r.factory = std::shared_ptr<rollout::PolicyFactory>(LoadPolicies(dir, options));
  return r;
}

}  // namespace pg::learning
