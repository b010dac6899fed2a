// The signed serial link: a signed frame byte for byte as hil/PROTOCOL.md gives it (computed
// independently with Python's hmac module), the receiver's verdict on every kind of bad frame,
// and the flight computer acting only on frames signed with its key: forged route and state
// frames dropped and counted, its own answers signed, and nothing acted on without a key.
#include <catch2/catch.hpp>
#include <cstring>
#include <vector>

#include "airtube/firmware/app/flight_computer.hpp"
#include "airtube/firmware/link/frame_authenticator.hpp"
#include "airtube/firmware/link/route_transfer.hpp"
#include "allocation_counter.hpp"
#include "test_key.hpp"

using namespace airtube;

namespace {

link::SigningKey keyOf(std::uint8_t first) {
  return test::keyCounting(first);
}

template <typename Msg>
std::vector<std::uint8_t> signedFrame(const Msg& m, const link::SigningKey& key,
                                      link::SenderId sender, std::uint64_t timestamp,
                                      std::uint8_t seq = 0) {
  std::uint8_t payload[link::kMaxPayload];
  const std::size_t n = m.encode(payload, sizeof payload);
  std::vector<std::uint8_t> out(link::kMaxFrame);
  out.resize(link::encodeSignedFrame(Msg::kId, seq, payload, n, key, sender, timestamp, out.data(),
                                     out.size()));
  return out;
}

template <typename Msg>
std::vector<std::uint8_t> unsignedFrame(const Msg& m, std::uint8_t seq = 0) {
  std::uint8_t payload[link::kMaxPayload];
  const std::size_t n = m.encode(payload, sizeof payload);
  std::vector<std::uint8_t> out(link::kMaxFrame);
  out.resize(link::encodeFrame(Msg::kId, seq, payload, n, out.data(), out.size()));
  return out;
}

std::vector<link::Frame> decode(const std::vector<std::uint8_t>& bytes, std::size_t n,
                                bool check_sequence = false) {
  link::FrameDecoder d;
  d.setSequenceCheck(check_sequence);
  std::vector<link::Frame> frames;
  link::Frame f;
  for (std::size_t i = 0; i < n; ++i) {
    if (d.push(bytes[i], f)) frames.push_back(f);
  }
  return frames;
}

std::uint32_t g_ticks = 0;
std::uint32_t fakeTicks() {
  return g_ticks += 1000;
}

using Fc = app::FlightComputer<double>;

/// Feeds bytes to the flight computer; the frames it wrote back.
std::vector<link::Frame> feed(Fc& fc, const std::vector<std::uint8_t>& in) {
  std::vector<std::uint8_t> out(8192);
  out.resize(fc.onBytes(in.data(), in.size(), out.data(), out.size()));
  return decode(out, out.size());
}

/// The challenge among frames the flight computer wrote (nonce 0 and false when none).
bool challengeIn(const std::vector<link::Frame>& frames, link::SessionChallengeMsg& out) {
  for (const link::Frame& f : frames) {
    if (out.decode(f)) return true;
  }
  return false;
}

/// The bridge's side of opening a session at timestamp t: the hello, the challenge, the
/// opening. Returns the opening's frame (what a recorder of the wire would keep).
std::vector<std::uint8_t> openSession(Fc& fc, const link::SigningKey& key, std::uint64_t t) {
  link::SessionChallengeMsg c;
  REQUIRE(challengeIn(
      feed(fc, signedFrame(link::SessionOpenMsg{}, key, link::SenderId::kBridge, t)), c));
  link::SessionOpenMsg open;
  open.nonce = c.nonce;
  const std::vector<std::uint8_t> frame = signedFrame(open, key, link::SenderId::kBridge, t + 1);
  feed(fc, frame);
  REQUIRE(fc.sessionOpen());
  return frame;
}

constexpr std::uint32_t kHz = 25000000;
/// Ticks of `s` seconds on the 25 MHz clock.
constexpr std::uint32_t ticksOf(double s) {
  return static_cast<std::uint32_t>(s * kHz);
}

const std::uint8_t* keyBytesOf(std::uint8_t first) {
  static std::uint8_t bytes[link::kKeyBytes];
  for (std::size_t i = 0; i < link::kKeyBytes; ++i) bytes[i] = static_cast<std::uint8_t>(first + i);
  return bytes;
}

link::StateMsg groundState(std::int64_t k) {
  link::StateMsg s;
  s.utime = k * 100000;
  s.boot_id = 7;
  s.on_ground = 1;
  return s;
}

}  // namespace

TEST_CASE("a signed frame is byte for byte the protocol's vector", "[link][signing]") {
  // PROTOCOL.md: TELEMETRY (utime 100000 us, all four armed), seq 5, signed by the bridge at
  // timestamp 0x0123456789AB with the key 00 01 02 ... 1F.
  link::TelemetryMsg t;
  t.utime = 100000;
  t.armed_mask = 0x0F;
  const link::SigningKey key = keyOf(0);
  const std::vector<std::uint8_t> frame =
      signedFrame(t, key, link::SenderId::kBridge, 0x0123456789ABull, 5);
  const std::vector<std::uint8_t> expected = {
      0xA5, 0x5A, 0x09, 0x84, 0x05, 0xA0, 0x86, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x0F, 0x03,
      0xAB, 0x89, 0x67, 0x45, 0x23, 0x01, 0xDB, 0x0C, 0x65, 0x00, 0x38, 0x02, 0x72, 0x95};
  CHECK(frame == expected);
  const std::vector<link::Frame> got = decode(frame, frame.size());
  REQUIRE(got.size() == 1);
  CHECK(got[0].is_signed);
  CHECK(got[0].id == static_cast<std::uint8_t>(link::MessageId::kTelemetry));
  CHECK(got[0].sender == 3);
  CHECK(got[0].timestamp == 0x0123456789ABull);
  link::FrameAuthenticator auth;
  auth.configure(&key, link::SenderId::kBridge);
  CHECK(auth.check(got[0], 0) == link::AuthVerdict::kAccepted);
}

TEST_CASE("the receiver drops unsigned, forged, wrong-sender, replayed and stale frames",
          "[link][signing]") {
  const link::SigningKey key = keyOf(1), other = keyOf(2);
  link::FrameAuthenticator auth;
  auth.configure(&key, link::SenderId::kBridge);
  link::StateMsg s;
  s.utime = 500000;
  auto verdict = [&](const std::vector<std::uint8_t>& bytes, std::uint64_t now = 0) {
    const std::vector<link::Frame> f = decode(bytes, bytes.size());
    REQUIRE(f.size() == 1);
    return auth.check(f[0], now);
  };
  CHECK(verdict(unsignedFrame(s)) == link::AuthVerdict::kUnsigned);
  CHECK(verdict(signedFrame(s, other, link::SenderId::kBridge, 100)) ==
        link::AuthVerdict::kBadSignature);
  CHECK(verdict(signedFrame(s, key, link::SenderId::kTool, 100)) ==
        link::AuthVerdict::kWrongSender);
  const std::vector<std::uint8_t> good = signedFrame(s, key, link::SenderId::kBridge, 100);
  CHECK(verdict(good) == link::AuthVerdict::kAccepted);
  CHECK(verdict(good) == link::AuthVerdict::kReplay);  // the same frame again
  CHECK(verdict(signedFrame(s, key, link::SenderId::kBridge, 99)) == link::AuthVerdict::kReplay);
  // One payload bit changed after signing (and the CRC made right again): a bad signature.
  std::vector<std::uint8_t> tampered = signedFrame(s, key, link::SenderId::kBridge, 200);
  tampered[10] ^= 0x01;
  const std::uint16_t crc = link::crc16Ccitt(tampered.data() + 2, tampered.size() - 4);
  tampered[tampered.size() - 2] = static_cast<std::uint8_t>(crc >> 8);
  tampered[tampered.size() - 1] = static_cast<std::uint8_t>(crc & 0xFF);
  CHECK(verdict(tampered) == link::AuthVerdict::kBadSignature);
  // A receiver with a clock refuses a timestamp more than the skew ahead of it, or more than
  // the past window behind it; at either edge it is taken.
  const std::uint64_t now = 1000000;
  CHECK(verdict(signedFrame(s, key, link::SenderId::kBridge, now + link::kTimestampFutureSkew + 1),
                now) == link::AuthVerdict::kOutOfWindow);
  CHECK(verdict(signedFrame(s, key, link::SenderId::kBridge, now - link::kTimestampPastWindow - 1),
                now) == link::AuthVerdict::kOutOfWindow);
  CHECK(verdict(signedFrame(s, key, link::SenderId::kBridge, now - link::kTimestampPastWindow),
                now) == link::AuthVerdict::kAccepted);
  CHECK(verdict(signedFrame(s, key, link::SenderId::kBridge, now + link::kTimestampFutureSkew),
                now) == link::AuthVerdict::kAccepted);
  // That one, dated a whole skew ahead, locks the sender out until the clock reaches it, and
  // no longer: a frame just after it, when the clock has moved on by the skew, is taken.
  CHECK(verdict(signedFrame(s, key, link::SenderId::kBridge, now + 10), now + 10) ==
        link::AuthVerdict::kReplay);
  CHECK(verdict(signedFrame(s, key, link::SenderId::kBridge, now + link::kTimestampFutureSkew + 1),
                now + link::kTimestampFutureSkew) == link::AuthVerdict::kAccepted);
  const link::AuthCounters& c = auth.counters();
  CHECK(c.accepted == 4);
  CHECK(c.unsigned_messages == 1);
  CHECK(c.bad_signature == 2);
  CHECK(c.wrong_sender == 1);
  CHECK(c.replayed == 3);
  CHECK(c.out_of_window == 2);
  CHECK(c.dropped() == 9);
}

TEST_CASE("a receiver's session refuses what was stamped before it opened", "[link][signing]") {
  link::ReplayGuard guard;
  guard.openSession(5000);
  using V = link::AuthVerdict;
  CHECK(guard.check(link::SenderId::kBridge, 5000, 0) == V::kReplay);  // before: a capture
  CHECK(guard.check(link::SenderId::kSimulator, 4000, 0) == V::kReplay);
  CHECK(guard.check(link::SenderId::kBridge, 5001, 0) == V::kAccepted);
  guard.accept(link::SenderId::kBridge, 5001);
  CHECK(guard.check(link::SenderId::kBridge, 5001, 0) == V::kReplay);
  // A session opened again (a new receiver start) forgets the senders but keeps the floor.
  guard.openSession(6000);
  CHECK(guard.check(link::SenderId::kBridge, 5500, 0) == V::kReplay);
  CHECK(guard.check(link::SenderId::kBridge, 6001, 0) == V::kAccepted);
}

TEST_CASE("the flight computer acts only on frames signed with its key", "[link][signing][app]") {
  static app::FlightComputer<double> fc;
  fc.init(app::Clock{&fakeTicks, 25000000});
  const link::SigningKey key = keyOf(9), rogue = keyOf(10);
  std::uint8_t key_bytes[link::kKeyBytes];
  for (std::size_t i = 0; i < link::kKeyBytes; ++i) key_bytes[i] = static_cast<std::uint8_t>(9 + i);
  fc.configureSecurity(app::FlightComputer<double>::Security::kSigned, key_bytes);
  REQUIRE(fc.security() == app::FlightComputer<double>::Security::kSigned);
  openSession(fc, key, 900);

  route::RouteDescription d;
  d.num_stops = 2;
  d.limits.cruise_speed_mps = 30;
  d.stop[1].x = 2000;
  std::strcpy(d.stop_name[0], "A");
  std::strcpy(d.stop_name[1], "B");
  link::RouteCommitMsg commit;
  commit.num_stops = 2;
  commit.tube_radius_m = 10;
  commit.route_crc = link::routeCrc32(d, commit);
  std::uint64_t t = 1000;
  auto route = [&](const link::SigningKey* k) {
    std::vector<std::uint8_t> in;
    auto add = [&](const std::vector<std::uint8_t>& f) { in.insert(in.end(), f.begin(), f.end()); };
    if (k == nullptr) {
      add(unsignedFrame(link::limitsMessage(d)));
      for (int i = 0; i < 2; ++i) add(unsignedFrame(link::stopMessage(d, i)));
      add(unsignedFrame(commit));
    } else {
      add(signedFrame(link::limitsMessage(d), *k, link::SenderId::kBridge, ++t));
      for (int i = 0; i < 2; ++i)
        add(signedFrame(link::stopMessage(d, i), *k, link::SenderId::kBridge, ++t));
      add(signedFrame(commit, *k, link::SenderId::kBridge, ++t));
    }
    std::vector<std::uint8_t> out(4096);
    out.resize(fc.onBytes(in.data(), in.size(), out.data(), out.size()));
    return out;
  };
  // A forged route, unsigned and under another key: no answer, not loaded, all counted.
  CHECK(route(nullptr).empty());
  CHECK(route(&rogue).empty());
  CHECK_FALSE(fc.routeReady());
  CHECK(fc.authCounters().unsigned_messages == 4);
  CHECK(fc.authCounters().bad_signature == 4);
  // The real one: accepted, and the acknowledgement is signed by the flight computer after the
  // bridge's last timestamp.
  const std::vector<std::uint8_t> ack = route(&key);
  REQUIRE(fc.routeReady());
  std::vector<link::Frame> frames = decode(ack, ack.size());
  REQUIRE(frames.size() == 1);
  link::FrameAuthenticator bridge_side;
  bridge_side.configure(&key, link::SenderId::kFlightComputer);
  CHECK(frames[0].is_signed);
  CHECK(frames[0].timestamp > t);
  CHECK(bridge_side.check(frames[0], 0) == link::AuthVerdict::kAccepted);

  // States: a forged one (another key) is not answered; a replay of a real one is not either.
  link::StateMsg s;
  s.utime = 0;
  s.boot_id = 7;
  s.on_ground = 1;
  const std::vector<std::uint8_t> real = signedFrame(s, key, link::SenderId::kBridge, ++t);
  std::vector<std::uint8_t> out(4096);
  CHECK(fc.onBytes(real.data(), real.size(), out.data(), out.size()) > 0);
  CHECK(fc.onBytes(real.data(), real.size(), out.data(), out.size()) == 0);  // replay
  link::StateMsg forged = s;
  forged.utime = 100000;
  forged.x[0] = 500;
  const std::vector<std::uint8_t> f = signedFrame(forged, rogue, link::SenderId::kBridge, ++t);
  CHECK(fc.onBytes(f.data(), f.size(), out.data(), out.size()) == 0);
  CHECK(fc.steps() == 1);
  CHECK(fc.authCounters().replayed == 1);
  CHECK(fc.authCounters().bad_signature == 5);
  // The answers to the next real state: a command and a status, both signed, and the status
  // reports the drops and the security.
  s.utime = 100000;
  const std::vector<std::uint8_t> next = signedFrame(s, key, link::SenderId::kBridge, ++t);
  std::size_t allocations = 1, written = 0;
  {
    // The signed path (check the tag, solve, sign two frames) allocates nothing.
    testing::AllocationCounter counter;
    written = fc.onBytes(next.data(), next.size(), out.data(), out.size());
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  out.resize(written);
  frames = decode(out, out.size());
  REQUIRE(frames.size() == 2);
  for (const link::Frame& a : frames)
    CHECK(bridge_side.check(a, 0) == link::AuthVerdict::kAccepted);
  link::StatusMsg status;
  REQUIRE(status.decode(frames[1]));
  // Every drop (the hello, an opening of no number, is none).
  CHECK(status.auth_dropped == fc.authCounters().dropped());
  CHECK(fc.staleOpenings() == 0);
  CHECK(status.security == 0);
  CHECK(status.sign_ticks > 0);
}

TEST_CASE("without a provisioned key the flight computer acts on nothing", "[link][signing][app]") {
  static app::FlightComputer<double> fc;
  fc.init(app::Clock{&fakeTicks, 25000000});
  fc.configureSecurity(app::FlightComputer<double>::Security::kSigned, nullptr);
  CHECK(fc.security() == app::FlightComputer<double>::Security::kNoKey);
  link::StateMsg s;
  const std::vector<std::uint8_t> a = unsignedFrame(s);
  const std::vector<std::uint8_t> b = signedFrame(s, keyOf(3), link::SenderId::kBridge, 5);
  std::vector<std::uint8_t> out(4096);
  CHECK(fc.onBytes(a.data(), a.size(), out.data(), out.size()) == 0);
  CHECK(fc.onBytes(b.data(), b.size(), out.data(), out.size()) == 0);
  CHECK(fc.framesWithoutKey() == 2);
  CHECK(fc.steps() == 0);
}

TEST_CASE("signed links: nothing before a session, and a session only for the current number",
          "[link][signing][session]") {
  static Fc fc;
  fc.init(app::Clock{&fakeTicks, kHz});
  fc.configureSecurity(Fc::Security::kSigned, keyBytesOf(9));
  const link::SigningKey key = keyOf(9);
  // Nothing is acted on before a session: a real, signed state is dropped and answered with a
  // challenge, not a command.
  std::vector<link::Frame> out =
      feed(fc, signedFrame(groundState(0), key, link::SenderId::kBridge, 50));
  link::SessionChallengeMsg c;
  REQUIRE(challengeIn(out, c));
  CHECK(out.size() == 1);
  CHECK(fc.framesWithoutSession() == 1);
  CHECK(c.sessions_opened == 0);
  // An opening of another number (one recorded from an earlier session) is refused.
  link::SessionOpenMsg wrong;
  wrong.nonce = c.nonce ^ 1;
  feed(fc, signedFrame(wrong, key, link::SenderId::kBridge, 60));
  CHECK_FALSE(fc.sessionOpen());
  CHECK(fc.staleOpenings() == 1);
  // Under another key, or unsigned, the right number opens nothing either.
  link::SessionOpenMsg right;
  right.nonce = c.nonce;
  feed(fc, signedFrame(right, keyOf(10), link::SenderId::kBridge, 61));
  feed(fc, unsignedFrame(right));
  CHECK_FALSE(fc.sessionOpen());
  // The right one opens it; the same opening again is refused (a new number after each).
  const std::vector<std::uint8_t> opening = signedFrame(right, key, link::SenderId::kBridge, 70);
  feed(fc, opening);
  REQUIRE(fc.sessionOpen());
  CHECK(fc.sessionsOpened() == 1);
  feed(fc, opening);
  CHECK(fc.staleOpenings() == 2);
  CHECK(fc.sessionsOpened() == 1);
}

TEST_CASE(
    "signed links: the board's clock refuses frames past the skew, and an accepted frame "
    "ahead locks the bridge out for less than the skew",
    "[link][signing][session]") {
  static Fc fc;
  fc.init(app::Clock{&fakeTicks, kHz});
  fc.configureSecurity(Fc::Security::kSigned, keyBytesOf(9));
  const link::SigningKey key = keyOf(9);
  const std::uint64_t t0 = 10000000;  // the bridge's clock at the opening (100 s)
  openSession(fc, key, t0);
  const auto replayed_before = fc.authCounters().replayed;
  auto stateAt = [&](std::uint64_t t) {
    return feed(fc, signedFrame(groundState(0), key, link::SenderId::kBridge, t));
  };
  // Dated years ahead, and one skew and a second ahead: refused, nothing accepted.
  stateAt(t0 + 3ULL * 365 * 24 * 3600 * 100000);
  stateAt(fc.sessionNow10us() + link::kTimestampFutureSkew + 100000);
  CHECK(fc.authCounters().out_of_window == 2);
  CHECK(fc.steps() == 0);
  // A real frame now is taken (through the signature check; the core then refuses a state
  // without a route).
  const std::uint64_t bridge_now = fc.sessionNow10us();
  auto accepted = fc.authCounters().accepted;
  stateAt(bridge_now + 10);
  CHECK(fc.authCounters().accepted == accepted + 1);
  // Just inside the skew (a key holder, or a bridge whose clock jumped ahead): accepted, so the
  // real bridge's next frames are not newer ...
  const std::uint64_t ahead = bridge_now + link::kTimestampFutureSkew - 1000;
  stateAt(ahead);
  stateAt(bridge_now + 50);
  CHECK(fc.authCounters().replayed == replayed_before + 1);
  // ... until the bridge's clock has passed it: at most the skew later, it is taken again.
  g_ticks += ticksOf(1.0);
  accepted = fc.authCounters().accepted;
  stateAt(bridge_now + link::kTimestampFutureSkew + 10);
  CHECK(fc.authCounters().accepted == accepted + 1);
}

TEST_CASE("signed links: a rebooted board takes nothing recorded before it started",
          "[link][signing][session]") {
  const link::SigningKey key = keyOf(9);
  std::vector<std::vector<std::uint8_t>> recorded;
  {
    static Fc yesterday;
    yesterday.init(app::Clock{&fakeTicks, kHz});
    yesterday.configureSecurity(Fc::Security::kSigned, keyBytesOf(9));
    recorded.push_back(openSession(yesterday, key, 5000));
    for (std::uint64_t k = 0; k < 5; ++k) {
      recorded.push_back(signedFrame(groundState(static_cast<std::int64_t>(k)), key,
                                     link::SenderId::kBridge, 6000 + k));
      feed(yesterday, recorded.back());
    }
  }
  static Fc rebooted;
  rebooted.init(app::Clock{&fakeTicks, kHz});
  g_ticks += 12345;  // it boots at another time
  rebooted.configureSecurity(Fc::Security::kSigned, keyBytesOf(9));
  int answered = 0;
  for (const std::vector<std::uint8_t>& f : recorded) {
    for (const link::Frame& a : feed(rebooted, f)) {
      link::SessionChallengeMsg c;
      if (!c.decode(a)) ++answered;  // anything but a challenge would be acting on it
    }
  }
  CHECK(answered == 0);
  CHECK_FALSE(rebooted.sessionOpen());
  CHECK(rebooted.staleOpenings() == 1);  // yesterday's opening: not today's number
  CHECK(rebooted.sessionsOpened() == 0);
  CHECK(rebooted.framesWithoutSession() == 5);
}

TEST_CASE("signed links: a bridge restarted with its clock 5 min behind is challenged again",
          "[link][signing][session]") {
  static Fc fc;
  fc.init(app::Clock{&fakeTicks, kHz});
  fc.configureSecurity(Fc::Security::kSigned, keyBytesOf(9));
  const link::SigningKey key = keyOf(9);
  const std::uint64_t t0 = 50000000;
  openSession(fc, key, t0);
  const auto accepted_first = fc.authCounters().accepted;
  feed(fc, signedFrame(groundState(0), key, link::SenderId::kBridge, t0 + 100));
  CHECK(fc.authCounters().accepted == accepted_first + 1);
  // The new bridge's frames are 5 min behind: refused; once it has been locked out for longer
  // than the core's stale limit, the board challenges again, and the new bridge opens a new
  // session at its own time.
  const std::uint64_t behind = fc.sessionNow10us() - 300ULL * 100000;
  link::SessionChallengeMsg c;
  bool challenged = false;
  for (int i = 0; i < 8 && !challenged; ++i) {
    g_ticks += ticksOf(0.1);
    challenged = challengeIn(
        feed(fc, signedFrame(groundState(1), key, link::SenderId::kBridge, behind + i)), c);
  }
  REQUIRE(challenged);
  CHECK(c.sessions_opened == 1);
  CHECK(fc.authCounters().out_of_window >= 3);
  link::SessionOpenMsg open;
  open.nonce = c.nonce;
  feed(fc, signedFrame(open, key, link::SenderId::kBridge, behind + 20));
  CHECK(fc.sessionsOpened() == 2);
  const auto accepted_before = fc.authCounters().accepted;
  feed(fc, signedFrame(groundState(2), key, link::SenderId::kBridge, behind + 30));
  CHECK(fc.authCounters().accepted == accepted_before + 1);
}
