// Minimal option parsing for the tools: "--name value", "--name=value", flags, positionals.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hqp_cli/parse.hpp"

namespace hqp::tools {

class CliArgs {
 public:
  explicit CliArgs(std::vector<std::string> args) : args_(std::move(args)) {}

  // Removes and returns the value of --name (or alias); nullopt when absent.
  std::optional<std::string> value(const std::string& name, const std::string& alias = "") {
    for (size_t i = 0; i < args_.size(); ++i) {
      const std::string& a = args_[i];
      for (const std::string& n : {name, alias}) {
        if (n.empty()) continue;
        if (a == n) {
          if (i + 1 >= args_.size()) throw std::invalid_argument(n + " needs a value");
          std::string v = args_[i + 1];
          args_.erase(args_.begin() + static_cast<long>(i), args_.begin() + static_cast<long>(i) + 2);
          return v;
        }
        if (a.rfind(n + "=", 0) == 0) {
          std::string v = a.substr(n.size() + 1);
          args_.erase(args_.begin() + static_cast<long>(i));
          return v;
        }
      }
    }
    return std::nullopt;
  }
  double number(const std::string& name, double fallback, const std::string& alias = "") {
    auto v = value(name, alias);
    if (!v) return fallback;
    return hqp::cli::number_arg(name, *v);
  }
  int integer(const std::string& name, int fallback, const std::string& alias = "") {
    auto v = value(name, alias);
    if (!v) return fallback;
    return hqp::cli::integer_arg(name, *v);
  }
  // Removes --name (or alias) and says whether it was there.
  bool flag(const std::string& name, const std::string& alias = "") {
    for (size_t i = 0; i < args_.size(); ++i) {
      if (args_[i] == name || (!alias.empty() && args_[i] == alias)) {
        args_.erase(args_.begin() + static_cast<long>(i));
        return true;
      }
    }
    return false;
  }
  // What is left once every option was taken; throws on a leftover "--option".
  std::vector<std::string> positionals() const {
    for (const std::string& a : args_) {
      if (a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9')) {
        throw std::invalid_argument("unknown option " + a);
      }
    }
    return args_;
  }

 private:
  std::vector<std::string> args_;
};

}  // namespace hqp::tools
