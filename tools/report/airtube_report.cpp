// airtube-report: the report of a flight recorded by lcm-logger (every channel of one prefix):
// report.json, trajectory.csv, reference.csv and the plots, the same files as airtube-fly; or
// every channel as CSV. The options, then report::reportLog (log_report.hpp).
#include <string>

#include "airtube/cli/command_line.hpp"
#include "airtube/cli/data_files.hpp"
#include "airtube/cli/link_security_options.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/mission/mission_config.hpp"
#include "log_report.hpp"

int main(int argc, char** argv) {
  using namespace airtube;
  cli::CommandLine app{
      "airtube-report: report.json, trajectory.csv, reference.csv and plots of a flight "
      "recorded by lcm-logger."};
  report::LogReportRequest r;
  r.prefix = hil::kDefaultPrefix;
  // What was flown: the record's own copy of the mission; an option given here overrides it
  // (and is all there is for a record without one).
  r.typed.route_file = cli::dataFile("routes/bay_area.toml");
  app.add_option("log", r.log_path, "LCM log file")->required()->check(cli::ExistingFile);
  app.add_option("--out", r.out_dir, "run folder (default: LOG.report)");
  app.add_option("--prefix", r.prefix, "channel prefix")->capture_default_str();
  mission::addMissionOptions(app, r.typed, mission::MissionOptions::kAll);
  app.add_flag("--no-plots", r.no_plots, "do not draw the PNG plots");
  app.add_option("--csv", r.csv_dir,
                 "instead of the report: every channel of the log as DIR/CHANNEL.csv (one column "
                 "a field, units in the headers; with --key-file a column says each message's "
                 "signature verdict)");
  cli::addLinkSecurityOptions(app, r.security);
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  return report::reportLog(r, app);
}
