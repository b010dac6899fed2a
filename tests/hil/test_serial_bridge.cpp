// The serial bridge in one process: the firmware's flight computer (compiled for the host, the
// board's own code) on the far side of a pseudo terminal, the LCM side over memq://. The bridge
// opens a signed session, hands the route over (its CRC checked by the board), and turns the
// simulator's states into STATE frames and the board's answers into ESC commands and
// statuses on LCM, speaking for the flight computer (its mission too).
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <thread>
#include <vector>

#include "airtube/controller_status_t.hpp"
#include "airtube/firmware/app/flight_computer.hpp"
#include "airtube/hil/lcm_translate.hpp"
#include "airtube/hil/serial_bridge.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission_t.hpp"
#include "test_key_ring.hpp"
#include "test_routes.hpp"

using namespace airtube;

namespace {

constexpr std::uint32_t kBoardHz = 25000000;  // the CMSDK watchdog's clock, as on mps2-an500

std::uint32_t boardTicks() {
  const auto now = std::chrono::steady_clock::now().time_since_epoch();
  return static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(now).count() / 40);
}

/// The board: a pseudo terminal's master side fed a byte at a time into the flight computer,
/// as its UART interrupt does, with the board's timer every 10 ms; on a thread of its own.
class PtyBoard {
 public:
  PtyBoard() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY);
    REQUIRE(master_ >= 0);
    REQUIRE(grantpt(master_) == 0);
    REQUIRE(unlockpt(master_) == 0);
    device_ = ptsname(master_);
    fc_ = std::make_unique<app::FlightComputer<double>>();
    fc_->init(app::Clock{&boardTicks, kBoardHz});
    std::uint8_t key[link::kKeyBytes];
    hil::KeyRing::deriveSerialKey(test::testKey(), key);
    fc_->configureSecurity(app::FlightComputer<double>::Security::kSigned, key);
    thread_ = std::thread([this] { run(); });
  }
  ~PtyBoard() {
    stop_ = true;
    thread_.join();
    close(master_);
  }
  const std::string& device() const { return device_; }
  long framesAnswered() const { return answered_; }

 private:
  void run() {
    std::uint8_t in[256], out[4096];
    auto last_tick = std::chrono::steady_clock::now();
    while (!stop_) {
      pollfd p{master_, POLLIN, 0};
      if (::poll(&p, 1, 1) == 1 && (p.revents & POLLIN) != 0) {
        const ssize_t n = ::read(master_, in, sizeof in);
        for (ssize_t i = 0; i < n; ++i) {
          const std::size_t w = fc_->onBytes(&in[i], 1, out, sizeof out);
          if (w > 0) {
            ++answered_;
            writeAll(out, w);
          }
        }
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - last_tick >= std::chrono::milliseconds(10)) {
        last_tick = now;
        const std::size_t w = fc_->onTick(out, sizeof out);
        if (w > 0) writeAll(out, w);
      }
    }
  }
  void writeAll(const std::uint8_t* data, std::size_t n) {
    std::size_t done = 0;
    while (done < n) {
      const ssize_t w = ::write(master_, data + done, n - done);
      if (w <= 0) return;  // the bridge closed its side
      done += static_cast<std::size_t>(w);
    }
  }
  int master_ = -1;
  std::string device_;
  std::unique_ptr<app::FlightComputer<double>> fc_;  // on the heap: the MPC's workspace
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<long> answered_{0};
};

struct Heard {
  std::vector<airtube::controller_status_t> statuses;
  int missions = 0;
  double mission_tube_radius_m = 0;
  hil::SignedBus* bus = nullptr;
  hil::Channels ch{"TEST_SERIAL_"};
  void onStatus(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::controller_status_t s;
    if (bus->receive(rbuf, channel, link::SenderId::kFlightComputer, s)) statuses.push_back(s);
  }
  void onMission(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    static airtube::mission_t m;
    if (!bus->receive(rbuf, channel, link::SenderId::kFlightComputer, m)) return;
    ++missions;
    mission_tube_radius_m = m.tube_radius_m;
  }
};

}  // namespace

TEST_CASE("the serial bridge flies the board's core over a pseudo terminal", "[serial]") {
  PtyBoard board;
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  Heard heard;
  hil::SignedBus listener(lcm, &test::testRing(), link::SenderId::kRecorder);
  heard.bus = &listener;
  lcm.subscribe(heard.ch.controllerStatus(), &Heard::onStatus, &heard);
  lcm.subscribe(heard.ch.mission(), &Heard::onMission, &heard);

  hil::SerialOptions o;
  o.link.endpoint = board.device();
  o.link.connect_timeout_s = 5;
  o.ack_timeout_s = 10;
  o.route = testing::twoLegTestRoute();
  o.mission.tube_radius_m = 10;
  o.mission.attitude_limit_deg = 30;
  o.mission.landing_tolerance_m = 2;
  const char kRouteText[] = "name = \"two legs\"\n";
  o.mission.route_text_bytes = static_cast<std::int32_t>(sizeof kRouteText - 1);
  std::memcpy(o.mission.route_text, kRouteText, sizeof kRouteText - 1);
  hil::SerialBridge bridge(o, lcm, heard.ch, &test::testRing());
  std::vector<airtube::esc_command_t> commands;
  bridge.setOnCommand([&](const airtube::esc_command_t& c) { commands.push_back(c); });
  REQUIRE(bridge.start());  // connected, a session opened, the route's CRC acknowledged

  // The simulator's states, resting at stop A: each is answered, in order, by a command for it.
  hil::SignedBus simulator(lcm, &test::testRing(), link::SenderId::kSimulator);
  constexpr int kStates = 20;
  for (int k = 0; k < kStates; ++k) {
    airtube::vehicle_state_t s{};
    s.utime = k * app::kControlPeriodUs;
    s.seq = k;
    s.boot_id = 42;
    s.on_ground = true;
    simulator.publish(heard.ch.state(), s);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (commands.size() < static_cast<std::size_t>(k + 1) &&
           std::chrono::steady_clock::now() < deadline) {
      lcm.handleTimeout(1);
      REQUIRE(bridge.poll());
    }
    REQUIRE(commands.size() == static_cast<std::size_t>(k + 1));
    CHECK(commands.back().state_utime == s.utime);
  }
  for (int i = 0; i < 20; ++i) lcm.handleTimeout(1);  // the last statuses
  CHECK(commands.back().armed);
  CHECK(heard.statuses.size() >= static_cast<std::size_t>(kStates));
  CHECK(heard.statuses.back().state_utime == (kStates - 1) * app::kControlPeriodUs);
  // The bridge speaks for the board's mission as the flight computer does.
  CHECK(heard.missions >= 1);
  CHECK(heard.mission_tube_radius_m == 10);
  CHECK(board.framesAnswered() >= kStates);
}
