#include "log_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <iterator>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <optional>
#include <vector>

#include "airtube/controller_status_t.hpp"
#include "airtube/heartbeat_t.hpp"
#include "airtube/hil/flight_recorder.hpp"
#include "airtube/hil/lcm_bus.hpp"
#include "airtube/hil/signed_bus.hpp"
#include "airtube/motor_forces_t.hpp"
#include "airtube/truth_t.hpp"
#include "airtube/vehicle_state_t.hpp"
#include "airtube/world_t.hpp"
#include "flight.hpp"
#include "flight_report.hpp"
#include "log_csv.hpp"
#include "recorded_mission.hpp"

namespace airtube::report {
namespace {
route::RoutePlan g_plan;

template <typename Msg>
bool decodeEvent(const lcm::LogEvent* ev, Msg& msg) {
  const int size = static_cast<int>(ev->datalen);
  return ev->data != nullptr && msg.decode(ev->data, 0, size) == size;
}

using StatusByStep = std::map<std::int64_t, airtube::controller_status_t>;

/// Who commanded the steps of a hot standby, from the bridge's forces.
struct CommandSelection {
  std::array<int, 2> steps_by{0, 0};
  int steps_without = 0, ladder_steps = 0;
  /// step time -> (the computer command went to, why)
  std::vector<std::pair<std::int64_t, std::pair<char, std::string>>> switches;
};

/// A hot standby's record: each step's status is its commander's (B's where B commanded, or
/// where A did not answer at all). Without B's statuses nothing changes.
CommandSelection takeCommanderStatuses(
    const std::map<std::int64_t, airtube::motor_forces_t>& forces, const StatusByStep& standby,
    StatusByStep& statuses) {
  CommandSelection out;
  for (const auto& [utime, f] : forces) {
    if (f.commander == 0 || f.commander == 1) {
      ++out.steps_by[static_cast<std::size_t>(f.commander)];
    } else {
      ++out.steps_without;
    }
    if (f.ladder) ++out.ladder_steps;
    if (f.switch_reason != 0) {
      out.switches.push_back(
          {utime,
           {f.commander == 1 ? 'B' : 'A', f.switch_reason == 1   ? "missing"
                                          : f.switch_reason == 2 ? "failsafe"
                                                                 : "restarted"}});
    }
    const auto b = standby.find(utime);
    if (f.commander == 1 && b != standby.end()) statuses[utime] = b->second;
  }
  for (const auto& [utime, m] : standby) statuses.emplace(utime, m);  // A silent there
  return out;
}

/// A process's part of the world from the record (the first of each part counts).
void takeWorld(const airtube::world_t& m, fly::WorldSummary& w, unsigned& parts) {
  if (m.part < 1 || m.part > 2 || (parts & (1u << (m.part - 1))) != 0) return;
  parts |= 1u << (m.part - 1);
  if (m.part == 1) {
    const char* const kGrades[] = {"truth", "gnss-ins", "rtk"};
    w.inertia = m.inertia == 0 ? "table1" : "point-masses";
    w.drag = m.drag != 0;
    w.drag_area_m2 = m.drag_area_m2;
    w.wind_east_mps = m.wind_east_mps;
    w.wind_north_mps = m.wind_north_mps;
    w.gust_std_mps = m.gust_std_mps;
    w.gust_tau_s = m.gust_tau_s;
    w.wind_seed = static_cast<std::uint64_t>(m.wind_seed);
    w.nav_grade = m.nav_grade >= 0 && m.nav_grade <= 2 ? kGrades[m.nav_grade] : "unknown";
    w.nav_seed = static_cast<std::uint64_t>(m.nav_seed);
    w.mass_scale = m.mass_scale;
    w.inertia_scale = m.inertia_scale;
    for (std::size_t i = 0; i < 4; ++i) {
      w.motor_scale[i] = m.motor_scale[i];
      w.motor_lag_s[i] = m.motor_lag_s[i];
    }
    w.nav_jump_from_s = m.nav_jump_from_s;
    w.nav_jump_s = m.nav_jump_s;
    w.nav_jump_m = m.nav_jump_m;
    return;
  }
  w.stop_motor = m.stop_motor;
  w.stop_at_s = m.stop_at_s;
  w.drop_rate = m.drop_rate;
  w.latency_ms = m.latency_ms;
  w.corrupt_rate = m.corrupt_rate;
  w.fault_seed = static_cast<std::uint64_t>(m.fault_seed);
}

void describeMissionSource(RecordedMission recorded, const std::vector<std::string>& overridden,
                           const std::string& route_name) {
  std::string text = recorded == RecordedMission::kFound
                         ? "the mission from the record (route '" + route_name + "')"
                         : "no mission in the record: the mission of the command line (route '" +
                               route_name + "')";
  if (!overridden.empty()) {
    text += "; given here instead:";
    for (const std::string& o : overridden) text += " " + o;
  }
  std::fprintf(stderr, "airtube-report: %s\n", text.c_str());
}

}  // namespace

int reportLog(const LogReportRequest& request, const cli::CommandLine& app) {
  const std::string& log_path = request.log_path;
  std::string out_dir = request.out_dir;
  const std::string& prefix = request.prefix;
  const std::string& csv_dir = request.csv_dir;
  const bool no_plots = request.no_plots;
  const mission::MissionConfig& typed = request.typed;
  const hil::LinkSecurityOptions& security_options = request.security;
  fly::ReportContext ctx;
  ctx.plant = "nonlinear";
  if (!csv_dir.empty()) {
    // The export needs no route; the key is optional (without it the rows are the raw record).
    hil::LinkSecurity security;
    if (!security_options.key_file.empty() &&
        !hil::resolveLinkSecurity(security_options, "airtube-report", security)) {
      return 2;
    }
    CsvExport result;
    std::string error;
    if (!exportLogCsv(log_path, csv_dir,
                      security_options.key_file.empty() ? nullptr : hil::keysOrNull(security),
                      hil::Channels{prefix}, result, error)) {
      std::cerr << "airtube-report: " << error << "\n";
      return 2;
    }
    std::printf("airtube-report: %lld messages of %s as CSV in %s:\n",
                static_cast<long long>(result.events), log_path.c_str(), csv_dir.c_str());
    for (const CsvChannel& c : result.channels) {
      if (c.file.empty()) {
        std::printf("  %-40s skipped: %lld messages of a type airtube does not define\n",
                    c.channel.c_str(), static_cast<long long>(c.skipped));
        continue;
      }
      std::printf("  %-40s %-30s %7lld rows %4d columns", c.channel.c_str(), c.type.c_str(),
                  static_cast<long long>(c.rows), c.columns);
      if (c.undecodable > 0 || c.skipped > 0) {
        std::printf(" (%lld undecodable, %lld of another type, left out)",
                    static_cast<long long>(c.undecodable), static_cast<long long>(c.skipped));
      }
      std::printf("\n");
    }
    return 0;
  }
  // With the key, the report believes only what the receivers would have acted on: a forged or
  // replayed message in the log is counted, never plotted.
  hil::LinkSecurity security;
  if (!hil::resolveLinkSecurity(security_options, "airtube-report", security)) return 2;

  mission::MissionConfig flown;
  std::string mission_error;
  const RecordedMission recorded =
      findMission(log_path, hil::Channels{prefix}, hil::keysOrNull(security), flown, mission_error);
  if (recorded == RecordedMission::kUnreadable) {
    std::cerr << "airtube-report: " << log_path << ": " << mission_error << "\n";
    return 2;
  }
  std::vector<std::string> overridden;
  if (recorded == RecordedMission::kFound) {
    overridden = mission::overrideWithGiven(app, typed, flown);
  } else {
    flown = typed;
  }
  route::LocalRoute local;
  try {
    if (flown.route_text.empty()) mission::readRouteText(flown);
    local = mission::planMission(flown, g_plan);
  } catch (const route::RouteError& e) {
    std::cerr << "airtube-report: " << e.what() << "\n";
    return 2;
  }
  describeMissionSource(recorded, overridden, local.spec.name);
  ctx.route_name = local.spec.name;
  ctx.profile = flown.profile;
  ctx.tube_frame = flown.tube_frame;
  ctx.controller = flown.controller.controller;
  if (ctx.controller == "contouring") ctx.tube_frame = "path";  // its tube is always the path's
  ctx.attitude_limit_deg = flown.attitude_limit_deg;
  ctx.options.aero.airspeed_drag = flown.speed.drag == "on";
  ctx.options.aero.drag_area_m2 = flown.speed.speed.drag_area_m2;
  ctx.tube_radius_m = flown.tube_radius_m;
  if (out_dir.empty()) out_dir = log_path + ".report";

  lcm::LogFile log(log_path, "r");
  if (!log.good()) {
    std::cerr << "airtube-report: cannot read LCM log " << log_path << "\n";
    return 2;
  }
  const hil::Channels ch{prefix};
  const auto period_us = static_cast<std::int64_t>(ctx.period_s * 1e6 + 0.5);
  std::map<std::int64_t, airtube::vehicle_state_t> states;
  StatusByStep statuses, standby_statuses;  // A's, and a hot standby's B's
  std::map<std::int64_t, airtube::motor_forces_t> forces;
  std::map<std::int64_t, airtube::truth_t> truths;  // the simulator's truth, when recorded
  // Wall-clock arrival at the logger of the first copy of each state and of its answer.
  std::map<std::int64_t, std::int64_t> state_heard_us, forces_heard_us;
  int failsafe_commands = 0;
  long events = 0, undecodable = 0, restarts = 0;
  std::int64_t last_state_utime = -1, last_boot_id = 0;
  std::int64_t candidate_boot_id = 0;  // another run id in the states, and its states in a row
  int candidate_states = 0;
  std::int64_t first_wall = -1, last_wall = -1;
  std::optional<hil::LogVerifier> verifier;
  if (const hil::KeyRing* keys = hil::keysOrNull(security)) verifier.emplace(*keys, ch);
  std::map<std::string, std::int64_t> auth_dropped;  // heartbeat channel -> its last count
  std::map<std::string, std::string> versions;       // heartbeat channel -> its sender's version
  unsigned world_parts = 0;                          // bit p-1: world part p seen
  for (const lcm::LogEvent* ev = log.readNextEvent(); ev != nullptr; ev = log.readNextEvent()) {
    ++events;
    // A step message decoded, or counted as undecodable.
    auto decoded = [&](auto& msg) {
      if (decodeEvent(ev, msg)) return true;
      ++undecodable;
      return false;
    };
    if (verifier && hil::allowedSender(ch, ev->channel) != link::SenderId::kNone &&
        verifier->check(ev->channel, static_cast<const std::uint8_t*>(ev->data),
                        static_cast<std::size_t>(ev->datalen),
                        ev->timestamp) != link::AuthVerdict::kAccepted) {
      continue;  // counted by the verifier
    }
    // The flight's wall time: from the first state to the last step message accepted (the
    // start-up and shut-down heartbeats are not part of it).
    const bool step_message = ev->channel == ch.state() || ev->channel == ch.controllerStatus() ||
                              ev->channel == ch.motorForces();
    if (step_message && first_wall < 0 && ev->channel == ch.state()) first_wall = ev->timestamp;
    if (step_message && first_wall >= 0) last_wall = ev->timestamp;
    if (ev->channel == ch.world("SIM") || ev->channel == ch.world("HIL")) {
      airtube::world_t w;
      if (decodeEvent(ev, w)) takeWorld(w, ctx.world, world_parts);
      continue;
    }
    if (ev->channel == ch.heartbeat("SIM") || ev->channel == ch.heartbeat("FC") ||
        ev->channel == ch.heartbeat("HIL") || ev->channel == ch.heartbeat("REC")) {
      airtube::heartbeat_t hb;
      if (decodeEvent(ev, hb)) {
        auth_dropped[ev->channel] = hb.auth_dropped;
        versions[ev->channel] = hil::softwareVersion(hb);
      }
      continue;
    }
    if (ev->channel == ch.state()) {
      airtube::vehicle_state_t m;
      if (decoded(m)) {
        if (last_state_utime >= 0 && m.boot_id != last_boot_id) {
          // Another run id: taken as a restart, as the flight computer and the recorder take it,
          // only after that many states of it in a row (one odd state, or zeros of another run
          // beside the real states, is no restart, and belongs to no step).
          if (m.boot_id != candidate_boot_id) {
            candidate_boot_id = m.boot_id;
            candidate_states = 0;
          }
          if (++candidate_states < hil::FlightRecorder::kRunConfirmStates) continue;
        } else {
          candidate_states = 0;
        }
        if (last_state_utime >= 0 && m.boot_id != last_boot_id) {
          // The simulator restarted (a new run id) and the flight began again: report the last
          // flight (the log keeps both). A time jump alone is not a restart: a forged state
          // far ahead is refused by the flight computer and never answered.
          ++restarts;
          candidate_states = 0;
          states.clear();
          statuses.clear();
          standby_statuses.clear();
          forces.clear();
          truths.clear();
          state_heard_us.clear();
          forces_heard_us.clear();
        }
        last_state_utime = m.utime;
        last_boot_id = m.boot_id;
        states.emplace(m.utime, m);  // first copy wins (retries repeat the same state)
        state_heard_us.emplace(m.utime, ev->timestamp);
      }
    } else if (ev->channel == ch.controllerStatus()) {
      airtube::controller_status_t m;
      if (decoded(m)) {
        statuses.emplace(m.state_utime, m);
        if (m.failsafe) ++failsafe_commands;
      }
    } else if (ev->channel == ch.controllerStatus(hil::Computer::kB)) {
      airtube::controller_status_t m;
      if (decoded(m)) standby_statuses.emplace(m.state_utime, m);
    } else if (ev->channel == ch.truth()) {
      airtube::truth_t m;
      if (decoded(m)) truths.emplace(m.utime, m);
    } else if (ev->channel == ch.motorForces()) {
      airtube::motor_forces_t m;
      if (decoded(m)) {
        forces.emplace(m.utime, m);
        forces_heard_us.emplace(m.utime, ev->timestamp);
      }
    }
  }
  const CommandSelection selection = takeCommanderStatuses(forces, standby_statuses, statuses);
  ctx.world.plant_part_known = (world_parts & 1u) != 0;
  ctx.world.link_part_known = (world_parts & 2u) != 0;
  if (states.empty()) {
    std::cerr << "airtube-report: " << log_path << " holds no " << ch.state()
              << " messages (wrong prefix?)\n";
    return 2;
  }
  fly::FlightLog flight;
  // With the simulator's truth in the record the tube is scored on it, and the navigation
  // error and the drag's work come from it; without (an older record) on the state the flight
  // computer got.
  const bool have_truth = !truths.empty();
  const char* const kGradeNames[] = {"truth", "gnss-ins", "rtk"};
  if (have_truth) {
    const airtube::truth_t& t = truths.begin()->second;
    flight.nav_grade = t.nav_grade >= 0 && t.nav_grade <= 2 ? kGradeNames[t.nav_grade] : "unknown";
    flight.nav_latency_s = t.nav_latency_s;
  } else {
    flight.nav_grade = "not in the record";
    ctx.drag_energy_known = false;
  }
  // The plant's own ground contacts, as the simulator recorded them step by step: a contact
  // between two samples (a skim or a bounce) is known only from them.
  if (have_truth) {
    flight.contacts_from_plant = true;
    for (const auto& [utime, t] : truths) {
      if (t.contacts_in_period <= 0) continue;
      sim::GroundContact c;
      c.t_s = t.contact_t_s;
      c.down_mps = t.contact_down_mps;
      c.across_mps = t.contact_across_mps;
      c.roll_deg = t.contact_roll_deg;
      c.pitch_deg = t.contact_pitch_deg;
      c.x_m = t.contact_x_m;
      c.y_m = t.contact_y_m;
      flight.contacts.push_back(c);
    }
  }
  // The flight computer's navigation filter does not report its counts over LCM: unknown here.
  flight.nav_rejected = -1;
  flight.nav_resyncs = -1;
  Eigen::Vector4d last_u = Eigen::Vector4d::Zero();
  airtube::controller_status_t unanswered_status{};  // a step no computer answered
  for (const auto& [utime, s] : states) {
    auto st = statuses.find(utime);
    if (st == statuses.end()) {
      // Not answered: the flight ended before it, or (bounded periods) its period ended with no
      // command and the ESCs ran on; that step is flown with what the previous status said.
      const auto f = forces.find(utime);
      if (f == forces.end() || f->second.commander >= 0 || flight.steps.empty()) continue;
      unanswered_status.landed = false;
      unanswered_status.solve_us = 0;
      unanswered_status.iterations = 0;
      unanswered_status.fallback = false;
      st = statuses.emplace(utime, unanswered_status).first;
    }
    unanswered_status = st->second;
    fly::StepRecord r;
    r.t_s = static_cast<double>(utime / period_us) * ctx.period_s;
    for (int i = 0; i < 3; ++i) {
      r.x(i) = s.position_m[i];
      r.x(3 + i) = s.velocity_mps[i];
      r.x(6 + i) = s.euler_rad[i];
      r.x(9 + i) = s.body_rate_radps[i];
    }
    r.nav_x = r.x;
    if (have_truth) {
      const auto t = truths.find(utime);
      if (t == truths.end()) continue;  // (counted among the log's gaps below)
      for (int i = 0; i < 3; ++i) {
        r.x(i) = t->second.position_m[i];
        r.x(3 + i) = t->second.velocity_mps[i];
        r.x(6 + i) = t->second.euler_rad[i];
        r.x(9 + i) = t->second.body_rate_radps[i];
      }
      for (int i = 0; i < 12; ++i) r.nav_error(i) = t->second.nav_error[i];
      r.drag_energy_j = t->second.drag_energy_j;
    }
    const airtube::controller_status_t& c = st->second;
    const route::ReferenceSample ref = g_plan.sample(r.t_s);
    r.ref_position_m = Eigen::Vector3d(ref.position_m.x, ref.position_m.y, ref.position_m.z);
    r.ref_velocity_mps =
        Eigen::Vector3d(ref.velocity_mps.x, ref.velocity_mps.y, ref.velocity_mps.z);
    r.leg = ref.leg;
    if (ctx.controller == "contouring") {
      // No clock of the plan's: the reference is the progress decision's, as the flight
      // computer reported it.
      for (int i = 0; i < 3; ++i) {
        r.ref_position_m(i) = c.reference_position_m[i];
        r.ref_velocity_mps(i) = c.reference_velocity_mps[i];
      }
      r.leg = c.leg;
    }
    if (c.landed) {
      r.u_n = last_u;
      flight.steps.push_back(r);
      flight.completed = true;
      flight.disarmed = true;
      break;
    }
    r.solve_us = c.solve_us;
    r.iterations = c.iterations;
    r.status = c.solver_status;
    r.fallback = c.fallback;
    r.holding = c.holding;
    r.active_state_bounds = c.active_state_bounds;
    r.rung = c.rung;
    r.phase = c.phase;
    const auto f = forces.find(utime);
    if (f != forces.end()) {
      for (int i = 0; i < 4; ++i) r.u_n(i) = f->second.force_n[i];
    }
    last_u = r.u_n;
    flight.steps.push_back(r);
  }
  flight.wall_time_s = (last_wall - first_wall) * 1e-6;
  // Steps the log misses: a state between the first and the last without its status or forces
  // (the logger lost them), or a step number skipped altogether.
  long log_gaps = 0, unanswered = 0;
  {
    // Among the answered states (a refused state, e.g. a forged one, has no answer and is only
    // counted): a step number skipped, or an answered state whose forces are missing.
    std::int64_t expected = -1;
    for (const auto& [utime, s] : states) {
      (void)s;
      const auto st = statuses.find(utime);
      if (st == statuses.end()) {
        ++unanswered;
        continue;
      }
      const std::int64_t k = utime / period_us;
      if (expected >= 0 && k > expected) log_gaps += k - expected;
      expected = k + 1;
      if (!st->second.landed && forces.find(utime) == forces.end()) ++log_gaps;
      if (have_truth && truths.find(utime) == truths.end()) ++log_gaps;
      if (st->second.landed) expected = -1;  // the flight is over; later states are not steps
    }
  }
  fly::FlightReport report = fly::computeReport(flight, g_plan, ctx);
  {
    std::vector<double> latency, jitter;
    std::int64_t previous = -1;
    for (const auto& [utime, heard] : state_heard_us) {
      if (previous >= 0)
        jitter.push_back(std::fabs((heard - previous) * 1e-3 - ctx.period_s * 1e3));
      previous = heard;
      const auto f = forces_heard_us.find(utime);
      if (f == forces_heard_us.end()) {
        if (statuses.count(utime) && !statuses[utime].landed) ++report.late_answers;
        continue;
      }
      const double ms = (f->second - heard) * 1e-3;
      latency.push_back(ms);
      if (ms > ctx.period_s * 1e3) ++report.late_answers;
    }
    auto stats = [](std::vector<double> v) {
      fly::Stats st;
      if (v.empty()) return st;
      std::sort(v.begin(), v.end());
      st.median = v[v.size() / 2];
      st.p99 = v[static_cast<std::size_t>(0.99 * static_cast<double>(v.size() - 1))];
      st.max = v.back();
      return st;
    };
    report.has_loop_timing = true;
    report.latency_ms = stats(latency);
    report.period_jitter_ms = stats(jitter);
    report.failsafe_commands = failsafe_commands;
    report.log_gaps = static_cast<int>(log_gaps);
  }
  // A hot standby's record, or steps whose period ended with no command (bounded periods).
  for (const auto& [utime, st] : statuses) {
    if (st.motor_lost > 0) {
      report.motor_lost = st.motor_lost;
      report.motor_lost_detected_t_s = static_cast<double>(utime / period_us) * ctx.period_s;
      break;
    }
  }
  if (!standby_statuses.empty() || selection.steps_without > 0) {
    report.has_command_selection = true;
    report.steps_by_a = selection.steps_by[0];
    report.steps_by_b = selection.steps_by[1];
    report.steps_without_command = selection.steps_without;
    report.ladder_steps = selection.ladder_steps;
    for (const auto& sw : selection.switches) {
      report.command_switches.push_back({static_cast<double>(sw.first / period_us) * ctx.period_s,
                                         sw.second.first, sw.second.second});
    }
  }
  report.has_link_security = true;
  report.links_signed = !security.insecure;
  if (verifier) {
    const link::AuthCounters& a = verifier->counters();
    report.log_unsigned = a.unsigned_messages;
    report.log_bad_signature = a.bad_signature;
    report.log_wrong_sender = a.wrong_sender;
    report.log_replayed = a.replayed + a.out_of_window;
  }
  auto dropped = [&](const std::string& process) {
    const auto it = auth_dropped.find(ch.heartbeat(process));
    return it == auth_dropped.end() ? std::int64_t{-1} : it->second;
  };
  report.sim_auth_dropped = dropped("SIM");
  report.fc_auth_dropped = dropped("FC");
  report.hil_auth_dropped = dropped("HIL");
  // What flew it: each process's version, from its heartbeats (the last one heard).
  for (const auto& [process, name] :
       {std::pair{"SIM", "sim"}, {"FC", "fc"}, {"HIL", "hil"}, {"REC", "recorder"}}) {
    const auto it = versions.find(ch.heartbeat(process));
    if (it != versions.end()) report.recorded_versions.emplace_back(name, it->second);
  }
  try {
    fly::writeRunFolder(out_dir, report, flight, g_plan, ctx);
  } catch (const std::exception& e) {
    std::cerr << "airtube-report: " << e.what() << "\n";
    return 3;
  }
  if (log_gaps > 0) {
    std::fprintf(stderr, "airtube-report: the log misses %ld steps (the logger lost messages)\n",
                 log_gaps);
  }
  std::printf(
      "%s: %ld log events (%ld undecodable, %ld simulator restarts, %ld steps missing), %d steps, "
      "%s, max "
      "box deviation %.2f m, %d tube-violation steps, %d fallbacks, wall %.2f s (x%.0f "
      "real time)\n",
      out_dir.c_str(), events, undecodable, restarts, log_gaps, report.steps,
      report.crashed ? ("CRASHED: " + report.crash_reason).c_str()
                     : (report.completed ? "landed" : "NOT COMPLETED"),
      report.max_box_deviation_m, report.tube_violation_steps, report.fallbacks, report.wall_time_s,
      report.real_time_factor);
  if (report.motor_lost > 0) {
    std::printf("%s: motor %d found lost at t = %.1f s\n", out_dir.c_str(), report.motor_lost,
                report.motor_lost_detected_t_s);
  }
  if (report.has_command_selection) {
    std::string switches;
    for (const auto& sw : report.command_switches) {
      char text[96];
      std::snprintf(text, sizeof text, "; at t = %.1f s to %c (%s)", sw.t_s, sw.to,
                    sw.reason.c_str());
      switches += text;
    }
    std::printf(
        "%s: who commanded: A %d steps, B %d, neither %d (the ESCs ran on without a frame), "
        "%d ladder steps%s\n",
        out_dir.c_str(), report.steps_by_a, report.steps_by_b, report.steps_without_command,
        report.ladder_steps, switches.c_str());
  }
  if (verifier) {
    const link::AuthCounters& a = verifier->counters();
    std::printf(
        "%s: signed links; the log holds %u messages not acted on (%u unsigned, %u bad "
        "signature, %u wrong sender, %u replayed); receivers dropped for the signature: sim "
        "%lld, fc %lld, hil %lld\n",
        out_dir.c_str(), a.dropped(), a.unsigned_messages, a.bad_signature, a.wrong_sender,
        a.replayed + a.out_of_window, static_cast<long long>(report.sim_auth_dropped),
        static_cast<long long>(report.fc_auth_dropped),
        static_cast<long long>(report.hil_auth_dropped));
  } else {
    std::printf("%s: INSECURE: the links were unsigned (--insecure)\n", out_dir.c_str());
  }
  std::fflush(stdout);
  if (!no_plots && !fly::drawPlots(out_dir, "airtube-report")) return 4;
  return 0;
}

}  // namespace airtube::report
