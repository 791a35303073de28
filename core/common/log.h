#pragma once
// Logging to stderr with a level, set once by the application (--verbose / --quiet). The level lives in
// a Logger the caller owns; free functions take it explicitly, so there is no global state.

#include <iostream>
#include <sstream>
#include <string>

namespace prismcad {

enum class LogLevel : int { Error = 0, Warn = 1, Info = 2, Debug = 3 };

class Logger {
 public:
  explicit Logger(LogLevel level = LogLevel::Info, std::ostream* out = &std::cerr) : level_(level), out_(out) {}
  void set_level(LogLevel l) { level_ = l; }
  LogLevel level() const { return level_; }
  void log(LogLevel l, const std::string& msg) const {
    if (static_cast<int>(l) > static_cast<int>(level_) || !out_) return;
    static const char* names[] = {"error", "warning", "info", "debug"};
    (*out_) << "prismcad: " << names[static_cast<int>(l)] << ": " << msg << "\n";
  }
  void error(const std::string& m) const { log(LogLevel::Error, m); }
  void warn(const std::string& m) const { log(LogLevel::Warn, m); }
  void info(const std::string& m) const { log(LogLevel::Info, m); }
  void debug(const std::string& m) const { log(LogLevel::Debug, m); }

 private:
  LogLevel level_;
  std::ostream* out_;
};

}  // namespace prismcad
