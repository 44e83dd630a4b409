#include "eval/videos.h"

#include <algorithm>
#include <filesystem>
#include <map>

#include "core/hash.h"
#include "render/env_camera.h"
#include "render/video.h"
#include "rollout/agents.h"
#include "rollout/parallel.h"

namespace fs = std::filesystem;

namespace pg::eval {
namespace {

// A policy wrapper that keeps the images it was shown (for videos).
class Capturing : public rollout::Policy {
 public:
  explicit Capturing(rollout::Policy* inner) : inner_(inner) {}
  void Reset(const rollout::Goal& g, uint64_t seed) override { inner_->Reset(g, seed); }
  robot::Action Act(const rollout::Observation& o) override {
    render::Image img;
    img.width = o.rgb_width;
    img.height = o.rgb_height;
    img.rgb = o.rgb;
    frames.push_back(std::move(img));
    return inner_->Act(o);
  }
  std::string name() const override { return inner_->name(); }
  bool done() const override { return inner_->done(); }
  std::vector<render::Image> frames;

 private:
  rollout::Policy* inner_;
};

// Side by side: the live view, then the goal.
render::Image Beside(const render::Image& a, const render::Image& b) {
  render::Image o;
  o.height = a.height;
  o.width = a.width + b.width;
  o.rgb.resize(static_cast<size_t>(o.height) * o.width * 3);
  for (int r = 0; r < o.height; ++r) {
    std::copy(a.at(r, 0), a.at(r, 0) + a.width * 3, o.at(r, 0));
    std::copy(b.at(r, 0), b.at(r, 0) + b.width * 3, o.at(r, a.width));
  }
  return o;
}

}  // namespace

std::vector<std::string> WriteVideos(const std::shared_ptr<const scene::Model>& model, const std::vector<Agent>& ms,
                                     const std::vector<TaskInstance>& instances, const std::vector<RolloutRecord>& records,
                                     const EvalOptions& eval, const VideoOptions& v,
                                     const std::function<void(int64_t done, int64_t total)>& progress) {
  fs::create_directories(v.dir);
  struct Job {
    size_t mi, ii;
    bool first;  // the task's first video of this model: a row of its contact sheet
  };
  std::vector<Job> jobs;
  for (size_t mi = 0; mi < ms.size(); ++mi) {
    std::map<tasks::Task, int> per_task;
    for (size_t ii = 0; ii < instances.size(); ++ii) {
      const int k = per_task[instances[ii].task]++;
      if (k < v.per_task) jobs.push_back({mi, ii, k == 0});
    }
  }
  struct Ctx {
    std::unique_ptr<rollout::Env> env;
    std::unique_ptr<render::EnvCamera> goal_cam;
  };
  struct Out {
    std::vector<render::Image> row;  // 0, 25, 50, 75 %, last frame, goal (first video of a task)
    std::string mismatch;            // an error line when the re-run differs from its record
  };
  std::vector<std::vector<std::vector<render::Image>>> sheets(ms.size());
  std::vector<std::string> mismatches;
  const int threads = std::max(1, eval.threads);
  rollout::OrderedParallel(
      static_cast<int64_t>(jobs.size()), threads, 2 * static_cast<int64_t>(threads),
      [&] {
        Ctx c;
        c.env = std::make_unique<rollout::Env>(model, std::make_unique<render::EnvCamera>(model, v.size));
        c.goal_cam = std::make_unique<render::EnvCamera>(model, v.size);
        return c;
      },
      [&](Ctx& c, int64_t k, const std::atomic<bool>&) {
        const Job& job = jobs[static_cast<size_t>(k)];
        const auto& inst = instances[job.ii];
        const Agent& m = ms[job.mi];
        const rollout::EpisodeSpec spec = MakeSpec(inst, m.info, eval.levels[0], eval);
        std::unique_ptr<rollout::Policy> owned =
            m.factory ? m.factory->Make() : std::make_unique<rollout::ReplayPolicy>(inst.demo_actions);
        Capturing cap(owned.get());
        const rollout::EpisodeResult r = rollout::RunEpisode(c.env.get(), &cap, spec);
        Out out;
        // Videos are made after a whole (unsharded) run, whose records are in job order.
        const RolloutRecord& rec = records.at(job.mi * instances.size() + job.ii);  // level 0
        if (rec.final_hash != r.final_hash)
          out.mismatch = "rollout " + std::to_string(rec.job) + " re-ran to another final state (" +
                         HexDigest(r.final_hash) + " vs " + HexDigest(rec.final_hash) + ")";
        rollout::Observation g = inst.goal_obs;
        c.goal_cam->Render(inst.final, &g);
        render::Image goal;
        goal.width = g.rgb_width, goal.height = g.rgb_height, goal.rgb = g.rgb;
        const std::string name = v.dir + "/" + m.info.method + "_" + std::to_string(job.mi) + "_" +
                                 tasks::Name(inst.task) + "_" + inst.demo + (r.success ? "_ok" : "_fail") + ".mp4";
        render::VideoWriter vw(name, 2 * v.size, v.size, 30);
        for (const auto& f : cap.frames) vw.Write(Beside(f, goal));
        vw.Close();
        if (job.first && !cap.frames.empty()) {
          for (int q = 0; q < 4; ++q) out.row.push_back(cap.frames[cap.frames.size() * q / 4]);
          out.row.push_back(cap.frames.back());
          out.row.push_back(goal);
        }
        return out;
      },
      [&](int64_t k, Out&& out) {
        if (!out.mismatch.empty()) mismatches.push_back(std::move(out.mismatch));
        if (!out.row.empty()) sheets[jobs[static_cast<size_t>(k)].mi].push_back(std::move(out.row));
        if (progress) progress(k + 1, static_cast<int64_t>(jobs.size()));
      });
  // Contact sheet: one row per task: 0, 25, 50, 75 %, last frame, goal.
  for (size_t mi = 0; mi < ms.size(); ++mi) {
    const auto& sheet = sheets[mi];
    if (sheet.empty()) continue;
    render::Image s;
    s.width = 6 * v.size;
    s.height = static_cast<int>(sheet.size()) * v.size;
    s.rgb.assign(static_cast<size_t>(s.width) * s.height * 3, 255);
    for (size_t rr = 0; rr < sheet.size(); ++rr)
      for (size_t c = 0; c < sheet[rr].size(); ++c)
        for (int y = 0; y < v.size; ++y)
          std::copy(sheet[rr][c].at(y, 0), sheet[rr][c].at(y, 0) + v.size * 3,
                    s.at(static_cast<int>(rr) * v.size + y, static_cast<int>(c) * v.size));
    render::WritePng(v.dir + "/sheet_" + ms[mi].info.method + "_" + std::to_string(mi) + ".png", s);
  }
  return mismatches;
}



}  // namespace pg::eval
