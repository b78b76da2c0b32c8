#pragma once
// Names shared by the generated MJCF model and the replay that reads it back.

namespace trigrasp::physics::internal {

/// The free body of the object in the validation model.
inline constexpr char kObjectBody[] = "object";

}  // namespace trigrasp::physics::internal
