// SHA-256 and HMAC-SHA-256 of the signed links against the published vectors: FIPS 180-4's
// examples (one block, two blocks, empty, a million 'a') and RFC 4231's test cases 1-7, whole
// and fed in pieces of every size, with no heap use. (Random inputs against OpenSSL's HMAC are
// in tests/hil/test_signing_reference.cpp: the host only.)
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <string>

#include "airtube/firmware/crypto/sha256.hpp"
#include "airtube/firmware/link/signature.hpp"
#include "allocation_counter.hpp"

using namespace airtube;

namespace {

std::string hex(const std::uint8_t* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    s += digits[p[i] >> 4];
    s += digits[p[i] & 15];
  }
  return s;
}

std::string sha256Hex(const std::string& m, std::size_t piece = 0) {
  crypto::Sha256 h;
  const auto* p = reinterpret_cast<const std::uint8_t*>(m.data());
  if (piece == 0) {
    h.update(p, m.size());
  } else {
    for (std::size_t i = 0; i < m.size(); i += piece)
      h.update(p + i, std::min(piece, m.size() - i));
  }
  std::uint8_t d[32];
  h.finish(d);
  return hex(d, 32);
}

std::string hmacHex(const std::string& key, const std::string& data, std::size_t piece = 0) {
  crypto::HmacSha256 h;
  h.setKey(reinterpret_cast<const std::uint8_t*>(key.data()), key.size());
  h.begin();
  const auto* p = reinterpret_cast<const std::uint8_t*>(data.data());
  if (piece == 0) {
    h.update(p, data.size());
  } else {
    for (std::size_t i = 0; i < data.size(); i += piece)
      h.update(p + i, std::min(piece, data.size() - i));
  }
  std::uint8_t mac[32];
  h.finish(mac);
  return hex(mac, 32);
}

}  // namespace

TEST_CASE("SHA-256 gives the FIPS 180-4 digests", "[crypto]") {
  CHECK(sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  const std::string two_blocks = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  CHECK(sha256Hex(two_blocks) ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  const std::string million(1000000, 'a');
  CHECK(sha256Hex(million) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // Fed in pieces of every size across the 55/56/64-byte padding edges: the same digest.
  for (std::size_t piece = 1; piece <= 130; ++piece) {
    CHECK(sha256Hex(two_blocks + two_blocks, piece) == sha256Hex(two_blocks + two_blocks));
  }
  CHECK(sha256Hex(million, 997) == sha256Hex(million));
}

TEST_CASE("HMAC-SHA-256 gives the RFC 4231 test-case MACs", "[crypto]") {
  const std::string aa131(131, '\xaa');
  struct Case {
    std::string key, data, mac;
  };
  std::string key4;
  for (int i = 1; i <= 25; ++i) key4 += static_cast<char>(i);
  const Case cases[] = {
      {std::string(20, '\x0b'), "Hi There",
       "b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7"},
      {"Jefe", "what do ya want for nothing?",
       "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843"},
      {std::string(20, '\xaa'), std::string(50, '\xdd'),
       "773ea91e36800e46854db8ebd09181a72959098b3ef8c122d9635514ced565fe"},
      {key4, std::string(50, '\xcd'),
       "82558a389a443c0ea4cc819899f2083a85f0faa3e578f8077a2e3ff46729665b"},
      // Case 5 is specified truncated to 128 bits: compared on its first 32 hex digits below.
      {std::string(20, '\x0c'), "Test With Truncation", "a3b6167473100ee06e0c796c2955552b"},
      {aa131, "Test Using Larger Than Block-Size Key - Hash Key First",
       "60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54"},
      {aa131,
       "This is a test using a larger than block-size key and a larger than block-size data. "
       "The key needs to be hashed before being used by the HMAC algorithm.",
       "9b09ffa71b942fcb27635fbcd5b0e944bfdc63644f0713938a7f51535c3a35e2"},
  };
  for (const Case& c : cases) {
    CHECK(hmacHex(c.key, c.data).substr(0, c.mac.size()) == c.mac);
    CHECK(hmacHex(c.key, c.data, 7).substr(0, c.mac.size()) == c.mac);
  }
}

TEST_CASE("a signature costs no heap and a wrong byte anywhere changes the tag", "[crypto]") {
  std::uint8_t key_bytes[link::kKeyBytes];
  for (std::size_t i = 0; i < sizeof key_bytes; ++i) key_bytes[i] = static_cast<std::uint8_t>(i);
  link::SigningKey key;
  std::uint8_t message[120];
  for (std::size_t i = 0; i < sizeof message; ++i) message[i] = static_cast<std::uint8_t>(3 * i);
  std::uint8_t tag[link::kTagBytes], again[link::kTagBytes];
  std::size_t allocations = 1;
  {
    testing::AllocationCounter guard;
    key.set(key_bytes);
    link::TagBuilder b(key);
    b.add(message, sizeof message);
    b.addTimestamp(0x123456789ABCull);
    b.finish(tag);
    allocations = guard.count();
  }
  CHECK(allocations == 0);
  for (std::size_t i = 0; i < sizeof message; ++i) {
    message[i] ^= 1;
    link::TagBuilder b(key);
    b.add(message, sizeof message);
    b.addTimestamp(0x123456789ABCull);
    b.finish(again);
    CHECK_FALSE(crypto::equalConstantTime(tag, again, sizeof tag));
    message[i] ^= 1;
  }
  link::TagBuilder b(key);
  b.add(message, sizeof message);
  b.addTimestamp(0x123456789ABDull);  // the timestamp is signed too
  b.finish(again);
  CHECK_FALSE(crypto::equalConstantTime(tag, again, sizeof tag));
}
