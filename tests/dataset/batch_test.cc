// trigrasp batch as a library: each grasp file holds what planning::Plan returns for the same
// request; a failing object is an "error" row and the run goes on; a rerun skips what is done
// and redoes what is missing; other settings or another object list are refused; shards merged
// equal a single run; two threads give the same dataset as one (scripts/tsan runs the
// concurrency test under ThreadSanitizer).

#include "dataset/batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dataset/grasp_file.h"
#include "dataset/grasp_record.h"
#include "dataset/internal/batch_folder.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/plan_request.h"

namespace trigrasp::dataset {
namespace {

namespace fs = std::filesystem;

std::string Scratch(const std::string& name) {
  const fs::path p = fs::path(TRIGRASP_BINARY_DIR) / "dataset_test_tmp" / ("batch_" + name);
  fs::remove_all(p);
  return p.string();
}

std::vector<ObjectEntry> Objects() {
  return ExpandObjects(
      {"box:0.06,0.05,0.12", "no/such/mesh.obj", "sphere:0.04", "cylinder:0.03,0.12"});
}

BatchOptions Options(const std::string& out, int threads = 1) {
  BatchOptions o;
  o.out_dir = out;
  o.hands = {"barrett8"};
  o.planner.planner = planning::PlannerKind::kRandom;
  o.num_grasps = 3;
  o.seed = 5;
  o.threads = threads;
  return o;
}

// A grasp file without its timings (which differ between runs of the same work).
GraspFile Timeless(GraspFile f) {
  f.stats.clear();
  return f;
}

// Both folders hold the same outcomes and grasp files.
void ExpectSameDataset(const std::string& a, const std::string& b) {
  const std::vector<IndexRow> ia = ReadIndex(a + "/index.csv"), ib = ReadIndex(b + "/index.csv");
  ASSERT_EQ(ia.size(), ib.size());
  for (size_t i = 0; i < ia.size(); ++i) {
    EXPECT_TRUE(ia[i].SameOutcome(ib[i])) << ia[i].object << " / " << ib[i].object;
    if (ia[i].file.empty()) continue;
    EXPECT_TRUE(Timeless(ReadGraspFile(a + "/" + ia[i].file)) ==
                Timeless(ReadGraspFile(b + "/" + ib[i].file)))
        << ia[i].file;
  }
}

TEST(Batch, FilesHoldWhatPlanReturnsAndFailuresAreRows) {
  const std::string out = Scratch("plan");
  const BatchSummary s = RunBatch(Objects(), Options(out));
  EXPECT_EQ(s.objects, 4);
  EXPECT_EQ(s.objects_planned, 4);
  EXPECT_EQ(s.failures, 1);
  ASSERT_EQ(s.index.size(), 4u);
  EXPECT_EQ(s.index[1].status, "error");
  EXPECT_NE(s.index[1].reason.find("no/such/mesh.obj"), std::string::npos) << s.index[1].reason;
  EXPECT_TRUE(s.index[1].file.empty());

  // The box's file against a direct plan of the same request.
  const meshes::ObjectModel box = meshes::LoadObject("box:0.06,0.05,0.12");
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  planning::PlanRequest request = planning::MakePlanRequest(box, hand);
  request.num_grasps = 3;
  request.seed = 5;
  planning::PlannerOptions planner;
  planner.planner = planning::PlannerKind::kRandom;
  const planning::PlanResult plan = planning::Plan(request, planner);
  const IndexRow& row = s.index[0];
  EXPECT_EQ(row.status, "success");
  EXPECT_EQ(row.file, "000000-box_0.06_0.05_0.12-barrett8.h5");
  const GraspFile f = ReadGraspFile(out + "/" + row.file);
  ASSERT_EQ(f.grasps.size(), plan.grasps.size());
  EXPECT_EQ(row.num_grasps, static_cast<int>(plan.grasps.size()));
  for (size_t i = 0; i < plan.grasps.size(); ++i) {
    EXPECT_TRUE(f.grasps[i] == MakeGraspRecord(plan.grasps[i], hand)) << i;
  }
  EXPECT_EQ(f.message, plan.message);
  EXPECT_EQ(f.joint_names, hand.joint_names());
  EXPECT_TRUE(f.settings == BatchSettings(Options(out)));
  EXPECT_EQ(s.grasps_total, s.index[0].num_grasps + s.index[2].num_grasps + s.index[3].num_grasps);
}

TEST(Batch, RerunSkipsFinishedAndRedoesMissing) {
  const std::string out = Scratch("resume");
  const BatchSummary first = RunBatch(Objects(), Options(out));
  const std::string reference = Scratch("resume_reference");
  fs::create_directories(reference);
  for (const IndexRow& r : first.index) {
    if (!r.file.empty()) fs::copy_file(out + "/" + r.file, reference + "/" + r.file);
  }
  fs::copy_file(out + "/index.csv", reference + "/index.csv");

  const BatchSummary again = RunBatch(Objects(), Options(out));
  EXPECT_EQ(again.objects_planned, 1);  // the failed object is tried again
  EXPECT_EQ(again.objects_skipped, 3);
  // A lost file (e.g. a copy that went wrong) is redone, and comes out the same.
  fs::remove(out + "/" + first.index[2].file);
  std::ofstream(out + "/" + first.index[0].file + ".tmp.123.4") << "leftover of a killed run";
  const BatchSummary redo = RunBatch(Objects(), Options(out));
  EXPECT_EQ(redo.objects_planned, 2);
  EXPECT_FALSE(fs::exists(out + "/" + first.index[0].file + ".tmp.123.4"));
  ExpectSameDataset(reference, out);
}

TEST(Batch, OtherSettingsOrObjectsAreRefused) {
  const std::string out = Scratch("refuse");
  RunBatch(Objects(), Options(out));
  BatchOptions k = Options(out);
  k.num_grasps = 4;
  try {
    RunBatch(Objects(), k);
    FAIL() << "mixed num_grasps";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("num_grasps: 3 in the folder, 4 now"), std::string::npos)
        << e.what();
  }
  std::vector<ObjectEntry> other = Objects();
  other[2] = ExpandObjects({"sphere:0.05"}, 2)[0];
  EXPECT_THROW(RunBatch(other, Options(out)), std::invalid_argument);
  BatchOptions shard = Options(out);
  shard.shard = {1, 2};
  EXPECT_THROW(RunBatch(Objects(), shard), std::invalid_argument);
  // An extended list is fine: only the new object is planned.
  std::vector<ObjectEntry> more = Objects();
  more.push_back(ExpandObjects({"sphere:0.05"}, 4)[0]);
  const BatchSummary s = RunBatch(more, Options(out));
  EXPECT_EQ(s.objects_planned, 2);  // the new one and the failed one
  EXPECT_EQ(s.index.size(), 5u);
}

TEST(Batch, FolderIsLockedWhileInUse) {
  const std::string out = Scratch("lock");
  const Attributes settings = BatchSettings(Options(out));
  internal::BatchFolder held(out, settings, {}, Shard{}, Objects());
  EXPECT_THROW(internal::BatchFolder(out, settings, {}, Shard{}, Objects()), std::runtime_error);
}

TEST(Batch, MergedShardsEqualOneRun) {
  const std::string single = Scratch("single"), merged = Scratch("merged");
  RunBatch(Objects(), Options(single));
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) {
    BatchOptions o = Options(Scratch("shard" + std::to_string(i)));
    o.shard = {i, 3};
    RunBatch(Objects(), o);
    shards.push_back(o.out_dir);
  }
  EXPECT_THROW(MergeShards({shards[0], shards[2]}, merged), std::invalid_argument);  // 1 missing
  const BatchSummary m = MergeShards(shards, merged);
  EXPECT_EQ(m.objects, 4);
  ExpectSameDataset(single, merged);
  // The merged folder is a finished single-process dataset: resuming it plans only the failure.
  EXPECT_EQ(RunBatch(Objects(), Options(merged)).objects_planned, 1);
}

TEST(BatchConcurrency, TwoThreadsGiveTheSameDatasetAsOne) {
  const std::string one = Scratch("threads1"), two = Scratch("threads2");
  std::vector<ObjectEntry> objects = ExpandObjects(
      {"box:0.06,0.05,0.12", "sphere:0.04", "cylinder:0.03,0.12", "box:0.05,0.05,0.05"});
  RunBatch(objects, Options(one, 1));
  const BatchSummary s = RunBatch(objects, Options(two, 2));
  EXPECT_EQ(s.threads, 2);
  ExpectSameDataset(one, two);
}

}  // namespace
}  // namespace trigrasp::dataset
