// The flight computer application over the serial link, on buffers: route set-up, a state
// answered with a DShot command and a status, repeats, refusals.
#include <catch2/catch.hpp>
#include <cstring>
#include <vector>

#include "airtube/firmware/app/flight_computer.hpp"
#include "airtube/firmware/esc/dshot.hpp"

using namespace airtube;

namespace {

std::uint32_t g_ticks = 0;
std::uint32_t fakeTicks() { return g_ticks += 1000; }

template <typename Msg>
std::vector<std::uint8_t> frameOf(const Msg& m, std::uint8_t seq) {
  std::uint8_t payload[link::kMaxPayload];
  const std::size_t n = m.encode(payload, sizeof payload);
  std::vector<std::uint8_t> out(link::kMaxFrame);
  out.resize(link::encodeFrame(Msg::kId, seq, payload, n, out.data(), out.size()));
  return out;
}

std::vector<link::Frame> run(app::FlightComputer<double>& fc, const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(4096);
  const std::size_t n = fc.onBytes(in.data(), in.size(), out.data(), out.size());
  link::FrameDecoder d;
  std::vector<link::Frame> frames;
  link::Frame f;
  for (std::size_t i = 0; i < n; ++i) {
    if (d.push(out[i], f)) frames.push_back(f);
  }
  return frames;
}

}  // namespace

TEST_CASE("the flight computer takes a route over the link and answers states", "[app]") {
  static app::FlightComputer<double> fc;
  fc.init(app::Clock{&fakeTicks, 25000000});
  std::uint8_t seq = 0;
  // A state before any route: refused.
  link::StateMsg s;
  s.utime = 0;
  CHECK(run(fc, frameOf(s, seq++)).empty());
  CHECK(fc.payloadsRejected() == 1);

  link::RouteLimitsMsg limits;
  limits.cruise_speed_mps = 30;
  link::RouteStopMsg a, b;
  a.index = 0;
  std::strcpy(a.name, "A");
  b.index = 1;
  b.x_m = 2000;
  std::strcpy(b.name, "B");
  link::RouteCommitMsg commit;
  commit.num_stops = 2;
  commit.tube_radius_m = 10;
  std::vector<std::uint8_t> in = frameOf(limits, seq++);
  for (const auto& part : {frameOf(a, seq++), frameOf(b, seq++), frameOf(commit, seq++)}) {
    in.insert(in.end(), part.begin(), part.end());
  }
  const std::vector<link::Frame> ack_frames = run(fc, in);
  REQUIRE(ack_frames.size() == 1);
  link::RouteAckMsg ack;
  REQUIRE(ack.decode(ack_frames[0]));
  CHECK(ack.plan_error == 0);
  CHECK(ack.setup_error == 0);
  CHECK(ack.plan_duration_s > 60);
  CHECK(ack.precision_bytes == 8);

  // First states: the arming sequence (stop frames), then throttle near hover.
  for (int k = 0; k < 6; ++k) {
    s.utime = k * 100000;
    const std::vector<link::Frame> out = run(fc, frameOf(s, seq++));
    REQUIRE(out.size() == 2);
    link::CommandMsg c;
    link::StatusMsg st;
    REQUIRE(c.decode(out[0]));
    REQUIRE(st.decode(out[1]));
    CHECK(c.state_utime == s.utime);
    CHECK(st.step_ticks == 1000);  // one fakeTicks() call before and after the step
    CHECK(st.tick_hz == 25000000);
    esc::DshotFrame d;
    REQUIRE(esc::decodeDshot(c.dshot[0], d));
    if (k < 5) {
      CHECK(d.kind == esc::DshotKind::kStop);
      CHECK(c.armed == 0);
    } else {
      CHECK(d.kind == esc::DshotKind::kThrottle);
      CHECK(c.armed == 1);
      // Take-off: a little more than hover.
      CHECK(esc::ThrustCurve{}.forceAt(d.value) > 1900);
    }
  }
  // A repeated state gets the same answer; an older one is refused.
  const std::vector<link::Frame> again = run(fc, frameOf(s, seq++));
  REQUIRE(again.size() == 2);
  link::CommandMsg c1;
  REQUIRE(c1.decode(again[0]));
  CHECK(c1.state_utime == s.utime);
  CHECK(fc.steps() == 6);
  link::StateMsg old = s;
  old.utime = 100000;
  CHECK(run(fc, frameOf(old, seq++)).empty());
  // A corrupted frame never reaches the application.
  std::vector<std::uint8_t> bad = frameOf(s, seq++);
  bad[10] ^= 1;
  CHECK(run(fc, bad).empty());
  CHECK(fc.linkCounters().bad_crc == 1);
}
