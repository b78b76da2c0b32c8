// `trigrasp info` and `trigrasp fit` (contract §4, §6): outputs, options and error handling of
// the built binary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace trigrasp::meshes_cli_test {
namespace {

namespace fs = std::filesystem;

// A folder private to one test, removed at scope exit.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag)
      : path_(fs::path(::testing::TempDir()) /
              ("trigrasp_meshes_cli_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteAll(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs the built binary with stdin from /dev/null, capturing stdout and stderr.
RunResult RunTrigrasp(const ScratchDir& dir, const std::string& args) {
  const std::string out = dir / ".stdout", err = dir / ".stderr";
  const std::string cmd = std::string(TRIGRASP_BINARY_DIR) + "/cli/trigrasp " + args +
                          " </dev/null >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  return r;
}

int CountLines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  if (!text.empty() && text.back() != '\n') ++n;
  return n;
}

constexpr double kS = 0.05;  // tetrahedron legs (m)

std::string TetObj(double s) {
  std::ostringstream os;
  os.precision(17);
  os << "v 0 0 0\nv " << s << " 0 0\nv 0 " << s << " 0\nv 0 0 " << s << "\n"
     << "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  return os.str();
}

// Exit 2, nothing on stdout, exactly one line on stderr containing `needle`.
void ExpectUsageError(const RunResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

TEST(InfoCommandTest, TetrahedronStatistics) {
  ScratchDir dir("info_tet");
  WriteAll(dir / "tet.obj", TetObj(kS));
  const RunResult r = RunTrigrasp(dir, "info " + (dir / "tet.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["triangles"], 4);
  EXPECT_EQ(j["vertices"], 4);
  EXPECT_EQ(j["watertight"], true);
  // Volume centroid of a tetrahedron: the mean of its vertices, (s/4, s/4, s/4); the farthest
  // vertex from it is (s,0,0) at s sqrt(11)/4. JSON keeps 17 digits: 1e-15 covers round-off.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["center"][k].get<double>(), kS / 4, 1e-15);
  EXPECT_NEAR(j["torque_scale"].get<double>(), kS * std::sqrt(11.0) / 4, 1e-15);
  EXPECT_NEAR(j["volume"].get<double>(), kS * kS * kS / 6, 1e-18);
  EXPECT_EQ(j["bounds"]["max"][0].get<double>(), kS);
  EXPECT_TRUE(j["warnings"].empty());
  EXPECT_TRUE(j["analytic"].is_null());
}

TEST(InfoCommandTest, PrimitiveSpecAndWarnings) {
  ScratchDir dir("info_prim");
  RunResult r = RunTrigrasp(dir, "info box:0.06,0.04,0.2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["analytic"]["primitive"], "box");
  EXPECT_NEAR(j["torque_scale"].get<double>(), 0.5 * std::sqrt(0.0036 + 0.0016 + 0.04), 1e-15);
  // An open mesh: one face missing gives 3 boundary edges and a warning.
  std::string open = TetObj(kS);
  open = open.substr(0, open.rfind("f 2 3 4"));
  WriteAll(dir / "open.obj", open);
  r = RunTrigrasp(dir, "info " + (dir / "open.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["watertight"], false);
  EXPECT_EQ(j["boundary_edges"], 3);
  ASSERT_EQ(j["warnings"].size(), 1u);
}

TEST(FitCommandTest, ContractFieldsForABox) {
  ScratchDir dir("fit_box");
  const RunResult r = RunTrigrasp(dir, "fit box:0.06,0.04,0.2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["primitive"], "box");
  EXPECT_EQ(j["dimensions"]["size"], nlohmann::json::array({0.06, 0.04, 0.2}));
  ASSERT_EQ(j["pose"]["position"].size(), 3u);
  ASSERT_EQ(j["pose"]["quaternion"].size(), 4u);
  double qn = 0;
  for (const auto& q : j["pose"]["quaternion"]) qn += q.get<double>() * q.get<double>();
  EXPECT_NEAR(qn, 1, 1e-12);
  ASSERT_EQ(j["candidates"].size(), 4u);
  for (const auto& c : j["candidates"]) {
    EXPECT_TRUE(c["primitive"].is_string());
    EXPECT_GT(c["fit_score"].get<double>(), 0);
    EXPECT_LE(c["fit_score"].get<double>(), 1);
  }
  EXPECT_GT(j["fit_score"].get<double>(), 0.99);  // the object is exactly this box
}

TEST(FitCommandTest, ScanOfACanIsACylinderAndOutIsWritten) {
  ScratchDir dir("fit_can");
  const std::string mesh =
      std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/ycb/005_tomato_soup_can.obj";
  const RunResult r = RunTrigrasp(dir, "fit " + mesh + " --out " + (dir / "fit.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const auto j = nlohmann::json::parse(ReadAll(dir / "fit.json"));
  EXPECT_EQ(j["primitive"], "cylinder");
  // SOURCES.md: AABB 0.068 x 0.068 x 0.102 m; the enclosing cylinder matches within 2 mm.
  EXPECT_NEAR(j["dimensions"]["radius"].get<double>(), 0.034, 0.002);
  EXPECT_NEAR(j["dimensions"]["height"].get<double>(), 0.102, 0.002);
}

TEST(MeshCommandsTest, BadInputsExitTwoWithOneLine) {
  ScratchDir dir("mesh_errors");
  ExpectUsageError(RunTrigrasp(dir, "info " + (dir / "missing.obj")), "missing.obj");
  ExpectUsageError(RunTrigrasp(dir, "fit box:0.06,abc"), "'abc' is not a number");
  ExpectUsageError(RunTrigrasp(dir, "info sphere:-1"), "sphere radius");
  WriteAll(dir / "tet.xyz", TetObj(kS));
  ExpectUsageError(RunTrigrasp(dir, "info " + (dir / "tet.xyz")), "unsupported format");
  // Millimetres: refused by the unit check, accepted with --scale 0.001.
  WriteAll(dir / "mm.obj", TetObj(2000.0));
  ExpectUsageError(RunTrigrasp(dir, "fit " + (dir / "mm.obj")), "--scale");
  const RunResult ok = RunTrigrasp(dir, "info " + (dir / "mm.obj") + " --scale 0.001");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NEAR(nlohmann::json::parse(ok.out)["bounds"]["max"][0].get<double>(), 2.0, 1e-12);
  ExpectUsageError(RunTrigrasp(dir, "info " + (dir / "mm.obj") + " --scale -1"), "--scale");
}

TEST(MeshCommandsTest, HelpHasAnExample) {
  ScratchDir dir("mesh_help");
  for (const char* cmd : {"info", "fit"}) {
    const RunResult r = RunTrigrasp(dir, std::string(cmd) + " --help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.out.find("Example"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--scale"), std::string::npos);
  }
}

}  // namespace
}  // namespace trigrasp::meshes_cli_test
