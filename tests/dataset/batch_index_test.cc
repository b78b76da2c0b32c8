// index.csv: rows survive a write/read with awkward text (commas, quotes, new lines, UTF-8),
// are sorted by object, and the file is what a CSV reader expects (checked field by field here
// and by Python's csv module in the batch tests).

#include "dataset/batch_index.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace trigrasp::dataset {
namespace {

namespace fs = std::filesystem;

TEST(BatchIndex, RoundTripWithQuotingAndOrder) {
  const fs::path dir = fs::path(TRIGRASP_BINARY_DIR) / "dataset_test_tmp" / "index";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "index.csv").string();
  std::vector<IndexRow> rows(3);
  rows[0] = {7,           "meshes/a,b.obj",         0.001, "barrett8", "success", 64,
             "64 grasps", "000007-a_b-barrett8.h5", 1.25};
  rows[1] = {
      2,  "box:0.06,0.04,0.2", 0, "bh282", "error", 0, "object 'x': \"bad\"\nsecond line — ü", "",
      0.5};
  rows[2] = {2,  "box:0.06,0.04,0.2",      0, "barrett8", "no_force_closure", 0,
             "", "000002-box-barrett8.h5", 0};
  WriteIndex(path, rows);
  const std::vector<IndexRow> back = ReadIndex(path);
  ASSERT_EQ(back.size(), 3u);
  // Sorted by index; equal indices keep their order.
  EXPECT_TRUE(back[0].SameOutcome(rows[1]));
  EXPECT_TRUE(back[1].SameOutcome(rows[2]));
  EXPECT_TRUE(back[2].SameOutcome(rows[0]));
  EXPECT_EQ(back[2].time_s, 1.25);
  EXPECT_EQ(back[2].scale, 0.001);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, kIndexHeader);
  fs::remove_all(dir);
}

TEST(BatchIndex, MalformedIndexNamesTheLine) {
  const fs::path dir = fs::path(TRIGRASP_BINARY_DIR) / "dataset_test_tmp" / "index_bad";
  fs::create_directories(dir);
  const std::string path = (dir / "index.csv").string();
  std::ofstream(path) << kIndexHeader << "\n1,a,0,h,success,1,,f.h5,0\n2,a,0,h,success\n";
  try {
    ReadIndex(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3: 5 fields"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "a,b\n";
  EXPECT_THROW(ReadIndex(path), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trigrasp::dataset
