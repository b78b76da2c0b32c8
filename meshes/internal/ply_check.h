#pragma once
// Private: checks of a PLY file's header and body before assimp reads it.

#include <string>

namespace trigrasp::meshes::internal {

/// @brief Checks the header of the PLY file `data` line by line and walks its body with the
/// header's layout (without interpreting values), rejecting what assimp 5.2 mishandles.
/// @throws std::invalid_argument("mesh '<path>': ...") naming the header line or element row.
void CheckPly(const std::string& data, const std::string& path);

}  // namespace trigrasp::meshes::internal
