// Keys per sender and channel: the derivation against vectors computed with Python's hmac (as
// tools/keygen derives them), a master ring that derives every key, a provisioned ring that
// holds only its own, keyring files read with their errors, and a node's ring that cannot
// sign as another node.
#include <catch2/catch.hpp>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <vector>

#include "airtube/hil/key_file.hpp"
#include "airtube/hil/key_ring.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "test_key.hpp"

using namespace airtube;

namespace {

link::SigningKey masterOf(std::uint8_t first) {
  return test::keyCounting(first);
}

std::string hexOf(const std::uint8_t* b, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += digits[b[i] >> 4];
    s += digits[b[i] & 15];
  }
  return s;
}

struct Inbox {
  hil::SignedBus* bus = nullptr;
  int accepted = 0;
  void on(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    airtube::vehicle_state_t m;
    if (bus->receive(rbuf, channel, link::SenderId::kSimulator, m)) ++accepted;
  }
};

}  // namespace

TEST_CASE("per-sender keys derive as tools/keygen derives them", "[signing][keyring]") {
  const link::SigningKey master = masterOf(0);  // bytes 00 01 .. 1F
  std::uint8_t k[link::kKeyBytes];
  hil::KeyRing::deriveChannelKey(master, link::SenderId::kSimulator, "AIRTUBE_STATE", k);
  CHECK(hexOf(k, sizeof k) == "b03005808005587d118c725e13de38205b7d56e07c23f10c8651b645310c88dc");
  hil::KeyRing::deriveSerialKey(master, k);
  CHECK(hexOf(k, sizeof k) == "675d757481077b610c0d5cb75a42b3453ff18bc836178dbddb376e07667ec1ab");
  // A master ring derives every key; two channels or two senders never share one.
  const hil::KeyRing ring = hil::KeyRing::fromMaster(master);
  REQUIRE(ring.key(link::SenderId::kSimulator, "AIRTUBE_STATE") != nullptr);
  std::uint8_t a[link::kKeyBytes], b[link::kKeyBytes];
  hil::KeyRing::deriveChannelKey(master, link::SenderId::kSimulator, "AIRTUBE_TRUTH", a);
  hil::KeyRing::deriveChannelKey(master, link::SenderId::kBridge, "AIRTUBE_STATE", b);
  CHECK(hexOf(a, sizeof a) != hexOf(b, sizeof b));
  CHECK(ring.serialKey() != nullptr);
}

TEST_CASE("a keyring file is read, and a bad one refused with its line", "[signing][keyring]") {
  const link::SigningKey master = masterOf(0);
  std::uint8_t k[link::kKeyBytes];
  hil::KeyRing::deriveChannelKey(master, link::SenderId::kSimulator, "P_STATE", k);
  const std::string good = std::string(hil::kKeyRingHeader) +
                           "\nnode fc\n# a comment\nkey 1 P_STATE " + hexOf(k, sizeof k) + "\n";
  hil::KeyRing ring;
  std::string error;
  REQUIRE(hil::parseKeyRing(good, ring, error));
  CHECK(ring.size() == 1);
  CHECK(ring.key(link::SenderId::kSimulator, "P_STATE") != nullptr);
  CHECK(ring.key(link::SenderId::kSimulator, "P_TRUTH") == nullptr);  // only what it holds
  CHECK(ring.key(link::SenderId::kBridge, "P_STATE") == nullptr);
  CHECK(ring.serialKey() == nullptr);
  auto refused = [&](const std::string& body) {
    hil::KeyRing r;
    std::string e;
    CHECK_FALSE(hil::parseKeyRing(std::string(hil::kKeyRingHeader) + "\n" + body, r, e));
    return e;
  };
  CHECK_THAT(refused("key 9 P_STATE " + hexOf(k, sizeof k)),
             Catch::Contains("line 2") && Catch::Contains("sender id 1..7"));
  CHECK_THAT(refused("key 1 P_STATE abc"), Catch::Contains("line 2") && Catch::Contains("64"));
  CHECK_THAT(refused("node x\nsecret " + hexOf(k, sizeof k)),
             Catch::Contains("line 3") && Catch::Contains("unknown entry 'secret'"));
  CHECK_THAT(refused("key 1 P_STATE " + hexOf(k, sizeof k) + " extra"),
             Catch::Contains("unexpected 'extra'"));
  CHECK_THAT(refused("node empty"), Catch::Contains("without a key"));
}

TEST_CASE("a node's ring signs as that node only", "[signing][keyring]") {
  const link::SigningKey master = masterOf(0);
  const std::string state = "KR_TEST_STATE", forces = "KR_TEST_MOTOR_FORCES";
  // The flight computer's ring checks states; the bridge's signs forces and holds no state key.
  std::uint8_t k[link::kKeyBytes];
  hil::KeyRing fc_ring, bridge_ring;
  hil::KeyRing::deriveChannelKey(master, link::SenderId::kSimulator, state, k);
  fc_ring.add(link::SenderId::kSimulator, state, k);
  hil::KeyRing::deriveChannelKey(master, link::SenderId::kBridge, forces, k);
  bridge_ring.add(link::SenderId::kBridge, forces, k);
  lcm::LCM lcm("memq://");
  REQUIRE(lcm.good());
  hil::SignedBus fc(lcm, &fc_ring, link::SenderId::kFlightComputer);
  Inbox inbox;
  inbox.bus = &fc;
  lcm.subscribe(state, &Inbox::on, &inbox);
  // The real simulator (the master's ring here): taken.
  const hil::KeyRing sim_ring = hil::KeyRing::fromMaster(master);
  hil::SignedBus sim(lcm, &sim_ring, link::SenderId::kSimulator);
  airtube::vehicle_state_t m{};
  m.utime = 100000;
  sim.publish(state, m);
  // The bridge's ring speaking as the simulator: it has no key to sign a state with.
  hil::SignedBus bridge_as_sim(lcm, &bridge_ring, link::SenderId::kSimulator);
  m.utime = 200000;
  bridge_as_sim.publish(state, m);
  CHECK(bridge_as_sim.counters().not_signable == 1);
  // ... and under its own key, claiming the simulator: a bad signature.
  m.utime = 300000;
  m.auth = {};
  m.auth.sender = static_cast<std::int8_t>(link::SenderId::kSimulator);
  m.auth.timestamp = static_cast<std::int64_t>(link::timestampFromUnixUs(hil::wallUtime()));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  REQUIRE(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())) ==
          static_cast<int>(bytes.size()));
  hil::lcmTag(*bridge_ring.key(link::SenderId::kBridge, forces), state, bytes.data(), bytes.size(),
              bytes.data() + bytes.size() - link::kTagBytes);
  lcm.publish(state, bytes.data(), static_cast<unsigned>(bytes.size()));
  while (lcm.handleTimeout(0) > 0) {
  }
  CHECK(inbox.accepted == 1);
  CHECK(fc.counters().auth.bad_signature == 1);
}
