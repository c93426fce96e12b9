#include "tipforge/lp/glpk_environment.hpp"

#include <glpk.h>

namespace tipforge {
namespace {

struct ReleaseAtExit {
  ReleaseAtExit() = default;
  ReleaseAtExit(const ReleaseAtExit&) = delete;
  ReleaseAtExit& operator=(const ReleaseAtExit&) = delete;
  ~ReleaseAtExit() { glp_free_env(); }
};

}  // namespace

void release_glpk_at_thread_exit() {
  thread_local const ReleaseAtExit release;
}

}  // namespace tipforge
