#pragma once
// MuJoCo reports problems through two process-wide hooks, mju_user_warning and mju_user_error
// (globals of libmujoco). Without them it prints to stdout and, on errors, calls exit(). A
// library may not print, so every MuJoCo call of this library runs inside a MujocoMessageScope.

#include <string>
#include <vector>

namespace trigrasp::physics::internal {

/// @brief RAII scope that routes MuJoCo messages of the calling thread into this object.
///
/// The first live scope in the process installs this library's hooks (remembering the previous
/// ones); the last one to end restores them. Install/restore and the reference count are guarded
/// by one mutex: the only mutable global state of this library, forced by MuJoCo's global hooks.
/// The hooks dispatch to the scope of the calling thread (thread_local pointer), so replays on
/// different threads do not serialise. A warning from a thread without a scope is dropped.
/// Errors: the hook throws std::runtime_error("MuJoCo error: ..."), which unwinds through
/// libmujoco's C frames (it is built with unwind tables on x86-64; without them the process would
/// terminate, as MuJoCo itself would call exit()). Scopes nest on one thread.
/// Code that installs its own hooks while a scope is live in another thread breaks this scheme;
/// this project has no such code.
class MujocoMessageScope {
 public:
  MujocoMessageScope();
  ~MujocoMessageScope();
  MujocoMessageScope(const MujocoMessageScope&) = delete;
  MujocoMessageScope& operator=(const MujocoMessageScope&) = delete;

  /// Warnings received on this thread since the scope began (and not yet taken).
  const std::vector<std::string>& warnings() const { return warnings_; }
  /// Returns and clears the warnings.
  std::vector<std::string> TakeWarnings();

  /// Called by the hook (public for the C callback only).
  void AddWarning(const char* message);

 private:
  std::vector<std::string> warnings_;
  MujocoMessageScope* previous_ = nullptr;  // enclosing scope on this thread
};

}  // namespace trigrasp::physics::internal
