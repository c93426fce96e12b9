#pragma once
/// \file
/// `tipforge merge`: the summary.json files of the shards of one batch (`tipforge plan --shard
/// I/N`, docs/scale-out.md) merged into one summary, as one unsharded run writes it.

#include "tipforge/plan/plan_file.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace tipforge {

/// The merged batch.
struct MergedPlans {
  std::vector<PlanSummaryRow> rows;  ///< every shard's rows in batch order; `plan` relative to the merged summary
  std::size_t objects = 0;           ///< objects in the batch
  std::size_t shards = 0;            ///< shards merged (N)
  std::filesystem::path summary;     ///< the summary.json written
};

/// Reads SHARD/summary.json of every folder in `shard_dirs`, checks that they are the N shards of
/// one batch — each with a shard block, the same N and object count, every index 0 … N − 1
/// exactly once, every object of the batch in exactly one of them — and writes
/// `out_dir`/summary.json (no shard block) with the rows in batch order, each row's plan.json path
/// made relative to `out_dir`. The plan.json files stay where the shards wrote them.
/// \throws InvalidInput naming the folder or file when one is not a shard summary, shards
///         disagree, a shard is missing or given twice, or an object is missing or planned twice
/// \throws IoError when a file cannot be read or written
[[nodiscard]] MergedPlans merge_plan_shards(const std::vector<std::filesystem::path>& shard_dirs,
                                            const std::filesystem::path& out_dir);

/// One line per row: object, pair, feasible, cost, stability, and the flat baseline's; then, when
/// stabilities are present, "designed holds more than flat on X of Y objects" (as plan prints it).
[[nodiscard]] std::string format_plan_summary_rows(const std::vector<PlanSummaryRow>& rows);

/// 0 when every row's designed pair is feasible, else 4 (as `tipforge plan`).
[[nodiscard]] int merged_exit_code(const std::vector<PlanSummaryRow>& rows);

}  // namespace tipforge
