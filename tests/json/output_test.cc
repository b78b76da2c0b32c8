// json::WriteFileAtomically and the JSON number rule of every contract document.

#include "json/output.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace trigrasp::json {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

fs::path Scratch(const std::string& tag) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("trigrasp_json_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(WriteFileAtomically, WritesTheTextAndANewline) {
  const fs::path dir = Scratch("write");
  WriteFileAtomically((dir / "a.json").string(), "{}");
  std::ifstream in(dir / "a.json", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "{}\n");
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"a.json"});  // no temporary left
  fs::remove_all(dir);
}

TEST(WriteFileAtomically, OverADirectoryFailsAndRemovesItsTemporary) {
  // rename(2) cannot replace a non-empty directory with a file: the failure comes after the
  // temporary was written, the path that must clean up after itself.
  const fs::path dir = Scratch("rename");
  fs::create_directories(dir / "q.json/inside");
  try {
    WriteFileAtomically((dir / "q.json").string(), "{}");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "q.json").string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(Entries(dir), std::vector<std::string>{"q.json"});
  EXPECT_TRUE(fs::is_directory(dir / "q.json/inside"));
  fs::remove_all(dir);
}

TEST(JsonNumber, NonFiniteValuesAreNull) {
  EXPECT_EQ(JsonNumber(1.5), nlohmann::json(1.5));
  EXPECT_TRUE(JsonNumber(std::numeric_limits<double>::infinity()).is_null());
  EXPECT_TRUE(JsonNumber(-std::numeric_limits<double>::infinity()).is_null());
  EXPECT_TRUE(JsonNumber(std::numeric_limits<double>::quiet_NaN()).is_null());
  EXPECT_EQ(Dump(nlohmann::json{{"a", JsonNumber(std::nan(""))}}), "{\n  \"a\": null\n}");
}

}  // namespace
}  // namespace trigrasp::json
