#include "json/hand_record.h"

#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

namespace trigrasp::json {
namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("hand: cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool IsBundled(const std::string& name) {
  const std::vector<std::string> bundled = kinematics::BundledHandNames();
  return std::find(bundled.begin(), bundled.end(), name) != bundled.end();
}

}  // namespace

std::string HandFilesSha256(const std::string& description_path, const std::string& urdf_path) {
  const std::string data = ReadBytes(description_path) + '\0' + ReadBytes(urdf_path);
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int size = 0;
  if (EVP_Digest(data.data(), data.size(), md.data(), &size, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("hand: SHA-256 of the hand files failed (OpenSSL)");
  }
  static const char* kHex = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) {
    hex += kHex[md[i] >> 4];
    hex += kHex[md[i] & 15];
  }
  return hex;
}

std::string PlanHandName(const std::string& given, const kinematics::HandModel& hand) {
  if (IsBundled(given)) return given;
  if (!hand.description_path().empty()) return hand.description_path();
  return given.empty() ? hand.name() : given;
}

nlohmann::json HandFilesJson(const kinematics::HandModel& hand) {
  if (hand.description_path().empty()) return nullptr;
  return {{"description", hand.description_path()},
          {"urdf", hand.urdf_path()},
          {"sha256", HandFilesSha256(hand.description_path(), hand.urdf_path())}};
}

kinematics::HandModel LoadPlanHand(const nlohmann::json& plan, const std::string& base_dir) {
  namespace fs = std::filesystem;
  const auto h = plan.is_object() ? plan.find("hand") : plan.end();
  if (!plan.is_object() || h == plan.end()) throw std::invalid_argument("hand: missing");
  if (!h->is_string() || h->get<std::string>().empty()) {
    throw std::invalid_argument("hand: expected a bundled hand's name or a description path");
  }
  std::string name = h->get<std::string>();
  std::error_code ec;
  if (!IsBundled(name) && fs::path(name).is_relative() && !fs::exists(name, ec) &&
      !base_dir.empty() && fs::exists(fs::path(base_dir) / name, ec)) {
    name = (fs::path(base_dir) / name).string();
  }
  kinematics::HandModel hand = kinematics::LoadHand(name);
  const auto files = plan.find("hand_files");
  if (files == plan.end() || files->is_null()) return hand;
  const auto sha = files->is_object() ? files->find("sha256") : files->end();
  if (!files->is_object() || sha == files->end() || !sha->is_string()) {
    throw std::invalid_argument("hand_files: expected {\"description\", \"urdf\", \"sha256\"}");
  }
  if (HandFilesSha256(hand.description_path(), hand.urdf_path()) != sha->get<std::string>()) {
    throw std::invalid_argument(
        "hand: " + hand.description_path() + " or its URDF " + hand.urdf_path() +
        " changed since the plan was made (their SHA-256 differs from hand_files.sha256); plan "
        "again with the hand as it is now");
  }
  return hand;
}

}  // namespace trigrasp::json
