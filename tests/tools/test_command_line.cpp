// The command-line facade (tools/cli): values, checks, errors and --help as CLI11 gives them.
#include <catch2/catch.hpp>

#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"

namespace {

namespace cli = airtube::cli;

/// Runs `parse` on the arguments (the program name first) and keeps what it printed.
struct Parsed {
  std::optional<int> exit_code;
  std::string out, err;
};

Parsed parse(cli::CommandLine& app, std::vector<std::string> args) {
  args.insert(args.begin(), "prog");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream out, err;
  auto* const old_out = std::cout.rdbuf(out.rdbuf());
  auto* const old_err = std::cerr.rdbuf(err.rdbuf());
  Parsed p;
  p.exit_code = app.parse(static_cast<int>(argv.size()), argv.data());
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  p.out = out.str();
  p.err = err.str();
  return p;
}

/// A program's options, declared as the programs do.
struct Options {
  int rounds = 10;
  double rate_hz = 50;
  double gain = 0;
  double offset_m = 0;  // no check of its own
  unsigned long seed = 7;
  std::string mode = "tracking", out, input = __FILE__;
  std::optional<double> wind_deg;
  std::vector<double> scale = {1, 1, 1, 1};
  bool quiet = false;
};

void declare(cli::CommandLine& app, Options& o) {
  app.add_option("--rounds", o.rounds, "rounds")->capture_default_str()->check(cli::Range(1, 100));
  app.add_option("--rate-hz", o.rate_hz, "rate")->check(cli::PositiveNumber);
  app.add_option("--gain", o.gain, "gain")->check(cli::NonNegativeNumber);
  app.add_option("--offset-m", o.offset_m, "offset");
  app.add_option("--seed", o.seed, "seed");
  app.add_option("--mode", o.mode, "mode")->check(cli::IsMember({"tracking", "contouring"}));
  app.add_option("--in", o.input, "input")->check(cli::ExistingFile);
  app.add_option("--wind-deg", o.wind_deg, "wind")->check(cli::Range(-60.0, 60.0));
  app.add_option("--scale", o.scale, "scales")->delimiter(',')->expected(4);
  app.add_option("--out", o.out, "output")->required();
  app.add_flag("--quiet", o.quiet, "quiet");
}

}  // namespace

TEST_CASE("the command line stores every option's value and leaves the others alone", "[cli]") {
  cli::CommandLine app{"prog: a test."};
  Options o;
  declare(app, o);
  const Parsed p = parse(app, {"--out", "x.log", "--rounds", "3", "--rate-hz", "12.5", "--seed",
                               "18446744073709551615", "--mode", "contouring", "--wind-deg", "-20",
                               "--scale", "0.95,1,1.03,0.97", "--quiet"});
  REQUIRE_FALSE(p.exit_code.has_value());
  CHECK(o.out == "x.log");
  CHECK(o.rounds == 3);
  CHECK(o.rate_hz == 12.5);
  CHECK(o.seed == 18446744073709551615UL);
  CHECK(o.mode == "contouring");
  REQUIRE(o.wind_deg.has_value());
  CHECK(*o.wind_deg == -20.0);
  CHECK(o.scale == std::vector<double>{0.95, 1, 1.03, 0.97});
  CHECK(o.quiet);
  CHECK(o.gain == 0);  // not given: as declared
  CHECK(o.offset_m == 0);
  CHECK(o.input == std::string(__FILE__));
  CHECK(p.out.empty());
  CHECK(p.err.empty());
}

TEST_CASE("the command line rejects a bad value with CLI11's message and a non-zero code",
          "[cli]") {
  struct Bad {
    std::vector<std::string> args;
    std::string names;  // in the message
  };
  const std::vector<Bad> cases = {
      {{"--rounds", "0"}, "--rounds"},        // below the integer range
      {{"--rounds", "101"}, "--rounds"},      // above it
      {{"--rounds", "2.5"}, "--rounds"},      // not an integer
      {{"--rate-hz", "0"}, "--rate-hz"},      // not positive
      {{"--rate-hz", "nan"}, "--rate-hz"},    // not a number in range
      {{"--gain", "-0.5"}, "--gain"},         // negative
      {{"--gain", "inf"}, "--gain"},          // not finite (CLI11 alone lets it through)
      {{"--offset-m", "nan"}, "--offset-m"},  // not finite, on an option with no check
      {{"--offset-m", "-inf"}, "--offset-m"},
      {{"--wind-deg", "nan"}, "--wind-deg"},          // NaN passes CLI11's Range alone
      {{"--scale", "1,nan,1,1"}, "--scale"},          // each value of a list
      {{"--mode", "fast"}, "--mode"},                 // not a member
      {{"--in", "/nonexistent/route.toml"}, "--in"},  // no such file
      {{"--wind-deg", "61"}, "--wind-deg"},           // outside the real range
      {{"--scale", "1,2,3"}, "--scale"},              // three of four values
      {{"--speed", "3"}, "--speed"},                  // no such option
  };
  for (const auto& bad : cases) {
    cli::CommandLine app{"prog: a test."};
    Options o;
    declare(app, o);
    std::vector<std::string> args = {"--out", "x.log"};
    args.insert(args.end(), bad.args.begin(), bad.args.end());
    const Parsed p = parse(app, args);
    INFO(bad.args[0] << " " << bad.args[1] << ": " << p.err);
    REQUIRE(p.exit_code.has_value());
    CHECK(*p.exit_code != 0);
    CHECK(p.err.find(bad.names) != std::string::npos);
  }
  // A required option left out.
  cli::CommandLine app{"prog: a test."};
  Options o;
  declare(app, o);
  const Parsed p = parse(app, {"--rounds", "3"});
  REQUIRE(p.exit_code.has_value());
  CHECK(*p.exit_code != 0);
  CHECK(p.err.find("--out is required") != std::string::npos);
}

TEST_CASE("--help prints the description, the options, defaults and checks, and exits 0", "[cli]") {
  cli::CommandLine app{"prog: a test."};
  Options o;
  declare(app, o);
  const Parsed p = parse(app, {"--help"});
  REQUIRE(p.exit_code.has_value());
  CHECK(*p.exit_code == 0);
  CHECK(p.out.find("prog: a test.") != std::string::npos);
  CHECK(p.out.find("--rounds INT:INT in [1 - 100]=10") != std::string::npos);
  CHECK(p.out.find("--mode TEXT:{tracking,contouring}") != std::string::npos);
  CHECK(p.out.find("--out TEXT REQUIRED") != std::string::npos);
  CHECK(p.err.empty());
}
