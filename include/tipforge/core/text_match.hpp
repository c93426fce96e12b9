#pragma once
/// \file
/// "Did you mean" for unknown words in input: the job's YAML keys, enum values, names of mounts
/// and finger types.

#include <cstddef>
#include <string>
#include <vector>

namespace tipforge {

/// Edit distance with adjacent transpositions (optimal string alignment distance).
[[nodiscard]] std::size_t edit_distance(const std::string& a, const std::string& b);

/// "; did you mean 'width'?" when the closest of `candidates` to `word` is at most
/// max(2, (|word| + 2) / 3) edits away (the first of equally close ones), else "".
[[nodiscard]] std::string suggestion(const std::string& word, const std::vector<std::string>& candidates);

/// "a, b, c".
[[nodiscard]] std::string join_words(const std::vector<std::string>& words);

}  // namespace tipforge
