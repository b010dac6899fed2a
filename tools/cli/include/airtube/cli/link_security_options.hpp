#pragma once
/// @file
/// The --key-file / --insecure options every LCM program has (docs/signed-links.md "Signed links");
/// what they resolve to is hil's (key_file.hpp).

#include "airtube/cli/command_line.hpp"
#include "airtube/hil/key_file.hpp"

namespace airtube::cli {

inline void addLinkSecurityOptions(CommandLine& app, hil::LinkSecurityOptions& o) {
  app.add_option("--key-file", o.key_file,
                 "the vehicle's link key (64 hex digits, mode 600; make one with tools/keygen), "
                 "or this program's keyring (tools/keygen --provision)");
  app.add_flag("--insecure", o.insecure,
               "run with unsigned links (any process on the network can command the vehicle)");
}

}  // namespace airtube::cli
