#pragma once
/// @file
/// --tube-frame world|path, the same in every program that sets up or reports a controller
/// (airtube-fly, airtube-fc, airtube-hil's serial mode, airtube-report): one spelling, one meaning.

#include <string>

#include "airtube/cli/command_line.hpp"
#include "airtube/firmware/control/mpc_config.hpp"

namespace airtube::route {

/// Adds the option; `what` is the help text's start (the program's own words for the tube).
inline void addTubeFrameOption(airtube::cli::CommandLine& app, std::string& tube_frame,
                               const std::string& what) {
  app.add_option("--tube-frame", tube_frame,
                 what +
                     ": world (the box around the timed reference point, the seed's) or path "
                     "(across the path in its own frame, progress along it free)")
      ->check(airtube::cli::IsMember({"world", "path"}))
      ->capture_default_str();
}

/// The controller's setting for a checked option value.
inline control::TubeFrame tubeFrameFromName(const std::string& name) {
  return name == "path" ? control::TubeFrame::kPath : control::TubeFrame::kWorld;
}

}  // namespace airtube::route
