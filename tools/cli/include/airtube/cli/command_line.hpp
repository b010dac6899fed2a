#pragma once
/// @file
/// The command line of every host program (simulator, bridge, flight computer adapter, tools),
/// with CLI11 compiled in one file.
///
/// Debian 12's CLI11 (2.1) is header-only: a file that makes a `CLI::App` compiles the whole
/// parser, its help formatter and its config reader. Measured on the 2-core VM: 9 s of GCC at
/// -O3 and 5 s of clang with the sanitizers, in each of the 14 programs' entry files, for code
/// that runs once per process. This facade keeps CLI11's way of declaring options
/// (`add_option`, `add_flag`, chained `->check(...)`) and its messages, help text and exit
/// codes, while CLI11 itself is compiled only in command_line.cpp. Two things are added: every
/// program has --version, and every real-valued option (double, std::optional<double>,
/// std::vector<double>) must be finite.
/// CLI11's Range, PositiveNumber and NonNegativeNumber let NaN through (and PositiveNumber
/// infinity), which reached the programs as, e.g., `--tube-radius nan`.
///
///     airtube::cli::CommandLine app{"airtube-x: what it does."};
///     app.add_option("--rate-hz", rate_hz, "publish rate")
///         ->capture_default_str()
///         ->check(airtube::cli::Range(1.0, 1000.0));
///     if (const auto exit_code = app.parse(argc, argv)) return *exit_code;

#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace airtube::cli {

/// airtube's version (the VERSION file): what every program's --version prints after its name,
/// and what a report names as the software that flew.
[[nodiscard]] const char* version();

/// A check on an option's value; each maps onto CLI11's validator of the same name.
struct Check {
  enum class Kind { kIntRange, kRealRange, kPositive, kNonNegative, kExistingFile, kMember };
  Kind kind;
  double low = 0;  ///< the ranges' bounds (an integer range keeps CLI11's "INT in [a - b]")
  double high = 0;
  std::vector<std::string> members;  ///< kMember: the accepted values
};

/// The value must lie in [low, high] (both included).
inline Check Range(int low, int high) {
  return {Check::Kind::kIntRange, double(low), double(high), {}};
}
inline Check Range(double low, double high) {
  return {Check::Kind::kRealRange, low, high, {}};
}
/// The value must be one of `members` (exact spelling).
inline Check IsMember(std::initializer_list<std::string> members) {
  return {Check::Kind::kMember, 0, 0, std::vector<std::string>(members)};
}
inline const Check PositiveNumber{Check::Kind::kPositive, 0, 0, {}};        ///< > 0
inline const Check NonNegativeNumber{Check::Kind::kNonNegative, 0, 0, {}};  ///< >= 0
inline const Check ExistingFile{Check::Kind::kExistingFile, 0, 0, {}};      ///< a readable file

/// One declared option. Every method returns the option itself, so that they chain as CLI11's
/// do (`->capture_default_str()->check(...)`).
class Option {
 public:
  Option* check(const Check& check);
  Option* required();
  /// Shows the variable's value at declaration time as the default in --help.
  Option* capture_default_str();
  /// Values per occurrence: exactly `count`, or from `low` to `high`.
  Option* expected(int count);
  Option* expected(int low, int high);
  /// Splits one argument into several values at `separator` (e.g. 0.95,1,1.03,0.97).
  Option* delimiter(char separator);

 private:
  friend class CommandLine;
  explicit Option(CLI::Option* option) : option_(option) {}
  CLI::Option* option_;
};

/// A program's command line: its description, options and flags, then one parse.
class CommandLine {
 public:
  explicit CommandLine(const std::string& description);
  ~CommandLine();
  CommandLine(const CommandLine&) = delete;
  CommandLine& operator=(const CommandLine&) = delete;

  /// An option that stores its value in `value` (kept at its current value when not given).
  /// T is one of the value types compiled in command_line.cpp (int, unsigned, long, double,
  /// std::string, std::optional<double>, std::vector<double>, ...; the linker names a missing
  /// one).
  template <typename T>
  Option* add_option(const std::string& names, T& value, const std::string& help);
  /// A flag: `value` becomes true when it is given.
  Option* add_flag(const std::string& names, bool& value, const std::string& help);
  /// An option naming a TOML file of options (CLI11's config file): each key is an option's
  /// long name (`tube-radius = 8`, `motor-scale = [0.95, 1, 1.03, 0.97]`), checked as on the
  /// command line; an unknown key is refused; what the command line gives wins.
  Option* add_options_file(const std::string& names, const std::string& help);

  /// Parses the arguments. Empty: the program goes on. Otherwise the program ends with the
  /// returned code: 0 after --help (printed on stdout), CLI11's code after a bad command line
  /// (its message on stderr, naming the option and the value).
  std::optional<int> parse(int argc, char** argv);
  /// After parse(): whether the option `name` (e.g. "--profile") was on the command line.
  [[nodiscard]] bool given(const std::string& name) const;

 private:
  Option* keep(CLI::Option* option);
  std::unique_ptr<CLI::App> app_;
  std::vector<std::unique_ptr<Option>> options_;  // stable addresses for the chained calls
};

}  // namespace airtube::cli
