// The serial link: CRC check value, byte-exact frames from hil/PROTOCOL.md, and every kind of
// bad frame dropped and counted.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include <cstring>

#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/firmware/link/route_transfer.hpp"

using namespace airtube::link;

namespace {

std::vector<std::uint8_t> frameOf(MessageId id, std::uint8_t seq, const std::uint8_t* payload,
                                  std::size_t n) {
  std::vector<std::uint8_t> out(kMaxFrame);
  out.resize(encodeFrame(id, seq, payload, n, out.data(), out.size()));
  return out;
}

template <typename Msg>
std::vector<std::uint8_t> frameOf(const Msg& m, std::uint8_t seq) {
  std::uint8_t payload[kMaxPayload];
  const std::size_t n = m.encode(payload, sizeof payload);
  return frameOf(Msg::kId, seq, payload, n);
}

int feed(FrameDecoder& d, const std::vector<std::uint8_t>& bytes, Frame& last) {
  int frames = 0;
  for (std::uint8_t b : bytes) frames += d.push(b, last) ? 1 : 0;
  return frames;
}

}  // namespace

TEST_CASE("CRC-16/CCITT-FALSE check value", "[link]") {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK(crc16Ccitt(check, sizeof check) == 0x29B1);
}

TEST_CASE("frames match the byte-exact examples of PROTOCOL.md", "[link]") {
  TelemetryMsg t;
  t.utime = 1234500000;
  t.armed_mask = 0x0F;
  CHECK(frameOf(t, 7) == std::vector<std::uint8_t>{0xA5, 0x5A, 0x09, 0x04, 0x07, 0xA0, 0xF9, 0x94,
                                                   0x49, 0x00, 0x00, 0x00, 0x00, 0x0F, 0x53, 0x0A});
  SessionOpenMsg open;
  open.nonce = 0x0123456789ABCDEFull;
  CHECK(frameOf(open, 1) == std::vector<std::uint8_t>{0xA5, 0x5A, 0x08, 0x06, 0x01, 0xEF, 0xCD,
                                                      0xAB, 0x89, 0x67, 0x45, 0x23, 0x01, 0xCE,
                                                      0xE9});
  // The challenge: the same number and the count after it, and both decode to what was sent.
  SessionChallengeMsg challenge;
  challenge.nonce = open.nonce;
  challenge.sessions_opened = 3;
  const std::vector<std::uint8_t> cf = frameOf(challenge, 2);
  REQUIRE(cf.size() == 5 + 12 + 2);
  CHECK(cf[3] == 0x05);
  CHECK(cf[12] == 0x01);  // the high word's top byte ...
  CHECK(cf[13] == 0x03);  // ... then the count
  FrameDecoder challenge_decoder;
  Frame challenge_frame;
  bool got = false;
  for (std::uint8_t b : cf) got = challenge_decoder.push(b, challenge_frame) || got;
  REQUIRE(got);
  SessionChallengeMsg challenge_back;
  REQUIRE(challenge_back.decode(challenge_frame));
  CHECK(challenge_back.nonce == challenge.nonce);
  CHECK(challenge_back.sessions_opened == 3);
  CommandMsg c;
  c.state_utime = 100000;
  c.dshot[0] = 0x82C6;
  c.dshot[1] = 0x0606;
  c.dshot[2] = 0x0000;
  c.dshot[3] = 0xFFFF;
  c.armed = 1;
  CHECK(frameOf(c, 0) == std::vector<std::uint8_t>{0xA5, 0x5A, 0x11, 0x02, 0x00, 0xA0, 0x86, 0x01,
                                                   0x00, 0x00, 0x00, 0x00, 0x00, 0xC6, 0x82, 0x06,
                                                   0x06, 0x00, 0x00, 0xFF, 0xFF, 0x01, 0x96, 0xC6});
  StateMsg s;
  s.utime = 2500000;
  s.boot_id = 0x2A2B2C2D;
  const double x[12] = {1, -2, 100, 50, 0, 0, 0.01, -0.02, 0, 0, 0, 0};
  for (int i = 0; i < 12; ++i) s.x[i] = x[i];
  const std::vector<std::uint8_t> sf = frameOf(s, 200);
  // Computed independently (Python struct + a bitwise CRC-16), as printed in PROTOCOL.md.
  CHECK(sf == std::vector<std::uint8_t>{
                  0xA5, 0x5A, 0x6D, 0x01, 0xC8, 0xA0, 0x25, 0x26, 0x00, 0x00, 0x00, 0x00, 0x00,
                  0x2D, 0x2C, 0x2B, 0x2A, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F, 0x00,
                  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                  0x59, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x49, 0x40, 0x00, 0x00, 0x00,
                  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                  0x7B, 0x14, 0xAE, 0x47, 0xE1, 0x7A, 0x84, 0x3F, 0x7B, 0x14, 0xAE, 0x47, 0xE1,
                  0x7A, 0x94, 0xBF, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                  0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x5E, 0x94});
  // Round trip.
  FrameDecoder d;
  Frame f;
  REQUIRE(feed(d, sf, f) == 1);
  StateMsg back;
  REQUIRE(back.decode(f));
  CHECK(back.utime == 2500000);
  CHECK(back.boot_id == 0x2A2B2C2Du);
  CHECK(back.x[7] == -0.02);
}

TEST_CASE("CRC-32 check value and the route CRC of PROTOCOL.md", "[link]") {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  CHECK(crc32(check, sizeof check) == 0xCBF43926u);
  // Chained calls equal one call over the concatenation.
  CHECK(crc32(check + 4, 5, crc32(check, 4)) == 0xCBF43926u);
  airtube::route::RouteDescription d;
  d.num_stops = 2;
  d.limits.cruise_speed_mps = 30;
  d.stop[1].x = 2000;
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  RouteCommitMsg commit;
  commit.num_stops = 2;
  commit.tube_radius_m = 10;
  commit.route_crc = routeCrc32(d, commit);
  CHECK(commit.route_crc == 0xC65BB1EAu);  // zlib.crc32 over the same payloads
  CHECK(frameOf(commit, 3) ==
        std::vector<std::uint8_t>{0xA5, 0x5A, 0x1E, 0x13, 0x03, 0x02, 0x00, 0x00, 0x00, 0x00,
                                  0x00, 0x00, 0x00, 0x24, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00,
                                  0x00, 0x3E, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                                  0x40, 0xEA, 0xB1, 0x5B, 0xC6, 0x0A, 0x05});
  // The CRC does not depend on route_crc itself, and any change of content changes it.
  RouteCommitMsg other = commit;
  other.route_crc = 1;
  CHECK(routeCrc32(d, other) == commit.route_crc);
  d.stop[1].y = 1e-9;
  CHECK(routeCrc32(d, commit) != commit.route_crc);
  d.stop[1].y = 0;
  d.num_via[1] = 1;
  d.via[1][0] = airtube::route::Point3{1000, 0, 100};
  CHECK(routeCrc32(d, commit) != commit.route_crc);
}

TEST_CASE(
    "ROUTE_COMMIT's options byte: the profile in bit 0, the tube frame in bit 1, the controller "
    "in bit 2",
    "[link]") {
  RouteCommitMsg commit;
  commit.num_stops = 2;
  commit.profile = 1;
  commit.tube_frame = 1;
  commit.tube_radius_m = 10;
  std::uint8_t payload[kMaxPayload];
  REQUIRE(commit.encode(payload, sizeof payload) == 30);
  CHECK(payload[0] == 0x02);
  CHECK(payload[1] == 0x03);  // seed profile | path-frame tube
  FrameDecoder d;
  Frame f;
  REQUIRE(feed(d, frameOf(MessageId::kRouteCommit, 0, payload, 30), f) == 1);
  RouteCommitMsg back;
  REQUIRE(back.decode(f));
  CHECK(back.profile == 1);
  CHECK(back.tube_frame == 1);
  CHECK(back.controller == 0);
  // The contouring controller: bit 2.
  RouteCommitMsg contouring = commit;
  contouring.controller = 1;
  REQUIRE(contouring.encode(payload, sizeof payload) == 30);
  CHECK(payload[1] == 0x07);  // seed | path | contouring
  REQUIRE(feed(d, frameOf(MessageId::kRouteCommit, 1, payload, 30), f) == 1);
  REQUIRE(back.decode(f));
  CHECK(back.controller == 1);
  REQUIRE(commit.encode(payload, sizeof payload) == 30);
  // The frame is part of what the route CRC covers.
  airtube::route::RouteDescription route;
  route.num_stops = 2;
  RouteCommitMsg world = commit;
  world.tube_frame = 0;
  CHECK(routeCrc32(route, world) != routeCrc32(route, commit));
  RouteCommitMsg tracking = contouring;
  tracking.controller = 0;
  CHECK(routeCrc32(route, tracking) != routeCrc32(route, contouring));
  // An undefined bit is refused (bits 3-7), the message left as it was.
  payload[1] = 0x0B;
  REQUIRE(feed(d, frameOf(MessageId::kRouteCommit, 2, payload, 30), f) == 1);
  RouteCommitMsg refused;
  CHECK_FALSE(refused.decode(f));
  CHECK(refused.tube_frame == 0);
}

TEST_CASE("the decoder resynchronises after the other side restarts its sequence", "[link]") {
  TelemetryMsg t;
  t.utime = 1;
  FrameDecoder d;
  Frame f;
  for (int seq = 0; seq < 100; ++seq)
    REQUIRE(feed(d, frameOf(t, static_cast<std::uint8_t>(seq)), f) == 1);
  // The sender restarts at 0: 157 behind. One frame is refused, the next in order re-anchors.
  CHECK(feed(d, frameOf(t, 0), f) == 0);
  CHECK(feed(d, frameOf(t, 1), f) == 1);
  CHECK(feed(d, frameOf(t, 2), f) == 1);
  CHECK(d.counters().resyncs == 1);
  CHECK(d.counters().out_of_order == 1);
  // A single stale frame (a replay) does not re-anchor: the next in-order frame is taken.
  CHECK(feed(d, frameOf(t, 200), f) == 0);
  CHECK(feed(d, frameOf(t, 3), f) == 1);
  CHECK(d.counters().resyncs == 1);
}

TEST_CASE("the sequence window's edges: 127 ahead is newer, 128 ahead is the past", "[link]") {
  TelemetryMsg t;
  t.utime = 1;
  FrameDecoder d;
  Frame f;
  REQUIRE(feed(d, frameOf(t, 10), f) == 1);
  CHECK(feed(d, frameOf(t, static_cast<std::uint8_t>(10 + 128)), f) == 0);  // 128 ahead
  CHECK(d.counters().out_of_order == 1);
  CHECK(feed(d, frameOf(t, static_cast<std::uint8_t>(10 + 127)), f) == 1);  // 127 ahead
  CHECK(f.seq == static_cast<std::uint8_t>(10 + 127));
  CHECK(d.counters().resyncs == 0);
}

TEST_CASE("bad frames are dropped and counted, the stream resynchronises", "[link]") {
  TelemetryMsg t;
  t.utime = 5;
  t.armed_mask = 3;
  FrameDecoder d;
  Frame f;
  std::vector<std::uint8_t> good = frameOf(t, 1);
  // Noise before a frame.
  std::vector<std::uint8_t> stream = {0x00, 0xA5, 0x13, 0x5A};
  stream.insert(stream.end(), good.begin(), good.end());
  CHECK(feed(d, stream, f) == 1);
  CHECK(d.counters().bytes_skipped == 3);  // 00, 13, 5A (the lone A5 was taken for a sync)
  // A flipped payload bit: bad CRC.
  std::vector<std::uint8_t> bad = frameOf(t, 2);
  bad[8] ^= 0x10;
  CHECK(feed(d, bad, f) == 0);
  CHECK(d.counters().bad_crc == 1);
  // A length above 200.
  CHECK(feed(d, {0xA5, 0x5A, 0xF0, 0x04, 0x03}, f) == 0);
  CHECK(d.counters().bad_length == 1);
  // An unknown id with a correct CRC.
  const std::uint8_t payload[1] = {0};
  std::vector<std::uint8_t> unknown = frameOf(static_cast<MessageId>(0x7E), 3, payload, 1);
  CHECK(feed(d, unknown, f) == 0);
  CHECK(d.counters().unknown_id == 1);
  // A repeat and a frame from the past: out of order.
  CHECK(feed(d, frameOf(t, 4), f) == 1);
  CHECK(feed(d, frameOf(t, 4), f) == 0);
  CHECK(feed(d, frameOf(t, 200), f) == 0);  // 196 ahead = 60 behind
  CHECK(d.counters().out_of_order == 2);
  // Wrap-around is in order.
  FrameDecoder w;
  CHECK(feed(w, frameOf(t, 255), f) == 1);
  CHECK(feed(w, frameOf(t, 0), f) == 1);
  CHECK(d.counters().frames_ok == 2);
}

TEST_CASE("payloads of the wrong size or with NaN are refused", "[link]") {
  FrameDecoder d;
  Frame f;
  const std::uint8_t short_payload[4] = {1, 2, 3, 4};
  REQUIRE(feed(d, frameOf(MessageId::kState, 1, short_payload, 4), f) == 1);
  StateMsg s;
  CHECK_FALSE(s.decode(f));
  StateMsg nan_state;
  nan_state.x[3] = NAN;
  REQUIRE(feed(d, frameOf(nan_state, 2), f) == 1);
  CHECK_FALSE(s.decode(f));
  CommandMsg c;
  CHECK_FALSE(c.decode(f));  // a STATE frame is not a COMMAND
  RouteStopMsg stop;
  stop.index = 1;
  stop.name[0] = 'A';
  REQUIRE(feed(d, frameOf(stop, 3), f) == 1);
  RouteStopMsg back;
  REQUIRE(back.decode(f));
  CHECK(back.name[0] == 'A');
  CHECK(back.name[1] == '\0');
  // The name on the wire is its length, printable ASCII, then zeros: a byte left after the end
  // (the fuzzer's find) or a control character inside it is refused.
  std::uint8_t raw[kMaxPayload];
  const std::size_t stop_size = stop.encode(raw, sizeof raw);
  REQUIRE(stop_size == 66);
  const std::size_t name_at = 1 + 8 + 8 + 1;
  raw[name_at + 47] = 'x';
  REQUIRE(feed(d, frameOf(MessageId::kRouteStop, 4, raw, stop_size), f) == 1);
  CHECK_FALSE(back.decode(f));
  raw[name_at + 47] = 0;
  raw[name_at] = '\t';
  REQUIRE(feed(d, frameOf(MessageId::kRouteStop, 5, raw, stop_size), f) == 1);
  CHECK_FALSE(back.decode(f));
  raw[name_at] = 'B';
  REQUIRE(feed(d, frameOf(MessageId::kRouteStop, 6, raw, stop_size), f) == 1);
  REQUIRE(back.decode(f));
  CHECK(back.name[0] == 'B');
}

TEST_CASE("route messages at their bounds: a name filling every byte, NaN, one index past the end",
          "[link]") {
  FrameDecoder d;
  Frame f;
  RouteStopMsg stop;
  stop.index = 1;
  std::uint8_t raw[kMaxPayload];
  const std::size_t stop_size = stop.encode(raw, sizeof raw);
  const std::size_t len_at = 1 + 8 + 8;
  // 48 printable bytes: no room for the terminator the name must keep.
  raw[len_at] = RouteStopMsg::kNameBytes;
  for (int i = 0; i < RouteStopMsg::kNameBytes; ++i) raw[len_at + 1 + i] = 'x';
  REQUIRE(feed(d, frameOf(MessageId::kRouteStop, 1, raw, stop_size), f) == 1);
  RouteStopMsg back;
  CHECK_FALSE(back.decode(f));
  // 47 of them, then the zero: the longest name there is.
  raw[len_at] = RouteStopMsg::kNameBytes - 1;
  raw[len_at + RouteStopMsg::kNameBytes] = 0;
  REQUIRE(feed(d, frameOf(MessageId::kRouteStop, 2, raw, stop_size), f) == 1);
  CHECK(back.decode(f));
  // A coordinate that is not a number, east or north.
  for (int axis = 0; axis < 2; ++axis) {
    RouteStopMsg bad;
    bad.index = 1;
    (axis == 0 ? bad.x_m : bad.y_m) = NAN;
    REQUIRE(feed(d, frameOf(bad, static_cast<std::uint8_t>(3 + axis)), f) == 1);
    CHECK_FALSE(back.decode(f));
  }
  // Indices one past the route's capacity are refused; the last one is taken.
  airtube::route::RouteDescription route;
  RouteStopMsg last;
  last.index = airtube::route::kMaxStops - 1;
  CHECK(applyStop(last, route));
  last.index = airtube::route::kMaxStops;
  CHECK_FALSE(applyStop(last, route));
  RouteViaMsg via;
  via.stop = 1;
  via.via = airtube::route::kMaxViaPerLeg - 1;
  CHECK(applyVia(via, route));
  via.via = airtube::route::kMaxViaPerLeg;
  CHECK_FALSE(applyVia(via, route));
  via.via = 0;
  via.stop = airtube::route::kMaxStops;
  CHECK_FALSE(applyVia(via, route));
}

TEST_CASE(
    "the decoder's edges: the largest length, the ids next to the known ones, a read one "
    "past the payload",
    "[link]") {
  FrameDecoder d;
  Frame f;
  // One above the largest payload: refused at once, from its length byte.
  CHECK(feed(d, {0xA5, 0x5A, static_cast<std::uint8_t>(kMaxPayload + 1), 0x04, 0x03}, f) == 0);
  CHECK(d.counters().bad_length == 1);
  // The ids on either side of each known range, each with a correct CRC: unknown.
  const std::uint8_t payload[1] = {0};
  std::uint8_t seq = 1;
  for (const int id : {0x00, 0x07, 0x0F, 0x15}) {
    CHECK(feed(d, frameOf(static_cast<MessageId>(id), seq++, payload, 1), f) == 0);
  }
  CHECK(d.counters().unknown_id == 4);
  // A reader never reads past its payload: a byte after the last, or 8 bytes out of 7.
  const std::uint8_t bytes[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  PayloadReader four(bytes, 4);
  CHECK(four.u32() == 0x04030201u);
  CHECK(four.done());
  CHECK(four.u8() == 0);
  CHECK_FALSE(four.ok());
  PayloadReader seven(bytes, 7);
  CHECK(seven.i64() == 0);
  CHECK_FALSE(seven.ok());
}
