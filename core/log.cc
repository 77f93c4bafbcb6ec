#include "core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace futureloc {
namespace {
std::atomic<LogLevel> g_level{LogLevel::kInfo};
std::mutex g_mutex;
}  // namespace

void SetLogLevel(LogLevel level) { g_level = level; }
LogLevel GetLogLevel() { return g_level; }

void LogLine(LogLevel level, std::string_view message) {
  if (level < g_level) return;
  const char* prefix = "";
  switch (level) {
    case LogLevel::kDebug:
      prefix = "debug: ";
      break;
    case LogLevel::kWarning:
      prefix = "warning: ";
      break;
    case LogLevel::kError:
      prefix = "error: ";
      break;
    default:
      break;
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "futureloc: %s%.*s\n", prefix, static_cast<int>(message.size()), message.data());
}

}  // namespace futureloc
