#pragma once
/// @file
/// How every contract document is written: numbers without NaN, one serialisation, and files
/// replaced atomically.

#include <nlohmann/json.hpp>
#include <string>

namespace trigrasp::json {

/// JSON for a double: finite values as numbers, +/-inf and NaN as null (the contract has no NaN).
nlohmann::json JsonNumber(double value);

/// Serialises JSON the same way everywhere (2-space indent), so equal results give equal bytes.
std::string Dump(const nlohmann::json& j);

/// @brief Writes `text` plus a newline to `path` atomically: a temporary file in the same folder
/// (`path`.tmp.<pid>), flushed and fsync'ed, then renamed over the target. A failed write leaves
/// neither a partial target nor the temporary, and an existing target untouched.
/// @throws std::invalid_argument naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace trigrasp::json
