// airtube-lcm-forge: a rogue publisher for tests. It listens to a flight, then sends well-formed
// hostile messages, each kind in a burst a few hundred real states apart:
//   state-ahead     the latest state, an hour ahead (the flight used to stop answering)
//   state-position  the next step's state, 500 m away (taken first, it would fly the vehicle)
//   stop-command    an ESC command with the largest sequence number and the lowest throttle
//   finish          "finished" heartbeats of the simulator and of the flight computer
//   restart         a simulator heartbeat with a new run id (the bridge would reset its ESCs)
//   disarm          ESC telemetry with every ESC unarmed, three times (the re-arm threshold)
//   zero-forces     zero motor forces for the step the simulator waits for
//   replay          real signed messages of every channel, captured early, sent again later
// Each forged message goes out unsigned and signed with a key that is not the vehicle's; given
// the vehicle's key (--key-file: an insider), also correctly signed but as a sender that may
// not send it. Every receiver must drop and count all of them and keep flying.
#include <chrono>
#include <cstdint>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/esc_telemetry_t.hpp"
#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/key_file.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/vehicle_state_t.hpp"

namespace {

using namespace airtube;

/// Hears the real flight: the latest state, and the first message of every channel after the
/// flight is under way (the replays' originals).
struct Listener {
  hil::Channels ch;
  airtube::vehicle_state_t latest{};
  long states = 0;
  long capture_after = 100;
  std::map<std::string, std::vector<std::uint8_t>> captured;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    // Only what the real processes signed (the forger hears its own messages too).
    std::int8_t sender = 0;
    std::int64_t timestamp = 0;
    const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
    if (!hil::readSignature(p, rbuf->data_size, sender, timestamp) || sender == 0 ||
        sender == static_cast<std::int8_t>(link::SenderId::kTool)) {
      return;
    }
    if (channel == ch.state()) {
      airtube::vehicle_state_t m;
      if (hil::decodeChecked(rbuf, m) && (states == 0 || m.utime > latest.utime)) {
        latest = m;
        ++states;
      }
    }
    if (states >= capture_after && captured.count(channel) == 0 &&
        hil::allowedSender(ch, channel) != link::SenderId::kNone) {
      captured[channel].assign(p, p + rbuf->data_size);
    }
  }
};

/// Publishes one forged message in every variant the rogue can make.
class Forger {
 public:
  Forger(lcm::LCM& lcm, const link::SigningKey* vehicle_key) : lcm_(lcm) {
    std::uint8_t bytes[link::kKeyBytes];
    for (std::size_t i = 0; i < sizeof bytes; ++i) bytes[i] = static_cast<std::uint8_t>(0xC3 ^ i);
    rogue_key_.set(bytes);
    unsigned_bus_ = std::make_unique<hil::SignedBus>(lcm, nullptr, link::SenderId::kTool);
    signed_rogue_ = std::make_unique<hil::SignedBus>(lcm, &rogue_key_, link::SenderId::kTool);
    if (vehicle_key != nullptr) {
      insider_ = std::make_unique<hil::SignedBus>(lcm, vehicle_key, link::SenderId::kTool);
    }
  }
  template <typename Msg>
  void send(const std::string& kind, const std::string& channel, const Msg& m) {
    unsigned_bus_->publish(channel, m);
    signed_rogue_->publish(channel, m);
    sent_[kind] += 2;
    if (insider_) {
      insider_->publish(channel, m);
      ++sent_[kind];
    }
  }
  void sendRaw(const std::string& kind, const std::string& channel,
               const std::vector<std::uint8_t>& bytes) {
    lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
    ++sent_[kind];
  }
  long total() const {
    long n = 0;
    for (const auto& [kind, count] : sent_) n += count;
    return n;
  }
  std::string summary() const {
    std::ostringstream s;
    for (const auto& [kind, count] : sent_) s << " " << kind << " " << count << ";";
    return s.str();
  }

 private:
  lcm::LCM& lcm_;
  link::SigningKey rogue_key_;
  std::unique_ptr<hil::SignedBus> unsigned_bus_, signed_rogue_, insider_;
  std::map<std::string, long> sent_;
};

const std::vector<std::string> kAllKinds = {"state-ahead", "state-position", "stop-command",
                                            "finish",      "restart",        "disarm",
                                            "zero-forces", "replay"};

void forge(const std::string& kind, const Listener& heard, const hil::Channels& ch, Forger& f) {
  const airtube::vehicle_state_t& s = heard.latest;
  if (kind == "state-ahead") {
    airtube::vehicle_state_t m = s;
    m.utime += 3600LL * 1000000;
    f.send(kind, ch.state(), m);
  } else if (kind == "state-position") {
    airtube::vehicle_state_t m = s;
    m.utime += 100000;
    m.position_m[0] += 500;
    f.send(kind, ch.state(), m);
  } else if (kind == "stop-command") {
    airtube::esc_command_t m{};
    m.utime = m.state_utime = s.utime;
    m.seq = std::numeric_limits<std::int64_t>::max();
    for (auto& w : m.dshot)
      w = static_cast<std::int16_t>(esc::encodeDshot(esc::kDshotMinThrottle, false));
    m.armed = true;
    f.send(kind, ch.escCommand(), m);
  } else if (kind == "finish") {
    airtube::heartbeat_t m{};
    m.utime = s.utime;
    m.boot_id = s.boot_id;
    m.process = static_cast<std::int8_t>(hil::Process::kSim);
    m.state = static_cast<std::int8_t>(hil::ProcessState::kFinished);
    f.send(kind, ch.heartbeat("SIM"), m);
    m.process = static_cast<std::int8_t>(hil::Process::kFlightComputer);
    f.send(kind, ch.heartbeat("FC"), m);
  } else if (kind == "restart") {
    airtube::heartbeat_t m{};
    m.utime = 0;
    m.boot_id = s.boot_id + 1;
    m.process = static_cast<std::int8_t>(hil::Process::kSim);
    m.state = static_cast<std::int8_t>(hil::ProcessState::kRunning);
    f.send(kind, ch.heartbeat("SIM"), m);
  } else if (kind == "disarm") {
    for (int i = 0; i < 3; ++i) {
      airtube::esc_telemetry_t m{};
      m.utime = s.utime;
      f.send(kind, ch.escTelemetry(), m);
    }
  } else if (kind == "zero-forces") {
    airtube::motor_forces_t m{};
    m.utime = s.utime + 100000;  // the step after the latest state: the one still to come
    f.send(kind, ch.motorForces(), m);
    m.utime = s.utime;
    f.send(kind, ch.motorForces(), m);
  } else if (kind == "replay") {
    for (const auto& [channel, bytes] : heard.captured) f.sendRaw(kind, channel, bytes);
  }
}

}  // namespace

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-lcm-forge: a rogue publisher for tests: forged states, stop commands, finish "
      "and restart heartbeats, disarm telemetry, zero forces and replays of captured signed "
      "messages, unsigned, signed with another key, and (with --key-file) signed by the "
      "wrong sender."};
  std::string url = hil::kDefaultLcmUrl, prefix = hil::kDefaultPrefix, kinds_text = "all";
  std::string key_file;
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
  app.add_option("--timeout", timeout_s, "give up after this many wall seconds")
      ->check(airtube::cli::PositiveNumber)
      ->capture_default_str();
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  std::vector<std::string> kinds;
  if (kinds_text == "all") {
    kinds = kAllKinds;
  } else {
    std::stringstream in(kinds_text);
    for (std::string k; std::getline(in, k, ',');) {
      bool known = false;
      for (const auto& a : kAllKinds) known = known || a == k;
      if (!known) {
        std::cerr << "airtube-lcm-forge: --kinds: unknown kind '" << k << "'\n";
        return 2;
      }
      kinds.push_back(k);
    }
  }
  link::SigningKey vehicle_key;
  if (!key_file.empty()) {
    hil::KeyFileResult k = hil::readKeyFile(key_file);
    if (!k.ok) {
      std::cerr << "airtube-lcm-forge: " << k.error << "\n";
      return 2;
    }
    vehicle_key.set(k.key);
  }
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::cerr << "airtube-lcm-forge: cannot open LCM at " << url << "\n";
    return 3;
  }
  Listener heard;
  heard.ch = hil::Channels{prefix};
  heard.capture_after = after / 2;
  lcm.subscribe(prefix + ".*", &Listener::on, &heard);
  Forger forger(lcm, key_file.empty() ? nullptr : &vehicle_key);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const long wanted = after + static_cast<long>(i) * every;
    while (heard.states < wanted) {
      if (lcm.handleTimeout(100) < 0) return 3;
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
          timeout_s) {
        std::cerr << "airtube-lcm-forge: only " << heard.states << " states within " << timeout_s
                  << " s; sent" << forger.summary() << "\n";
        return 4;
      }
    }
    forge(kinds[i], heard, heard.ch, forger);
  }
  std::cerr << "airtube-lcm-forge: sent " << forger.total()
            << " forged messages:" << forger.summary()
            << " the last after the state at t = " << heard.latest.utime * 1e-6 << " s\n";
  return 0;
}
