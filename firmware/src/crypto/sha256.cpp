#include "airtube/firmware/crypto/sha256.hpp"

namespace airtube::crypto {
namespace {

// FIPS 180-4, 4.2.2: the first 32 bits of the fractional parts of the cube roots of the first
// 64 primes.
constexpr std::uint32_t kRound[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
    0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
    0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
    0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
    0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
    0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
    0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

constexpr std::uint32_t rotr(std::uint32_t x, int n) {
  return (x >> n) | (x << (32 - n));
}

}  // namespace

void Sha256::reset() {
  // FIPS 180-4, 5.3.3: the square roots of the first eight primes.
  constexpr std::uint32_t kInitial[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                         0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  for (int i = 0; i < 8; ++i) h_[i] = kInitial[i];
  buffered_ = 0;
  total_bytes_ = 0;
}

void Sha256::compress(const std::uint8_t block[kSha256BlockBytes]) {
  // The message schedule is kept as a 16-word ring: 64 bytes of stack instead of 256.
  std::uint32_t w[16];
  for (std::size_t i = 0; i < 16; ++i) {
    w[i] = static_cast<std::uint32_t>(block[4 * i]) << 24 |
           static_cast<std::uint32_t>(block[4 * i + 1]) << 16 |
           static_cast<std::uint32_t>(block[4 * i + 2]) << 8 | block[4 * i + 3];
  }
  std::uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3], e = h_[4], f = h_[5], g = h_[6],
                h = h_[7];
  for (int t = 0; t < 64; ++t) {
    if (t >= 16) {
      const std::uint32_t w15 = w[(t - 15) & 15], w2 = w[(t - 2) & 15];
      const std::uint32_t s0 = rotr(w15, 7) ^ rotr(w15, 18) ^ (w15 >> 3);
      const std::uint32_t s1 = rotr(w2, 17) ^ rotr(w2, 19) ^ (w2 >> 10);
      w[t & 15] += s0 + w[(t - 7) & 15] + s1;
    }
    const std::uint32_t big_s1 = rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25);
    const std::uint32_t choose = (e & f) ^ (~e & g);
    const std::uint32_t t1 = h + big_s1 + choose + kRound[t] + w[t & 15];
    const std::uint32_t big_s0 = rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22);
    const std::uint32_t majority = (a & b) ^ (a & c) ^ (b & c);
    const std::uint32_t t2 = big_s0 + majority;
    h = g;
    g = f;
    f = e;
    e = d + t1;
    d = c;
    c = b;
    b = a;
    a = t1 + t2;
  }
  h_[0] += a;
  h_[1] += b;
  h_[2] += c;
  h_[3] += d;
  h_[4] += e;
  h_[5] += f;
  h_[6] += g;
  h_[7] += h;
}

void Sha256::update(const std::uint8_t* data, std::size_t size) {
  total_bytes_ += size;
  std::size_t i = 0;
  if (buffered_ > 0) {
    while (i < size && buffered_ < kSha256BlockBytes) buffer_[buffered_++] = data[i++];
    if (buffered_ < kSha256BlockBytes) return;
    compress(buffer_);
    buffered_ = 0;
  }
  for (; i + kSha256BlockBytes <= size; i += kSha256BlockBytes) compress(data + i);
  while (i < size) buffer_[buffered_++] = data[i++];
}

void Sha256::finish(std::uint8_t digest[kSha256DigestBytes]) {
  const std::uint64_t bits = total_bytes_ * 8u;
  // Padding (FIPS 180-4, 5.1.1): 0x80, zeros to 56 mod 64, the length in bits big-endian.
  buffer_[buffered_++] = 0x80;
  if (buffered_ > 56) {
    while (buffered_ < kSha256BlockBytes) buffer_[buffered_++] = 0;
    compress(buffer_);
    buffered_ = 0;
  }
  while (buffered_ < 56) buffer_[buffered_++] = 0;
  for (int i = 0; i < 8; ++i) buffer_[56 + i] = static_cast<std::uint8_t>(bits >> (56 - 8 * i));
  compress(buffer_);
  buffered_ = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    digest[4 * i] = static_cast<std::uint8_t>(h_[i] >> 24);
    digest[4 * i + 1] = static_cast<std::uint8_t>(h_[i] >> 16);
    digest[4 * i + 2] = static_cast<std::uint8_t>(h_[i] >> 8);
    digest[4 * i + 3] = static_cast<std::uint8_t>(h_[i]);
  }
}

void HmacSha256::setKey(const std::uint8_t* key, std::size_t size) {
  std::uint8_t block[kSha256BlockBytes] = {};
  if (size > kSha256BlockBytes) {
    Sha256 k;
    k.update(key, size);
    k.finish(block);  // the rest of the block stays zero
  } else {
    for (std::size_t i = 0; i < size; ++i) block[i] = key[i];
  }
  std::uint8_t pad[kSha256BlockBytes];
  for (std::size_t i = 0; i < kSha256BlockBytes; ++i) pad[i] = block[i] ^ 0x36;
  inner_keyed_.reset();
  inner_keyed_.update(pad, sizeof pad);
  for (std::size_t i = 0; i < kSha256BlockBytes; ++i) pad[i] = block[i] ^ 0x5c;
  outer_keyed_.reset();
  outer_keyed_.update(pad, sizeof pad);
  for (std::size_t i = 0; i < kSha256BlockBytes; ++i) block[i] = pad[i] = 0;  // no key copy left
  inner_ = inner_keyed_;
}

void HmacSha256::finish(std::uint8_t mac[kSha256DigestBytes]) {
  std::uint8_t inner_digest[kSha256DigestBytes];
  inner_.finish(inner_digest);
  Sha256 outer = outer_keyed_;
  outer.update(inner_digest, sizeof inner_digest);
  outer.finish(mac);
}

bool equalConstantTime(const std::uint8_t* a, const std::uint8_t* b, std::size_t size) {
  std::uint8_t diff = 0;
  for (std::size_t i = 0; i < size; ++i) diff = static_cast<std::uint8_t>(diff | (a[i] ^ b[i]));
  return diff == 0;
}

}  // namespace airtube::crypto
