#pragma once
/// @file
/// The report of a flight record (an LCM log of one prefix): report.json, trajectory.csv,
/// reference.csv and the plots, against the mission the record holds (options given override
/// it); or every channel of the log as CSV. What airtube-report runs.

#include <string>

#include "airtube/cli/command_line.hpp"
#include "airtube/hil/key_file.hpp"
#include "airtube/mission/mission_config.hpp"

namespace airtube::report {

struct LogReportRequest {
  std::string log_path;
  std::string out_dir;  ///< empty: LOG.report
  std::string prefix;   ///< the flight's channel prefix
  std::string csv_dir;  ///< set: every channel as CSV there, instead of the report
  bool no_plots = false;
  mission::MissionConfig typed;  ///< the mission options as given (or defaulted)
  hil::LinkSecurityOptions security;
};

/// Writes the report (or the CSV) of `request.log_path`; `app` tells which mission options were
/// given (they override the record's). The exit code: 0, or 2 for an unreadable log or mission.
[[nodiscard]] int reportLog(const LogReportRequest& request, const cli::CommandLine& app);

}  // namespace airtube::report
