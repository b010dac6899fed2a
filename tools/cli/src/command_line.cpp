// The one file that compiles CLI11 (command_line.hpp says why).
#include "airtube/cli/command_line.hpp"

#include "airtube/firmware/version.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <type_traits>

namespace airtube::cli {
namespace {

/// CLI11's Range, PositiveNumber and NonNegativeNumber let NaN through (every comparison with
/// it is false) and PositiveNumber lets infinity through: every real-valued option of every
/// program must be finite, so each gets this check first. (No help text: it holds for all.)
CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str()) return std::string{};  // not a number: CLI11's own message
        return std::isfinite(v) ? std::string{} : "Value " + text + " is not a finite number";
      },
      "");
}

template <typename T>
struct IsReal : std::is_floating_point<T> {};
template <typename T>
struct IsReal<std::optional<T>> : std::is_floating_point<T> {};
template <typename T>
struct IsReal<std::vector<T>> : std::is_floating_point<T> {};

}  // namespace

Option* Option::check(const Check& check) {
  switch (check.kind) {
    case Check::Kind::kIntRange:
      option_->check(
          CLI::Range(static_cast<long long>(check.low), static_cast<long long>(check.high)));
      break;
    case Check::Kind::kRealRange:
      option_->check(CLI::Range(check.low, check.high));
      break;
    case Check::Kind::kPositive:
      option_->check(CLI::PositiveNumber);
      break;
    case Check::Kind::kNonNegative:
      option_->check(CLI::NonNegativeNumber);
      break;
    case Check::Kind::kExistingFile:
      option_->check(CLI::ExistingFile);
      break;
    case Check::Kind::kMember:
      option_->check(CLI::IsMember(check.members));
      break;
  }
  return this;
}

Option* Option::required() {
  option_->required();
  return this;
}

Option* Option::capture_default_str() {
  option_->capture_default_str();
  return this;
}

Option* Option::expected(int count) {
  option_->expected(count);
  return this;
}

Option* Option::expected(int low, int high) {
  option_->expected(low, high);
  return this;
}

Option* Option::delimiter(char separator) {
  option_->delimiter(separator);
  return this;
}

CommandLine::CommandLine(const std::string& description)
    : app_(std::make_unique<CLI::App>(description)) {
  // "airtube-x: what it does." -> "airtube-x 0.2.0".
  const std::string name = description.substr(0, description.find(':'));
  app_->set_version_flag("--version", name + " " + version(),
                         "print the program's version and exit");
}

const char* version() {
  return firmware::kVersion;
}

CommandLine::~CommandLine() = default;

Option* CommandLine::keep(CLI::Option* option) {
  options_.push_back(std::unique_ptr<Option>(new Option(option)));
  return options_.back().get();
}

template <typename T>
Option* CommandLine::add_option(const std::string& names, T& value, const std::string& help) {
  CLI::Option* option = app_->add_option(names, value, help);
  if constexpr (IsReal<T>::value) option->check(finiteNumber());
  return keep(option);
}

Option* CommandLine::add_flag(const std::string& names, bool& value, const std::string& help) {
  return keep(app_->add_flag(names, value, help));
}

Option* CommandLine::add_options_file(const std::string& names, const std::string& help) {
  app_->allow_config_extras(false);
  CLI::Option* option = app_->set_config(names, "", help);
  option->check(CLI::ExistingFile);
  return keep(option);
}

bool CommandLine::given(const std::string& name) const {
  return app_->count(name) > 0;
}

std::optional<int> CommandLine::parse(int argc, char** argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::ConfigError& e) {
    // CLI11 names the key but not the file: say which, and what a stray key usually is.
    const CLI::Option* file = app_->get_config_ptr();
    std::cerr << (file != nullptr && file->count() > 0 ? file->as<std::string>() : "options file")
              << ": " << e.what() << " (not an option of this program: a typo?)\n";
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    return app_->exit(e);  // --help: the help text and 0; else the message and CLI11's code
  }
  return std::nullopt;
}

#define AIRTUBE_CLI_INSTANTIATE(T) \
  template Option* CommandLine::add_option<T>(const std::string&, T&, const std::string&);
AIRTUBE_CLI_INSTANTIATE(int)
AIRTUBE_CLI_INSTANTIATE(unsigned)
AIRTUBE_CLI_INSTANTIATE(long)
AIRTUBE_CLI_INSTANTIATE(unsigned long)
AIRTUBE_CLI_INSTANTIATE(long long)
AIRTUBE_CLI_INSTANTIATE(unsigned long long)
AIRTUBE_CLI_INSTANTIATE(double)
AIRTUBE_CLI_INSTANTIATE(std::string)
AIRTUBE_CLI_INSTANTIATE(std::optional<double>)
AIRTUBE_CLI_INSTANTIATE(std::vector<double>)
AIRTUBE_CLI_INSTANTIATE(std::vector<std::string>)
#undef AIRTUBE_CLI_INSTANTIATE

}  // namespace airtube::cli
