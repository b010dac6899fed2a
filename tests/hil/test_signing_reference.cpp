// The firmware's HMAC-SHA-256 against OpenSSL's on random keys and messages of every length up
// to three blocks, and the LCM signatures as a receiver with OpenSSL would check them: the tag
// of an encoded message is the first 6 bytes of HMAC(key, channel || 0 || bytes before the tag).
// Then SignedBus's verdict on each kind of hostile message, over memq://.
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <random>
#include <vector>

#include "airtube/firmware/crypto/sha256.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "test_key.hpp"

using namespace airtube;

namespace {

std::vector<std::uint8_t> opensslHmac(const std::vector<std::uint8_t>& key,
                                      const std::vector<std::uint8_t>& data) {
  std::vector<std::uint8_t> mac(32);
  unsigned int n = 0;
  HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), data.data(), data.size(), mac.data(),
       &n);
  mac.resize(n);
  return mac;
}

struct Inbox {
  hil::SignedBus* bus = nullptr;
  std::vector<airtube::vehicle_state_t> accepted;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::vehicle_state_t m;
    if (bus->receive(rbuf, channel, link::SenderId::kSimulator, m)) accepted.push_back(m);
  }
};

struct Raw {
  std::vector<std::vector<std::uint8_t>> messages;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
    messages.emplace_back(p, p + rbuf->data_size);
  }
};

}  // namespace

TEST_CASE("HMAC-SHA-256 agrees with OpenSSL on random inputs", "[signing]") {
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<std::uint8_t> key(trial % 3 == 0 ? 32 : 1 + trial % 140);
    std::vector<std::uint8_t> data(static_cast<std::size_t>(trial % 193));
    for (auto& b : key) b = static_cast<std::uint8_t>(byte(rng));
    for (auto& b : data) b = static_cast<std::uint8_t>(byte(rng));
    crypto::HmacSha256 h;
    h.setKey(key.data(), key.size());
    h.begin();
    h.update(data.data(), data.size() / 2);
    h.update(data.data() + data.size() / 2, data.size() - data.size() / 2);
    std::vector<std::uint8_t> mac(32);
    h.finish(mac.data());
    REQUIRE(mac == opensslHmac(key, data));
  }
}

TEST_CASE("LCM messages are signed as documented and checked by SignedBus", "[signing][lcm]") {
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  const std::string channel = "SIGN_TEST_STATE";
  Raw raw;
  lcm.subscribe(channel, &Raw::on, &raw);
  hil::SignedBus receiver(lcm, &test::testKey(), link::SenderId::kFlightComputer);
  Inbox inbox;
  inbox.bus = &receiver;
  lcm.subscribe(channel, &Inbox::on, &inbox);
  hil::SignedBus sim(lcm, &test::testKey(), link::SenderId::kSimulator);
  hil::SignedBus rogue(lcm, &test::otherKey(), link::SenderId::kSimulator);
  hil::SignedBus insider(lcm, &test::testKey(), link::SenderId::kBridge);
  hil::SignedBus unsigned_bus(lcm, nullptr, link::SenderId::kSimulator);
  airtube::vehicle_state_t m{};
  m.utime = 100000;
  m.position_m[0] = 12.5;
  sim.publish(channel, m);
  while (lcm.handleTimeout(0) > 0) {
  }
  REQUIRE(raw.messages.size() == 1);
  REQUIRE(inbox.accepted.size() == 1);
  CHECK(inbox.accepted[0].position_m[0] == 12.5);
  // The tag, recomputed with OpenSSL from the documented construction: the key of the sender
  // on the channel, HMAC-SHA-256(master, "airtube lcm key" 0 sender 0 channel), then the tag
  // under it over the channel, a zero byte and the message before the tag.
  {
    const std::vector<std::uint8_t>& bytes = raw.messages[0];
    std::vector<std::uint8_t> master(link::kKeyBytes);
    for (std::size_t i = 0; i < link::kKeyBytes; ++i)
      master[i] = static_cast<std::uint8_t>(7 * i + 1);
    const std::string label = std::string("airtube lcm key") + '\0' +
                              static_cast<char>(link::SenderId::kSimulator) + '\0' + channel;
    const std::vector<std::uint8_t> channel_key =
        opensslHmac(master, std::vector<std::uint8_t>(label.begin(), label.end()));
    std::vector<std::uint8_t> signed_part(channel.begin(), channel.end());
    signed_part.push_back(0);
    signed_part.insert(signed_part.end(), bytes.begin(), bytes.end() - 6);
    const std::vector<std::uint8_t> mac = opensslHmac(channel_key, signed_part);
    CHECK(std::equal(mac.begin(), mac.begin() + 6, bytes.end() - 6));
    std::int8_t sender = 0;
    std::int64_t timestamp = 0;
    REQUIRE(hil::readSignature(bytes.data(), bytes.size(), sender, timestamp));
    CHECK(sender == static_cast<std::int8_t>(link::SenderId::kSimulator));
    CHECK(timestamp > 0);
  }
  // Hostile copies: each dropped and counted by its reason, never handed to the caller.
  m.position_m[0] = 999;
  unsigned_bus.publish(channel, m);
  rogue.publish(channel, m);
  insider.publish(channel, m);
  lcm.publish(channel, raw.messages[0].data(), static_cast<unsigned>(raw.messages[0].size()));
  std::vector<std::uint8_t> tampered = raw.messages[0];
  tampered[20] ^= 0x40;
  lcm.publish(channel, tampered.data(), static_cast<unsigned>(tampered.size()));
  // The same message on another channel is not the same message: the channel is signed.
  hil::SignedBus other_channel(lcm, &test::testKey(), link::SenderId::kSimulator);
  while (lcm.handleTimeout(0) > 0) {
  }
  CHECK(inbox.accepted.size() == 1);
  const hil::BusCounters& c = receiver.counters();
  CHECK(c.auth.unsigned_messages == 1);
  CHECK(c.auth.bad_signature == 2);
  CHECK(c.auth.wrong_sender == 1);
  CHECK(c.auth.replayed == 1);
  {
    // A valid message of another channel replayed onto this one: a bad signature.
    const std::string elsewhere = "SIGN_TEST_OTHER";
    Raw heard;
    lcm.subscribe(elsewhere, &Raw::on, &heard);
    other_channel.publish(elsewhere, m);
    while (lcm.handleTimeout(0) > 0) {
    }
    REQUIRE(heard.messages.size() == 1);
    lcm.publish(channel, heard.messages[0].data(), static_cast<unsigned>(heard.messages[0].size()));
    while (lcm.handleTimeout(0) > 0) {
    }
    CHECK(c.auth.bad_signature == 3);
  }
  // And the next real message is taken.
  m.utime = 200000;
  sim.publish(channel, m);
  while (lcm.handleTimeout(0) > 0) {
  }
  CHECK(inbox.accepted.size() == 2);
}
