// The flight computer over the serial link, on buffers: route hand-over with its CRC, states
// answered with a DShot command and a status, repeats, refusals, the route lock in flight, a
// forged far-future state, a restart of the state source, and the failsafe on the firmware's
// own clock when states stop.
#include <catch2/catch.hpp>
#include <cstring>
#include <vector>

#include "airtube/firmware/app/flight_computer.hpp"
#include "airtube/firmware/esc/dshot.hpp"
#include "airtube/firmware/link/route_transfer.hpp"

using namespace airtube;

namespace {

// The board's 25 MHz tick counter: every read advances it by 1000 ticks (40 us), and a test can
// jump it forward (time passing without states).
std::uint32_t g_ticks = 0;
std::uint32_t fakeTicks() {
  return g_ticks += 1000;
}
constexpr std::uint32_t kHz = 25000000;

template <typename Msg>
std::vector<std::uint8_t> frameOf(const Msg& m, std::uint8_t seq) {
  std::uint8_t payload[link::kMaxPayload];
  const std::size_t n = m.encode(payload, sizeof payload);
  std::vector<std::uint8_t> out(link::kMaxFrame);
  out.resize(link::encodeFrame(Msg::kId, seq, payload, n, out.data(), out.size()));
  return out;
}

std::vector<link::Frame> decodeAll(const std::vector<std::uint8_t>& bytes, std::size_t n) {
  link::FrameDecoder d;
  std::vector<link::Frame> frames;
  link::Frame f;
  for (std::size_t i = 0; i < n; ++i) {
    if (d.push(bytes[i], f)) frames.push_back(f);
  }
  return frames;
}

std::vector<link::Frame> run(app::FlightComputer<double>& fc, const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(4096);
  const std::size_t n = fc.onBytes(in.data(), in.size(), out.data(), out.size());
  return decodeAll(out, n);
}

std::vector<link::Frame> tick(app::FlightComputer<double>& fc) {
  std::vector<std::uint8_t> out(4096);
  const std::size_t n = fc.onTick(out.data(), out.size());
  return decodeAll(out, n);
}

/// The bridge's side of the route: A -> B, 2 km east, 10 m tube.
struct Route {
  route::RouteDescription d;
  link::RouteCommitMsg commit;
  Route() {
    d.num_stops = 2;
    d.limits.cruise_speed_mps = 30;
    d.stop[1].x = 2000;
    std::strcpy(d.stop_name[0], "A");
    std::strcpy(d.stop_name[1], "B");
    commit.num_stops = 2;
    commit.tube_radius_m = 10;
    commit.route_crc = link::routeCrc32(d, commit);
  }
  /// Every frame of the hand-over; `skip_stop` leaves one ROUTE_STOP out (a lost frame).
  std::vector<std::uint8_t> frames(std::uint8_t& seq, int skip_stop = -1) const {
    std::vector<std::uint8_t> in = frameOf(link::limitsMessage(d), seq++);
    for (int i = 0; i < d.num_stops; ++i) {
      const std::vector<std::uint8_t> f = frameOf(link::stopMessage(d, i), seq++);
      if (i != skip_stop) in.insert(in.end(), f.begin(), f.end());
    }
    const std::vector<std::uint8_t> c = frameOf(commit, seq++);
    in.insert(in.end(), c.begin(), c.end());
    return in;
  }
};

link::RouteAckMsg ackOf(const std::vector<link::Frame>& frames) {
  REQUIRE(frames.size() == 1);
  link::RouteAckMsg ack;
  REQUIRE(ack.decode(frames[0]));
  return ack;
}

struct Answer {
  link::CommandMsg command;
  link::StatusMsg status;
};

Answer answerOf(const std::vector<link::Frame>& frames) {
  REQUIRE(frames.size() == 2);
  Answer a;
  REQUIRE(a.command.decode(frames[0]));
  REQUIRE(a.status.decode(frames[1]));
  return a;
}

link::StateMsg stateAt(std::int64_t k, std::uint32_t boot_id = 7) {
  link::StateMsg s;
  s.utime = k * 100000;
  s.boot_id = boot_id;
  return s;
}

}  // namespace

TEST_CASE("the flight computer takes a route over the link and answers states", "[app]") {
  static app::FlightComputer<double> fc;
  fc.init(app::Clock{&fakeTicks, kHz});
  std::uint8_t seq = 0;
  // A state before any route: refused and counted.
  CHECK(run(fc, frameOf(stateAt(0), seq++)).empty());
  CHECK(fc.core().counters().no_route_states == 1);

  // A hand-over that lost a ROUTE_STOP frame: the CRCs differ, the route is not taken.
  const Route r;
  link::RouteAckMsg ack = ackOf(run(fc, r.frames(seq, /*skip_stop=*/1)));
  CHECK(ack.result == link::RouteAckMsg::kCrcMismatch);
  CHECK(ack.route_crc != r.commit.route_crc);
  CHECK_FALSE(fc.routeReady());
  // Sent again whole: the CRCs match, the plan is built and the controller set up.
  ack = ackOf(run(fc, r.frames(seq)));
  CHECK(ack.result == link::RouteAckMsg::kAccepted);
  CHECK(ack.route_crc == r.commit.route_crc);
  CHECK(ack.plan_error == 0);
  CHECK(ack.setup_error == 0);
  CHECK(ack.plan_duration_s > 60);
  CHECK(ack.precision_bytes == 8);
  REQUIRE(fc.routeReady());
  CHECK(fc.core().controller().config().tube_frame == control::TubeFrame::kWorld);

  // First states: the arming sequence (stop frames), then throttle near hover.
  link::StateMsg s;
  for (int k = 0; k < 6; ++k) {
    s = stateAt(k);
    const Answer a = answerOf(run(fc, frameOf(s, seq++)));
    CHECK(a.command.state_utime == s.utime);
    CHECK(a.status.step_ticks == 1000);  // one fakeTicks() call before and after the step
    CHECK(a.status.tick_hz == kHz);
    CHECK(a.status.rung == static_cast<std::uint8_t>(app::Rung::kNominal));
    CHECK(a.status.phase == static_cast<std::uint8_t>(app::Phase::kFlying));
    esc::DshotFrame d;
    REQUIRE(esc::decodeDshot(a.command.dshot[0], d));
    if (k < 5) {
      CHECK(d.kind == esc::DshotKind::kStop);
      CHECK(a.command.armed == 0);
    } else {
      CHECK(d.kind == esc::DshotKind::kThrottle);
      CHECK(a.command.armed == 1);
      CHECK(esc::ThrustCurve{}.forceAt(d.value) > 1900);  // take-off: a little over hover
    }
  }
  // A repeated state gets the same answer without a second solve; an older one is refused.
  const Answer again = answerOf(run(fc, frameOf(s, seq++)));
  CHECK(again.command.state_utime == s.utime);
  CHECK(fc.steps() == 6);
  CHECK(run(fc, frameOf(stateAt(1), seq++)).empty());
  CHECK(fc.core().intakeCounters().old == 1);

  // Routes are locked while armed: a new hand-over is refused, the flight goes on.
  ack = ackOf(run(fc, r.frames(seq)));
  CHECK(ack.result == link::RouteAckMsg::kLocked);
  CHECK(fc.routeMessagesRefused() >= 3);
  CHECK(fc.core().phase() == app::Phase::kFlying);

  // One forged state an hour ahead: refused; the next real state is flown.
  CHECK(run(fc, frameOf(stateAt(36000), seq++)).empty());
  CHECK(fc.core().intakeCounters().ahead == 1);
  const Answer next = answerOf(run(fc, frameOf(stateAt(6), seq++)));
  CHECK(next.command.state_utime == 600000);
  CHECK(next.command.armed == 1);
  CHECK(fc.steps() == 7);

  // A corrupted frame never reaches the application.
  std::vector<std::uint8_t> bad = frameOf(stateAt(7), seq++);
  bad[10] ^= 1;
  CHECK(run(fc, bad).empty());
  CHECK(fc.linkCounters().bad_crc == 1);
}

TEST_CASE("the route commit's tube frame sets up the controller's tube", "[app]") {
  static app::FlightComputer<double> fc;
  fc.init(app::Clock{&fakeTicks, kHz});
  std::uint8_t seq = 0;
  Route r;
  r.commit.tube_frame = 1;
  r.commit.route_crc = link::routeCrc32(r.d, r.commit);
  REQUIRE(ackOf(run(fc, r.frames(seq))).result == link::RouteAckMsg::kAccepted);
  CHECK(fc.core().controller().config().tube_frame == control::TubeFrame::kPath);
}

TEST_CASE("the firmware's own clock runs the failsafe when states stop", "[app][failsafe]") {
  static app::FlightComputer<double> fc;
  fc.init(app::Clock{&fakeTicks, kHz});
  std::uint8_t seq = 0;
  const Route r;
  REQUIRE(ackOf(run(fc, r.frames(seq))).result == link::RouteAckMsg::kAccepted);
  for (int k = 0; k < 20; ++k) answerOf(run(fc, frameOf(stateAt(k), seq++)));
  // Ticks while states arrive: nothing to send.
  CHECK(tick(fc).empty());
  // 0.15 s without a state: not stale yet, but the ESCs need frames: the last COMMAND again,
  // unchanged (the same state time, the same words), and nothing else.
  g_ticks += kHz / 100 * 15;
  const std::vector<link::Frame> refresh = tick(fc);
  REQUIRE(refresh.size() == 1);
  link::CommandMsg again;
  REQUIRE(again.decode(refresh[0]));
  CHECK(again.state_utime == 19 * 100000);
  CHECK(fc.commandRefreshes() == 1);
  // 0.4 s without a state: the tick answers with the open-loop descent, flagged as from the
  // firmware's clock, below m g.
  g_ticks += kHz / 100 * 25;
  const Answer a = answerOf(tick(fc));
  CHECK(a.status.rung == static_cast<std::uint8_t>(app::Rung::kOpenLoopDescent));
  CHECK((a.status.flags & link::StatusMsg::kFromTick) != 0);
  CHECK(a.command.state_utime == 19 * 100000);
  esc::DshotFrame d;
  REQUIRE(esc::decodeDshot(a.command.dshot[0], d));
  const double force_n = esc::ThrustCurve{}.forceAt(d.value);
  CHECK(force_n < 800 * 9.81 / 4);
  // The descent law's vertical acceleration is bounded (3 m/s^2): never a free fall.
  CHECK(force_n > (9.81 - 3.0) / 9.81 * 800 * 9.81 / 4 - 1.0);
  // States back within 2 s: the route is flown again.
  const Answer back = answerOf(run(fc, frameOf(stateAt(20), seq++)));
  CHECK(back.status.rung == static_cast<std::uint8_t>(app::Rung::kNominal));
  CHECK(fc.core().counters().stale_recoveries == 1);
  // States stop for good: past the open-loop bound (30 s) the overrun is counted, and the
  // motors keep the descent's thrust (no state says the vehicle is on the ground).
  for (int i = 0; i < 320; ++i) {
    g_ticks += kHz / 10;
    tick(fc);
  }
  CHECK(fc.core().rung() == app::Rung::kOpenLoopDescent);
  CHECK(fc.core().phase() == app::Phase::kFlying);
  CHECK(fc.core().counters().open_loop_descents == 2);
  CHECK(fc.core().counters().open_loop_overruns == 1);
  g_ticks += kHz / 10;
  const Answer still = answerOf(tick(fc));
  CHECK(still.command.armed == 1);
}

TEST_CASE("a restarted state source is flown again from the start after its run id confirms",
          "[app]") {
  static app::FlightComputer<double> fc;
  fc.init(app::Clock{&fakeTicks, kHz});
  std::uint8_t seq = 0;
  const Route r;
  REQUIRE(ackOf(run(fc, r.frames(seq))).result == link::RouteAckMsg::kAccepted);
  // On the ground, in the arming sequence: the core's own record of the ground.
  for (int k = 0; k < 4; ++k) answerOf(run(fc, frameOf(stateAt(k, 7), seq++)));
  // The simulator restarts: run id 8, time from 0. Two states are refused (a forged message
  // with another id cannot take over), the third starts the flight again: arming first.
  CHECK(run(fc, frameOf(stateAt(0, 8), seq++)).empty());
  CHECK(run(fc, frameOf(stateAt(0, 8), seq++)).empty());  // a retry of the same state counts
  const Answer a = answerOf(run(fc, frameOf(stateAt(1, 8), seq++)));
  CHECK(fc.core().counters().restarts == 1);
  CHECK(a.command.armed == 0);  // the arming sequence again
  CHECK(a.command.state_utime == 100000);
  // The old run's states are now refused.
  CHECK(run(fc, frameOf(stateAt(5, 7), seq++)).empty());
  CHECK(fc.core().intakeCounters().other_run == 3);
}

TEST_CASE("route frames that do not decode are dropped, a bad route is refused with its reason",
          "[app]") {
  // A board without a tick counter: the answers carry zero times, and its stack report.
  static app::FlightComputer<double> fc;
  fc.init(app::Clock{}, [] { return std::uint32_t{12345}; });
  std::uint8_t seq = 0;
  // Each route message with a payload one byte long: dropped, nothing answered, nothing staged.
  for (const link::MessageId id : {link::MessageId::kRouteLimits, link::MessageId::kRouteStop,
                                   link::MessageId::kRouteVia, link::MessageId::kRouteCommit}) {
    const std::uint8_t payload[1] = {0};
    std::vector<std::uint8_t> in(link::kMaxFrame);
    in.resize(link::encodeFrame(id, seq++, payload, 1, in.data(), in.size()));
    INFO("message id " << static_cast<int>(id));
    CHECK(run(fc, in).empty());
  }
  CHECK_FALSE(fc.routeReady());
  CHECK(fc.payloadsRejected() == 4);
  // A state and a telemetry frame that do not decode, and a message only the firmware sends:
  // rejected and counted; a telemetry frame that decodes is taken (nothing to answer).
  for (const link::MessageId id :
       {link::MessageId::kState, link::MessageId::kTelemetry, link::MessageId::kStatus}) {
    const std::uint8_t payload[1] = {0};
    std::vector<std::uint8_t> in(link::kMaxFrame);
    in.resize(link::encodeFrame(id, seq++, payload, 1, in.data(), in.size()));
    CHECK(run(fc, in).empty());
  }
  CHECK(fc.payloadsRejected() == 7);
  CHECK(run(fc, frameOf(link::TelemetryMsg{}, seq++)).empty());
  CHECK(fc.payloadsRejected() == 7);
  // A stop index past the route's capacity and a via point past a leg's: refused when staged.
  link::RouteStopMsg far_stop;
  far_stop.index = route::kMaxStops;
  std::strcpy(far_stop.name, "X");
  CHECK(run(fc, frameOf(far_stop, seq++)).empty());
  link::RouteViaMsg far_via;
  far_via.via = route::kMaxViaPerLeg;
  CHECK(run(fc, frameOf(far_via, seq++)).empty());

  // Two stops at one place: the plan does not build, and the bridge is told why.
  Route same_place;
  same_place.d.stop[1].x = 0;
  same_place.commit.route_crc = link::routeCrc32(same_place.d, same_place.commit);
  link::RouteAckMsg ack = ackOf(run(fc, same_place.frames(seq)));
  CHECK(ack.result == link::RouteAckMsg::kPlanError);
  CHECK(ack.plan_error == static_cast<std::uint8_t>(route::PlanError::kDuplicateStop));
  CHECK_FALSE(fc.routeReady());
  // A tube narrower than the vehicle: the controller does not set up.
  Route narrow;
  narrow.commit.tube_radius_m = 0.5;
  narrow.commit.route_crc = link::routeCrc32(narrow.d, narrow.commit);
  ack = ackOf(run(fc, narrow.frames(seq)));
  CHECK(ack.result == link::RouteAckMsg::kSetupError);
  CHECK(ack.setup_error == static_cast<std::uint8_t>(control::SetupError::kBadTube));
  CHECK_FALSE(fc.routeReady());

  // The seed's weights and the contouring controller, as the commit's options ask.
  Route seed_contouring;
  seed_contouring.commit.profile = 1;
  seed_contouring.commit.controller = 1;
  seed_contouring.commit.route_crc = link::routeCrc32(seed_contouring.d, seed_contouring.commit);
  ack = ackOf(run(fc, seed_contouring.frames(seq)));
  REQUIRE(ack.result == link::RouteAckMsg::kAccepted);
  CHECK(fc.core().controller().contouring());
  CHECK(fc.core().controller().config().weights.r_force == control::seedWeights().r_force);
  const Answer a = answerOf(run(fc, frameOf(stateAt(0), seq++)));
  CHECK(a.status.step_ticks == 0);
  CHECK(a.status.stack_peak_bytes == 12345);
  CHECK(a.status.flags == 0);  // no fallback, hold, rejection, tick or landing
  // Signed links asked for without a key: no key, so nothing is taken, signed or not.
  using Security = app::FlightComputer<double>::Security;
  fc.configureSecurity(Security::kInsecure, nullptr);
  CHECK(fc.security() == Security::kInsecure);
  fc.configureSecurity(Security::kSigned, nullptr);
  CHECK(fc.security() == Security::kNoKey);
  CHECK(run(fc, frameOf(stateAt(1), seq++)).empty());
}
