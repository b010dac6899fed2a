// airtube-lcm-forge: a test tool that forges one vehicle state. It listens to the real states,
// and after a given number of them publishes a copy of the latest with its time moved far
// ahead (same sender run id: a forger that has heard the link). The flight computer must refuse
// it, count it, and keep flying on the real states.
#include <CLI/CLI.hpp>
#include <chrono>
#include <iostream>

#include "airtube/hil/lcm_bus.hpp"
#include "airtube/vehicle_state_t.hpp"

namespace {

struct Watcher {
  airtube::vehicle_state_t latest{};
  long seen = 0;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    airtube::vehicle_state_t m;
    if (!airtube::hil::decodeChecked(rbuf, m)) return;
    if (seen > 0 && m.utime <= latest.utime) return;  // retries
    latest = m;
    ++seen;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "airtube-lcm-forge: after N real vehicle states, publishes one forged copy of "
      "the latest with its time far ahead (a fault injector for tests)."};
  std::string url = airtube::hil::kDefaultLcmUrl, prefix = airtube::hil::kDefaultPrefix;
  long after = 500;
  double ahead_s = 3600, timeout_s = 120;
  app.add_option("--lcm-url", url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", prefix, "channel prefix")->capture_default_str();
  app.add_option("--after", after, "real states to hear first")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--ahead-s", ahead_s, "seconds the forged state is ahead")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--timeout", timeout_s, "give up after this many wall seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "airtube-lcm-forge: cannot open LCM at " << url << "\n";
    return 3;
  }
  const airtube::hil::Channels ch{prefix};
  Watcher w;
  lcm.subscribe(ch.state(), &Watcher::on, &w);
  const auto start = std::chrono::steady_clock::now();
  while (w.seen < after) {
    if (lcm.handleTimeout(100) < 0) return 3;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
        timeout_s) {
      std::cerr << "airtube-lcm-forge: only " << w.seen << " states within " << timeout_s << " s\n";
      return 4;
    }
  }
  airtube::vehicle_state_t forged = w.latest;
  forged.utime += static_cast<std::int64_t>(ahead_s * 1e6);
  lcm.publish(ch.state(), &forged);
  std::cerr << "airtube-lcm-forge: after state t = " << w.latest.utime * 1e-6
            << " s, published one forged state at t = " << forged.utime * 1e-6 << " s\n";
  return 0;
}
