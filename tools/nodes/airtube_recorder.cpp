// airtube-recorder: the flight recorder as a process (hil/flight_recorder.hpp). Writes every
// message of a channel prefix into an LCM log and, in lockstep, acknowledges each step once it
// holds all of it, so that a simulator started with --recorder never runs ahead of the record.
// Stops on SIGINT or SIGTERM, after writing what is still queued.
#include <csignal>
#include <cstdio>
#include <iostream>

#include "airtube/cli/command_line.hpp"
#include "airtube/cli/link_security_options.hpp"
#include "airtube/hil/flight_recorder.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace airtube;
  airtube::cli::CommandLine app{
      "airtube-recorder: the flight recorder. Writes every message of one channel prefix into "
      "an LCM log (lcm-logger's format) and acknowledges each lockstep step once the log holds "
      "all of it (state, ESC command, controller status, motor forces); airtube-sim "
      "--recorder waits for that. Stops on SIGINT/SIGTERM."};
  hil::RecorderOptions o;
  bool no_command = false, no_ack = false;
  app.add_option("--out", o.log_path, "the LCM log to write (replaced if it exists)")->required();
  app.add_option("--lcm-url", o.url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", o.prefix, "channel prefix")->capture_default_str();
  app.add_flag("--no-command", no_command,
               "a step is complete without an ESC_COMMAND message (a flight computer that does "
               "not publish its DShot words)");
  app.add_flag("--no-ack", no_ack, "record only: publish no step acknowledgements");
  app.add_flag("--quiet", o.quiet, "no summary");
  hil::LinkSecurityOptions security_options;
  cli::addLinkSecurityOptions(app, security_options);
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  o.expect_command = !no_command;
  o.acknowledge = !no_ack;
  hil::LinkSecurity security;
  if (!hil::resolveLinkSecurity(security_options, "airtube-recorder", security)) return 2;
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    std::cerr << "airtube-recorder: cannot open LCM at " << o.url << "\n";
    return 3;
  }
  hil::FlightRecorder recorder(lcm, o, hil::keysOrNull(security));
  if (!recorder.open()) return 3;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  int rc = 0;
  while (g_stop == 0) {
    if (!recorder.spinOnce(100)) {
      if (g_stop != 0) break;  // the signal interrupted the wait: not an error
      rc = 4;
      break;
    }
  }
  recorder.drain(20);
  recorder.close();
  if (!o.quiet) std::fprintf(stderr, "%s\n", recorder.summary().c_str());
  if (recorder.counters().write_errors > 0) rc = 4;
  return rc;
}
