#pragma once
/// @file
/// The framed binary protocol of the serial link between the flight computer and the ESC bridge
/// (specified byte by byte in hil/PROTOCOL.md): sync 0xA5 0x5A, payload length, message id,
/// sequence number, payload, CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over length..payload,
/// sent high byte first. A signed frame sets bit 7 of the id and carries, between the payload
/// and the CRC, the sender id, a 48-bit timestamp and a 6-byte tag (signature.hpp). Shared by
/// the firmware image and the host bridge. No heap.

#include <cstddef>
#include <cstdint>

#include "airtube/firmware/link/signature.hpp"

namespace airtube::link {

inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::size_t kMaxPayload = 200;
inline constexpr std::size_t kOverhead = 7;        ///< sync (2), length, id, seq, CRC (2)
inline constexpr std::uint8_t kSignedFlag = 0x80;  ///< on the id byte: a signature follows
inline constexpr std::size_t kSignatureBytes = 1 + 6 + kTagBytes;  ///< sender, time, tag
inline constexpr std::size_t kMaxFrame = kMaxPayload + kOverhead + kSignatureBytes;

/// Message ids (PROTOCOL.md lists their payloads).
enum class MessageId : std::uint8_t {
  kState = 0x01,             ///< bridge -> firmware: the vehicle state
  kCommand = 0x02,           ///< firmware -> bridge: four DShot words
  kStatus = 0x03,            ///< firmware -> bridge: timing and controller figures
  kTelemetry = 0x04,         ///< bridge -> firmware: which ESCs are armed
  kSessionChallenge = 0x05,  ///< firmware -> bridge: a fresh number to open a session with
  kSessionOpen = 0x06,       ///< bridge -> firmware: opens the session of that number
  kRouteLimits = 0x10,       ///< bridge -> firmware: the route's limits
  kRouteStop = 0x11,         ///< bridge -> firmware: one stop
  kRouteVia = 0x12,          ///< bridge -> firmware: one via point
  kRouteCommit = 0x13,       ///< bridge -> firmware: build the plan, set up the controller
  kRouteAck = 0x14,          ///< firmware -> bridge: the result
};
[[nodiscard]] bool isKnownId(std::uint8_t id);

std::uint16_t crc16Ccitt(const std::uint8_t* data, std::size_t size, std::uint16_t crc = 0xFFFF);
/// CRC-32 (IEEE 802.3 / zlib: reflected 0xEDB88320, init and final xor 0xFFFFFFFF). Chain calls
/// by passing the previous result as `crc`; "123456789" gives 0xCBF43926.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

/// Writes one unsigned frame into out (capacity `capacity`); returns its size, 0 if it does not
/// fit.
[[nodiscard]] std::size_t encodeFrame(MessageId id, std::uint8_t seq, const std::uint8_t* payload,
                                      std::size_t payload_size, std::uint8_t* out,
                                      std::size_t capacity);

/// Writes one signed frame: the tag covers length, id (with kSignedFlag), seq, payload, sender
/// and timestamp. Returns its size, 0 if it does not fit.
[[nodiscard]] std::size_t encodeSignedFrame(MessageId id, std::uint8_t seq,
                                            const std::uint8_t* payload, std::size_t payload_size,
                                            const SigningKey& key, SenderId sender,
                                            std::uint64_t timestamp, std::uint8_t* out,
                                            std::size_t capacity);

struct Frame {
  std::uint8_t id = 0;  ///< without kSignedFlag
  std::uint8_t seq = 0;
  std::uint8_t size = 0;
  std::uint8_t payload[kMaxPayload] = {};
  bool is_signed = false;
  std::uint8_t sender = 0;
  std::uint64_t timestamp = 0;
  std::uint8_t tag[kTagBytes] = {};
};

/// The tag a signed frame's fields should carry under `key`.
void frameTag(const SigningKey& key, const Frame& f, std::uint8_t tag[kTagBytes]);

struct LinkCounters {
  std::uint32_t frames_ok = 0;
  std::uint32_t bad_crc = 0;
  std::uint32_t bad_length = 0;  ///< length above kMaxPayload
  std::uint32_t unknown_id = 0;
  std::uint32_t out_of_order = 0;   ///< unsigned: a sequence number not newer than the last
  std::uint32_t resyncs = 0;        ///< re-anchored on two consecutive frames (a restart)
  std::uint32_t bytes_skipped = 0;  ///< bytes outside any frame (resynchronisation)
};

/// Byte-stream parser: push bytes as they arrive; a complete, checked, in-order frame is
/// returned once. Bad frames are dropped and counted, never returned. Signed frames are not
/// ordered here: their signed timestamp is, once the tag is checked (FrameAuthenticator), so
/// that a forged frame cannot move the sequence window of the real ones.
class FrameDecoder {
 public:
  /// True when `byte` completed a good frame, now in `out`.
  [[nodiscard]] bool push(std::uint8_t byte, Frame& out);
  const LinkCounters& counters() const { return counters_; }
  /// On a signed link the sequence numbers are not checked at all: the signed timestamps order
  /// the frames once their tag is good, and a forged unsigned frame must not be able to move
  /// the window either. Unsigned links (an insecure run) keep the check.
  void setSequenceCheck(bool on) { check_sequence_ = on; }
  /// Forget a frame begun before the line was broken (a device unplugged and reopened): its
  /// first bytes and the next frame's would make one frame with a bad CRC, and the good one
  /// would be lost with it.
  void dropPartialFrame() {
    stage_ = Stage::kWaitSync0;
    filled_ = 0;
  }
  /// Forget the sequence history (the other side restarted).
  void resetSequence() {
    have_seq_ = false;
    have_candidate_ = false;
  }

 private:
  /// The frame's last byte is in: its CRC and id checked, its signature block unpacked.
  [[nodiscard]] bool completeFrame(Frame& out);
  /// An unsigned frame on a link that checks the order: newer than the last, or a restart.
  [[nodiscard]] bool acceptInSequence(Frame& out);
  enum class Stage : std::uint8_t {
    kWaitSync0,
    kWaitSync1,
    kLength,
    kId,
    kSeq,
    kPayload,
    kSignature,
    kCrcHigh,
    kCrcLow
  };
  Stage stage_ = Stage::kWaitSync0;
  Frame frame_;
  std::size_t filled_ = 0;
  std::uint8_t signature_[kSignatureBytes] = {};
  std::uint16_t crc_received_ = 0;
  std::uint8_t last_seq_ = 0;
  bool have_seq_ = false;
  std::uint8_t candidate_seq_ = 0;  ///< the last frame refused as out of order
  bool have_candidate_ = false;
  bool check_sequence_ = true;
  LinkCounters counters_;
};

/// Little-endian field writer and reader over a payload buffer (no alignment assumptions).
class PayloadWriter {
 public:
  PayloadWriter(std::uint8_t* buf, std::size_t capacity) : buf_(buf), capacity_(capacity) {}
  void u8(std::uint8_t v);
  void u16(std::uint16_t v);
  void u32(std::uint32_t v);
  void i64(std::int64_t v);
  void f64(double v);
  std::size_t size() const { return size_; }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  void put(std::uint64_t v, int bytes);
  std::uint8_t* buf_;
  std::size_t capacity_, size_ = 0;
  bool ok_ = true;
};

class PayloadReader {
 public:
  PayloadReader(const std::uint8_t* buf, std::size_t size) : buf_(buf), size_(size) {}
  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::int64_t i64();
  double f64();
  /// True when every read was inside the payload and the payload is used up exactly.
  [[nodiscard]] bool done() const { return ok_ && pos_ == size_; }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  std::uint64_t get(int bytes);
  const std::uint8_t* buf_;
  std::size_t size_, pos_ = 0;
  bool ok_ = true;
};

}  // namespace airtube::link
