#pragma once
/// @file
/// Where trigrasp's bundled data is found at run time: the hands (`kinematics/hands/`) and the
/// objects (`meshes/data/`), in one data folder laid out like the source tree.

#include <string>

namespace trigrasp::meshes {

/// @brief The data folder: the first of these that holds `kinematics/hands/`:
/// 1. the environment variable TRIGRASP_DATA_DIR (when set, it must be a data folder);
/// 2. `<A>/share/trigrasp` for each ancestor folder A of the binary this code is linked into
///    (the executable or the Python module): `<prefix>/share/trigrasp` of an installed (or moved)
///    trigrasp, and `<build>/share/trigrasp` of a build tree, which links to the source tree;
/// 3. `<install prefix>/share/trigrasp` of the prefix trigrasp was configured with, for programs
///    of other projects linked against an installed trigrasp.
/// @throws std::invalid_argument naming what was tried when none is a data folder.
std::string DataDirectory();

}  // namespace trigrasp::meshes
