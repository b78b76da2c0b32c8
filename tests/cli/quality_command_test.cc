// `trigrasp quality`: runs the built binary and compares with the library (contract §4-5).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "quality/grasp_quality.h"

namespace trigrasp {
namespace {

using nlohmann::json;

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "trigrasp_quality_" + std::to_string(::getpid()) + "_" + name;
}

// Runs `trigrasp <args>` with `stdin_text` on stdin; captures exit code, stdout, stderr.
RunResult RunTrigrasp(const std::string& args, const std::string& stdin_text = "") {
  const std::string in = TempPath("stdin"), out = TempPath("stdout"), err = TempPath("stderr");
  std::ofstream(in) << stdin_text;
  const std::string cmd = std::string(TRIGRASP_BINARY_DIR) + "/cli/trigrasp " + args + " <" + in +
                          " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  std::remove(in.c_str());
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TempPath(name);
  std::ofstream(path) << text;
  return path;
}

json ContactsJson(const std::vector<quality::Contact>& contacts) {
  json arr = json::array();
  for (const auto& c : contacts) {
    arr.push_back({{"point", {c.p_OC.x(), c.p_OC.y(), c.p_OC.z()}},
                   {"normal", {c.nhat_OC.x(), c.nhat_OC.y(), c.nhat_OC.z()}}});
  }
  return arr;
}

std::vector<quality::Contact> Equator(const std::vector<double>& degrees, double r) {
  std::vector<quality::Contact> out;
  for (double deg : degrees) {
    const double a = deg * 3.14159265358979323846 / 180.0;
    const Eigen::Vector3d p(r * std::cos(a), r * std::sin(a), 0.0);
    out.push_back({p, -p / r});
  }
  return out;
}

// nlohmann writes doubles in round-trip form, so the CLI's numbers equal the library's exactly.
void ExpectMatches(const json& out, const quality::GraspQuality& q) {
  EXPECT_EQ(out.at("force_closure").get<bool>(), q.force_closure);
  if (std::isinf(q.J)) {
    EXPECT_TRUE(out.at("J").is_null());
  } else {
    EXPECT_EQ(out.at("J").get<double>(), q.J);
  }
  EXPECT_EQ(out.at("J_normalized").get<double>(), q.J_normalized);
  EXPECT_EQ(out.at("epsilon").get<double>(), q.epsilon);
  EXPECT_EQ(out.at("volume").get<double>(), q.volume);
  EXPECT_EQ(out.at("s").get<double>(), q.s);
  EXPECT_EQ(out.at("d").get<double>(), q.d);
  EXPECT_EQ(out.size(), 7u);
}

TEST(QualityCommand, FileMatchesLibraryForEveryModel) {
  const auto contacts = Equator({0, 100, 240}, 0.03);
  for (const char* model : {"frictionless", "point_with_friction", "soft_finger"}) {
    json in = {{"contacts", ContactsJson(contacts)},
               {"friction", 0.7},
               {"cone_edges", 6},
               {"contact_model", model},
               {"center", {0.001, 0.0, -0.002}},
               {"torque_scale", 0.04},
               {"torsional_friction", 0.004}};
    const std::string path = WriteFile(std::string(model) + ".json", in.dump());
    const RunResult r = RunTrigrasp("quality " + path);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    quality::QualityOptions o;
    o.friction = 0.7;
    o.cone_edges = 6;
    o.model = *quality::ParseContactModel(model);
    o.torsional_friction = 0.004;
    quality::WrenchFrame f;
    f.center = Eigen::Vector3d(0.001, 0.0, -0.002);
    f.torque_scale = 0.04;
    ExpectMatches(json::parse(r.out), quality::EvaluateGraspQuality(contacts, o, f));
    std::remove(path.c_str());
  }
}

// Defaults (contract §5): friction 0.5, 8 edges, point with friction, center 0, rho = max |p - c|.
TEST(QualityCommand, StdinWithDefaults) {
  const auto contacts = Equator({0, 100, 240}, 0.03);
  const RunResult r = RunTrigrasp("quality -", json{{"contacts", ContactsJson(contacts)}}.dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  quality::WrenchFrame f;
  f.torque_scale = quality::DefaultTorqueScale(contacts, f.center);
  EXPECT_NEAR(f.torque_scale, 0.03, 1e-15);
  ExpectMatches(json::parse(r.out), quality::EvaluateGraspQuality(contacts, {}, f));
}

// P = O (three contacts 120 degrees apart): J = +inf is written as null, J_normalized = 1.
TEST(QualityCommand, InfiniteJIsNull) {
  const RunResult r = RunTrigrasp(
      "quality -", json{{"contacts", ContactsJson(Equator({0, 120, 240}, 0.03))}}.dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_TRUE(out.at("J").is_null());
  EXPECT_EQ(out.at("J_normalized").get<double>(), 1.0);
  EXPECT_TRUE(out.at("force_closure").get<bool>());
}

TEST(QualityCommand, OutFileIsWrittenAndStdoutStaysEmpty) {
  const std::string out_path = TempPath("result.json");
  const RunResult r =
      RunTrigrasp("quality - --out " + out_path,
                  json{{"contacts", ContactsJson(Equator({0, 100, 240}, 0.03))}}.dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const json out = json::parse(ReadAll(out_path));
  EXPECT_TRUE(out.at("force_closure").get<bool>());
  std::remove(out_path.c_str());
}

TEST(QualityCommand, HelpHasAnExample) {
  const RunResult r = RunTrigrasp("quality --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Example"), std::string::npos);
  EXPECT_NE(r.out.find("contact_model"), std::string::npos);
}

// Bad input: exit 2, exactly one line on stderr naming the problem (and the source), no stdout.
TEST(QualityCommand, BadInputExitsTwoWithOneLine) {
  const std::string good_contacts = ContactsJson(Equator({0, 100, 240}, 0.03)).dump();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"contacts\": [", "malformed JSON"},
      {"", "malformed JSON"},
      {"[1, 2]", "expected a JSON object"},
      {"{}", "contacts: missing"},
      {"{\"contacts\": 3}", "contacts: expected an array"},
      {"{\"contacts\": [{\"point\": [0,0,1]}, {\"point\": [0,0,-1], \"normal\": [0,0,1]}]}",
       "contacts[0].normal: missing"},
      {"{\"contacts\": [{\"point\": [0,0], \"normal\": [0,0,1]}, {\"point\": [0,0,-1], "
       "\"normal\": [0,0,1]}]}",
       "contacts[0].point: expected an array of 3 numbers"},
      {"{\"contacts\": [{\"point\": [0,0,\"x\"], \"normal\": [0,0,1]}]}",
       "contacts[0].point: expected an array of 3 numbers"},
      {"{\"contacts\": " + good_contacts + ", \"friction\": \"high\"}",
       "friction: expected a number"},
      {"{\"contacts\": " + good_contacts + ", \"cone_edges\": 4.5}",
       "cone_edges: expected an integer"},
      {"{\"contacts\": " + good_contacts + ", \"contact_model\": \"sticky\"}",
       "contact_model: unknown \"sticky\""},
      {"{\"contacts\": " + good_contacts + ", \"contact_model\": 1}",
       "contact_model: expected a string"},
      {"{\"contacts\": " + good_contacts + ", \"frictoin\": 0.5}", "unknown field \"frictoin\""},
      {"{\"contacts\": " + good_contacts + ", \"friction\": -1}", "friction:"},
      {"{\"contacts\": " + good_contacts + ", \"cone_edges\": 2}", "cone_edges:"},
      {"{\"contacts\": " + good_contacts + ", \"torque_scale\": 0}", "torque_scale:"},
      {"{\"contacts\": " + good_contacts + ", \"center\": [0, 0]}", "center: expected an array"},
      {"{\"contacts\": [{\"point\": [0.03,0,0], \"normal\": [-0.5,0,0]}, {\"point\": [-0.03,0,0], "
       "\"normal\": [1,0,0]}]}",
       "contacts[0].normal: length 0.5 is not 1"},
      {"{\"contacts\": [{\"point\": [0.03,0,0], \"normal\": [-1,0,0]}]}", "contacts: 1 given"},
      {"{\"contacts\": " + good_contacts + ", \"friction\": 1e999}", "malformed JSON"},
  };
  for (const auto& [input, expected] : cases) {
    const RunResult r = RunTrigrasp("quality -", input);
    EXPECT_EQ(r.exit_code, 2) << input;
    EXPECT_TRUE(r.out.empty()) << input << " -> " << r.out;
    EXPECT_NE(r.err.find(expected), std::string::npos) << input << " -> " << r.err;
    EXPECT_NE(r.err.find("<stdin>"), std::string::npos) << r.err;
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  }
  // A missing file names the file.
  const RunResult missing = RunTrigrasp("quality /nonexistent/grasp.json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(missing.out.empty());
  EXPECT_NE(missing.err.find("/nonexistent/grasp.json"), std::string::npos);
  EXPECT_EQ(missing.err.find('\n'), missing.err.size() - 1);
}

}  // namespace
}  // namespace trigrasp
