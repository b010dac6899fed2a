#include "log_csv.hpp"

#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>

#include "airtube/controller_status_t.hpp"
#include "airtube/esc_command_t.hpp"
#include "airtube/esc_telemetry_t.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/message_layout.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/mission_t.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/truth_t.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "airtube/world_t.hpp"

namespace airtube::report {
namespace {

/// One CSV row, and on the first row of a file its header: every column says its unit.
class Row {
 public:
  explicit Row(bool with_header) : with_header_(with_header) {}

  void real(const std::string& name, const char* unit, double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);  // exact: a double survives the round trip
    add(name, unit, buf);
  }
  void integer(const std::string& name, const char* unit, std::int64_t v) {
    add(name, unit, std::to_string(v));
  }
  void flag(const std::string& name, bool v) { add(name, "0/1", v ? "1" : "0"); }
  void text(const std::string& name, const char* unit, const std::string& v) { add(name, unit, v); }
  template <typename T, std::size_t N>
  void reals(const std::string& name, const char* unit, const T (&a)[N]) {
    for (std::size_t i = 0; i < N; ++i) real(name + "_" + std::to_string(i), unit, a[i]);
  }
  template <typename T, std::size_t N>
  void integers(const std::string& name, const char* unit, const T (&a)[N]) {
    for (std::size_t i = 0; i < N; ++i) integer(name + "_" + std::to_string(i), unit, a[i]);
  }
  template <typename T, std::size_t N>  // LCM's boolean is an int8_t
  void flags(const std::string& name, const T (&a)[N]) {
    for (std::size_t i = 0; i < N; ++i) flag(name + "_" + std::to_string(i), a[i] != 0);
  }
  /// The signature every message carries as its last field.
  void signature(const airtube::signature_t& s) {
    integer("auth_sender", "enum: 1 sim 2 fc 3 bridge 4 tool 5 recorder 6 fc B", s.sender);
    integer("auth_timestamp", "10 us since 2015-01-01 UTC", s.timestamp);
    char hex[13];
    for (int i = 0; i < 6; ++i) {
      std::snprintf(hex + 2 * i, 3, "%02x", static_cast<unsigned>(s.tag[i] & 0xFF));
    }
    text("auth_tag", "hex", hex);
  }

  const std::string& header() const { return header_; }
  const std::string& values() const { return values_; }
  int columns() const { return columns_; }

 private:
  void add(const std::string& name, const char* unit, const std::string& value) {
    if (columns_ > 0) values_ += ',';
    values_ += value;
    if (with_header_) {
      if (columns_ > 0) header_ += ',';
      header_ += name;
      if (unit != nullptr && unit[0] != '\0') {
        header_ += " [";
        header_ += unit;
        header_ += ']';
      }
    }
    ++columns_;
  }
  bool with_header_;
  std::string header_, values_;
  int columns_ = 0;
};

// --- the columns of each message type (units from the .lcm files' comments) -------------------

/// The 12 states as the state and the truth both carry them.
template <typename Msg>
void stateColumns(Row& r, const Msg& m) {
  r.reals("position_m", "m", m.position_m);
  r.reals("velocity_mps", "m/s", m.velocity_mps);
  r.reals("euler_rad", "rad", m.euler_rad);
  r.reals("body_rate_radps", "rad/s", m.body_rate_radps);
}

void columns(Row& r, const airtube::vehicle_state_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("seq", "count", m.seq);
  r.integer("boot_id", "id", m.boot_id);
  stateColumns(r, m);
  r.flag("on_ground", m.on_ground);
  r.signature(m.auth);
}

void columns(Row& r, const airtube::truth_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("seq", "count", m.seq);
  stateColumns(r, m);
  // The navigation error is in the 12 states' own units.
  static const char* const kStateUnits[12] = {"m",   "m",   "m",   "m/s",   "m/s",   "m/s",
                                              "rad", "rad", "rad", "rad/s", "rad/s", "rad/s"};
  for (int i = 0; i < 12; ++i)
    r.real("nav_error_" + std::to_string(i), kStateUnits[i], m.nav_error[i]);
  r.real("nav_latency_s", "s", m.nav_latency_s);
  r.integer("nav_grade", "enum: 0 truth 1 gnss-ins 2 rtk", m.nav_grade);
  r.reals("wind_mps", "m/s", m.wind_mps);
  r.real("drag_energy_j", "J", m.drag_energy_j);
  r.signature(m.auth);
}

void columns(Row& r, const airtube::controller_status_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("seq", "count", m.seq);
  r.integer("state_utime", "us", m.state_utime);
  r.real("solve_us", "us", m.solve_us);
  r.integer("iterations", "solver passes", m.iterations);
  r.integer("solver_status", "enum: solver::SolveStatus", m.solver_status);
  r.flag("fallback", m.fallback);
  r.flag("holding", m.holding);
  r.flag("failsafe", m.failsafe);
  r.integer("rung", "enum: app::Rung", m.rung);
  r.integer("phase", "enum: app::Phase", m.phase);
  r.integer("motor_lost", "0 none or motor 1..4", m.motor_lost);
  r.flag("from_tick", m.from_tick);
  r.integer("states_refused", "count", m.states_refused);
  r.flag("landed", m.landed);
  r.integer("active_state_bounds", "count", m.active_state_bounds);
  r.integer("fallbacks_total", "count", m.fallbacks_total);
  r.integer("leg", "index", m.leg);
  r.reals("motor_force_cmd_n", "N", m.motor_force_cmd_n);
  r.reals("reference_position_m", "m", m.reference_position_m);
  r.reals("reference_velocity_mps", "m/s", m.reference_velocity_mps);
  for (int k = 0; k < hil::kPredictedPoints; ++k) {
    r.reals("predicted_position_m_" + std::to_string(k), "m", m.predicted_position_m[k]);
  }
  r.integer("messages_dropped", "count", m.messages_dropped);
  r.integer("step_instructions", "instructions", m.step_instructions);
  r.integer("stack_peak_bytes", "B", m.stack_peak_bytes);
  r.signature(m.auth);
}

void columns(Row& r, const airtube::esc_command_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("seq", "count", m.seq);
  r.integer("state_utime", "us", m.state_utime);
  // The 16-bit DShot frames, as unsigned numbers (LCM carries them as int16).
  for (int i = 0; i < 4; ++i) {
    r.integer("dshot_" + std::to_string(i), "DShot600 frame",
              static_cast<std::uint16_t>(m.dshot[i]));
  }
  r.flag("armed", m.armed);
  r.integer("rung", "enum: app::Rung", m.rung);
  r.integer("phase", "enum: app::Phase", m.phase);
  r.integer("boot_id", "run id", m.boot_id);
  r.signature(m.auth);
}

void columns(Row& r, const airtube::esc_telemetry_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("seq", "count", m.seq);
  r.integers("erpm", "eRPM", m.erpm);
  r.integers("temperature_c", "degC", m.temperature_c);
  r.reals("voltage_v", "V", m.voltage_v);
  r.reals("current_a", "A", m.current_a);
  r.integers("consumption_mah", "mAh", m.consumption_mah);
  r.flags("armed", m.armed);
  r.integer("frames_ok", "count", m.frames_ok);
  r.integer("bad_checksum", "count", m.bad_checksum);
  r.integer("commands_ignored", "count", m.commands_ignored);
  r.integer("throttle_disarmed", "count", m.throttle_disarmed);
  r.integer("signal_loss_cuts", "count", m.signal_loss_cuts);
  r.integer("messages_dropped", "count", m.messages_dropped);
  r.signature(m.auth);
}

void columns(Row& r, const airtube::motor_forces_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("seq", "count", m.seq);
  r.integer("command_seq", "count", m.command_seq);
  r.reals("force_n", "N", m.force_n);
  r.flags("motor_running", m.motor_running);
  r.integer("commander", "0 A 1 B -1 none", m.commander);
  r.integer("switch_reason", "enum: 0 none 1 missing 2 failsafe 3 restarted", m.switch_reason);
  r.flag("ladder", m.ladder);
  r.signature(m.auth);
}

void columns(Row& r, const airtube::heartbeat_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("wall_utime", "us since 1970-01-01 UTC", m.wall_utime);
  r.integer("seq", "count", m.seq);
  r.integer("process", "enum: 1 sim 2 fc 3 bridge 4 launcher 5 recorder", m.process);
  r.integer("state", "enum: 0 starting 1 running 2 finished 3 failed", m.state);
  r.integer("boot_id", "id", m.boot_id);
  r.integer("auth_dropped", "count", m.auth_dropped);
  r.integer("security", "enum: 0 signed 1 insecure", m.security);
  r.text("software_version", "airtube version", hil::softwareVersion(m));
  r.signature(m.auth);
}

void columns(Row& r, const airtube::mission_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("boot_id", "id", m.boot_id);
  r.integer("profile", "enum: 0 default 1 seed", m.profile);
  r.integer("tube_frame", "enum: 0 world 1 path", m.tube_frame);
  r.integer("controller", "enum: 0 tracking 1 contouring", m.controller);
  r.real("tube_radius_m", "m", m.tube_radius_m);
  r.real("attitude_limit_deg", "deg", m.attitude_limit_deg);
  r.real("landing_tolerance_m", "m", m.landing_tolerance_m);
  r.real("time_energy_weight", "0 min energy .. 1 min time", m.time_energy_weight);
  r.real("jerk_limit_mps3", "m/s^3", m.jerk_limit_mps3);
  r.flag("drag", m.drag != 0);
  r.real("drag_area_m2", "m^2", m.drag_area_m2);
  r.flag("tilt_check", m.tilt_check != 0);
  r.real("tilt_margin_deg", "deg", m.tilt_margin_deg);
  r.integer("forecast_wind_given", "bits: 1 east 2 north", m.forecast_wind_given);
  r.real("forecast_wind_east_mps", "m/s", m.forecast_wind_east_mps);
  r.real("forecast_wind_north_mps", "m/s", m.forecast_wind_north_mps);
  // The route's text stays out of the table (airtube-report reads it from the record).
  r.integer("route_text_bytes", "bytes", m.route_text_bytes);
  r.signature(m.auth);
}

void columns(Row& r, const airtube::world_t& m) {
  r.integer("utime", "us", m.utime);
  r.integer("part", "enum: 1 the simulator's 2 the bridge's", m.part);
  r.integer("inertia", "enum: 0 table1 1 point-masses", m.inertia);
  r.flag("drag", m.drag != 0);
  r.real("drag_area_m2", "m^2", m.drag_area_m2);
  r.real("wind_east_mps", "m/s", m.wind_east_mps);
  r.real("wind_north_mps", "m/s", m.wind_north_mps);
  r.real("gust_std_mps", "m/s", m.gust_std_mps);
  r.real("gust_tau_s", "s", m.gust_tau_s);
  r.integer("wind_seed", "seed", m.wind_seed);
  r.integer("nav_grade", "enum: 0 truth 1 gnss-ins 2 rtk", m.nav_grade);
  r.integer("nav_seed", "seed", m.nav_seed);
  r.real("mass_scale", "ratio", m.mass_scale);
  r.real("inertia_scale", "ratio", m.inertia_scale);
  r.reals("motor_scale", "ratio", m.motor_scale);
  r.reals("motor_lag_s", "s", m.motor_lag_s);
  r.real("nav_jump_from_s", "s", m.nav_jump_from_s);
  r.real("nav_jump_s", "s", m.nav_jump_s);
  r.real("nav_jump_m", "m", m.nav_jump_m);
  r.integer("stop_motor", "motor 1..4 (0: none)", m.stop_motor);
  r.real("stop_at_s", "s", m.stop_at_s);
  r.real("drop_rate", "share", m.drop_rate);
  r.real("latency_ms", "ms", m.latency_ms);
  r.real("corrupt_rate", "share", m.corrupt_rate);
  r.integer("fault_seed", "seed", m.fault_seed);
  r.signature(m.auth);
}

// --- recognising a message by its fingerprint ---------------------------------------------------

/// Decodes `data` as Msg and fills the row; false for a truncated or malformed body.
using RowFiller = std::function<bool(const void* data, int size, Row& row)>;

template <typename Msg>
RowFiller fillerFor() {
  return [](const void* data, int size, Row& row) {
    Msg m{};  // value-initialised: decode fills every field, the compiler cannot see it
    if (m.decode(data, 0, size) != size) return false;
    columns(row, m);
    return true;
  };
}

struct KnownType {
  std::int64_t hash;
  const char* name;
  RowFiller fill;
};

template <typename Msg>
KnownType known(const char* name) {
  return {Msg::getHash(), name, fillerFor<Msg>()};
}

const std::vector<KnownType>& knownTypes() {
  static const std::vector<KnownType> types = {
      known<airtube::vehicle_state_t>("airtube.vehicle_state_t"),
      known<airtube::truth_t>("airtube.truth_t"),
      known<airtube::controller_status_t>("airtube.controller_status_t"),
      known<airtube::esc_command_t>("airtube.esc_command_t"),
      known<airtube::esc_telemetry_t>("airtube.esc_telemetry_t"),
      known<airtube::motor_forces_t>("airtube.motor_forces_t"),
      known<airtube::heartbeat_t>("airtube.heartbeat_t"),
      known<airtube::mission_t>("airtube.mission_t"),
      known<airtube::world_t>("airtube.world_t"),
  };
  return types;
}

const KnownType* typeOf(const void* data, std::int64_t size) {
  if (data == nullptr || size < 8) return nullptr;
  const auto* b = static_cast<const std::uint8_t*>(data);
  std::uint64_t h = 0;
  for (int i = 0; i < 8; ++i) h = (h << 8) | b[i];  // LCM writes the fingerprint big-endian
  for (const KnownType& t : knownTypes()) {
    if (static_cast<std::uint64_t>(t.hash) == h) return &t;
  }
  return nullptr;
}

std::string fileNameFor(const std::string& channel) {
  std::string s = channel;
  for (char& c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) c = '_';
  }
  return s + ".csv";
}

struct OpenChannel {
  std::size_t index = 0;  ///< into CsvExport::channels
  std::FILE* file = nullptr;
  const KnownType* type = nullptr;
};

}  // namespace

bool exportLogCsv(const std::string& log_path, const std::string& dir, const hil::KeyRing* keys,
                  const hil::Channels& channels, CsvExport& out, std::string& error) {
  out = CsvExport{};
  lcm::LogFile log(log_path, "r");
  if (!log.good()) {
    error = "cannot read LCM log " + log_path;
    return false;
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  std::unique_ptr<hil::LogVerifier> verifier;
  if (keys != nullptr) verifier = std::make_unique<hil::LogVerifier>(*keys, channels);
  std::map<std::string, OpenChannel> open;
  bool ok = true;
  for (const lcm::LogEvent* ev = log.readNextEvent(); ev != nullptr; ev = log.readNextEvent()) {
    ++out.events;
    auto it = open.find(ev->channel);
    if (it == open.end()) {
      OpenChannel oc;
      oc.index = out.channels.size();
      oc.type = typeOf(ev->data, ev->datalen);
      CsvChannel c;
      c.channel = ev->channel;
      if (oc.type != nullptr) {
        c.type = oc.type->name;
        c.file = (std::filesystem::path(dir) / fileNameFor(ev->channel)).string();
        oc.file = std::fopen(c.file.c_str(), "w");
        if (oc.file == nullptr) {
          error = "cannot write " + c.file;
          ok = false;
          break;
        }
      }
      out.channels.push_back(c);
      it = open.emplace(ev->channel, oc).first;
    }
    OpenChannel& oc = it->second;
    CsvChannel& c = out.channels[oc.index];
    const KnownType* type = typeOf(ev->data, ev->datalen);
    if (type == nullptr || type != oc.type) {
      // A foreign type, or another type than the channel's first message: never mixed into
      // one file with other columns.
      ++c.skipped;
      continue;
    }
    Row row(c.rows == 0);
    row.integer("log_utime", "us since 1970-01-01 UTC (logger)", ev->timestamp);
    if (!type->fill(ev->data, static_cast<int>(ev->datalen), row)) {
      ++c.undecodable;
      continue;
    }
    if (verifier) {
      const bool signed_channel =
          hil::allowedSender(channels, ev->channel) != link::SenderId::kNone;
      const link::AuthVerdict v =
          signed_channel ? verifier->check(ev->channel, static_cast<const std::uint8_t*>(ev->data),
                                           static_cast<std::size_t>(ev->datalen), ev->timestamp)
                         : link::AuthVerdict::kAccepted;
      row.text("signature", signed_channel ? "verdict" : "verdict (channel not checked)",
               link::toString(v));
    }
    if (c.rows == 0) {
      std::fprintf(oc.file, "%s\n", row.header().c_str());
      c.columns = row.columns();
    }
    std::fprintf(oc.file, "%s\n", row.values().c_str());
    ++c.rows;
  }
  for (auto& [name, oc] : open) {
    if (oc.file != nullptr && std::fclose(oc.file) != 0 && ok) {
      error = "error writing " + out.channels[oc.index].file;
      ok = false;
    }
  }
  return ok;
}

}  // namespace airtube::report
