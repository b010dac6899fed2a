// airtube-lcm-forge: a rogue publisher for tests (hil/lcm_forger.hpp: the kinds it sends): the
// options, then hil::runForger.
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/hil/key_file.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/lcm_forger.hpp"

using namespace airtube;

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-lcm-forge: a rogue publisher for tests: forged states, stop commands, finish "
      "and restart heartbeats, disarm telemetry, zero forces and replays of captured signed "
      "messages, unsigned, signed with another key, and (with --key-file) signed by the "
      "wrong sender."};
  std::string url = hil::kDefaultLcmUrl, prefix = hil::kDefaultPrefix, kinds_text = "all";
  std::string key_file, capture_file, replay_file;
  struct {
    double rate_hz = 20000, duration_s = 5;
  } flood_options;
  long after = 300, every = 60;
  double timeout_s = 120;
  app.add_option("--lcm-url", url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", prefix, "channel prefix")->capture_default_str();
  app.add_option("--kinds", kinds_text, "comma-separated kinds, or all")->capture_default_str();
  app.add_option("--after", after, "real states to hear before the first kind")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--every", every, "real states between two kinds")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--key-file", key_file,
                 "the vehicle's key: also send correctly signed messages from the wrong sender");
  app.add_option("--flood-rate", flood_options.rate_hz, "flood: messages a second")
      ->check(airtube::cli::Range(1.0, 1e6))
      ->capture_default_str();
  app.add_option("--flood-s", flood_options.duration_s, "flood: how long (wall seconds)")
      ->check(airtube::cli::Range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--capture", capture_file,
                 "at the end, write the signed messages captured from this flight to FILE");
  app.add_option("--replay-file", replay_file,
                 "before the flight: send the messages of FILE (another run's --capture) every "
                 "ms until the real simulator's first state, and 1 s after it")
      ->check(airtube::cli::ExistingFile);
  app.add_option("--timeout", timeout_s, "give up after this many wall seconds")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  hil::ForgeOptions o;
  o.url = url;
  o.prefix = prefix;
  o.after = after;
  o.every = every;
  o.timeout_s = timeout_s;
  o.flood_rate_hz = flood_options.rate_hz;
  o.flood_s = flood_options.duration_s;
  o.capture_file = capture_file;
  o.replay_file = replay_file;
  std::string error;
  if (!hil::parseForgeKinds(kinds_text, o.kinds, error)) {
    std::cerr << "airtube-lcm-forge: " << error << "\n";
    return 2;
  }
  std::optional<hil::KeyRing> vehicle_key;  // a master's ring, or one node's
  if (!key_file.empty()) {
    hil::KeyFileResult k = hil::readKeyFile(key_file);
    if (!k.ok) {
      std::cerr << "airtube-lcm-forge: " << k.error << "\n";
      return 2;
    }
    if (k.ring) {
      vehicle_key = std::move(k.ring);
    } else {
      link::SigningKey master;
      master.set(k.key);
      vehicle_key = hil::KeyRing::fromMaster(master);
    }
  }
  return hil::runForger(o, vehicle_key ? &*vehicle_key : nullptr);
}
