// merge_plan_shards: N shard summaries of one batch into one (docs/scale-out.md).

#include "tipforge/plan/merge.hpp"

#include "tipforge/core/errors.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

namespace tipforge {
namespace {
namespace fs = std::filesystem;

struct Shard {
  fs::path dir;
  PlanSummary summary;
};

Shard read_shard(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  if (!fs::is_regular_file(file)) {
    throw InvalidInput(dir.string() + ": no summary.json (expected the --out folder of `tipforge plan --shard I/N`)");
  }
  Shard shard{dir, read_plan_summary(file)};
  if (!shard.summary.shard) {
    throw InvalidInput(file.string() +
                       ": has no shard block (expected a summary written by `tipforge plan --shard I/N`)");
  }
  for (std::size_t r = 0; r < shard.summary.rows.size(); ++r) {
    if (!shard.summary.rows[r].object_index) {
      throw InvalidInput(file.string() + ": results[" + std::to_string(r) + "]: object_index is missing");
    }
  }
  return shard;
}

/// Same N and object count everywhere, every index once.
void check_shards_agree(const std::vector<Shard>& shards) {
  const PlanShard& first = *shards.front().summary.shard;
  std::map<std::size_t, fs::path> seen;
  for (const Shard& s : shards) {
    const PlanShard& p = *s.summary.shard;
    if (p.count != first.count || p.objects != first.objects) {
      throw InvalidInput(s.dir.string() + ": shard " + std::to_string(p.index) + "/" + std::to_string(p.count) +
                         " of " + std::to_string(p.objects) + " objects, but " + shards.front().dir.string() +
                         " is of " + std::to_string(first.count) + " shards of " + std::to_string(first.objects) +
                         " objects (expected the shards of one batch)");
    }
    if (const auto other = seen.find(p.index); other != seen.end()) {
      throw InvalidInput(s.dir.string() + ": shard " + std::to_string(p.index) + " is given twice (also " +
                         other->second.string() + ")");
    }
    seen.emplace(p.index, s.dir);
  }
  std::string missing;
  for (std::size_t i = 0; i < first.count; ++i) {
    if (seen.count(i) == 0) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  }
  if (!missing.empty()) {
    throw InvalidInput("merge: shard(s) " + missing + " of " + std::to_string(first.count) +
                       " are missing (give every shard's --out folder)");
  }
}

/// Every object of the batch exactly once, in the shard its index belongs to.
void check_objects_covered(const std::vector<Shard>& shards, std::size_t objects) {
  std::vector<std::optional<fs::path>> owner(objects);
  for (const Shard& s : shards) {
    const PlanShard& p = *s.summary.shard;
    std::set<std::size_t> mine;
    for (const PlanSummaryRow& row : s.summary.rows) mine.insert(*row.object_index);
    for (const std::size_t k : mine) {
      if (k >= objects || k % p.count != p.index) {
        throw InvalidInput(s.dir.string() + ": object " + std::to_string(k) + " does not belong to shard " +
                           std::to_string(p.index) + "/" + std::to_string(p.count) + " of " + std::to_string(objects) +
                           " objects");
      }
      owner[k] = s.dir;
    }
  }
  for (std::size_t k = 0; k < objects; ++k) {
    if (!owner[k]) {
      throw InvalidInput("merge: object " + std::to_string(k) + " of the batch has no result in shard " +
                         std::to_string(k % shards.front().summary.shard->count) +
                         " (did that shard stop early? rerun it)");
    }
  }
}

}  // namespace

MergedPlans merge_plan_shards(const std::vector<fs::path>& shard_dirs, const fs::path& out_dir) {
  if (shard_dirs.empty()) throw InvalidInput("merge: no shard folder given");
  std::vector<Shard> shards;
  for (const fs::path& dir : shard_dirs) shards.push_back(read_shard(dir));
  check_shards_agree(shards);
  MergedPlans merged;
  merged.objects = shards.front().summary.shard->objects;
  merged.shards = shards.front().summary.shard->count;
  check_objects_covered(shards, merged.objects);
  const fs::path out = fs::absolute(out_dir).lexically_normal();
  for (const Shard& s : shards) {
    for (PlanSummaryRow row : s.summary.rows) {
      row.plan = (fs::absolute(s.dir) / row.plan).lexically_normal().lexically_relative(out).string();
      merged.rows.push_back(std::move(row));
    }
  }
  std::stable_sort(merged.rows.begin(), merged.rows.end(),
                   [](const PlanSummaryRow& a, const PlanSummaryRow& b) { return *a.object_index < *b.object_index; });
  merged.summary = out_dir / "summary.json";
  write_plan_summary_json(merged.summary, merged.rows);
  return merged;
}

std::string format_plan_summary_rows(const std::vector<PlanSummaryRow>& rows) {
  std::string out;
  char line[512];
  const auto cost = [](const std::optional<double>& v) {
    char buf[32];
    if (v) {
      std::snprintf(buf, sizeof buf, "%9.3f", *v);
    } else {
      std::snprintf(buf, sizeof buf, "%9s", "-");
    }
    return std::string(buf);
  };
  std::snprintf(line, sizeof line, "%-22s %-9s %-8s %9s %9s | %-8s %9s %9s\n", "object", "pair", "feasible", "cost mm2",
                "stab N", "flat", "cost mm2", "stab N");
  out += line;
  std::map<std::size_t, std::pair<double, double>> best;  // object → (best designed min_n, flat min_n)
  for (const PlanSummaryRow& r : rows) {
    std::snprintf(line, sizeof line, "%-22s %-9s %-8s %s %s | %-8s %s %s\n", r.object.substr(0, 22).c_str(),
                  r.pair.c_str(), r.feasible ? "yes" : "NO", cost(r.cost_mm2).c_str(), cost(r.stability_n).c_str(),
                  r.flat_feasible ? "yes" : "NO", cost(r.flat_cost_mm2).c_str(), cost(r.flat_stability_n).c_str());
    out += line;
    if (r.stability_n && r.flat_stability_n && r.object_index) {
      auto [it, fresh] = best.emplace(*r.object_index, std::make_pair(*r.stability_n, *r.flat_stability_n));
      if (!fresh) it->second.first = std::max(it->second.first, *r.stability_n);
    }
  }
  if (!best.empty()) {
    const auto more =
        std::count_if(best.begin(), best.end(), [](const auto& b) { return b.second.first > b.second.second; });
    out += "designed holds more than flat on " + std::to_string(more) + " of " + std::to_string(best.size()) +
           " objects\n";
  }
  return out;
}

int merged_exit_code(const std::vector<PlanSummaryRow>& rows) {
  return std::all_of(rows.begin(), rows.end(), [](const PlanSummaryRow& r) { return r.feasible; }) ? 0 : 4;
}

}  // namespace tipforge
