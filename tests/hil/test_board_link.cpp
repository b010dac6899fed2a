// The board's byte link (board_link.hpp) on each carrier, in one process: the emulator's bulk
// link (two files), QEMU's UART as a TCP server (a socket of the test's), and a serial device (a
// pseudo terminal) that goes away and does not come back.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "airtube/hil/board_link.hpp"

using namespace airtube;

namespace {

std::string readAllOf(hil::BoardLink& link, std::size_t want) {
  std::string got;
  std::uint8_t buf[256];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (got.size() < want && std::chrono::steady_clock::now() < deadline) {
    std::size_t n = 0;
    if (link.read(buf, sizeof buf, n) == hil::BoardLink::Read::kData) {
      got.append(reinterpret_cast<const char*>(buf), n);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  return got;
}

/// What the link reads next once it reads anything (up to 2 s).
hil::BoardLink::Read nextNonEmptyRead(hil::BoardLink& link) {
  std::uint8_t buf[16];
  std::size_t n = 0;
  hil::BoardLink::Read r = hil::BoardLink::Read::kNothing;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (r == hil::BoardLink::Read::kNothing && std::chrono::steady_clock::now() < deadline) {
    r = link.read(buf, sizeof buf, n);
  }
  return r;
}

const std::uint8_t kFrame[] = {0xA5, 0x5A, 0x01, 0x02, 0x03};

}  // namespace

TEST_CASE("the bulk link writes the in-file and reads the out-file", "[board-link]") {
  const std::filesystem::path dir = std::filesystem::path(AIRTUBE_TEST_OUTPUT_DIR) / "bulk-link";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "airtube-link.in").close();
  std::ofstream(dir / "airtube-link.out").close();
  hil::BoardLink link(hil::BoardLinkOptions{"file:" + dir.string()});
  REQUIRE(link.open());
  link.write(kFrame, sizeof kFrame);
  std::ifstream in(dir / "airtube-link.in", std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(written == std::string(reinterpret_cast<const char*>(kFrame), sizeof kFrame));
  std::size_t n = 0;
  std::uint8_t buf[64];
  CHECK(link.read(buf, sizeof buf, n) == hil::BoardLink::Read::kNothing);
  std::ofstream(dir / "airtube-link.out", std::ios::app | std::ios::binary) << "board";
  CHECK(readAllOf(link, 5) == "board");
  CHECK(link.counters().bytes_down == 5);
  CHECK(link.counters().bytes_up == 5);
}

TEST_CASE("the bulk link says what is missing", "[board-link]") {
  hil::BoardLink link(hil::BoardLinkOptions{"file:/nonexistent/airtube"});
  CHECK_FALSE(link.open());
}

TEST_CASE("QEMU's UART over TCP: bytes both ways, then the close ends the link", "[board-link]") {
  const int server = socket(AF_INET, SOCK_STREAM, 0);
  REQUIRE(server >= 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(bind(server, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0);
  socklen_t len = sizeof addr;
  REQUIRE(getsockname(server, reinterpret_cast<sockaddr*>(&addr), &len) == 0);
  REQUIRE(listen(server, 1) == 0);
  hil::BoardLinkOptions o;
  o.endpoint = "tcp:127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
  o.connect_timeout_s = 2;
  hil::BoardLink link(o);
  REQUIRE(link.open());
  const int board = accept(server, nullptr, nullptr);
  REQUIRE(board >= 0);
  link.write(kFrame, sizeof kFrame);
  std::uint8_t got[sizeof kFrame] = {};
  REQUIRE(recv(board, got, sizeof got, MSG_WAITALL) == static_cast<ssize_t>(sizeof got));
  CHECK(std::equal(got, got + sizeof got, kFrame));
  REQUIRE(send(board, "up", 2, 0) == 2);
  CHECK(readAllOf(link, 2) == "up");
  close(board);
  CHECK(nextNonEmptyRead(link) == hil::BoardLink::Read::kClosed);
  close(server);
}

TEST_CASE("no emulator listening, or a malformed endpoint: a clear refusal", "[board-link]") {
  hil::BoardLinkOptions o;
  o.endpoint = "tcp:127.0.0.1:1";  // nothing listens on port 1
  o.connect_timeout_s = 0.3;
  CHECK_FALSE(hil::BoardLink(o).open());
  o.endpoint = "tcp:no-port";
  CHECK_FALSE(hil::BoardLink(o).open());
  o.endpoint = "/dev/airtube-no-such-tty";
  CHECK_FALSE(hil::BoardLink(o).open());
}

TEST_CASE("a serial device that goes away is unplugged, retried, and given up after its timeout",
          "[board-link]") {
  int master = posix_openpt(O_RDWR | O_NOCTTY);
  REQUIRE(master >= 0);
  REQUIRE(grantpt(master) == 0);
  REQUIRE(unlockpt(master) == 0);
  hil::BoardLinkOptions o;
  o.endpoint = ptsname(master);
  o.reconnect_timeout_s = 0.3;
  hil::BoardLink link(o);
  REQUIRE(link.open());
  CHECK(link.isSerialDevice());
  link.write(kFrame, sizeof kFrame);
  std::uint8_t got[sizeof kFrame] = {};
  pollfd p{master, POLLIN, 0};
  REQUIRE(::poll(&p, 1, 1000) == 1);
  REQUIRE(::read(master, got, sizeof got) == static_cast<ssize_t>(sizeof got));
  CHECK(std::equal(got, got + sizeof got, kFrame));
  REQUIRE(::write(master, "ok", 2) == 2);
  CHECK(readAllOf(link, 2) == "ok");

  close(master);  // the board is gone (its pseudo terminal with it)
  REQUIRE(nextNonEmptyRead(link) == hil::BoardLink::Read::kUnplugged);
  CHECK(link.unplugged());
  link.write(kFrame, sizeof kFrame);  // lost, and counted
  CHECK(link.counters().frames_lost_unplugged == 1);
  hil::BoardLink::Reconnect rc = hil::BoardLink::Reconnect::kWaiting;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (rc == hil::BoardLink::Reconnect::kWaiting && std::chrono::steady_clock::now() < give_up) {
    rc = link.reconnect();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  CHECK(rc == hil::BoardLink::Reconnect::kGaveUp);
  CHECK(link.counters().reconnects == 0);
}
