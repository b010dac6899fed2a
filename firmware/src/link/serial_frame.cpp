#include "airtube/firmware/link/serial_frame.hpp"

#include <cstring>

namespace airtube::link {

bool isKnownId(std::uint8_t id) {
  return (id >= 0x01 && id <= 0x06) || (id >= 0x10 && id <= 0x14);
}

std::uint16_t crc16Ccitt(const std::uint8_t* data, std::size_t size, std::uint16_t crc) {
  for (std::size_t i = 0; i < size; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (static_cast<std::uint16_t>(data[i]) << 8));
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x8000) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021)
                           : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  // Reflected, polynomial 0x04C11DB7 (0xEDB88320 reversed); callers start from 0 and get the
  // standard value (initial and final xor with 0xFFFFFFFF are applied here).
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int b = 0; b < 8; ++b) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return ~crc;
}

std::size_t encodeFrame(MessageId id, std::uint8_t seq, const std::uint8_t* payload,
                        std::size_t payload_size, std::uint8_t* out, std::size_t capacity) {
  if (payload_size > kMaxPayload || capacity < payload_size + kOverhead) return 0;
  out[0] = kSync0;
  out[1] = kSync1;
  out[2] = static_cast<std::uint8_t>(payload_size);
  out[3] = static_cast<std::uint8_t>(id);
  out[4] = seq;
  for (std::size_t i = 0; i < payload_size; ++i) out[5 + i] = payload[i];
  const std::uint16_t crc = crc16Ccitt(out + 2, payload_size + 3);
  out[5 + payload_size] = static_cast<std::uint8_t>(crc >> 8);
  out[6 + payload_size] = static_cast<std::uint8_t>(crc & 0xFF);
  return payload_size + kOverhead;
}

std::size_t encodeSignedFrame(MessageId id, std::uint8_t seq, const std::uint8_t* payload,
                              std::size_t payload_size, const SigningKey& key, SenderId sender,
                              std::uint64_t timestamp, std::uint8_t* out, std::size_t capacity) {
  if (payload_size > kMaxPayload || capacity < payload_size + kOverhead + kSignatureBytes) {
    return 0;
  }
  Frame f;
  f.id = static_cast<std::uint8_t>(id);
  f.seq = seq;
  f.size = static_cast<std::uint8_t>(payload_size);
  for (std::size_t i = 0; i < payload_size; ++i) f.payload[i] = payload[i];
  f.is_signed = true;
  f.sender = static_cast<std::uint8_t>(sender);
  f.timestamp = timestamp & kTimestampMask;
  frameTag(key, f, f.tag);
  out[0] = kSync0;
  out[1] = kSync1;
  out[2] = f.size;
  out[3] = static_cast<std::uint8_t>(f.id | kSignedFlag);
  out[4] = seq;
  std::size_t n = 5;
  for (std::size_t i = 0; i < payload_size; ++i) out[n++] = payload[i];
  out[n++] = f.sender;
  for (int i = 0; i < 6; ++i) out[n++] = static_cast<std::uint8_t>(f.timestamp >> (8 * i));
  for (std::size_t i = 0; i < kTagBytes; ++i) out[n++] = f.tag[i];
  const std::uint16_t crc = crc16Ccitt(out + 2, n - 2);
  out[n++] = static_cast<std::uint8_t>(crc >> 8);
  out[n++] = static_cast<std::uint8_t>(crc & 0xFF);
  return n;
}

void frameTag(const SigningKey& key, const Frame& f, std::uint8_t tag[kTagBytes]) {
  TagBuilder b(key);
  const std::uint8_t head[3] = {f.size, static_cast<std::uint8_t>(f.id | kSignedFlag), f.seq};
  b.add(head, sizeof head);
  b.add(f.payload, f.size);
  b.addU8(f.sender);
  b.addTimestamp(f.timestamp);
  b.finish(tag);
}

bool FrameDecoder::push(std::uint8_t byte, Frame& out) {
  switch (stage_) {
    case Stage::kWaitSync0:
      if (byte == kSync0) {
        stage_ = Stage::kWaitSync1;
      } else {
        ++counters_.bytes_skipped;
      }
      return false;
    case Stage::kWaitSync1:
      if (byte == kSync1) {
        stage_ = Stage::kLength;
      } else {
        ++counters_.bytes_skipped;
        stage_ = byte == kSync0 ? Stage::kWaitSync1 : Stage::kWaitSync0;
      }
      return false;
    case Stage::kLength:
      if (byte > kMaxPayload) {
        ++counters_.bad_length;
        stage_ = Stage::kWaitSync0;
        return false;
      }
      frame_.size = byte;
      stage_ = Stage::kId;
      return false;
    case Stage::kId:
      frame_.id = static_cast<std::uint8_t>(byte & ~kSignedFlag);
      frame_.is_signed = (byte & kSignedFlag) != 0;
      frame_.sender = 0;
      frame_.timestamp = 0;
      stage_ = Stage::kSeq;
      return false;
    case Stage::kSeq:
      frame_.seq = byte;
      filled_ = 0;
      stage_ = frame_.size > 0    ? Stage::kPayload
               : frame_.is_signed ? Stage::kSignature
                                  : Stage::kCrcHigh;
      return false;
    case Stage::kPayload:
      frame_.payload[filled_++] = byte;
      if (filled_ == frame_.size) {
        filled_ = 0;
        stage_ = frame_.is_signed ? Stage::kSignature : Stage::kCrcHigh;
      }
      return false;
    case Stage::kSignature:
      signature_[filled_++] = byte;
      if (filled_ == kSignatureBytes) stage_ = Stage::kCrcHigh;
      return false;
    case Stage::kCrcHigh:
      crc_received_ = static_cast<std::uint16_t>(byte << 8);
      stage_ = Stage::kCrcLow;
      return false;
    case Stage::kCrcLow:
      stage_ = Stage::kWaitSync0;
      crc_received_ = static_cast<std::uint16_t>(crc_received_ | byte);
      return completeFrame(out);
  }
  return false;
}

bool FrameDecoder::completeFrame(Frame& out) {
  const std::uint8_t id_byte =
      static_cast<std::uint8_t>(frame_.id | (frame_.is_signed ? kSignedFlag : 0));
  std::uint8_t head[3] = {frame_.size, id_byte, frame_.seq};
  std::uint16_t crc = crc16Ccitt(head, 3);
  crc = crc16Ccitt(frame_.payload, frame_.size, crc);
  if (frame_.is_signed) crc = crc16Ccitt(signature_, kSignatureBytes, crc);
  if (crc != crc_received_) {
    ++counters_.bad_crc;
    return false;
  }
  if (!isKnownId(frame_.id)) {
    ++counters_.unknown_id;
    return false;
  }
  if (frame_.is_signed || !check_sequence_) {
    frame_.sender = signature_[0];
    frame_.timestamp = 0;
    for (int i = 0; i < 6; ++i) {
      frame_.timestamp |= static_cast<std::uint64_t>(signature_[1 + i]) << (8 * i);
    }
    for (std::size_t i = 0; i < kTagBytes; ++i) frame_.tag[i] = signature_[7 + i];
    if (!frame_.is_signed) {
      frame_.sender = 0;
      frame_.timestamp = 0;
    }
    ++counters_.frames_ok;
    out = frame_;
    return true;
  }
  return acceptInSequence(out);
}

bool FrameDecoder::acceptInSequence(Frame& out) {
  // Newer means 1..127 ahead (modulo 256); anything else is a repeat or from the past.
  const auto ahead = static_cast<std::uint8_t>(frame_.seq - last_seq_);
  if (have_seq_ && (ahead == 0 || ahead > 127)) {
    // Two good frames in a row outside the window, the second right after the first: the
    // other side restarted its counter. Re-anchor on them instead of refusing up to 128.
    const bool follows =
        have_candidate_ && frame_.seq == static_cast<std::uint8_t>(candidate_seq_ + 1);
    if (!follows) {
      have_candidate_ = true;
      candidate_seq_ = frame_.seq;
      ++counters_.out_of_order;
      return false;
    }
    ++counters_.resyncs;
  }
  have_candidate_ = false;
  have_seq_ = true;
  last_seq_ = frame_.seq;
  ++counters_.frames_ok;
  out = frame_;
  return true;
}

void PayloadWriter::put(std::uint64_t v, int bytes) {
  if (size_ + static_cast<std::size_t>(bytes) > capacity_) {
    ok_ = false;
    return;
  }
  for (int i = 0; i < bytes; ++i) buf_[size_++] = static_cast<std::uint8_t>(v >> (8 * i));
}
void PayloadWriter::u8(std::uint8_t v) {
  put(v, 1);
}
void PayloadWriter::u16(std::uint16_t v) {
  put(v, 2);
}
void PayloadWriter::u32(std::uint32_t v) {
  put(v, 4);
}
void PayloadWriter::i64(std::int64_t v) {
  put(static_cast<std::uint64_t>(v), 8);
}
void PayloadWriter::f64(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  put(bits, 8);
}

std::uint64_t PayloadReader::get(int bytes) {
  if (pos_ + static_cast<std::size_t>(bytes) > size_) {
    ok_ = false;
    return 0;
  }
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(buf_[pos_++]) << (8 * i);
  return v;
}
std::uint8_t PayloadReader::u8() {
  return static_cast<std::uint8_t>(get(1));
}
std::uint16_t PayloadReader::u16() {
  return static_cast<std::uint16_t>(get(2));
}
std::uint32_t PayloadReader::u32() {
  return static_cast<std::uint32_t>(get(4));
}
std::int64_t PayloadReader::i64() {
  return static_cast<std::int64_t>(get(8));
}
double PayloadReader::f64() {
  const std::uint64_t bits = get(8);
  double v = 0;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace airtube::link
