#pragma once
/// @file
/// The bytes to and from a flight-computer board, whatever carries them: QEMU's UART as a TCP
/// server (tcp:HOST:PORT, a byte per emulator round trip), the emulator's bulk link (file:DIR:
/// DIR/airtube-link.in and DIR/airtube-link.out, made by the launcher before QEMU starts;
/// firmware/board/mps2_an500/emulator_link.hpp), or a serial device PATH[@BAUD] (a board's
/// port, a pseudo terminal; serial_port.hpp) that may go away and come back. Frames are the
/// serial bridge's; this only moves bytes, with a timeout on every wait.
#include <cstddef>
#include <cstdint>
#include <string>

#include "airtube/hil/serial_port.hpp"

namespace airtube::hil {

struct BoardLinkOptions {
  std::string endpoint;  ///< tcp:HOST:PORT, file:DIR or PATH[@BAUD]
  bool rtscts = false;   ///< serial device: hardware flow control (RTS/CTS)
  /// How long to wait for the emulator's socket, or for a device that is not there yet.
  double connect_timeout_s = 20;
  /// Serial device: how long a device that disappeared (a board reset, a cable pulled) may stay
  /// away before the link gives up; it is reopened every 100 ms meanwhile.
  double reconnect_timeout_s = 30;
  double send_timeout_s = 1;  ///< one frame into the socket or the line
};

struct BoardLinkCounters {
  std::int64_t bytes_down = 0, bytes_up = 0;
  std::int64_t send_timeouts = 0;          ///< frames the line or the socket did not take in time
  std::int64_t frames_lost_unplugged = 0;  ///< frames written while the device was away
  std::int64_t reconnects = 0;
  double longest_unplug_s = 0;
};

class BoardLink {
 public:
  explicit BoardLink(const BoardLinkOptions& options);
  ~BoardLink();
  BoardLink(const BoardLink&) = delete;
  BoardLink& operator=(const BoardLink&) = delete;

  /// Connects or opens the endpoint, waiting up to the connect timeout. False, with the reason
  /// on stderr, when it cannot.
  [[nodiscard]] bool open();
  /// Writes one frame (or any bytes) within the send timeout; what does not go is counted.
  void write(const std::uint8_t* bytes, std::size_t n);

  enum class Read : std::uint8_t {
    kData,       ///< `n` bytes read
    kNothing,    ///< nothing more now
    kUnplugged,  ///< the serial device went away (said why): reconnect() brings it back
    kClosed,     ///< the socket or the emulator's link closed: the link is over
  };
  /// Reads what has arrived, without waiting.
  [[nodiscard]] Read read(std::uint8_t* buf, std::size_t capacity, std::size_t& n);

  enum class Reconnect : std::uint8_t { kWaiting, kBack, kGaveUp };
  /// While unplugged, called on every poll: reopens the device every 100 ms; kBack once it is
  /// open again, kGaveUp past the reconnect timeout (said on stderr).
  [[nodiscard]] Reconnect reconnect();
  [[nodiscard]] bool unplugged() const { return tty_ && fd_ < 0; }
  /// Seconds the device was away before the last kBack.
  [[nodiscard]] double lastAbsenceS() const { return last_absence_s_; }

  /// A descriptor that becomes readable when the board has sent something (for poll(2)); a
  /// serial device reopened has a new one.
  [[nodiscard]] int waitDescriptor() const { return file_ ? notify_fd_ : fd_; }
  [[nodiscard]] bool isSerialDevice() const { return tty_; }
  [[nodiscard]] const SerialDeviceSpec& device() const { return tty_spec_; }
  [[nodiscard]] const BoardLinkCounters& counters() const { return counters_; }

 private:
  [[nodiscard]] bool openFileLink(const std::string& dir);
  [[nodiscard]] bool openTty(bool first);
  void lose(const char* why);

  BoardLinkOptions o_;
  BoardLinkCounters counters_;
  int fd_ = -1;         ///< bytes to the board (the socket, the bulk link's in-file, the tty)
  int rx_fd_ = -1;      ///< bytes from the board (the socket, or the out-file)
  int notify_fd_ = -1;  ///< bulk link: inotify on the out-file
  bool file_ = false, tty_ = false;
  SerialDeviceSpec tty_spec_;
  SerialPort port_;
  double unplugged_since_s_ = -1;  ///< monotonic time the device went away (-1: connected)
  double last_reopen_s_ = 0, last_absence_s_ = 0;
  std::string last_open_error_;
};

}  // namespace airtube::hil
