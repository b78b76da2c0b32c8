// libFuzzer target: the `quality` command's JSON (contract §5) — json::ParseQualityRequestText,
// then json::EvaluateQualityRequest on whatever parses.
//
// Contract checked (json/quality_json.h, quality/grasp_quality.h): malformed or ill-typed input
// and out-of-range values throw std::invalid_argument, nothing else throws; the output has
// exactly the contract's seven fields, no NaN or infinity (J = +inf is null), J_normalized in
// [-1, 1], s, d, epsilon, volume >= 0, and force_closure <=> s > d <=> J > 0.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "json/output.h"
#include "json/quality_json.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  trigrasp::json::QualityRequest request;
  try {
    request = trigrasp::json::ParseQualityRequestText(text);
  } catch (const std::invalid_argument&) {
    return 0;  // exit 2 with a one-line message
  }
  // Bounded cost: the reference measures (epsilon, volume) build a 6-D Qhull hull of every
  // contact wrench, whose cost explodes with the count (cone_edges 410 x 3 contacts runs for
  // minutes; an open finding, tests/fuzz/open/quality_json/). Up to 256 wrenches (16 soft
  // contacts with the default 8 edges) the fuzzer evaluates.
  const long per_contact = request.options.model == trigrasp::quality::ContactModel::kFrictionless
                               ? 1
                           : request.options.model == trigrasp::quality::ContactModel::kSoftFinger
                               ? 2L * request.options.cone_edges
                               : request.options.cone_edges;
  if (static_cast<long>(request.contacts.size()) * per_contact > 256) return 0;
  nlohmann::json out;
  try {
    out = trigrasp::json::EvaluateQualityRequest(request);
  } catch (const std::invalid_argument&) {
    return 0;  // exit 2 with a one-line message
  }
  TRIGRASP_FUZZ_CHECK(out.is_object() && out.size() == 7);
  for (const char* key : {"J_normalized", "epsilon", "volume", "s", "d"}) {
    TRIGRASP_FUZZ_CHECK(out.contains(key) && out[key].is_number());
    TRIGRASP_FUZZ_CHECK(std::isfinite(out[key].get<double>()));
  }
  TRIGRASP_FUZZ_CHECK(out.contains("J") && (out["J"].is_null() || out["J"].is_number()));
  TRIGRASP_FUZZ_CHECK(out.contains("force_closure") && out["force_closure"].is_boolean());
  const bool fc = out["force_closure"].get<bool>();
  const double jn = out["J_normalized"].get<double>();
  const double s = out["s"].get<double>();
  const double d = out["d"].get<double>();
  TRIGRASP_FUZZ_CHECK(jn >= -1 && jn <= 1);
  TRIGRASP_FUZZ_CHECK(s >= 0 && d >= 0);
  TRIGRASP_FUZZ_CHECK(out["epsilon"].get<double>() >= 0 && out["volume"].get<double>() >= 0);
  TRIGRASP_FUZZ_CHECK(fc == (s > d));
  TRIGRASP_FUZZ_CHECK(fc == (jn > 0));
  if (out["J"].is_null()) {
    TRIGRASP_FUZZ_CHECK(fc);  // J = +inf only when d = 0 (P = O), a force-closure grasp
  } else {
    TRIGRASP_FUZZ_CHECK(fc == (out["J"].get<double>() > 0));
  }
  // The CLI prints it; serialisation must succeed for any result.
  TRIGRASP_FUZZ_CHECK(!trigrasp::json::Dump(out).empty());
  return 0;
}
