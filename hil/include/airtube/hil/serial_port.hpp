#pragma once
/// @file
/// A serial device (a flight-computer board's USB CDC-ACM port, an FTDI adapter, a pseudo
/// terminal) opened with termios in raw mode: 8 data bits, no parity, 1 stop bit, no echo, no
/// line discipline, non-blocking reads and writes. Used by the bridge's `--serial PATH[@BAUD]`.
#include <cstdint>
#include <string>

namespace airtube::hil {

/// `PATH[@BAUD]` as given to --serial: the device path and its baud rate.
struct SerialDeviceSpec {
  std::string path;
  int baud = 115200;  ///< default: what every USB-serial bridge and board supports
  bool rtscts = false;
};

/// Parses `PATH[@BAUD]`. False (with `error` saying why) for an empty path or a baud rate this
/// POSIX system has no constant for.
[[nodiscard]] bool parseSerialDevice(const std::string& text, SerialDeviceSpec& out,
                                     std::string& error);

/// The baud rates termios can set on Linux (B9600 ... B4000000), comma-separated, for errors.
std::string supportedBaudRates();

/// Bytes a second an 8N1 line carries at `baud` (10 bits a byte: start, 8 data, stop).
inline double bytesPerSecond8N1(int baud) {
  return baud / 10.0;
}

/// An open serial device. Not copyable; closes on destruction.
class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort() { close(); }

  /// Opens and configures the device. On failure returns false and `error` says what went wrong
  /// in the user's terms: a missing device, a busy one (another program holds it), a permission
  /// problem, a path that is not a serial device, a rate the device refuses.
  [[nodiscard]] bool open(const SerialDeviceSpec& spec, std::string& error);
  void close();
  [[nodiscard]] bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace airtube::hil
