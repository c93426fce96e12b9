#include "tipforge/stage_files/provenance.hpp"

#include "tipforge/core/errors.hpp"

namespace tipforge {
namespace {

const char* const rerun = "the folder mixes files of two runs; rerun the stages from the first that differs";

}  // namespace

const InputRecord* find_input(const std::vector<InputRecord>& inputs, const std::string& role) {
  for (const InputRecord& input : inputs) {
    if (input.role == role) return &input;
  }
  return nullptr;
}

void check_input_hash(const std::string& stage_file, const std::vector<InputRecord>& inputs, const std::string& role,
                      const std::filesystem::path& file) {
  const InputRecord* input = find_input(inputs, role);
  if (input == nullptr) {
    throw InvalidInput(stage_file + ": inputs: no \"" + role + "\" input recorded (expected the hash of " +
                       file.string() + "; written by an older tipforge? rerun the stage)");
  }
  const std::string actual = file_content_hash(file);
  if (actual != input->hash) {
    throw InvalidInput(stage_file + ": was made from a " + role + " file with hash " + input->hash + ", but " +
                       file.string() + " has hash " + actual + ": " + rerun);
  }
}

void check_same_job(const std::string& file_a, const std::string& job_hash_a, const std::string& file_b,
                    const std::string& job_hash_b) {
  if (job_hash_a != job_hash_b) {
    throw InvalidInput(file_a + " (job hash " + (job_hash_a.empty() ? "none" : job_hash_a) + ") and " + file_b +
                       " (job hash " + (job_hash_b.empty() ? "none" : job_hash_b) +
                       ") come from different jobs: " + rerun);
  }
}

void check_file_hash(const std::filesystem::path& file, const std::string& recorded, const std::string& where) {
  const std::string actual = file_content_hash(file);
  if (actual != recorded) {
    throw InvalidInput(file.string() + ": content hash " + actual + " differs from " + where + " (" + recorded +
                       "): " + rerun);
  }
}

}  // namespace tipforge
