#include "airtube/hil/board_link.hpp"
#include "airtube/hil/diagnostic.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/inotify.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>

namespace airtube::hil {
namespace {

double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// connect() that gives up after timeout_s (a blocking connect can wait minutes for a SYN).
bool connectWithin(int fd, const sockaddr* addr, socklen_t len, double timeout_s) {
  const int flags = fcntl(fd, F_GETFL, 0);
  fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  bool ok = connect(fd, addr, len) == 0;
  if (!ok && errno == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    const int ms = timeout_s > 0 ? static_cast<int>(timeout_s * 1000) : 0;
    int err = 0;
    socklen_t err_len = sizeof err;
    ok = ::poll(&p, 1, ms) == 1 && getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &err_len) == 0 &&
         err == 0;
  }
  fcntl(fd, F_SETFL, flags);  // blocking again; every later wait has its own timeout
  return ok;
}

/// tcp:HOST:PORT within timeout_s: the socket, -1 when nothing answered, -2 for a bad spec.
int connectTcp(const std::string& endpoint, double timeout_s) {
  const std::string rest = endpoint.substr(4);
  const auto colon = rest.rfind(':');
  if (colon == std::string::npos) return -2;
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  const double start = nowS();
  while (nowS() - start < timeout_s) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* res = nullptr;
    if (getaddrinfo(host.c_str(), port.c_str(), &hints, &res) == 0 && res != nullptr) {
      const int fd = socket(res->ai_family, res->ai_socktype, res->ai_protocol);
      if (fd >= 0 && connectWithin(fd, res->ai_addr, res->ai_addrlen, start + timeout_s - nowS())) {
        freeaddrinfo(res);
        const int one = 1;
        setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        return fd;
      }
      if (fd >= 0) close(fd);
      freeaddrinfo(res);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return -1;
}

}  // namespace

BoardLink::BoardLink(const BoardLinkOptions& options) : o_(options) {}

BoardLink::~BoardLink() {
  if (tty_) {  // the port owns the descriptor
    port_.close();
    fd_ = rx_fd_ = -1;
  }
  if (rx_fd_ >= 0 && rx_fd_ != fd_) close(rx_fd_);
  if (notify_fd_ >= 0) close(notify_fd_);
  if (fd_ >= 0) close(fd_);
}

bool BoardLink::open() {
  if (o_.endpoint.rfind("file:", 0) == 0) return openFileLink(o_.endpoint.substr(5));
  if (o_.endpoint.rfind("tcp:", 0) == 0) {
    fd_ = rx_fd_ = connectTcp(o_.endpoint, o_.connect_timeout_s);
    if (fd_ == -2) {
      std::cerr << "airtube-hil: --serial wants tcp:HOST:PORT or file:DIR, got '" << o_.endpoint
                << "'\n";
      return false;
    }
    if (fd_ < 0) {
      std::cerr << "airtube-hil: cannot connect to the firmware's UART at " << o_.endpoint
                << " within " << o_.connect_timeout_s << " s (is qemu-system-arm running?)\n";
      return false;
    }
    return true;
  }
  std::string error;
  if (!parseSerialDevice(o_.endpoint, tty_spec_, error)) {
    std::cerr << "airtube-hil: " << error << "\n";
    return false;
  }
  tty_spec_.rtscts = o_.rtscts;
  tty_ = true;
  // A device that is not there yet may still be enumerating (a board just plugged in): wait
  // for it up to the connect timeout; any other error is final at once.
  const double give_up = nowS() + o_.connect_timeout_s;
  while (!openTty(true)) {
    const bool absent = ::access(tty_spec_.path.c_str(), F_OK) != 0;
    if (!absent || nowS() >= give_up) {
      std::cerr << "airtube-hil: cannot open the serial device: " << last_open_error_;
      if (absent) std::cerr << " (waited " << o_.connect_timeout_s << " s for it)";
      std::cerr << "\n";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  printDiagnostic("airtube-hil: serial device %s open: %d baud 8N1, %s flow control\n",
                  tty_spec_.path.c_str(), tty_spec_.baud, tty_spec_.rtscts ? "RTS/CTS" : "no");
  return true;
}

bool BoardLink::openFileLink(const std::string& dir) {
  const std::string in = dir + "/airtube-link.in", out = dir + "/airtube-link.out";
  fd_ = ::open(in.c_str(), O_WRONLY | O_APPEND);
  rx_fd_ = ::open(out.c_str(), O_RDONLY | O_NONBLOCK);
  if (fd_ < 0 || rx_fd_ < 0) {
    std::cerr << "airtube-hil: the bulk link needs " << in << " and " << out
              << " (made before QEMU starts): " << std::strerror(errno) << "\n";
    return false;
  }
  notify_fd_ = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (notify_fd_ < 0 || inotify_add_watch(notify_fd_, out.c_str(), IN_MODIFY) < 0) {
    std::cerr << "airtube-hil: cannot watch " << out << ": " << std::strerror(errno) << "\n";
    return false;
  }
  file_ = true;
  return true;
}

bool BoardLink::openTty(bool first) {
  std::string error;
  if (!port_.open(tty_spec_, error)) {
    // While reconnecting, each new reason is said once (open() says its own).
    if (!first && error != last_open_error_) std::cerr << "airtube-hil: " << error << "\n";
    last_open_error_ = error;
    return false;
  }
  last_open_error_.clear();
  fd_ = rx_fd_ = port_.fd();
  return true;
}

void BoardLink::lose(const char* why) {
  if (!tty_ || fd_ < 0) return;
  port_.close();
  fd_ = rx_fd_ = -1;
  unplugged_since_s_ = nowS();
  last_reopen_s_ = unplugged_since_s_;
  std::cerr << "airtube-hil: the serial device " << tty_spec_.path << " went away (" << why
            << "); trying to reopen it every 100 ms for up to " << o_.reconnect_timeout_s
            << " s (the firmware's own clock keeps it safe meanwhile)\n";
}

BoardLink::Reconnect BoardLink::reconnect() {
  const double now = nowS();
  if (now - unplugged_since_s_ > o_.reconnect_timeout_s) {
    std::cerr << "airtube-hil: the serial device " << tty_spec_.path << " did not come back within "
              << o_.reconnect_timeout_s << " s\n";
    return Reconnect::kGaveUp;
  }
  if (now - last_reopen_s_ < 0.1) return Reconnect::kWaiting;
  last_reopen_s_ = now;
  if (!openTty(false)) return Reconnect::kWaiting;
  last_absence_s_ = nowS() - unplugged_since_s_;
  counters_.longest_unplug_s = std::max(counters_.longest_unplug_s, last_absence_s_);
  ++counters_.reconnects;
  unplugged_since_s_ = -1;
  return Reconnect::kBack;
}

void BoardLink::write(const std::uint8_t* bytes, std::size_t n) {
  std::size_t done = 0;
  const double deadline = nowS() + o_.send_timeout_s;
  if (tty_) {
    if (fd_ < 0) {
      ++counters_.frames_lost_unplugged;  // a lost state is asked for again by the simulator
      return;
    }
    while (done < n) {
      pollfd p{fd_, POLLOUT, 0};
      const int left_ms = static_cast<int>((deadline - nowS()) * 1000);
      if (left_ms <= 0 || ::poll(&p, 1, left_ms) <= 0) {
        ++counters_.send_timeouts;  // the line is slower than the frames (the frame budget)
        return;
      }
      if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
        lose("hung up while writing");
        ++counters_.frames_lost_unplugged;
        return;
      }
      const ssize_t w = ::write(fd_, bytes + done, n - done);
      if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
      if (w <= 0) {
        lose(w < 0 ? std::strerror(errno) : "write returned 0");
        ++counters_.frames_lost_unplugged;
        return;
      }
      done += static_cast<std::size_t>(w);
      counters_.bytes_down += w;
    }
    return;
  }
  if (file_) {
    // A regular file takes everything at once; a short write means the disk is full.
    while (done < n) {
      const ssize_t w = ::write(fd_, bytes + done, n - done);
      if (w <= 0) {
        ++counters_.send_timeouts;
        return;
      }
      done += static_cast<std::size_t>(w);
      counters_.bytes_down += w;
    }
    return;
  }
  while (done < n) {
    // Wait until the socket takes bytes, never longer than the send timeout in all.
    pollfd p{fd_, POLLOUT, 0};
    const int left_ms = static_cast<int>((deadline - nowS()) * 1000);
    if (left_ms <= 0 || ::poll(&p, 1, left_ms) <= 0) {
      ++counters_.send_timeouts;
      return;  // the frame is lost; a lost state is asked for again by the simulator
    }
    const ssize_t w = ::send(fd_, bytes + done, n - done, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    if (w <= 0) return;  // a broken link shows up when it is read
    done += static_cast<std::size_t>(w);
    counters_.bytes_down += w;
  }
}

BoardLink::Read BoardLink::read(std::uint8_t* buf, std::size_t capacity, std::size_t& n) {
  n = 0;
  ssize_t got = 0;
  if (file_) {
    std::uint8_t events[4096];
    while (::read(notify_fd_, events, sizeof events) > 0) {
    }
    got = ::read(rx_fd_, buf, capacity);
    if (got == 0 || (got < 0 && errno == EAGAIN)) return Read::kNothing;
  } else if (tty_) {
    if (fd_ < 0) return Read::kNothing;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return Read::kNothing;
    got = ::read(fd_, buf, capacity);
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) return Read::kNothing;
    if (got <= 0) {
      // The other end went away: a USB device unplugged or reset gives EIO, a pseudo terminal
      // whose master closed gives EIO or a hang-up (bytes that came before it were read and
      // decoded on the earlier rounds).
      lose(got < 0 ? std::strerror(errno) : "hang-up");
      return Read::kUnplugged;
    }
  } else {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return Read::kNothing;
    got = recv(fd_, buf, capacity, 0);
    // QEMU writes the UART a byte at a time, and its socket may delay small writes until they
    // are acknowledged (Nagle); acknowledging at once keeps a step from waiting 40 ms for the
    // delayed ACK.
    const int one = 1;
    setsockopt(fd_, IPPROTO_TCP, TCP_QUICKACK, &one, sizeof one);
  }
  if (got <= 0) {
    std::cerr << "airtube-hil: the serial link to the firmware closed\n";
    return Read::kClosed;
  }
  n = static_cast<std::size_t>(got);
  counters_.bytes_up += got;
  return Read::kData;
}

}  // namespace airtube::hil
