#include "airtube/hil/flight_recorder.hpp"
#include "airtube/hil/diagnostic.hpp"

#include <cerrno>
#include <cstring>
#include <iostream>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/truth_t.hpp"
#include "airtube/vehicle_state_t.hpp"

namespace airtube::hil {

namespace {
/// Escapes a channel prefix for LCM's subscription regex (prefixes are plain names).
std::string regexQuote(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::strchr(".^$|()[]{}*+?\\", c) != nullptr) out += '\\';
    out += c;
  }
  return out;
}
}  // namespace

FlightRecorder::FlightRecorder(lcm::LCM& lcm, const RecorderOptions& o,
                               const link::SigningKey* master)
    : FlightRecorder(lcm, o, nullptr,
                     master != nullptr && master->isSet()
                         ? std::optional<KeyRing>(KeyRing::fromMaster(*master))
                         : std::nullopt) {}

FlightRecorder::FlightRecorder(lcm::LCM& lcm, const RecorderOptions& o, const KeyRing* ring)
    : FlightRecorder(lcm, o, ring, std::nullopt) {}

FlightRecorder::FlightRecorder(lcm::LCM& lcm, const RecorderOptions& o, const KeyRing* ring,
                               std::optional<KeyRing> owned)
    : lcm_(lcm),
      o_(o),
      owned_(std::move(owned)),
      ring_(owned_ ? &*owned_ : ring),
      bus_(lcm, ring_, link::SenderId::kRecorder),
      ch_{o.prefix} {
  openSessionNow(guard_);
  complete_mask_ = kState | kStatus | kForces | (o.expect_command ? kCommand : 0) |
                   (o.expect_truth ? kTruth : 0);
  boot_id_ = wallUtime();
}

FlightRecorder::~FlightRecorder() {
  if (log_) close();
}

bool FlightRecorder::open() {
  std::FILE* probe = std::fopen(o_.log_path.c_str(), "wb");
  if (probe == nullptr) {
    std::cerr << "airtube-recorder: cannot write the log '" << o_.log_path
              << "': " << std::strerror(errno) << "\n";
    return false;
  }
  if (std::fclose(probe) != 0) {
    std::cerr << "airtube-recorder: cannot write the log '" << o_.log_path
              << "': " << std::strerror(errno) << "\n";
    return false;
  }
  log_ = std::make_unique<lcm::LogFile>(o_.log_path, "w");
  if (!log_->good()) {
    std::cerr << "airtube-recorder: cannot open the log '" << o_.log_path << "'\n";
    log_.reset();
    return false;
  }
  lcm_.subscribe(regexQuote(o_.prefix) + ".*", &FlightRecorder::onMessage, this);
  heartbeat(ProcessState::kRunning);
  return true;
}

bool FlightRecorder::spinOnce(int timeout_ms) {
  if (lcm_.handleTimeout(timeout_ms) < 0) return false;
  const std::int64_t now = wallUtime();
  if (now - last_heartbeat_wall_us_ > static_cast<std::int64_t>(o_.heartbeat_period_s * 1e6)) {
    heartbeat(ProcessState::kRunning);
  }
  return !failed_;
}

void FlightRecorder::drain(int quiet_ms, int max_ms) {
  const std::int64_t end_us = wallUtime() + static_cast<std::int64_t>(max_ms) * 1000;
  while (wallUtime() < end_us && lcm_.handleTimeout(quiet_ms) > 0) {
  }
}

void FlightRecorder::close() {
  if (!log_) return;
  heartbeat(failed_ ? ProcessState::kFailed : ProcessState::kFinished);
  drain(50);  // our own last heartbeat, and anything behind it
  if (std::fflush(log_->getFilePtr()) != 0) {
    ++counters_.write_errors;
    failed_ = true;
  }
  log_.reset();
}

bool FlightRecorder::stepOf(const lcm::ReceiveBuffer* rbuf, const std::string& channel,
                            StepMessage& out) const {
  // Decodes as Msg and hands the message to `take`, which fills `out` (false: not a step's).
  auto decode = [rbuf](auto msg, auto take) { return decodeChecked(rbuf, msg) && take(msg); };
  if (channel == ch_.state()) {
    return decode(airtube::vehicle_state_t{}, [&](const auto& m) {
      out = {m.utime, kState, m.boot_id};
      return true;
    });
  }
  if (channel == ch_.truth()) {
    return decode(airtube::truth_t{}, [&](const auto& m) {
      out = {m.utime, kTruth, 0};
      return true;
    });
  }
  // A hot standby's computers: either one's command and status complete a step (the record
  // keeps both; the forces say whose reached the motors).
  if (channel == ch_.escCommand() || channel == ch_.escCommand(Computer::kB)) {
    return decode(airtube::esc_command_t{}, [&](const auto& m) {
      out = {m.state_utime, kCommand, 0};
      return true;
    });
  }
  if (channel == ch_.controllerStatus() || channel == ch_.controllerStatus(Computer::kB)) {
    return decode(airtube::controller_status_t{}, [&](const auto& m) {
      out = {m.state_utime, kStatus, 0};
      return !m.from_tick;  // a status of the FC's own clock answers no step
    });
  }
  if (channel == ch_.motorForces()) {
    return decode(airtube::motor_forces_t{}, [&](const auto& m) {
      // Forces of a step whose period ended with no command (bounded periods): no computer
      // answered it, so it has no command or status to wait for.
      out = {m.utime,
             static_cast<std::uint8_t>(m.commander < 0 ? kForces | kCommand | kStatus : kForces),
             0};
      return true;
    });
  }
  return false;
}

bool FlightRecorder::genuine(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  if (ring_ == nullptr) return true;
  const link::AuthVerdict v = checkLcmSignature(
      *ring_, guard_, channel, static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size,
      allowedSender(ch_, channel), link::timestampFromUnixUs(wallUtime()));
  return v == link::AuthVerdict::kAccepted;
}

bool FlightRecorder::writeEvent(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  lcm::LogEvent ev{};
  ev.timestamp = rbuf->recv_utime;
  ev.channel = channel;
  ev.datalen = static_cast<std::int32_t>(rbuf->data_size);
  ev.data = rbuf->data;
  if (log_->writeEvent(&ev) != 0) {
    ++counters_.write_errors;
    if (!failed_) {
      std::cerr << "airtube-recorder: writing '" << o_.log_path
                << "' failed: " << std::strerror(errno) << "\n";
    }
    failed_ = true;  // never acknowledge a step that is not in the log
    return false;
  }
  ++counters_.events;
  counters_.bytes += rbuf->data_size;
  return true;
}

void FlightRecorder::onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  if (!log_ || rbuf == nullptr || rbuf->data == nullptr) return;
  // The vehicle's own messages are written, all of them; the rest (forged, replayed, broken:
  // evidence) within the step's budget, so that no flood can grow the log without bound.
  StepMessage step;
  const bool is_step = stepOf(rbuf, channel, step);
  const bool own =
      (is_step || allowedSender(ch_, channel) != link::SenderId::kNone) && genuine(rbuf, channel);
  if (!own) {
    const auto size = static_cast<std::int64_t>(rbuf->data_size);
    if (evidence_bytes_this_step_ + size > o_.evidence_bytes_per_step) {
      ++counters_.evidence_not_written;
      if (is_step) ++counters_.not_counted;
      return;
    }
    evidence_bytes_this_step_ += size;
    ++counters_.evidence_written;
  }
  if (!writeEvent(rbuf, channel)) return;
  if (!is_step) return;
  const std::int64_t utime = step.utime;
  if (!own) {
    ++counters_.not_counted;
    return;
  }
  ++counters_.step_messages;
  if (step.part == kState) {
    if (step.boot_id != state_boot_id_) {
      // Another run id: a simulator (re)started, or one odd state. As the flight computer's
      // gate does, the steps begin again from zero only after kRunConfirmStates states of that
      // run in a row; until then it counts for no step (written all the same).
      if (state_boot_id_ != 0 && !confirmRun(step.boot_id)) {
        ++counters_.other_run_states;
        return;
      }
      state_boot_id_ = step.boot_id;
      candidate_states_ = 0;
      parts_.clear();
      last_complete_utime_ = -1;
    } else {
      candidate_states_ = 0;  // a state of the simulator's run breaks another run's streak
    }
    if (utime <= last_complete_utime_) {
      // Asked again: our acknowledgement (or something else of the step) was lost.
      acknowledge(utime);
      return;
    }
  }
  if (utime <= last_complete_utime_) return;  // a repeat of a step already held
  std::uint8_t& held = parts_[utime];
  held = static_cast<std::uint8_t>(held | step.part);
  if ((held & complete_mask_) != complete_mask_) return;
  // Everything of the step is in the log's buffer: hand it to the operating system before
  // saying so (a crash of the recorder then loses nothing acknowledged).
  if (std::fflush(log_->getFilePtr()) != 0) {
    failed_ = true;
    ++counters_.write_errors;
    return;
  }
  last_complete_utime_ = utime;
  evidence_bytes_this_step_ = 0;
  parts_.erase(parts_.begin(), parts_.upper_bound(utime));
  ++counters_.steps_acknowledged;
  acknowledge(utime);
}

bool FlightRecorder::confirmRun(std::int64_t boot_id) {
  if (boot_id != candidate_boot_id_) {
    candidate_boot_id_ = boot_id;
    candidate_states_ = 0;
  }
  return ++candidate_states_ >= kRunConfirmStates;
}

void FlightRecorder::acknowledge(std::int64_t utime) {
  if (!o_.acknowledge || failed_) return;
  airtube::heartbeat_t hb{};
  hb.utime = utime;
  hb.wall_utime = wallUtime();
  hb.seq = heartbeat_seq_++;
  hb.process = static_cast<std::int8_t>(Process::kRecorder);
  hb.state = static_cast<std::int8_t>(ProcessState::kRunning);
  hb.boot_id = boot_id_;
  hb.security = bus_.secure() ? 0 : 1;
  stampSoftwareVersion(hb);
  bus_.publish(ch_.recorderAck(), hb);
}

void FlightRecorder::heartbeat(ProcessState state) {
  last_heartbeat_wall_us_ = wallUtime();
  publishHeartbeat(bus_, ch_.heartbeat("REC"), Process::kRecorder, state, last_complete_utime_,
                   heartbeat_seq_, boot_id_);
}

std::string FlightRecorder::summary() const {
  return formatText(
      "airtube-recorder: %lld messages (%lld bytes) in %s; %lld steps held and "
      "acknowledged; %lld messages not counted for a step (undecodable or refused "
      "signature); evidence (messages not the vehicle's own): %lld written, %lld "
      "over the budget of %lld bytes a step counted but not written; %lld write errors",
      static_cast<long long>(counters_.events), static_cast<long long>(counters_.bytes),
      o_.log_path.c_str(), static_cast<long long>(counters_.steps_acknowledged),
      static_cast<long long>(counters_.not_counted),
      static_cast<long long>(counters_.evidence_written),
      static_cast<long long>(counters_.evidence_not_written),
      static_cast<long long>(o_.evidence_bytes_per_step),
      static_cast<long long>(counters_.write_errors));
}

}  // namespace airtube::hil
