#pragma once
/// \file
/// GLPK's per-thread environment (docs/architecture.md, "Threads"): GLPK keeps one environment per
/// thread, which only that thread can free. Modules that solve LPs with GLPK (cluster, stability)
/// call release_glpk_at_thread_exit() before they create a problem, so the workers of
/// parallel_for free theirs when they end and the main thread at program exit.

namespace tipforge {

/// Arranges for glp_free_env() to run when the calling thread exits; calling it again on the same
/// thread does nothing more. Call it on the thread that will create GLPK problems.
void release_glpk_at_thread_exit();

}  // namespace tipforge
