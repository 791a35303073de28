// Command-line parsing for prismcad-train.
#include "app/train/args.h"

#include <cstdlib>

namespace prismcad::train {

void Args::option(const std::string& name, const std::string& def, const std::string& help) {
  order_.push_back(name);
  opts_[name] = Opt{def, help, false, false};
}

void Args::flag(const std::string& name, const std::string& help) {
  order_.push_back(name);
  opts_[name] = Opt{"0", help, true, false};
}

Status Args::parse(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0) return Error(ErrorKind::InvalidValue, "unexpected argument '" + a + "'");
    std::string name = a.substr(2), value;
    bool has_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    auto it = opts_.find(name);
    if (it == opts_.end()) return Error(ErrorKind::InvalidValue, "unknown option '--" + name + "' (see --help)");
    Opt& o = it->second;
    if (o.is_flag) {
      if (has_value) return Error(ErrorKind::InvalidValue, "option '--" + name + "' takes no value");
      o.value = "1";
    } else {
      if (!has_value) {
        if (i + 1 >= argc) return Error(ErrorKind::InvalidValue, "option '--" + name + "' needs a value");
        value = argv[++i];
      }
      o.value = value;
    }
    o.given = true;
  }
  return {};
}

std::string Args::str(const std::string& name) const { return opts_.at(name).value; }

Expected<long long> Args::integer(const std::string& name) const {
  const std::string& v = opts_.at(name).value;
  char* end = nullptr;
  long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end) return Error(ErrorKind::InvalidValue, "--" + name + ": '" + v + "' is not an integer");
  return x;
}

Expected<double> Args::number(const std::string& name) const {
  const std::string& v = opts_.at(name).value;
  char* end = nullptr;
  double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end) return Error(ErrorKind::InvalidValue, "--" + name + ": '" + v + "' is not a number");
  return x;
}

bool Args::on(const std::string& name) const { return opts_.at(name).value == "1"; }
bool Args::given(const std::string& name) const { return opts_.at(name).given; }

std::string Args::help() const {
  std::string s;
  for (const std::string& n : order_) {
    const Opt& o = opts_.at(n);
    std::string head = "  --" + n + (o.is_flag ? "" : " VALUE");
    if (head.size() < 26) head.resize(26, ' ');
    s += head + " " + o.help;
    if (!o.is_flag && !o.value.empty()) s += " (default: " + o.value + ")";
    s += "\n";
  }
  return s;
}

}  // namespace prismcad::train
