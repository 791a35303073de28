#pragma once
// A small command-line parser for prismcad-train (the training tool must build where CLI11 is absent):
// "--name value", "--name=value" and boolean "--flag"; every option declared with a default and help.

#include <map>
#include <string>
#include <vector>

#include "core/common/expected.h"

namespace prismcad::train {

class Args {
 public:
  /// Declares an option taking a value.
  void option(const std::string& name, const std::string& default_value, const std::string& help);
  /// Declares a boolean flag (false unless given).
  void flag(const std::string& name, const std::string& help);
  /// Parses argv[first..argc). Errors name the offending argument.
  Status parse(int argc, char** argv, int first);

  std::string str(const std::string& name) const;
  Expected<long long> integer(const std::string& name) const;
  Expected<double> number(const std::string& name) const;
  bool on(const std::string& name) const;
  bool given(const std::string& name) const;
  /// "  --name VALUE   help (default: x)" lines.
  std::string help() const;

 private:
  struct Opt {
    std::string value, help;
    bool is_flag = false, given = false;
  };
  std::vector<std::string> order_;
  std::map<std::string, Opt> opts_;
};

}  // namespace prismcad::train
