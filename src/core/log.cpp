#include "tipforge/core/log.hpp"

#include <atomic>
#include <iostream>
#include <mutex>

namespace tipforge {
namespace {

std::atomic<int> current_level{static_cast<int>(LogLevel::info)};
std::mutex sink_mutex;

void default_sink(LogLevel level, const std::string& message) {
  static const char* const prefixes[] = {"debug: ", "", "warning: ", "error: "};
  std::cerr << "tipforge: " << prefixes[static_cast<int>(level)] << message << '\n';
}

LogSink& sink() {
  static LogSink instance = default_sink;
  return instance;
}

void emit(LogLevel level, const std::string& message) {
  if (static_cast<int>(level) < current_level.load()) return;
  const std::lock_guard<std::mutex> lock(sink_mutex);
  sink()(level, message);
}

}  // namespace

void set_log_level(LogLevel level) {
  current_level.store(static_cast<int>(level));
}

void set_log_sink(LogSink new_sink) {
  const std::lock_guard<std::mutex> lock(sink_mutex);
  sink() = new_sink ? std::move(new_sink) : LogSink(default_sink);
}

void log_debug(const std::string& message) {
  emit(LogLevel::debug, message);
}
void log_info(const std::string& message) {
  emit(LogLevel::info, message);
}
void log_warning(const std::string& message) {
  emit(LogLevel::warning, message);
}
void log_error(const std::string& message) {
  emit(LogLevel::error, message);
}

}  // namespace tipforge
