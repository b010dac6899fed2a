#include "airtube/hil/serial_port.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace airtube::hil {
namespace {

struct BaudEntry {
  int baud;
  speed_t constant;
};

// Only the rates with a termios constant: a custom divisor (termios2, BOTHER) is not portable and
// no board here needs one.
constexpr BaudEntry kBaudRates[] = {
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000},
};

bool baudConstant(int baud, speed_t& out) {
  for (const BaudEntry& e : kBaudRates) {
    if (e.baud == baud) {
      out = e.constant;
      return true;
    }
  }
  return false;
}

std::string openError(const std::string& path, int err) {
  switch (err) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
      return path + ": no such device (is the board plugged in and powered?)";
    case EACCES:
    case EPERM:
      return path +
             ": permission denied (add the user to the device's group, usually dialout: "
             "sudo usermod -aG dialout $USER, then log in again)";
    case EBUSY:
      return path + ": busy (another program has it open)";
    default:
      return path + ": " + std::strerror(err);
  }
}

}  // namespace

std::string supportedBaudRates() {
  std::string s;
  for (const BaudEntry& e : kBaudRates) {
    if (!s.empty()) s += ", ";
    s += std::to_string(e.baud);
  }
  return s;
}

bool parseSerialDevice(const std::string& text, SerialDeviceSpec& out, std::string& error) {
  out = SerialDeviceSpec{};
  const auto at = text.rfind('@');
  out.path = at == std::string::npos ? text : text.substr(0, at);
  if (out.path.empty()) {
    error =
        "--serial: no device path in '" + text + "' (want PATH[@BAUD], e.g. /dev/ttyACM0@921600)";
    return false;
  }
  if (at != std::string::npos) {
    const std::string rate = text.substr(at + 1);
    char* end = nullptr;
    errno = 0;
    const long baud = std::strtol(rate.c_str(), &end, 10);
    speed_t unused;
    if (rate.empty() || *end != '\0' || errno != 0 || baud <= 0 || baud > 4000000 ||
        !baudConstant(static_cast<int>(baud), unused)) {
      error = "--serial: bad baud rate '" + rate + "' in '" + text +
              "' (supported: " + supportedBaudRates() + ")";
      return false;
    }
    out.baud = static_cast<int>(baud);
  }
  return true;
}

bool SerialPort::open(const SerialDeviceSpec& spec, std::string& error) {
  close();
  speed_t speed;
  if (!baudConstant(spec.baud, speed)) {
    error = spec.path + ": baud rate " + std::to_string(spec.baud) + " not supported (" +
            supportedBaudRates() + ")";
    return false;
  }
  // O_NOCTTY: the board must never become our controlling terminal; O_NONBLOCK: open does not
  // wait for carrier detect, and every read and write returns at once.
  const int fd = ::open(spec.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = openError(spec.path, errno);
    return false;
  }
  // Two bridges on one board would interleave their frames: take an exclusive advisory lock
  // (what minicom, screen and pyserial's exclusive mode honour) and the kernel's TIOCEXCL.
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    ::close(fd);
    error = err == EWOULDBLOCK ? openError(spec.path, EBUSY) : openError(spec.path, err);
    return false;
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int err = errno;
    ::close(fd);
    error = err == ENOTTY ? spec.path + ": not a serial device (tcgetattr: not a tty)"
                          : openError(spec.path, err);
    return false;
  }
  ::ioctl(fd, TIOCEXCL);
  ::cfmakeraw(&tio);  // no echo, no canonical mode, no signals, no CR/LF translation, 8 bits
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;  // CLOCAL: ignore modem lines (a bare UART has none)
  if (spec.rtscts) tio.c_cflag |= CRTSCTS;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);  // binary frames: no XON/XOFF
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0 ||
      ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int err = errno;
    ::close(fd);
    error = spec.path + ": the device refused 8N1 at " + std::to_string(spec.baud) +
            " baud: " + std::strerror(err);
    return false;
  }
  ::tcflush(fd, TCIOFLUSH);  // bytes from before we opened it are from another session
  fd_ = fd;
  return true;
}

void SerialPort::close() {
  if (fd_ >= 0) {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
    fd_ = -1;
  }
}

}  // namespace airtube::hil
