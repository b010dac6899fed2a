#include "airtube/sim/state_fault.hpp"

#include <cmath>
#include <cstdlib>

namespace airtube::sim {

bool parseStateFault(const std::string& text, StateFault& out, std::string& error) {
  const std::size_t at = text.find('@');
  const std::string kind = text.substr(0, at);
  const std::string value = at == std::string::npos ? "" : text.substr(at + 1);
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || end == nullptr || *end != '\0' || !std::isfinite(v) || v < 0) {
    error = "'" + text +
            "': expected KIND@VALUE with a value >= 0 (seconds, or metres for "
            "stop-above)";
    return false;
  }
  StateFault f;
  if (kind == "zeros-new-run") {
    f.kind = StateFault::Kind::kZerosNewRun;
  } else if (kind == "bad-state") {
    f.kind = StateFault::Kind::kBadState;
  } else if (kind == "freeze") {
    f.kind = StateFault::Kind::kFreeze;
  } else if (kind == "stop-above") {
    f.kind = StateFault::Kind::kStopAbove;
  } else if (kind == "pause") {
    f.kind = StateFault::Kind::kPause;
  } else {
    error = "'" + text + "': unknown fault '" + kind +
            "' (zeros-new-run, bad-state, freeze, pause or stop-above)";
    return false;
  }
  if (f.kind == StateFault::Kind::kStopAbove) {
    f.height_m = v;
  } else {
    f.at_s = v;
  }
  out = f;
  return true;
}

bool parseStateFaults(const std::string& text, std::vector<StateFault>& out, std::string& error) {
  out.clear();
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = text.find(',', begin);
    StateFault f;
    if (!parseStateFault(text.substr(begin, end - begin), f, error)) return false;
    out.push_back(f);
    if (end == std::string::npos) return true;
    begin = end + 1;
  }
}

}  // namespace airtube::sim
