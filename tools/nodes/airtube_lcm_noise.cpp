// airtube-lcm-noise: a test tool that publishes garbage on every airtube channel of a prefix:
// random bytes, truncated messages and messages of the wrong type. Every receiver must drop and
// count them and keep flying.
#include <chrono>
#include <iostream>
#include <random>
#include <thread>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/vehicle_state_t.hpp"

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-lcm-noise: publishes random bytes, truncated messages and wrong-type "
      "messages on every airtube channel (a fault injector for tests)."};
  std::string url = airtube::hil::kDefaultLcmUrl, prefix = airtube::hil::kDefaultPrefix;
  double duration_s = 10, rate_hz = 50;
  std::uint64_t seed = 7;
  app.add_option("--lcm-url", url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", prefix, "channel prefix")->capture_default_str();
  app.add_option("--duration", duration_s, "seconds")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  app.add_option("--rate", rate_hz, "bursts per second")
      ->check(airtube::cli::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--seed", seed, "random seed")->capture_default_str();
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "airtube-lcm-noise: cannot open LCM at " << url << "\n";
    return 3;
  }
  const airtube::hil::Channels ch{prefix};
  const std::vector<std::string> channels = {
      ch.state(),         ch.escCommand(),       ch.motorForces(),
      ch.escTelemetry(),  ch.controllerStatus(), ch.heartbeat("SIM"),
      ch.heartbeat("FC"), ch.heartbeat("HIL")};
  std::mt19937_64 rng(seed);
  // A valid message of each kind to truncate, and one to send on the wrong channel.
  airtube::vehicle_state_t state{};
  airtube::esc_command_t command{};
  airtube::motor_forces_t forces{};
  std::vector<std::uint8_t> encoded[3];
  encoded[0].resize(static_cast<std::size_t>(state.getEncodedSize()));
  state.encode(encoded[0].data(), 0, static_cast<int>(encoded[0].size()));
  encoded[1].resize(static_cast<std::size_t>(command.getEncodedSize()));
  command.encode(encoded[1].data(), 0, static_cast<int>(encoded[1].size()));
  encoded[2].resize(static_cast<std::size_t>(forces.getEncodedSize()));
  forces.encode(encoded[2].data(), 0, static_cast<int>(encoded[2].size()));
  airtube::heartbeat_t wrong{};
  long sent = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto period = std::chrono::microseconds(static_cast<long>(1e6 / rate_hz));
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
         duration_s) {
    for (const std::string& c : channels) {
      std::vector<std::uint8_t> junk(rng() % 64);
      for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
      lcm.publish(c, junk.data(), static_cast<unsigned>(junk.size()));
      const auto& e = encoded[rng() % 3];
      lcm.publish(c, e.data(), static_cast<unsigned>(e.size() - 1 - rng() % (e.size() - 1)));
      sent += 2;
    }
    lcm.publish(ch.state(), &wrong);  // a heartbeat where a state belongs
    lcm.publish(ch.motorForces(), &state);
    sent += 2;
    std::this_thread::sleep_for(period);
  }
  std::cerr << "airtube-lcm-noise: published " << sent << " bad messages\n";
  return 0;
}
