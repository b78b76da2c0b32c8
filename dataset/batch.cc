#include "dataset/batch.h"

#include <sched.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "dataset/grasp_record.h"
#include "dataset/internal/batch_folder.h"
#include "dataset/versions.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "physics/physics_object.h"
#include "physics/push_ladder.h"
#include "planning/plan_request.h"

namespace trigrasp::dataset {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Hands the free pages of every malloc arena back to the system once an object is done. An
// object's structures (ray caster, distance field, plan scratch) are large and short-lived while
// the index grows by a little with each object; without this the heap's free holes stay resident
// and a long run's memory climbs with the number of objects (47 -> 97 MB over 1,000 YCB scans on
// one thread), not with the objects in flight.
void ReleaseFreeMemory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

int AvailableCpus() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

std::string HandName(const std::string& hand) {
  const fs::path p(hand);
  return SafeName(p.has_extension() ? p.stem().string() : p.filename().string());
}

// Everything one worker needs, shared read-only.
struct Shared {
  const BatchOptions& options;
  const std::vector<kinematics::HandModel>& hands;
  const Attributes& settings;
  const Attributes& versions;
};

IndexRow ErrorRow(const ObjectEntry& e, const std::string& hand, const std::string& why,
                  double time_s) {
  IndexRow r;
  r.index = e.index;
  r.object = e.source;
  r.scale = e.scale;
  r.hand = hand;
  r.status = "error";
  r.reason = why;
  r.time_s = time_s;
  return r;
}

// The grasp file of one plan (with physics verdicts when validating).
GraspFile MakeFile(const ObjectEntry& e, const meshes::ObjectModel& object, size_t h,
                   const planning::PlanResult& plan, const physics::PhysicsObject* body,
                   const Shared& s, double* validate_ms) {
  const kinematics::HandModel& hand = s.hands[h];
  GraspFile f;
  f.object_source = e.source;
  f.object_name = e.name;
  f.object_scale = e.scale;
  f.object_center = object.center();
  f.object_torque_scale = object.torque_scale();
  f.hand = s.options.hands[h];
  f.planner = std::string(planning::PlannerKindName(s.options.planner.planner));
  f.seed = s.options.seed;
  f.status = std::string(planning::PlanStatusName(plan.status));
  f.message = plan.message;
  f.settings = s.settings;
  f.versions = s.versions;
  f.joint_names = hand.joint_names();
  physics::ValidationOptions validation;
  validation.rest_stop = s.options.rest_stop;
  const Clock::time_point start = Clock::now();
  for (const planning::PlannedGrasp& g : plan.grasps) {
    GraspRecord r = MakeGraspRecord(g, hand);
    if (body != nullptr) {
      const physics::PushLadderResult v =
          physics::RunPushLadder(hand, *body, g.X_OH, hand.JointValues(g.q), validation);
      r.physics = PhysicsRecord{
          v.held, v.held ? "" : std::string(physics::PhaseName(v.failed_phase)), v.max_push_held_g};
    }
    f.grasps.push_back(std::move(r));
  }
  *validate_ms = 1e3 * Seconds(start);
  f.stats = {{"time_ms", plan.stats.time_ms},
             {"quality_evaluations", std::int64_t{plan.stats.quality_evaluations}},
             {"solver_iterations", std::int64_t{plan.stats.solver_iterations}},
             {"seeds_tried", std::int64_t{plan.stats.seeds_tried}}};
  if (body != nullptr) f.stats.emplace_back("validate_ms", *validate_ms);
  return f;
}

// Plans one object for every hand and writes its files; never throws for the object's own
// failures (they become "error" rows).
std::vector<IndexRow> RunObject(const ObjectEntry& e, const Shared& s, long* grasps) {
  const BatchOptions& o = s.options;
  std::vector<IndexRow> rows;
  Clock::time_point start = Clock::now();
  auto fail_all = [&](const std::string& why) {
    for (size_t h = rows.size(); h < o.hands.size(); ++h) {
      rows.push_back(ErrorRow(e, o.hands[h], why, h == 0 ? Seconds(start) : 0.0));
    }
    return rows;
  };
  std::optional<meshes::ObjectModel> object;
  planning::PlanRequest base;
  std::unique_ptr<physics::PhysicsObject> body;
  try {
    meshes::MeshLoadOptions load;
    load.scale = e.scale;
    object = meshes::LoadObject(e.source, load);
    base = planning::MakePlanRequest(*object, s.hands.front(), o.grasp_types);
    if (o.validate)
      body = std::make_unique<physics::PhysicsObject>(physics::MakePhysicsObject(*object));
  } catch (const std::exception& ex) {
    return fail_all(ex.what());
  }
  base.quality = o.quality;
  base.acceptance.table = o.table;
  base.budget = o.budget;
  base.seed = o.seed;
  base.num_grasps = o.num_grasps;
  base.diversity = o.diversity;
  for (size_t h = 0; h < s.hands.size(); ++h) {
    const std::string file = GraspFileName(e, o.hands[h]);
    try {
      planning::PlanRequest request = base;
      request.hand = &s.hands[h];
      const planning::PlanResult plan = planning::Plan(request, o.planner);
      double validate_ms = 0;
      const GraspFile f = MakeFile(e, *object, h, plan, body.get(), s, &validate_ms);
      WriteGraspFile((fs::path(o.out_dir) / file).string(), f);
      IndexRow r;
      r.index = e.index;
      r.object = e.source;
      r.scale = e.scale;
      r.hand = o.hands[h];
      r.status = f.status;
      r.num_grasps = static_cast<int>(f.grasps.size());
      r.reason = plan.message;
      r.file = file;
      r.time_s = Seconds(start);
      rows.push_back(std::move(r));
      *grasps += static_cast<long>(f.grasps.size());
    } catch (const std::exception& ex) {
      rows.push_back(ErrorRow(e, o.hands[h], ex.what(), Seconds(start)));
    }
    start = Clock::now();
  }
  return rows;
}

}  // namespace

bool BatchOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (out_dir.empty()) return fail("out_dir: empty");
  if (hands.empty()) return fail("hands: none given");
  if (num_grasps < 1) return fail("num_grasps: must be >= 1");
  if (threads < 0) return fail("threads: must be >= 0");
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    return fail("shard: needs 0 <= index < count");
  }
  std::string sub;
  if (!diversity.IsValid(&sub)) return fail("diversity." + sub);
  if (!quality.IsValid(&sub)) return fail(sub);
  if (!budget.IsValid(&sub)) return fail(sub);
  return true;
}

Attributes BatchSettings(const BatchOptions& o) {
  std::string hands, types;
  for (const std::string& h : o.hands) hands += (hands.empty() ? "" : ",") + h;
  for (taxonomy::GraspType t : o.grasp_types) {
    types += (types.empty() ? "" : ",") + std::string(taxonomy::GraspTypeName(t));
  }
  Attributes a = {
      {"planner", std::string(planning::PlannerKindName(o.planner.planner))},
      {"hands", hands},
      {"num_grasps", std::int64_t{o.num_grasps}},
      {"diversity_min_position_m", o.diversity.min_position_m},
      {"diversity_min_angle_rad", o.diversity.min_angle_rad},
      {"grasp_types", types},  // "" = Table 2 for each object's primitive
      {"friction", o.quality.friction},
      {"cone_edges", std::int64_t{o.quality.cone_edges}},
      {"contact_model", std::string(quality::ContactModelName(o.quality.model))},
      {"torsional_friction", o.quality.torsional_friction},
      {"table", o.table},
      {"time_limit_ms", o.budget.time_limit_ms},
      {"max_evaluations", std::int64_t{o.budget.max_evaluations}},
      {"seed", static_cast<std::int64_t>(o.seed)},
      {"validate", o.validate},
  };
  if (o.validate) a.emplace_back("validate_rest_stop", o.rest_stop);
  if (o.planner.planner == planning::PlannerKind::kRandom) {
    const planning::RandomPlannerOptions& r = o.planner.random;
    a.emplace_back("random.trials_per_type", std::int64_t{r.trials_per_type});
    a.emplace_back("random.max_rounds", std::int64_t{r.max_rounds});
    a.emplace_back("random.perturbation", r.perturbation);
    a.emplace_back("random.j_threshold", r.j_threshold);
  }
  return a;
}

std::string GraspFileName(const ObjectEntry& object, const std::string& hand) {
  char index[16];
  std::snprintf(index, sizeof(index), "%06d", object.index);
  return std::string(index) + "-" + object.name + "-" + HandName(hand) + ".h5";
}

BatchSummary RunBatch(const std::vector<ObjectEntry>& objects, const BatchOptions& options,
                      const std::function<void(const BatchProgress&)>& on_progress) {
  const Clock::time_point start = Clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("batch: " + error);
  std::vector<kinematics::HandModel> hands;
  for (const std::string& h : options.hands) hands.push_back(kinematics::LoadHand(h));

  const std::vector<ObjectEntry> mine = SelectShard(objects, options.shard);
  const Attributes settings = BatchSettings(options);
  const Attributes versions = BuildVersions();
  internal::BatchFolder folder(options.out_dir, settings, versions, options.shard, mine);
  // Finished earlier: skip. Everything else is (re)done.
  std::vector<IndexRow> index = folder.finished();
  std::vector<ObjectEntry> pending;
  for (const ObjectEntry& e : mine) {
    if (!folder.IsFinished(e, options.hands)) pending.push_back(e);
  }

  BatchSummary summary;
  summary.objects = static_cast<int>(mine.size());
  summary.objects_skipped = static_cast<int>(mine.size() - pending.size());
  summary.note = folder.note();
  summary.threads = std::max(1, std::min(options.threads > 0 ? options.threads : AvailableCpus(),
                                         static_cast<int>(pending.size())));

  const Shared shared{options, hands, settings, versions};
  std::mutex mutex;  // guards index, summary counters, progress and the index file
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::exception_ptr fatal;
  BatchProgress progress;
  progress.objects_total = summary.objects;
  progress.objects_skipped = summary.objects_skipped;
  progress.objects_done = summary.objects_skipped;
  for (const IndexRow& r : index) progress.failures += r.status == "error";

  auto worker = [&]() {
    for (size_t i; !stop && (i = next++) < pending.size();) {
      long grasps = 0;
      std::vector<IndexRow> rows = RunObject(pending[i], shared, &grasps);
      ReleaseFreeMemory();
      std::lock_guard<std::mutex> lock(mutex);
      try {
        for (IndexRow& r : rows) {
          progress.failures += r.status == "error";
          index.push_back(std::move(r));
        }
        WriteIndex(folder.index_path(), index);
      } catch (...) {
        if (!fatal) fatal = std::current_exception();
        stop = true;
        return;
      }
      ++summary.objects_planned;
      summary.grasps_written += grasps;
      ++progress.objects_done;
      progress.grasps = summary.grasps_written;
      progress.elapsed_s = Seconds(start);
      const int done_here = summary.objects_planned;
      const int left = progress.objects_total - progress.objects_done;
      progress.eta_s = done_here > 0 ? progress.elapsed_s / done_here * left : 0;
      if (on_progress) on_progress(progress);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < summary.threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (fatal) std::rethrow_exception(fatal);

  WriteIndex(folder.index_path(), index);  // also when nothing was left to do
  summary.index = ReadIndex(folder.index_path());
  for (const IndexRow& r : summary.index) {
    summary.failures += r.status == "error";
    summary.grasps_total += r.num_grasps;
  }
  summary.elapsed_s = Seconds(start);
  return summary;
}

}  // namespace trigrasp::dataset
