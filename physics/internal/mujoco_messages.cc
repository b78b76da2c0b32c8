#include "physics/internal/mujoco_messages.h"

#include <mujoco/mujoco.h>

#include <mutex>
#include <stdexcept>
#include <utility>

namespace trigrasp::physics::internal {
namespace {

// Scope of the current thread (innermost), read by the hooks.
thread_local MujocoMessageScope* tl_scope = nullptr;

// The hooks' installation state. Function-local static: MuJoCo's hooks are process globals, so
// the bookkeeping of who installed them has to be process-wide too.
struct HookState {
  std::mutex mutex;
  int live_scopes = 0;
  void (*previous_warning)(const char*) = nullptr;
  void (*previous_error)(const char*) = nullptr;
};

HookState& State() {
  static HookState state;
  return state;
}

void WarningHook(const char* message) {
  if (tl_scope != nullptr) tl_scope->AddWarning(message);
}

[[noreturn]] void ErrorHook(const char* message) {
  throw std::runtime_error(std::string("MuJoCo error: ") + (message ? message : "(none)"));
}

}  // namespace

MujocoMessageScope::MujocoMessageScope() {
  HookState& state = State();
  {
    std::lock_guard<std::mutex> lock(state.mutex);
    if (state.live_scopes++ == 0) {
      state.previous_warning = mju_user_warning;
      state.previous_error = mju_user_error;
      mju_user_warning = &WarningHook;
      mju_user_error = &ErrorHook;
    }
  }
  previous_ = tl_scope;
  tl_scope = this;
}

MujocoMessageScope::~MujocoMessageScope() {
  tl_scope = previous_;
  HookState& state = State();
  std::lock_guard<std::mutex> lock(state.mutex);
  if (--state.live_scopes == 0) {
    mju_user_warning = state.previous_warning;
    mju_user_error = state.previous_error;
  }
}

std::vector<std::string> MujocoMessageScope::TakeWarnings() {
  std::vector<std::string> out;
  out.swap(warnings_);
  return out;
}

void MujocoMessageScope::AddWarning(const char* message) {
  warnings_.emplace_back(message ? message : "");
}

}  // namespace trigrasp::physics::internal
