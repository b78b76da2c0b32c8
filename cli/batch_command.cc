// `trigrasp batch OBJECTS... --out DIR`: a grasp dataset (one HDF5 file per object and hand,
// index.csv, dataset.json), resumable, on every core, optionally one shard of many; and
// `trigrasp dataset merge SHARD... --out DIR`, which joins shard folders.
//
// A thin adapter: options -> dataset::BatchOptions -> dataset::RunBatch (or MergeShards) -> a
// JSON summary on stdout; a progress bar with ETA on stderr when it is a terminal.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/common.h"
#include "dataset/batch.h"
#include "dataset/manifest.h"
#include "json/output.h"
#include "planning/planner.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kBatchFooter =
    R"(OBJECTS: mesh files, primitive specs or bundled names; a folder (its .obj/.stl/.ply files)
or a quoted glob pattern ('scans/*.obj'). --manifest FILE: one object per line, optionally
followed by a scale (e.g. "parts/bolt.stl 0.001"); '#' starts a comment.
Output folder: one grasp file per object and hand (<index>-<object>-<hand>.h5, layout in
dataset/grasp_file.h; trigrasp.load_dataset reads it into numpy arrays), index.csv (object,
hand, status, num_grasps, reason, file, time_s) and dataset.json (settings, objects).
Running the same command again resumes; a folder made with other settings is refused.
--shard i/N (default: SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT of an array job) does the
objects whose position modulo N is i; `trigrasp dataset merge` joins the shard folders.
The default planner is random: it keeps sampling until it holds K diverse grasps; the optimiser
returns the accepted grasps its stages reach (usually fewer than K).
Exit codes: 0 done (per-object failures are in index.csv), 2 bad input.
Example:
  trigrasp batch meshes/data/ycb --out ycb_grasps --num-grasps 64
  trigrasp batch --manifest objects.txt --hands barrett8,bh282 --out data --validate)";

struct BatchArgs {
  bool quiet = false;
  std::vector<std::string> objects;
  std::vector<std::string> manifests;
  std::string out;
  std::string hands = "barrett8";
  std::string planner = "random";
  std::string grasp_types;
  int num_grasps = 64;
  double friction = 0.5;
  int cone_edges = 8;
  double time_limit_ms = 0;
  long max_evaluations = 0;
  std::uint64_t seed = 1;
  bool table = false;
  bool validate = false;
  bool rest_stop = false;
  int threads = 0;
  std::string shard;
};

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  for (size_t b = 0, e; b <= text.size(); b = e + 1) {
    e = std::min(text.find(',', b), text.size());
    if (e > b) out.push_back(text.substr(b, e - b));
  }
  return out;
}

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : "";
}

std::string Clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

// One progress line, redrawn in place: "[#####.....] 12/24 objects  768 grasps  0 failed
// 0:35 elapsed  ETA 0:40".
void DrawProgress(const dataset::BatchProgress& p, bool final) {
  constexpr int kWidth = 24;
  const int filled = p.objects_total > 0 ? kWidth * p.objects_done / p.objects_total : kWidth;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "\r[%s] %d/%d objects  %ld grasps  %d failed  %s elapsed  ETA %s%s",
               bar.c_str(), p.objects_done, p.objects_total, p.grasps, p.failures,
               Clock(p.elapsed_s).c_str(), p.eta_s > 0 ? Clock(p.eta_s).c_str() : "-",
               final ? "\n" : "   ");
  std::fflush(stderr);
}

nlohmann::json SummaryToJson(const dataset::BatchSummary& s, const std::string& out) {
  nlohmann::json j = {{"out", out},
                      {"objects", s.objects},
                      {"objects_skipped", s.objects_skipped},
                      {"objects_planned", s.objects_planned},
                      {"failures", s.failures},
                      {"grasps", s.grasps_total},
                      {"grasps_written", s.grasps_written},
                      {"threads", s.threads},
                      {"elapsed_s", s.elapsed_s},
                      {"index", out + "/index.csv"}};
  if (!s.note.empty()) j["note"] = s.note;
  return j;
}

void RunBatchCommand(const BatchArgs& a) {
  std::vector<dataset::ObjectEntry> objects;
  for (const std::string& m : a.manifests) {
    for (dataset::ObjectEntry& e : dataset::ReadManifest(m, static_cast<int>(objects.size()))) {
      objects.push_back(std::move(e));
    }
  }
  for (dataset::ObjectEntry& e :
       dataset::ExpandObjects(a.objects, static_cast<int>(objects.size()))) {
    objects.push_back(std::move(e));
  }
  if (objects.empty()) throw UsageError("batch: no objects (give OBJECTS or --manifest)");

  dataset::BatchOptions o;
  o.out_dir = a.out;
  o.hands = SplitList(a.hands);
  o.planner.planner = planning::PlannerKindFromName(a.planner);
  try {
    o.grasp_types = taxonomy::ParseGraspTypeList(a.grasp_types);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--grasp-type: ") + e.what());
  }
  o.num_grasps = a.num_grasps;
  o.quality.friction = a.friction;
  o.quality.cone_edges = a.cone_edges;
  o.table = a.table;
  o.budget.time_limit_ms = a.time_limit_ms;
  o.budget.max_evaluations = a.max_evaluations;
  o.seed = a.seed;
  o.validate = a.validate;
  o.rest_stop = a.rest_stop;
  o.threads = a.threads;
  if (!a.shard.empty()) {
    o.shard = dataset::ParseShard(a.shard);
  } else {
    dataset::ShardFromSlurm(Env("SLURM_ARRAY_TASK_ID"), Env("SLURM_ARRAY_TASK_COUNT"),
                            Env("SLURM_ARRAY_TASK_MIN"), Env("SLURM_ARRAY_TASK_STEP"), &o.shard);
  }
  const bool bar = !a.quiet && ::isatty(STDERR_FILENO) != 0;
  const dataset::BatchSummary s =
      dataset::RunBatch(objects, o, [bar](const dataset::BatchProgress& p) {
        if (bar) DrawProgress(p, p.objects_done == p.objects_total);
      });
  if (!s.note.empty()) std::fprintf(stderr, "trigrasp: note: %s\n", s.note.c_str());
  WriteOutput("", json::Dump(SummaryToJson(s, a.out)));
}

}  // namespace

void AddBatchCommand(CLI::App& app, ExitCode* code) {
  auto a = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "batch", "Plan grasp sets for many objects into a dataset folder (HDF5, resumable)");
  cmd->add_option("OBJECTS", a->objects, "Objects, folders or glob patterns");
  cmd->add_option("--manifest", a->manifests, "Object list file (one object [scale] per line)");
  cmd->add_option("--out", a->out, "Dataset folder (created; resumed when it exists)")->required();
  cmd->add_option("--hands", a->hands, "Comma-separated hands")->capture_default_str();
  cmd->add_option("--num-grasps", a->num_grasps, "K: grasps per object and hand")
      ->capture_default_str();
  cmd->add_option("--planner", a->planner, "random or optimize")->capture_default_str();
  cmd->add_option("--grasp-type", a->grasp_types, "Grasp types (comma list); default Table 2");
  cmd->add_option("--friction", a->friction, "Friction coefficient mu")->capture_default_str();
  cmd->add_option("--cone-edges", a->cone_edges, "Friction cone edges m")->capture_default_str();
  cmd->add_option("--time-limit-ms", a->time_limit_ms,
                  "Wall-time budget per object and hand [ms], 0 = none (a limit makes results "
                  "depend on the machine's speed)")
      ->capture_default_str();
  cmd->add_option("--max-evaluations", a->max_evaluations,
                  "Quality evaluations per object and hand, 0 = the planner's own limit")
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of every plan (same seed, same dataset)")
      ->capture_default_str();
  cmd->add_flag("--table", a->table, "Each object rests on a table at its lowest point");
  cmd->add_flag("--validate", a->validate,
                "Replay every grasp in MuJoCo: verdict and largest push held (0.5-8 g)");
  cmd->add_flag("--rest-stop", a->rest_stop,
                "With --validate: end a push stage once the grasp is at rest (see README)");
  cmd->add_option("--threads", a->threads, "Worker threads, 0 = every CPU this process may use")
      ->capture_default_str();
  cmd->add_option("--shard", a->shard, "Do shard i of N (i/N, 0 <= i < N)");
  cmd->add_flag("--quiet,-q", a->quiet, "No progress bar (shown only on a terminal)");
  cmd->footer(kBatchFooter);
  cmd->callback([a, code]() {
    try {
      RunBatchCommand(*a);
      code->value = 0;
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  });

  CLI::App* ds = app.add_subcommand("dataset", "Work on dataset folders");
  ds->require_subcommand(1);
  ds->footer(
      "Subcommands: merge SHARD... --out DIR [--quiet] joins the shard folders of a sharded\n"
      "batch.\n"
      "Example:\n  trigrasp dataset merge data/shards/* --out data/merged");
  auto shards = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* merge = ds->add_subcommand(
      "merge", "Join the shard folders of a sharded batch into one dataset folder");
  merge->add_option("SHARDS", *shards, "Shard folders (all N of them)")->required();
  merge->add_option("--out", *out, "The joint dataset folder (new or empty)")->required();
  // Merging prints no progress; --quiet is accepted as by every command.
  merge->add_flag("--quiet,-q", "Print nothing on stderr (merge prints only errors there)");
  merge->footer(
      "Grasp files are hard-linked (copied across filesystems); the index is the union.\n"
      "Example:\n  trigrasp dataset merge data/shards/* --out data/merged");
  merge->callback([shards, out, code]() {
    try {
      const dataset::BatchSummary s = dataset::MergeShards(*shards, *out);
      WriteOutput("", json::Dump(SummaryToJson(s, *out)));
      code->value = 0;
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  });
}

}  // namespace trigrasp::cli
