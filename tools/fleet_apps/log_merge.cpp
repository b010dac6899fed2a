// airtube-log-merge: one LCM log from several (the fleet log: every vehicle's lossless lockstep
// record, merged in the order the events were heard). Reads and writes with LCM's own log API,
// so the result is what lcm-logger writes: lcm-logplayer, lcm-spy and airtube-report read it.
#include <cstdint>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-log-merge: merges LCM logs into one, events in timestamp order (ties: the order "
      "of the inputs)."};
  std::string out_path;
  std::vector<std::string> inputs;
  app.add_option("--out", out_path, "the merged log")->required();
  app.add_option("logs", inputs, "the LCM logs to merge")
      ->required()
      ->check(airtube::cli::ExistingFile);
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;

  struct Source {
    std::unique_ptr<lcm::LogFile> log;
    const lcm::LogEvent* next = nullptr;
    std::int64_t events = 0;
  };
  std::vector<Source> sources;
  for (const std::string& path : inputs) {
    Source s;
    s.log = std::make_unique<lcm::LogFile>(path, "r");
    if (!s.log->good()) {
      std::cerr << "airtube-log-merge: cannot read LCM log " << path << "\n";
      return 2;
    }
    s.next = s.log->readNextEvent();
    sources.push_back(std::move(s));
  }
  lcm::LogFile out(out_path, "w");
  if (!out.good()) {
    std::cerr << "airtube-log-merge: cannot write " << out_path << "\n";
    return 2;
  }
  std::int64_t written = 0;
  for (;;) {
    int pick = -1;
    for (std::size_t i = 0; i < sources.size(); ++i) {
      if (sources[i].next == nullptr) continue;
      if (pick < 0 || sources[i].next->timestamp < sources[pick].next->timestamp) {
        pick = static_cast<int>(i);
      }
    }
    if (pick < 0) break;
    Source& s = sources[pick];
    lcm::LogEvent ev = *s.next;  // the event number is the merged log's own
    ev.eventnum = written;
    if (out.writeEvent(&ev) != 0) {
      std::cerr << "airtube-log-merge: write error on " << out_path << "\n";
      return 2;
    }
    ++written;
    ++s.events;
    s.next = s.log->readNextEvent();
  }
  for (std::size_t i = 0; i < sources.size(); ++i) {
    std::cout << "airtube-log-merge: " << sources[i].events << " events from " << inputs[i] << "\n";
  }
  std::cout << "airtube-log-merge: " << written << " events in " << out_path << "\n";
  return 0;
}
