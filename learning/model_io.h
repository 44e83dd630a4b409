// Model files (internal to learning/: includes torch).
//   model.pt    torch::pickle_save of a dict name -> tensor (the NetImpl parameter and buffer names):
//               Python reads it with torch.load(path) (benchmarks/pg_models.py builds the same
//               modules and calls load_state_dict).
//   model.json  what the module is: method, obs, image size, task (bc), the method's config, the
//               normalisation statistics, action bounds, bins, and the hash of model.pt's bytes.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "learning/nets.h"

namespace pg::learning {

std::vector<char> PickleTensors(const std::vector<std::pair<std::string, torch::Tensor>>& named);
// Throws pg::Error("<where>: ...") if the bytes are not such a dict.
std::vector<std::pair<std::string, torch::Tensor>> UnpickleTensors(const std::vector<char>& bytes,
                                                                   const std::string& where);
// Copies named tensors into the net, checking every name and shape.
void LoadInto(Net& net, const std::vector<std::pair<std::string, torch::Tensor>>& named, const std::string& prefix,
              const std::string& where);

std::string SpecJson(const NetSpec& spec, int task, const std::string& model_hash);
NetSpec SpecFromJson(const std::string& text, const std::string& where, int* task, std::string* model_hash);

// Writes model.pt and model.json into `dir` (atomically, model.pt first).
void SaveNet(const std::string& dir, Net& net, int task);
// Reads a directory written by SaveNet; one-line pg::Error on a missing, truncated or altered file.
Net LoadNet(const std::string& dir, int* task = nullptr);

std::vector<char> ReadBytes(const std::string& path);

}  // namespace pg::learning
