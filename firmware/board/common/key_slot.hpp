#pragma once
/// @file
/// The vehicle's link key as provisioned into the last 4 KiB of code memory (`_key_slot` in
/// toolchain/mps2-an500.ld; under QEMU, `-device loader,file=SLOT,addr=0x003FF000`, made by
/// tools/keygen --slot). Layout, little-endian: u32 magic, 32 key bytes, u32 CRC-32 of the
/// magic and key. Magic "AKEY": sign the link with the key. Magic "AINS": an explicit insecure
/// run (the key bytes are ignored). Anything else, including an erased slot: no key, and the
/// firmware acts on no frame at all.

#include <cstdint>

#include "airtube/firmware/app/flight_computer.hpp"
#include "airtube/firmware/link/serial_frame.hpp"

extern "C" const std::uint8_t _key_slot[];

namespace airtube::board {

inline constexpr std::uint32_t kKeySlotSigned = 0x59454B41;    // "AKEY"
inline constexpr std::uint32_t kKeySlotInsecure = 0x534E4941;  // "AINS"

struct ProvisionedKey {
  std::uint8_t key[link::kKeyBytes] = {};
  bool signed_link = false, insecure = false;
};

inline ProvisionedKey readKeySlot() {
  ProvisionedKey k;
  const std::uint8_t* slot = _key_slot;
  auto u32 = [slot](int at) {
    return static_cast<std::uint32_t>(slot[at]) | static_cast<std::uint32_t>(slot[at + 1]) << 8 |
           static_cast<std::uint32_t>(slot[at + 2]) << 16 |
           static_cast<std::uint32_t>(slot[at + 3]) << 24;
  };
  const std::uint32_t magic = u32(0);
  if (link::crc32(slot, 4 + link::kKeyBytes) != u32(4 + link::kKeyBytes)) return k;
  if (magic == kKeySlotInsecure) {
    k.insecure = true;
  } else if (magic == kKeySlotSigned) {
    for (std::size_t i = 0; i < link::kKeyBytes; ++i) k.key[i] = slot[4 + i];
    k.signed_link = true;
  }
  return k;
}

}  // namespace airtube::board
