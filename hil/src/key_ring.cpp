#include "airtube/hil/key_ring.hpp"

#include <cstring>

#include "airtube/firmware/crypto/sha256.hpp"

namespace airtube::hil {

namespace {

void hmacOf(const link::SigningKey& master, const std::uint8_t* data, std::size_t size,
            std::uint8_t out[link::kKeyBytes]) {
  crypto::HmacSha256 h = master.hmac();
  h.begin();
  h.update(data, size);
  h.finish(out);  // kSha256DigestBytes == kKeyBytes
}

}  // namespace

static_assert(crypto::kSha256DigestBytes == link::kKeyBytes, "a derived key is one digest");

void KeyRing::deriveChannelKey(const link::SigningKey& master, link::SenderId sender,
                               const std::string& channel, std::uint8_t out[link::kKeyBytes]) {
  std::string label = std::string("airtube lcm key") + '\0';
  label += static_cast<char>(sender);
  label += '\0';
  label += channel;
  hmacOf(master, reinterpret_cast<const std::uint8_t*>(label.data()), label.size(), out);
}

void KeyRing::deriveSerialKey(const link::SigningKey& master, std::uint8_t out[link::kKeyBytes]) {
  static constexpr char kLabel[] = "airtube serial key";
  hmacOf(master, reinterpret_cast<const std::uint8_t*>(kLabel), sizeof kLabel - 1, out);
}

KeyRing KeyRing::fromMaster(const link::SigningKey& master) {
  KeyRing r;
  r.master_ = master;
  std::uint8_t serial[link::kKeyBytes];
  deriveSerialKey(master, serial);
  r.addSerial(serial);
  std::memset(serial, 0, sizeof serial);
  return r;
}

const link::SigningKey* KeyRing::key(link::SenderId sender, const std::string& channel) const {
  const auto slot = static_cast<std::size_t>(sender);
  if (slot >= link::kMaxSenders) return nullptr;
  auto it = keys_.find(channel);
  if (it != keys_.end() && it->second[slot]) return &*it->second[slot];
  if (!master_) return nullptr;
  if (it == keys_.end()) it = keys_.emplace(channel, SenderKeys{}).first;
  std::uint8_t k[link::kKeyBytes];
  deriveChannelKey(*master_, sender, channel, k);
  it->second[slot].emplace();
  it->second[slot]->set(k);
  std::memset(k, 0, sizeof k);
  return &*it->second[slot];
}

const link::SigningKey* KeyRing::serialKey() const {
  return serial_ ? &*serial_ : nullptr;
}

void KeyRing::add(link::SenderId sender, const std::string& channel,
                  const std::uint8_t key[link::kKeyBytes]) {
  const auto slot = static_cast<std::size_t>(sender);
  if (slot >= link::kMaxSenders) return;  // the file reader refuses such ids first
  std::optional<link::SigningKey>& k = keys_[channel][slot];
  if (!k) ++count_;
  k.emplace();
  k->set(key);
}

void KeyRing::addSerial(const std::uint8_t key[link::kKeyBytes]) {
  serial_.emplace();
  serial_->set(key);
}

}  // namespace airtube::hil
