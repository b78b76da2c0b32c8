// Object lists of a batch: manifest lines (scale, comments, paths beside the manifest), folders
// and glob patterns in sorted order, shards that partition the list, Slurm's array variables.

#include "dataset/manifest.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace trigrasp::dataset {
namespace {

namespace fs = std::filesystem;

class ManifestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(TRIGRASP_BINARY_DIR) / "dataset_test_tmp" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "meshes");
    for (const char* f : {"b.obj", "a.STL", "c.ply", "notes.txt"})
      std::ofstream(dir_ / "meshes" / f) << "x";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

TEST_F(ManifestTest, LinesScalesCommentsAndPaths) {
  const std::string path = Write("objects.txt",
                                 "# a comment\n"
                                 "box:0.06,0.04,0.2\n"
                                 "\n"
                                 "  meshes/b.obj   0.001 \n"
                                 "013_apple 2\n"
                                 "meshes/missing.obj\n"
                                 "cylinder:0.03,0.12\r\n");
  const std::vector<ObjectEntry> e = ReadManifest(path, 10);
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(e[0].source, "box:0.06,0.04,0.2");
  EXPECT_EQ(e[0].scale, 0);
  EXPECT_EQ(e[0].index, 10);
  EXPECT_EQ(e[0].name, "box_0.06_0.04_0.2");
  EXPECT_EQ(e[1].source, (dir_ / "meshes/b.obj").string());  // beside the manifest
  EXPECT_EQ(e[1].scale, 0.001);
  EXPECT_EQ(e[1].name, "b");
  EXPECT_EQ(e[2].source, "013_apple");  // a bundled name stays as written
  EXPECT_EQ(e[2].scale, 2);
  EXPECT_EQ(e[3].source, "meshes/missing.obj");  // no such file beside it: kept
  EXPECT_EQ(e[4].source, "cylinder:0.03,0.12");
  EXPECT_EQ(e[4].index, 14);
}

TEST_F(ManifestTest, BadScaleNamesTheLine) {
  const std::string path = Write("bad.txt", "box:0.1,0.1,0.1\nmeshes/b.obj -1\n");
  try {
    ReadManifest(path);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2: scale -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadManifest((dir_ / "absent.txt").string()), std::invalid_argument);
}

TEST_F(ManifestTest, FoldersAndPatternsExpandSorted) {
  const std::string folder = (dir_ / "meshes").string();
  const std::vector<ObjectEntry> e = ExpandObjects({folder, folder + "/*.obj", "sphere:0.04"});
  std::vector<std::string> got;
  for (const ObjectEntry& x : e) got.push_back(fs::path(x.source).filename().string());
  EXPECT_EQ(got, (std::vector<std::string>{"a.STL", "b.obj", "c.ply", "b.obj", "sphere:0.04"}));
  for (size_t i = 0; i < e.size(); ++i) EXPECT_EQ(e[i].index, static_cast<int>(i));
  EXPECT_THROW(ExpandObjects({folder + "/*.xyz"}), std::invalid_argument);
  fs::create_directories(dir_ / "empty");
  EXPECT_THROW(ExpandObjects({(dir_ / "empty").string()}), std::invalid_argument);
}

TEST(Shard, ShardsPartitionTheList) {
  std::vector<ObjectEntry> all(23);
  for (int i = 0; i < 23; ++i) all[i].index = i;
  for (int n : {1, 2, 4, 7, 30}) {
    std::set<int> seen;
    size_t total = 0;
    for (int i = 0; i < n; ++i) {
      for (const ObjectEntry& e : SelectShard(all, {i, n})) {
        EXPECT_EQ(e.index % n, i);
        seen.insert(e.index);
        ++total;
      }
    }
    EXPECT_EQ(total, all.size()) << n;  // each object in exactly one shard
    EXPECT_EQ(seen.size(), all.size()) << n;
  }
}

TEST(Shard, ParseAndSlurm) {
  EXPECT_TRUE((ParseShard("3/4") == Shard{3, 4}));
  for (const char* bad : {"4/4", "1", "-1/4", "a/b", "1/0", "1/4/5"}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << bad;
  }
  Shard s;
  EXPECT_FALSE(ShardFromSlurm("", "", "", "", &s));
  ASSERT_TRUE(ShardFromSlurm("2", "4", "0", "1", &s));
  EXPECT_TRUE((s == Shard{2, 4}));
  ASSERT_TRUE(ShardFromSlurm("4", "4", "1", "", &s));  // --array=1-4
  EXPECT_TRUE((s == Shard{3, 4}));
  EXPECT_THROW(ShardFromSlurm("4", "4", "0", "1", &s), std::invalid_argument);
  EXPECT_THROW(ShardFromSlurm("5", "4", "1", "1", &s), std::invalid_argument);
  EXPECT_THROW(ShardFromSlurm("2", "4", "0", "2", &s), std::invalid_argument);
}

TEST(SafeName, KeepsOnlyPortableCharacters) {
  EXPECT_EQ(SafeName("box:0.06,0.04,0.2"), "box_0.06_0.04_0.2");
  EXPECT_EQ(SafeName("Äpfel mit/Birnen"), "__pfel_mit_Birnen");
  EXPECT_EQ(SafeName(""), "_");
}

}  // namespace
}  // namespace trigrasp::dataset
