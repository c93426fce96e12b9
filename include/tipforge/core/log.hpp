#pragma once
/// \file
/// Minimal logging to stderr (docs/architecture.md, "Logs": logs to stderr, data to files). Tests may install a
/// sink to capture messages.

#include <functional>
#include <string>

namespace tipforge {

/// Severity of a log message.
enum class LogLevel { debug = 0, info = 1, warning = 2, error = 3 };

/// Receives every message at or above the current level.
using LogSink = std::function<void(LogLevel, const std::string&)>;

/// Messages below `level` are dropped (default: info).
void set_log_level(LogLevel level);
/// Replaces the sink (default: "tipforge: warning: …" lines on stderr); an empty sink restores
/// the default. Not thread-safe with concurrent logging.
void set_log_sink(LogSink sink);

void log_debug(const std::string& message);    ///< debug message
void log_info(const std::string& message);     ///< progress message
void log_warning(const std::string& message);  ///< something the user should look at
void log_error(const std::string& message);    ///< an error about to be reported

}  // namespace tipforge
