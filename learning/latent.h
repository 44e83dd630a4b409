// The latent plan space of a trained Play-LMP (the paper's Fig. 6): plan-recognition means
// E[q(z | window)] of random play windows and of whole expert demos. No torch in this header.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pg::learning {

struct LatentPoints {
  int dim = 0;
  std::vector<double> z;            // n x dim, row-major
  std::vector<std::string> label;   // "play" or the demo's task name
};

// `windows` play windows drawn with the model's kappa range (seeded) from the play file's
// training episodes, then every demo of the expert set's "val" split (whole demo as one window).
// Throws a one-line pg::Error if the model is not Play-LMP or a file is wrong.
LatentPoints EmbedPlans(const std::string& model_dir, const std::string& play_path, int windows, uint64_t seed,
                        const std::string& expert_path);

}  // namespace pg::learning
