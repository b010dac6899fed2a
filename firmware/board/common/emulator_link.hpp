#pragma once
/// @file
/// The emulator's bulk link: the same serial-link bytes as UART0, moved between QEMU and the
/// bridge in whole buffers through two host files (ARM semihosting SYS_READ / SYS_WRITE),
/// instead of one byte per emulator round trip. Only under QEMU: a semihosting call on a board
/// without a debugger would stop the processor, so the image uses this link only when the
/// emulator has written the request word "BULK" at `_emulator_link` (toolchain/mps2-an500.ld;
/// QEMU `-device loader,file=...`), which no provisioning of a real board writes.
///
/// The bridge appends the frames for the image to `airtube-link.in` and reads the image's
/// frames from `airtube-link.out`, both in QEMU's working directory. Reading at the end of a
/// regular file returns at once, so polling never blocks the image's own clock.

#include <cstddef>
#include <cstdint>

extern "C" const std::uint8_t _emulator_link[];

namespace airtube::board {

inline constexpr std::uint32_t kBulkLinkRequest = 0x4B4C5542;  // "BULK", little-endian

/// True when the emulator asked for the bulk link.
inline bool bulkLinkRequested() {
  const std::uint8_t* w = _emulator_link;
  const std::uint32_t word =
      static_cast<std::uint32_t>(w[0]) | static_cast<std::uint32_t>(w[1]) << 8 |
      static_cast<std::uint32_t>(w[2]) << 16 | static_cast<std::uint32_t>(w[3]) << 24;
  return word == kBulkLinkRequest;
}

/// ARM semihosting: operation in r0, the address of its argument block in r1, result in r0.
inline int semihost(int operation, const void* arguments) {
  register int r0 __asm("r0") = operation;
  register const void* r1 __asm("r1") = arguments;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

class BulkLink {
 public:
  /// Opens both files; false when either is missing (the bridge makes them before QEMU starts).
  /// After a reset (`warm`), reading starts at the end of what the bridge has written so far:
  /// those bytes were for the image before the reset. A fresh start reads everything.
  bool open(bool warm) {
    in_ = openFile("airtube-link.in", kModeReadBinary);
    out_ = openFile("airtube-link.out", kModeAppendBinary);
    // Writing starts at the end as well: the emulator opens "ab" without appending, so a
    // second opening would write over the start of what the bridge has already read.
    return in_ >= 0 && out_ >= 0 && (!warm || seekToEnd(in_)) && seekToEnd(out_);
  }
  /// Up to `capacity` bytes that have arrived; 0 when there are none. Never waits.
  std::size_t read(std::uint8_t* data, std::size_t capacity) {
    const std::uintptr_t args[3] = {static_cast<std::uintptr_t>(in_),
                                    reinterpret_cast<std::uintptr_t>(data), capacity};
    const int not_read = semihost(kSysRead, args);
    if (not_read < 0 || static_cast<std::size_t>(not_read) > capacity) return 0;
    return capacity - static_cast<std::size_t>(not_read);
  }
  /// Sends `size` bytes; false when the host did not take them all.
  bool write(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return true;
    const std::uintptr_t args[3] = {static_cast<std::uintptr_t>(out_),
                                    reinterpret_cast<std::uintptr_t>(data), size};
    return semihost(kSysWrite, args) == 0;
  }

 private:
  static constexpr int kSysOpen = 0x01, kSysWrite = 0x05, kSysRead = 0x06, kSysSeek = 0x0A,
                       kSysFlen = 0x0C;
  static constexpr std::uintptr_t kModeReadBinary = 1, kModeAppendBinary = 9;  // "rb", "ab"
  static bool seekToEnd(int handle) {
    const std::uintptr_t file[1] = {static_cast<std::uintptr_t>(handle)};
    const int length = semihost(kSysFlen, file);
    if (length <= 0) return length == 0;
    const std::uintptr_t seek[2] = {static_cast<std::uintptr_t>(handle),
                                    static_cast<std::uintptr_t>(length)};
    return semihost(kSysSeek, seek) == 0;
  }
  static int openFile(const char* name, std::uintptr_t mode) {
    std::size_t length = 0;
    while (name[length] != '\0') ++length;
    const std::uintptr_t args[3] = {reinterpret_cast<std::uintptr_t>(name), mode, length};
    return semihost(kSysOpen, args);
  }
  int in_ = -1, out_ = -1;
};

}  // namespace airtube::board
