// airtube-bench-signing: the host's cost of the link signatures, per message: the tag of a
// signed STATE frame (what the bridge makes and the firmware checks), the check of one, and the
// tag of the LCM state and controller-status messages (the smallest and the largest). Prints
// the median, p99 and worst of single timed operations, and the share of the 100 ms period.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "airtube/cli/command_line.hpp"
#include "airtube/firmware/link/frame_authenticator.hpp"
#include "airtube/firmware/link/link_messages.hpp"
#include "airtube/firmware/link/serial_frame.hpp"

using namespace airtube;

namespace {

struct Result {
  double median_ns = 0, p99_ns = 0, max_ns = 0;
};

Result timeIt(int reps, const std::function<void()>& op) {
  std::vector<double> ns(static_cast<std::size_t>(reps));
  for (int i = 0; i < 200; ++i) op();  // warm the caches
  for (auto& v : ns) {
    const auto t0 = std::chrono::steady_clock::now();
    op();
    v = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  }
  std::sort(ns.begin(), ns.end());
  return {ns[ns.size() / 2],
          ns[static_cast<std::size_t>(0.99 * static_cast<double>(ns.size() - 1))], ns.back()};
}

}  // namespace

int main(int argc, char** argv) {
  airtube::cli::CommandLine app{
      "airtube-bench-signing: the host's cost of signing and checking one message."};
  int reps = 20000;
  app.add_option("--reps", reps, "timed operations per case")
      ->check(airtube::cli::Range(100, 10000000))
      ->capture_default_str();
  if (const auto exit_code = app.parse(argc, argv)) return *exit_code;
  std::uint8_t key_bytes[link::kKeyBytes];
  for (std::size_t i = 0; i < link::kKeyBytes; ++i) key_bytes[i] = static_cast<std::uint8_t>(i);
  link::SigningKey key;
  key.set(key_bytes);
  link::StateMsg state;
  std::uint8_t payload[link::kMaxPayload], frame[link::kMaxFrame];
  const std::size_t n = state.encode(payload, sizeof payload);
  std::uint64_t t = 1;
  std::size_t frame_size = 0;
  volatile std::uint8_t sink = 0;
  const Result sign_frame = timeIt(reps, [&] {
    frame_size = link::encodeSignedFrame(link::MessageId::kState, 0, payload, n, key,
                                         link::SenderId::kBridge, ++t, frame, sizeof frame);
    sink = static_cast<std::uint8_t>(sink ^ frame[frame_size - 3]);
  });
  link::FrameDecoder decoder;
  decoder.setSequenceCheck(false);
  link::Frame f;
  bool decoded = false;
  for (std::size_t i = 0; i < frame_size; ++i) decoded = decoder.push(frame[i], f);
  if (!decoded) {
    std::fprintf(stderr, "airtube-bench-signing: the signed frame did not decode\n");
    return 1;
  }
  const Result check_frame = timeIt(reps, [&] {
    std::uint8_t tag[link::kTagBytes];
    link::frameTag(key, f, tag);
    sink = static_cast<std::uint8_t>(sink ^
                                     (crypto::equalConstantTime(tag, f.tag, sizeof tag) ? 1 : 0));
  });
  // LCM: the encoded sizes of vehicle_state_t (144 B) and controller_status_t (1,051 B) plus
  // the channel name; what is hashed is all that matters for the cost.
  auto lcm_case = [&](std::size_t bytes) {
    std::vector<std::uint8_t> msg(bytes + 20, 0x5A);
    return timeIt(reps, [&] {
      link::TagBuilder b(key);
      b.add(msg.data(), msg.size());
      std::uint8_t tag[link::kTagBytes];
      b.finish(tag);
      sink = static_cast<std::uint8_t>(sink ^ tag[0]);
    });
  };
  const Result lcm_state = lcm_case(144), lcm_status = lcm_case(1051);
  std::printf("%-40s %10s %10s %10s %12s\n", "operation", "median_ns", "p99_ns", "max_ns",
              "max/period");
  auto row = [](const char* name, const Result& r) {
    std::printf("%-40s %10.0f %10.0f %10.0f %12.2e\n", name, r.median_ns, r.p99_ns, r.max_ns,
                r.max_ns * 1e-9 / 0.1);
  };
  row("sign a STATE frame (109 B payload)", sign_frame);
  row("check a STATE frame's tag", check_frame);
  row("tag an LCM vehicle_state_t (144 B)", lcm_state);
  row("tag an LCM controller_status_t (1051 B)", lcm_status);
  std::printf("(%d timed operations each; %zu-byte signed frame)\n", reps, frame_size);
  return sink == 0xFF ? 1 : 0;
}
