// The edges every payload decoder and every name table shares: a buffer too small to encode
// into, a frame of another message, a payload a byte short or long, each field out of its range;
// and the names and counters of every verdict, rung and phase (the logs and status texts read
// them), with the value past the last one named "unknown" rather than read out of a table.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>

#include "airtube/firmware/app/flight_core.hpp"
#include "airtube/firmware/app/state_intake.hpp"
#include "airtube/firmware/link/frame_authenticator.hpp"
#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/firmware/link/route_transfer.hpp"
#include "airtube/firmware/link/signature.hpp"

using namespace airtube;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The frame a receiver would hand to decode(): the message's id and its encoded payload.
template <typename Msg>
link::Frame frameOf(const Msg& m) {
  link::Frame f;
  f.id = static_cast<std::uint8_t>(Msg::kId);
  const std::size_t n = m.encode(f.payload, sizeof(f.payload));
  REQUIRE(n > 0);
  f.size = static_cast<std::uint8_t>(n);
  return f;
}

/// The edges of one message type, from a valid sample `m`.
template <typename Msg>
void checkEdges(const Msg& m, const char* name) {
  INFO(name);
  link::Frame f = frameOf(m);
  const std::size_t n = f.size;
  Msg decoded;
  CHECK(decoded.decode(f));
  // Encoding into one byte less than the payload needs writes nothing and says so.
  std::uint8_t small[link::kMaxPayload] = {};
  CHECK(m.encode(small, n - 1) == 0);
  // Another message's id: not this message, whatever the bytes.
  link::Frame other = f;
  other.id = static_cast<std::uint8_t>(f.id + 1);
  CHECK_FALSE(decoded.decode(other));
  // A byte short, a byte long.
  link::Frame shorter = f;
  shorter.size = static_cast<std::uint8_t>(n - 1);
  CHECK_FALSE(decoded.decode(shorter));
  link::Frame longer = f;
  longer.size = static_cast<std::uint8_t>(n + 1);
  CHECK_FALSE(decoded.decode(longer));
}

/// decode() of `m` after `spoil` changed one field: refused, and the message left as it was.
template <typename Msg, typename Spoil>
void checkRefused(const Msg& valid, Spoil spoil, const char* what) {
  INFO(what);
  Msg m = valid;
  spoil(m);
  const link::Frame f = frameOf(m);
  Msg decoded = valid;
  CHECK_FALSE(decoded.decode(f));
  link::Frame again = frameOf(decoded);
  CHECK(std::memcmp(again.payload, frameOf(valid).payload, again.size) == 0);
}

link::RouteStopMsg namedStop() {
  link::RouteStopMsg m;
  m.index = 1;
  m.x_m = 100;
  m.y_m = -50;
  std::strcpy(m.name, "B");
  return m;
}

}  // namespace

TEST_CASE("every payload: too small a buffer, another id, a byte short or long are refused",
          "[link][edges]") {
  checkEdges(link::StateMsg{}, "state");
  checkEdges(link::CommandMsg{}, "command");
  checkEdges(link::StatusMsg{}, "status");
  checkEdges(link::TelemetryMsg{}, "telemetry");
  checkEdges(link::SessionChallengeMsg{}, "session challenge");
  checkEdges(link::SessionOpenMsg{}, "session open");
  checkEdges(link::RouteLimitsMsg{}, "route limits");
  checkEdges(namedStop(), "route stop");
  checkEdges(link::RouteViaMsg{}, "route via");
  checkEdges(link::RouteCommitMsg{}, "route commit");
  checkEdges(link::RouteAckMsg{}, "route ack");
}

TEST_CASE("payload fields out of their range are refused at the boundary", "[link][edges]") {
  checkRefused(
      link::TelemetryMsg{}, [](auto& m) { m.armed_mask = 0x10; }, "a fifth ESC armed");
  checkRefused(
      link::StatusMsg{}, [](auto& m) { m.security = 3; }, "an unknown security mode");
  for (int i = 0; i < 10; ++i) {
    checkRefused(
        link::RouteLimitsMsg{},
        [i](auto& m) {
          double* fields[] = {&m.cruise_altitude_m,
                              &m.cruise_speed_mps,
                              &m.max_accel_mps2,
                              &m.max_climb_mps,
                              &m.dwell_s,
                              &m.drag_per_mass_1pm,
                              &m.forecast_wind_east_mps,
                              &m.forecast_wind_north_mps,
                              &m.tilt_limit_deg,
                              &m.tilt_margin_deg};
          *fields[i] = kNaN;
        },
        "a NaN route limit");
  }
  checkRefused(
      link::RouteViaMsg{}, [](auto& m) { m.x_m = kNaN; }, "a via point at NaN east");
  checkRefused(
      link::RouteViaMsg{}, [](auto& m) { m.y_m = kNaN; }, "a via point at NaN north");
  checkRefused(
      link::RouteViaMsg{}, [](auto& m) { m.z_m = kNaN; }, "a via point at NaN height");
  checkRefused(
      namedStop(), [](auto& m) { m.y_m = kNaN; }, "a stop at NaN north");
  checkRefused(
      namedStop(),
      [](auto& m) {
        m.name[1] = 0x7f;
        m.name[2] = 0;
      },
      "a control byte");
  checkRefused(
      link::RouteCommitMsg{}, [](auto& m) { m.tube_radius_m = kNaN; }, "a NaN tube");
  checkRefused(
      link::RouteCommitMsg{}, [](auto& m) { m.attitude_limit_deg = kNaN; }, "a NaN attitude limit");
  checkRefused(
      link::RouteCommitMsg{}, [](auto& m) { m.landing_tolerance_m = kNaN; },
      "a NaN landing tolerance");
  checkRefused(
      link::RouteAckMsg{}, [](auto& m) { m.result = link::RouteAckMsg::kSetupError + 1; },
      "an unknown route result");
  // The largest values in range still decode.
  link::TelemetryMsg all_armed;
  all_armed.armed_mask = 0x0F;
  link::TelemetryMsg t;
  CHECK(t.decode(frameOf(all_armed)));
  link::RouteAckMsg setup_error;
  setup_error.result = link::RouteAckMsg::kSetupError;
  link::RouteAckMsg a;
  CHECK(a.decode(frameOf(setup_error)));
}

TEST_CASE("every verdict, phase, rung and route result has a name of its own; past them, unknown",
          "[link][app][names]") {
  std::set<std::string> verdicts;
  link::AuthCounters counters;
  for (int v = 0; v <= static_cast<int>(link::AuthVerdict::kOutOfWindow); ++v) {
    const auto verdict = static_cast<link::AuthVerdict>(v);
    verdicts.insert(link::toString(verdict));
    counters.count(verdict);
  }
  CHECK(verdicts.size() == 6);
  CHECK(verdicts.count("?") == 0);
  CHECK(counters.accepted == 1);
  CHECK(counters.unsigned_messages == 1);
  CHECK(counters.bad_signature == 1);
  CHECK(counters.wrong_sender == 1);
  CHECK(counters.replayed == 1);
  CHECK(counters.out_of_window == 1);
  CHECK(counters.dropped() == 5);
  // A value no sender can produce is named as such and counted nowhere.
  const auto bogus = static_cast<link::AuthVerdict>(200);
  CHECK(std::string(link::toString(bogus)) == "?");
  counters.count(bogus);
  CHECK(counters.dropped() == 5);
  CHECK(counters.accepted == 1);

  auto names = [](auto first, auto last) {
    std::set<std::string> out;
    for (int v = static_cast<int>(first); v <= static_cast<int>(last); ++v) {
      out.insert(app::toString(static_cast<decltype(first)>(v)));
    }
    return out;
  };
  const auto phases = names(app::Phase::kNoRoute, app::Phase::kDisarmed);
  CHECK(phases.size() == 6);
  const auto rungs = names(app::Rung::kNominal, app::Rung::kDisarmed);
  CHECK(rungs.size() == 7);
  const auto loads = names(app::RouteLoad::kOk, app::RouteLoad::kNavConfig);
  CHECK(loads.size() == 5);
  const auto intake = names(app::IntakeVerdict::kAccepted, app::IntakeVerdict::kBadTime);
  CHECK(intake.size() == 8);
  for (const auto* set : {&phases, &rungs, &loads, &intake}) CHECK(set->count("unknown") == 0);
  CHECK(std::string(app::toString(static_cast<app::Phase>(99))) == "unknown");
  CHECK(std::string(app::toString(static_cast<app::Rung>(99))) == "unknown");
  CHECK(std::string(app::toString(static_cast<app::RouteLoad>(99))) == "unknown");
  CHECK(std::string(app::toString(static_cast<app::IntakeVerdict>(99))) == "unknown");
}

TEST_CASE(
    "frames: a payload past the largest or a buffer a byte short writes nothing; an empty "
    "payload goes through, signed or not",
    "[link][edges]") {
  std::uint8_t key_bytes[link::kKeyBytes] = {};
  for (std::size_t i = 0; i < sizeof key_bytes; ++i) key_bytes[i] = static_cast<std::uint8_t>(i);
  link::SigningKey key;
  key.set(key_bytes);
  std::uint8_t payload[link::kMaxPayload + 1] = {};
  std::uint8_t out[link::kMaxFrame + 1] = {};
  const auto id = link::MessageId::kState;
  // Unsigned.
  CHECK(link::encodeFrame(id, 0, payload, link::kMaxPayload + 1, out, sizeof out) == 0);
  CHECK(link::encodeFrame(id, 0, payload, 10, out, 10 + link::kOverhead - 1) == 0);
  CHECK(link::encodeFrame(id, 0, payload, 10, out, 10 + link::kOverhead) == 10 + link::kOverhead);
  // Signed.
  const auto sender = link::SenderId::kBridge;
  CHECK(link::encodeSignedFrame(id, 0, payload, link::kMaxPayload + 1, key, sender, 1, out,
                                sizeof out) == 0);
  const std::size_t signed_size = 10 + link::kOverhead + link::kSignatureBytes;
  CHECK(link::encodeSignedFrame(id, 0, payload, 10, key, sender, 1, out, signed_size - 1) == 0);
  CHECK(link::encodeSignedFrame(id, 0, payload, 10, key, sender, 1, out, signed_size) ==
        signed_size);
  // A frame of no payload, unsigned then signed: decoded whole, the signature read after the
  // header.
  for (const bool is_signed : {false, true}) {
    INFO((is_signed ? "signed" : "unsigned"));
    const std::size_t n =
        is_signed ? link::encodeSignedFrame(id, 9, payload, 0, key, sender, 77, out, sizeof out)
                  : link::encodeFrame(id, 9, payload, 0, out, sizeof out);
    REQUIRE(n > 0);
    link::FrameDecoder decoder;
    link::Frame f;
    int frames = 0;
    for (std::size_t i = 0; i < n; ++i) frames += decoder.push(out[i], f) ? 1 : 0;
    CHECK(frames == 1);
    CHECK(f.size == 0);
    CHECK(f.seq == 9);
    CHECK(f.is_signed == is_signed);
    if (is_signed) CHECK(f.timestamp == 77);
  }
}

TEST_CASE(
    "the replay guard refuses a sender id past its table; an insecure authenticator "
    "takes every tag",
    "[link][edges]") {
  link::ReplayGuard guard;
  const auto unknown = static_cast<link::SenderId>(200);
  CHECK(guard.check(unknown, 100, 0) == link::AuthVerdict::kWrongSender);
  guard.accept(unknown, 100);  // nothing recorded: no slot of its own
  CHECK(guard.check(unknown, 100, 0) == link::AuthVerdict::kWrongSender);
  CHECK(guard.check(link::SenderId::kBridge, 100, 0) == link::AuthVerdict::kAccepted);
  // Without a key (an --insecure link) the session's opening is not judged by its tag.
  link::FrameAuthenticator insecure;
  insecure.configure(nullptr, link::SenderId::kBridge);
  link::Frame f;
  f.id = static_cast<std::uint8_t>(link::MessageId::kSessionOpen);
  CHECK(insecure.checkTag(f) == link::AuthVerdict::kAccepted);
  CHECK(insecure.counters().accepted == 1);
}

TEST_CASE(
    "the route's edges on the link: a name of every byte, a via point sent again, a leg "
    "counted past its capacity, a sync byte twice",
    "[link][edges]") {
  // A 47-character name (the 48th byte is its terminator) goes through whole.
  link::RouteStopMsg longest = namedStop();
  std::memset(longest.name, 'a', link::RouteStopMsg::kNameBytes - 1);
  longest.name[link::RouteStopMsg::kNameBytes - 1] = '\0';
  link::RouteStopMsg decoded;
  REQUIRE(decoded.decode(frameOf(longest)));
  CHECK(std::string(decoded.name) == std::string(link::RouteStopMsg::kNameBytes - 1, 'a'));
  // Via points 1 then 0 of one leg: the leg has two, whatever the order they came in.
  route::RouteDescription d;
  d.num_stops = 2;
  link::RouteViaMsg via;
  via.stop = 1;
  via.via = 1;
  REQUIRE(link::applyVia(via, d));
  via.via = 0;
  REQUIRE(link::applyVia(via, d));
  CHECK(d.num_via[1] == 2);
  // A description that claims more via points on a leg than it can hold: the route's CRC reads
  // only the capacity (no read past the leg's array).
  link::RouteCommitMsg commit;
  commit.num_stops = 2;
  route::RouteDescription full = d;
  full.num_via[1] = route::kMaxViaPerLeg;
  route::RouteDescription over = full;
  over.num_via[1] = route::kMaxViaPerLeg + 5;
  CHECK(link::routeCrc32(over, commit) == link::routeCrc32(full, commit));
  // A first sync byte twice before the second: the decoder takes the later one and the frame.
  std::uint8_t payload[4] = {1, 2, 3, 4};
  std::uint8_t bytes[link::kMaxFrame + 1] = {link::kSync0};
  const std::size_t n = link::encodeFrame(link::MessageId::kState, 3, payload, sizeof payload,
                                          bytes + 1, link::kMaxFrame);
  REQUIRE(n > 0);
  link::FrameDecoder decoder;
  link::Frame f;
  int frames = 0;
  for (std::size_t i = 0; i < n + 1; ++i) frames += decoder.push(bytes[i], f) ? 1 : 0;
  CHECK(frames == 1);
  CHECK(f.size == 4);
  CHECK(decoder.counters().bytes_skipped == 1);
}
