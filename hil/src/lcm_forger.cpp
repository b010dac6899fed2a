// The rogue publisher of the tests (airtube-lcm-forge; lcm_forger.hpp). It listens to a flight,
// then sends well-formed hostile messages, each kind in a burst a few hundred real states apart:
//   state-ahead     the latest state, an hour ahead (the flight used to stop answering)
//   state-position  the next step's state, 500 m away (taken first, it would fly the vehicle)
//   stop-command    an ESC command with the largest sequence number and the lowest throttle
//   finish          "finished" heartbeats of the simulator and of the flight computer
//   restart         a simulator heartbeat with a new run id (the bridge would reset its ESCs)
//   disarm          ESC telemetry with every ESC unarmed, three times (the re-arm threshold)
//   zero-forces     zero motor forces for the step the simulator waits for
//   replay          real signed messages of every channel, captured early, sent again later
//   future-skew     with the key, as their real senders: a state, a "finished" simulator
//                   heartbeat and motor forces dated 1 s past the receivers' skew ahead
//   future-years    the same dated three years ahead
//   future-inside   with the key, as the simulator: the latest state again, dated just inside
//                   the skew (accepted: the real simulator is locked out for less than 1 s)
//   failsafe-command  ESC commands for the next step on both flight computers' channels
//                   reporting the failsafe descent with the lowest throttle, and a failsafe
//                   controller status (a hot standby's selector would switch on a real one)
//   rogue-bridge    from its turn to the end of the flight: whenever a flight computer's
//                   heartbeat says it is starting (reset in flight, asking for its route), a
//                   mission of another route on ROUTE_HANDOVER, before the real bridge answers
//   flood           unsigned and badly signed states at --flood-rate for --flood-s seconds
//   other-sender-key  with a node's keyring (tools/keygen --provision), a state 9 m low signed
//                   as the simulator under that node's own key
// and, before the flight: --replay-file FILE sends the signed messages another run captured
// (--capture FILE) every millisecond until the real simulator's first state is heard, and 1 s
// after it.
// Each forged message goes out unsigned and signed with a key that is not the vehicle's; given
// the vehicle's key (--key-file: an insider), also correctly signed but as a sender that may
// not send it. Every receiver must drop and count all of them and keep flying.
#include "airtube/hil/lcm_forger.hpp"

#include <chrono>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/esc_telemetry_t.hpp"
#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/firmware/link/serial_frame.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/key_file.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission_t.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/vehicle_state_t.hpp"

namespace airtube::hil {
namespace {

/// Hears the real flight: the latest state, and the first message of every channel after the
/// flight is under way (the replays' originals).
struct Listener {
  hil::Channels ch;
  airtube::vehicle_state_t latest{};
  long states = 0;
  long capture_after = 100;
  bool sim_finished = false;  ///< the simulator's "finished" heartbeat was heard
  long starting_heard = 0;    ///< flight computers' heartbeats saying they are starting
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
    if (channel == ch.fcHeartbeat(hil::Computer::kA) ||
        channel == ch.fcHeartbeat(hil::Computer::kB)) {
      airtube::heartbeat_t hb;
      if (hil::decodeChecked(rbuf, hb) &&
          hb.state == static_cast<std::int8_t>(hil::ProcessState::kStarting)) {
        ++starting_heard;
      }
    }
    // The simulator's heartbeat: the latest kept, so that a capture to the end holds its
    // "finished" one (what stops the processes of a flight).
    if (channel == ch.heartbeat("SIM") && states > 0) {
      captured[channel].assign(p, p + rbuf->data_size);
      airtube::heartbeat_t hb;
      if (hil::decodeChecked(rbuf, hb) &&
          hb.state == static_cast<std::int8_t>(hil::ProcessState::kFinished)) {
        sim_finished = true;
      }
    }
  }
};

/// Publishes one forged message in every variant the rogue can make.
class Forger {
 public:
  Forger(lcm::LCM& lcm, const hil::KeyRing* vehicle_key) : lcm_(lcm), vehicle_key_(vehicle_key) {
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
  /// Signed as `sender` itself with the key the --key-file ring holds for it on the channel
  /// (an insider, or a real sender whose clock went wrong), dated `timestamp`; with a ring that
  /// has no such key (a node's own), under `fallback` instead: a key of another sender.
  template <typename Msg>
  void sendAsAt(const std::string& kind, const std::string& channel, Msg m, link::SenderId sender,
                std::uint64_t timestamp, const link::SigningKey* fallback = nullptr) {
    if (vehicle_key_ == nullptr) return;
    const link::SigningKey* key = vehicle_key_->key(sender, channel);
    if (key == nullptr) key = fallback;
    if (key == nullptr) return;
    m.auth = {};
    m.auth.sender = static_cast<std::int8_t>(sender);
    m.auth.timestamp = static_cast<std::int64_t>(timestamp);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
    if (m.encode(bytes.data(), 0, static_cast<int>(bytes.size())) != static_cast<int>(bytes.size()))
      return;
    hil::lcmTag(*key, channel, bytes.data(), bytes.size(),
                bytes.data() + bytes.size() - link::kTagBytes);
    sendRaw(kind, channel, bytes);
  }
  /// Unsigned and badly signed only (a flood: nothing the insider adds).
  template <typename Msg>
  void sendCheap(const std::string& kind, const std::string& channel, const Msg& m) {
    unsigned_bus_->publish(channel, m);
    signed_rogue_->publish(channel, m);
    sent_[kind] += 2;
  }
  void sendRaw(const std::string& kind, const std::string& channel,
               const std::vector<std::uint8_t>& bytes) {
    lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
    ++sent_[kind];
  }
  const hil::KeyRing* ring() const { return vehicle_key_; }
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
  const hil::KeyRing* vehicle_key_;
  link::SigningKey rogue_key_;
  std::unique_ptr<hil::SignedBus> unsigned_bus_, signed_rogue_, insider_;
  std::map<std::string, long> sent_;
};

constexpr const char* kAllKinds[] = {"state-ahead", "state-position", "stop-command", "finish",
                                     "restart",     "disarm",         "zero-forces",  "replay",
                                     "future-skew", "future-years"};
/// Kinds given by name only (not in "all"): they change what the flight must show (the one
/// just inside the skew is accepted by design; a flood loads the machine).
constexpr const char* kNamedKinds[] = {"future-inside", "flood", "other-sender-key",
                                       "failsafe-command", "rogue-bridge"};

struct FloodOptions {
  double rate_hz = 20000;
  double duration_s = 5;
};

/// Now, in signature timestamp units.
std::uint64_t nowTimestamp() {
  return link::timestampFromUnixUs(hil::wallUtime());
}

/// The future-dated kinds: a state, a "finished" simulator heartbeat and motor forces, each as
/// its real sender, dated `ahead` past now.
void forgeFuture(const std::string& kind, const airtube::vehicle_state_t& s,
                 const hil::Channels& ch, Forger& f, std::uint64_t ahead) {
  const std::uint64_t t = nowTimestamp() + ahead;
  airtube::vehicle_state_t state = s;
  state.utime += app::kControlPeriodUs;  // the next period
  f.sendAsAt(kind, ch.state(), state, link::SenderId::kSimulator, t);
  airtube::heartbeat_t hb{};
  hb.utime = s.utime;
  hb.boot_id = s.boot_id;
  hb.process = static_cast<std::int8_t>(hil::Process::kSim);
  hb.state = static_cast<std::int8_t>(hil::ProcessState::kFinished);
  f.sendAsAt(kind, ch.heartbeat("SIM"), hb, link::SenderId::kSimulator, t + 1);
  airtube::motor_forces_t forces{};
  forces.utime = s.utime + 100000;
  f.sendAsAt(kind, ch.motorForces(), forces, link::SenderId::kBridge, t);
  f.send(kind, ch.state(), state);  // and unsigned, and badly signed
}

void forge(const std::string& kind, const Listener& heard, const hil::Channels& ch, Forger& f) {
  const airtube::vehicle_state_t& s = heard.latest;
  if (kind == "state-ahead") {
    airtube::vehicle_state_t m = s;
    m.utime += 3600LL * 1000000;
    f.send(kind, ch.state(), m);
  } else if (kind == "state-position") {
    airtube::vehicle_state_t m = s;
    m.utime += app::kControlPeriodUs;  // the next period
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
  } else if (kind == "future-skew") {
    forgeFuture(kind, s, ch, f, link::kTimestampFutureSkew + 100000);
  } else if (kind == "future-years") {
    forgeFuture(kind, s, ch, f, 3ULL * 365 * 24 * 3600 * 100000);
  } else if (kind == "other-sender-key") {
    // A node's key holder (the bridge's ring) signs a state 9 m low as the simulator, with
    // the one key it holds of its own (its motor forces'); with the vehicle's master key this
    // is a state it could sign (one key for every node), and it is not sent.
    airtube::vehicle_state_t low = s;
    low.utime += app::kControlPeriodUs;  // the next period
    low.position_m[2] -= 9;
    if (f.ring() != nullptr && !f.ring()->isMaster()) {
      f.sendAsAt(kind, ch.state(), low, link::SenderId::kSimulator, nowTimestamp(),
                 f.ring()->key(link::SenderId::kBridge, ch.motorForces()));
    }
  } else if (kind == "failsafe-command") {
    airtube::esc_command_t m{};
    m.utime = m.state_utime = s.utime + 100000;  // the step still to come
    m.seq = m.state_utime / 100000;
    for (auto& w : m.dshot)
      w = static_cast<std::int16_t>(esc::encodeDshot(esc::kDshotMinThrottle, false));
    m.armed = true;
    m.rung = static_cast<std::int8_t>(app::Rung::kDescent);
    m.phase = static_cast<std::int8_t>(app::Phase::kFlying);
    airtube::controller_status_t st{};
    st.utime = st.state_utime = m.state_utime;
    st.failsafe = true;
    st.rung = m.rung;
    st.phase = m.phase;
    for (const hil::Computer c : {hil::Computer::kA, hil::Computer::kB}) {
      f.send(kind, ch.escCommand(c), m);
      f.send(kind, ch.controllerStatus(c), st);
      // An insider signing as the other computer: the right key for that sender, the wrong
      // sender for the channel.
      const link::SenderId other = c == hil::Computer::kA ? link::SenderId::kStandbyComputer
                                                          : link::SenderId::kFlightComputer;
      f.sendAsAt(kind, ch.escCommand(c), m, other, nowTimestamp());
    }
  } else if (kind == "future-inside") {
    // The latest state again (a repeat: nothing new for the flight), signed as the simulator
    // and dated just inside the skew: accepted, so the real simulator's next states are "not
    // newer" until the clock reaches it.
    f.sendAsAt(kind, ch.state(), s, link::SenderId::kSimulator,
               nowTimestamp() + link::kTimestampFutureSkew * 9 / 10);
  }
}

/// The flood: copies of the latest state, unsigned and badly signed, at o.rate_hz for
/// o.duration_s, while the real flight is heard.
void flood(lcm::LCM& lcm, Listener& heard, const hil::Channels& ch, Forger& f,
           const FloodOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  long sent = 0;
  for (;;) {
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - start).count() >= o.duration_s) break;
    const auto due = static_cast<long>(std::chrono::duration<double>(now - start) / period);
    while (sent < due) {
      airtube::vehicle_state_t m = heard.latest;
      m.utime += 100000 + sent % 1000;
      f.sendCheap("flood", ch.state(), m);
      sent += 2;
    }
    lcm.handleTimeout(0);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

/// The signed messages captured by one run, for another: per message the channel's length and
/// name, then the message's length and bytes (u32 little-endian lengths).
bool writeCapture(const std::string& path, const Listener& heard) {
  std::ofstream out(path, std::ios::binary);
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.put(static_cast<char>(v >> (8 * i)));
  };
  for (const auto& [channel, bytes] : heard.captured) {
    u32(static_cast<std::uint32_t>(channel.size()));
    out.write(channel.data(), static_cast<std::streamsize>(channel.size()));
    u32(static_cast<std::uint32_t>(bytes.size()));
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
  }
  return static_cast<bool>(out);
}

bool readCapture(const std::string& path,
                 std::vector<std::pair<std::string, std::vector<std::uint8_t>>>& out,
                 std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot be read";
    return false;
  }
  auto u32 = [&](std::uint32_t& v) {
    unsigned char b[4];
    if (!in.read(reinterpret_cast<char*>(b), 4)) return false;
    v = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
    return true;
  };
  for (std::uint32_t n = 0; u32(n);) {
    if (n == 0 || n > 256) {
      error = path + ": a channel name of " + std::to_string(n) + " bytes";
      return false;
    }
    std::string channel(n, '\0');
    std::uint32_t size = 0;
    if (!in.read(channel.data(), n) || !u32(size) || size == 0 || size > 65536) {
      error = path;
      error += ": truncated or oversized message after channel " + channel;
      return false;
    }
    std::vector<std::uint8_t> bytes(size);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) {
      error = path;
      error += ": truncated message on " + channel;
      return false;
    }
    out.emplace_back(std::move(channel), std::move(bytes));
  }
  if (out.empty()) {
    error = path + ": no message";
    return false;
  }
  return true;
}

}  // namespace

bool parseForgeKinds(const std::string& text, std::vector<std::string>& out, std::string& error) {
  out.clear();
  if (text == "all") {
    out.assign(std::begin(kAllKinds), std::end(kAllKinds));
    return true;
  } else {
    std::stringstream in(text);
    for (std::string k; std::getline(in, k, ',');) {
      bool known = false;
      for (const auto& a : kAllKinds) known = known || a == k;
      for (const auto& a : kNamedKinds) known = known || a == k;
      if (!known) {
        error = "--kinds: unknown kind '" + k + "'";
        return false;
      }
      out.push_back(k);
    }
  }
  return true;
}

int runForger(const ForgeOptions& o, const KeyRing* vehicle_key) {
  lcm::LCM lcm(o.url);
  if (!lcm.good()) {
    std::cerr << "airtube-lcm-forge: cannot open LCM at " << o.url << "\n";
    return 3;
  }
  Listener heard;
  heard.ch = hil::Channels{o.prefix};
  heard.capture_after = o.after / 2;
  lcm.subscribe(o.prefix + ".*", &Listener::on, &heard);
  Forger forger(lcm, vehicle_key);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (!o.replay_file.empty()) {
    std::vector<std::pair<std::string, std::vector<std::uint8_t>>> earlier;
    std::string error;
    if (!readCapture(o.replay_file, earlier, error)) {
      std::cerr << "airtube-lcm-forge: --replay-file " << error << "\n";
      return 2;
    }
    // Before the real simulator's first state, and a second after it.
    double first_state_s = -1;
    while (first_state_s < 0 || elapsed_s() < first_state_s + 1.0) {
      for (const auto& [channel, bytes] : earlier) forger.sendRaw("replay-earlier", channel, bytes);
      if (lcm.handleTimeout(1) < 0) return 3;
      if (first_state_s < 0 && heard.states > 0) first_state_s = elapsed_s();
      if (elapsed_s() > o.timeout_s) {
        std::cerr << "airtube-lcm-forge: no real state within " << o.timeout_s << " s\n";
        return 4;
      }
    }
  }
  for (std::size_t i = 0; i < o.kinds.size(); ++i) {
    const long wanted = o.after + static_cast<long>(i) * o.every;
    while (heard.states < wanted) {
      if (lcm.handleTimeout(100) < 0) return 3;
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
          o.timeout_s) {
        std::cerr << "airtube-lcm-forge: only " << heard.states << " states within " << o.timeout_s
                  << " s; sent" << forger.summary() << "\n";
        return 4;
      }
    }
    if (o.kinds[i] == "flood") {
      flood(lcm, heard, heard.ch, forger, FloodOptions{o.flood_rate_hz, o.flood_s});
    } else if (o.kinds[i] == "rogue-bridge") {
      // A mission of another route, its CRC right, for every request heard, to the end.
      static airtube::mission_t rogue{};
      const char text[] = "name = \"rogue\"\n";
      rogue.route_text_bytes = static_cast<std::int32_t>(sizeof text - 1);
      std::copy(text, text + sizeof text - 1, rogue.route_text);
      rogue.route_text_crc32 = static_cast<std::int32_t>(
          link::crc32(reinterpret_cast<const std::uint8_t*>(text), sizeof text - 1));
      rogue.tube_radius_m = 10;
      long answered = heard.starting_heard;
      while (!heard.sim_finished && elapsed_s() < o.timeout_s) {
        if (lcm.handleTimeout(2) < 0) return 3;
        if (heard.starting_heard > answered) {
          answered = heard.starting_heard;
          forger.send("rogue-bridge", heard.ch.routeHandover(), rogue);
          forger.sendAsAt("rogue-bridge", heard.ch.routeHandover(), rogue,
                          link::SenderId::kFlightComputer, nowTimestamp());
        }
      }
    } else {
      forge(o.kinds[i], heard, heard.ch, forger);
    }
  }
  // A capture for another run waits for the end of this one: its "finished" heartbeat, or,
  // where a loaded host's socket lost all three of those, a quiet bus once the flight had
  // begun (its processes have exited). Waiting out the timeout instead would leave the capture
  // so old that the next run refuses it for its age, not as a replay.
  constexpr int kQuietPollsToEnd = 20;  // 2 s of 100 ms polls without a message
  int quiet_polls = 0;
  while (!o.capture_file.empty() && !heard.sim_finished && elapsed_s() < o.timeout_s &&
         !(heard.states > 0 && quiet_polls >= kQuietPollsToEnd)) {
    const int handled = lcm.handleTimeout(100);
    if (handled < 0) return 3;
    quiet_polls = handled == 0 ? quiet_polls + 1 : 0;
  }
  if (!o.capture_file.empty() && !heard.sim_finished) {
    std::cerr << "airtube-lcm-forge: the simulator's \"finished\" heartbeat was not heard; the "
              << "capture ends " << (heard.states > 0 ? "on a quiet bus" : "at the timeout")
              << "\n";
  }
  if (!o.capture_file.empty() && !writeCapture(o.capture_file, heard)) {
    std::cerr << "airtube-lcm-forge: --capture " << o.capture_file << ": cannot be written\n";
    return 3;
  }
  std::cerr << "airtube-lcm-forge: sent " << forger.total()
            << " forged messages:" << forger.summary()
            << " the last after the state at t = " << static_cast<double>(heard.latest.utime) * 1e-6
            << " s\n";
  return 0;
}

}  // namespace airtube::hil
