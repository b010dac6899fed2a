// The route hand-over (route_handover.hpp) against the board's own flight computer, on buffers:
// one transfer is taken with the CRC the bridge computed, a transfer with a frame lost is
// answered "send it again", a board that is flying keeps its route ("locked"), and a refusal
// that another transfer cannot fix is told apart from one it can.
#include <catch2/catch.hpp>
#include <memory>
#include <type_traits>
#include <vector>

#include "airtube/firmware/app/flight_computer.hpp"
#include "airtube/firmware/link/serial_frame.hpp"
#include "airtube/hil/route_handover.hpp"
#include "test_routes.hpp"

using namespace airtube;

namespace {

std::uint32_t g_ticks = 0;
std::uint32_t ticks() {
  return g_ticks += 1000;
}

airtube::mission_t mission() {
  airtube::mission_t m{};
  m.tube_radius_m = 10;
  m.attitude_limit_deg = 30;
  m.landing_tolerance_m = 2;
  return m;
}

/// The board's answers (decoded frames) to the bytes of `messages` sent from sequence `seq`.
struct Board {
  std::unique_ptr<app::FlightComputer<double>> fc = std::make_unique<app::FlightComputer<double>>();
  std::uint8_t seq = 0;
  Board() { fc->init(app::Clock{&ticks, 25000000}); }
  template <typename Msg>
  std::vector<link::Frame> send(const Msg& m, bool lose = false) {
    std::uint8_t payload[link::kMaxPayload], frame[link::kMaxFrame];
    const std::size_t size = m.encode(payload, sizeof payload);
    const std::size_t n = link::encodeFrame(Msg::kId, seq++, payload, size, frame, sizeof frame);
    std::vector<link::Frame> answers;
    if (lose) return answers;
    std::uint8_t out[4096];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t w = fc->onBytes(&frame[i], 1, out, sizeof out);
      link::FrameDecoder d;
      link::Frame f;
      for (std::size_t k = 0; k < w; ++k) {
        if (d.push(out[k], f)) answers.push_back(f);
      }
    }
    return answers;
  }
  /// One transfer; `lose_stop` drops that ROUTE_STOP frame. The acknowledgement, decoded.
  link::RouteAckMsg handOver(const hil::RouteHandover& h, int lose_stop = -1) {
    link::RouteAckMsg ack;
    bool have = false;
    int stop = 0;
    h.transfer([&](const auto& message) {
      using Msg = std::decay_t<decltype(message)>;
      const bool lose = std::is_same_v<Msg, link::RouteStopMsg> && stop++ == lose_stop;
      for (const link::Frame& f : send(message, lose)) have = ack.decode(f) || have;
    });
    REQUIRE(have);
    return ack;
  }
};

}  // namespace

TEST_CASE("a route handed over is taken with the CRC the bridge computed", "[serial][route]") {
  const hil::RouteHandover h(testing::twoLegTestRoute(), mission());
  CHECK(h.commit().num_stops == 3);
  CHECK(h.commit().tube_radius_m == 10);
  Board board;
  const link::RouteAckMsg ack = board.handOver(h);
  CHECK(ack.route_crc == h.crc());
  CHECK(h.answer(ack) == hil::RouteHandover::Answer::kAccepted);
}

TEST_CASE("a frame lost in a transfer is sent again, then taken", "[serial][route]") {
  const hil::RouteHandover h(testing::twoLegTestRoute(), mission());
  Board board;
  const link::RouteAckMsg lost = board.handOver(h, 1);
  CHECK(lost.result == link::RouteAckMsg::kCrcMismatch);
  CHECK(h.answer(lost) == hil::RouteHandover::Answer::kResend);
  CHECK(h.answer(board.handOver(h)) == hil::RouteHandover::Answer::kAccepted);
}

TEST_CASE("a board in flight keeps its route; a refusal for good is told apart",
          "[serial][route]") {
  const hil::RouteHandover h(testing::twoLegTestRoute(), mission());
  Board board;
  REQUIRE(h.answer(board.handOver(h)) == hil::RouteHandover::Answer::kAccepted);
  link::StateMsg state;  // at stop A, on the ground: the flight begins (the ESCs arm)
  state.utime = 0;
  state.boot_id = 7;
  state.on_ground = 1;
  REQUIRE_FALSE(board.send(state).empty());
  const link::RouteAckMsg locked = board.handOver(h);
  CHECK(locked.result == link::RouteAckMsg::kLocked);
  CHECK(h.answer(locked) == hil::RouteHandover::Answer::kLocked);
  link::RouteAckMsg other;  // taken, but not the route sent: not this one
  other.result = link::RouteAckMsg::kAccepted;
  other.route_crc = h.crc() ^ 1;
  CHECK(h.answer(other) == hil::RouteHandover::Answer::kResend);
  other.result = link::RouteAckMsg::kPlanError;
  CHECK(h.answer(other) == hil::RouteHandover::Answer::kRefused);
  other.result = link::RouteAckMsg::kSetupError;
  CHECK(h.answer(other) == hil::RouteHandover::Answer::kRefused);
}

TEST_CASE("the mission's settings are under the route's CRC", "[serial][route]") {
  const hil::RouteHandover a(testing::twoLegTestRoute(), mission());
  airtube::mission_t seed = mission();
  seed.profile = 1;
  airtube::mission_t wider = mission();
  wider.tube_radius_m = 12;
  CHECK(hil::RouteHandover(testing::twoLegTestRoute(), seed).crc() != a.crc());
  CHECK(hil::RouteHandover(testing::twoLegTestRoute(), wider).crc() != a.crc());
  CHECK(hil::RouteHandover(testing::twoLegTestRoute(), mission()).crc() == a.crc());
}
