// toml++ 3.3.0 (Debian 12) turns its internal checks into compiler assumptions under NDEBUG
// (TOML_ASSERT_ASSUME): malformed input that breaks one is undefined behaviour inside the
// parser (fuzzing found several: a table header without a name, '}' as an array element).
// So the parser is compiled here from its headers (not Debian's shared library, built with
// NDEBUG) with its checks kept: a failed one is recorded (some sit in noexcept functions, so it
// cannot throw there) and parseRoute turns it into a clear error once the parser returns.
// Its Unicode tables also reach an unreachable branch for some code points near U+FEFF, so
// parseRoute refuses non-ASCII text before the parser sees it (checkTextShape).
#ifdef NDEBUG
#undef NDEBUG
#endif
#undef TOML_HEADER_ONLY
#define TOML_HEADER_ONLY 1
#undef TOML_SHARED_LIB
#define TOML_SHARED_LIB 0
#include <string>
namespace airtube::route {
void tomlCheckFailed(const char* check) noexcept;
}
#define TOML_ASSERT(expr) ((expr) ? static_cast<void>(0) : airtube::route::tomlCheckFailed(#expr))
#include <toml++/toml.h>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <utility>

#include "airtube/route/route_spec.hpp"

namespace airtube::route {
namespace {

/// Builds "source:line: key 'name': problem".
class ErrorContext {
 public:
  explicit ErrorContext(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const toml::node* node, const std::string& key,
                         const std::string& problem) const {
    std::ostringstream msg;
    msg << source_;
    if (node != nullptr && node->source().begin.line > 0) msg << ':' << node->source().begin.line;
    msg << ": key '" << key << "': " << problem;
    throw RouteError(msg.str());
  }
  [[noreturn]] void failTop(const std::string& problem) const {
    throw RouteError(source_ + ": " + problem);
  }

 private:
  std::string source_;
};

void rejectUnknownKeys(const ErrorContext& ctx, const toml::table& table,
                       const std::set<std::string>& known, const std::string& prefix) {
  for (const auto& [key, node] : table) {
    const std::string k(key.str());
    if (known.count(k) == 0) ctx.fail(&node, prefix + k, "unknown key (a typo?)");
  }
}

double readNumber(const ErrorContext& ctx, const toml::table& table, const std::string& key,
                  const std::string& prefix, std::optional<double> fallback) {
  const toml::node* node = table.get(key);
  if (node == nullptr) {
    if (fallback) return *fallback;
    ctx.fail(&table, prefix + key, "missing");
  }
  const auto value = node->value<double>();  // integers convert too
  if (!value || !(node->is_floating_point() || node->is_integer())) {
    ctx.fail(node, prefix + key, "must be a number");
  }
  if (!std::isfinite(*value)) ctx.fail(node, prefix + key, "must be finite");
  return *value;
}

std::string readString(const ErrorContext& ctx, const toml::table& table, const std::string& key,
                       const std::string& prefix) {
  const toml::node* node = table.get(key);
  if (node == nullptr) ctx.fail(&table, prefix + key, "missing");
  const auto value = node->value<std::string>();
  if (!value || !node->is_string()) ctx.fail(node, prefix + key, "must be a string");
  if (value->empty()) ctx.fail(node, prefix + key, "must not be empty");
  return *value;
}

void checkLatLon(const ErrorContext& ctx, const toml::table& table, const std::string& prefix,
                 double lat, double lon) {
  if (lat < -90 || lat > 90) {
    ctx.fail(table.get("lat_deg"), prefix + "lat_deg",
             "latitude " + std::to_string(lat) + " is outside [-90, 90]");
  }
  if (lon < -180 || lon > 180) {
    ctx.fail(table.get("lon_deg"), prefix + "lon_deg",
             "longitude " + std::to_string(lon) + " is outside [-180, 180]");
  }
}

void requirePositive(const ErrorContext& ctx, const toml::table& t, const std::string& key,
                     double value, bool allow_zero) {
  if (value < 0 || (!allow_zero && value == 0)) {
    ctx.fail(t.get(key), key,
             std::string("must be ") + (allow_zero ? "non-negative" : "positive") + ", got " +
                 std::to_string(value));
  }
}

/// The first of the TOML parser's checks that failed during the current parse (null: none).
thread_local const char* g_toml_check_failed = nullptr;

bool bareKeyStart(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '"' ||
         c == '\'';
}

/// What the TOML library must never see (see the top of this file): anything but ASCII text;
/// a table header whose key, or a part of a dotted key, does not begin with a key character or
/// a quote; multi-line strings; and a bare word (a key or value outside quotes) longer than 64
/// characters, which makes the parser scan ahead past its 127-character history (found by
/// fuzzing: a date-like value of 120 underscores).
void checkTextShape(const std::string& text, const std::string& source) {
  auto fail = [&](int line, int column, const std::string& problem) {
    std::ostringstream msg;
    msg << source << ':' << line << ": column " << column << ": " << problem;
    throw RouteError(msg.str());
  };
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size()) {
      const auto c = static_cast<unsigned char>(text[i]);
      if (c >= 0x80 || (c < 0x20 && c != '\t' && c != '\r' && c != '\n') || c == 0x7F) {
        std::ostringstream what;
        what << "byte 0x" << std::hex << static_cast<int>(c)
             << ": route files are ASCII text (names too), without control characters";
        fail(line, static_cast<int>(i - line_start) + 1, what.str());
      }
      if (c != '\n') continue;
    }
    // One whole line [line_start, i): its bare words, outside strings and comments.
    {
      constexpr std::size_t kMaxBareWord = 64;
      char quote = 0;
      std::size_t word = 0;
      for (std::size_t q = line_start; q < i; ++q) {
        const char ch = text[q];
        if (quote != 0) {
          if (ch == '\\' && quote == '"') {
            ++q;
          } else if (ch == quote) {
            quote = 0;
          }
          continue;
        }
        if (ch == '#') break;
        if (ch == '"' || ch == '\'') {
          if (q + 2 < i && text[q + 1] == ch && text[q + 2] == ch) {
            fail(line, static_cast<int>(q - line_start) + 1,
                 "multi-line strings are not used in route files");
          }
          quote = ch;
          word = 0;
          continue;
        }
        const bool separator = ch == ' ' || ch == '\t' || ch == '\r' || ch == '=' || ch == ',' ||
                               ch == '[' || ch == ']' || ch == '{' || ch == '}';
        word = separator ? 0 : word + 1;
        if (word > kMaxBareWord) {
          fail(line, static_cast<int>(q - line_start) + 1,
               "TOML syntax: a key or value longer than 64 characters");
        }
      }
    }
    // A table header's key parts must start well.
    std::size_t p = line_start;
    while (p < i && (text[p] == ' ' || text[p] == '\t')) ++p;
    if (p < i && text[p] == '[') {
      ++p;
      if (p < i && text[p] == '[') ++p;
      for (bool first = true;; first = false) {
        while (p < i && (text[p] == ' ' || text[p] == '\t')) ++p;
        if (first && p < i && text[p] == ']') break;  // "[]": the parser reports it itself
        if (p >= i || text[p] == '\r') {
          fail(line, static_cast<int>(p - line_start) + 1,
               "TOML syntax: a table header needs its name on the same line");
        }
        if (!bareKeyStart(text[p])) {
          fail(line, static_cast<int>(p - line_start) + 1,
               std::string("TOML syntax: a table name cannot start with '") + text[p] + "'");
        }
        // Past this part: a quoted one to its closing quote, a bare one to a non-key character.
        if (text[p] == '"' || text[p] == '\'') {
          const char q = text[p++];
          while (p < i && text[p] != q) p += (text[p] == '\\' && q == '"') ? 2 : 1;
          ++p;
        } else {
          while (p < i && bareKeyStart(text[p]) && text[p] != '"' && text[p] != '\'') ++p;
        }
        while (p < i && (text[p] == ' ' || text[p] == '\t')) ++p;
        if (p >= i || text[p] != '.') break;
        ++p;
      }
    }
    ++line;
    line_start = i + 1;
  }
}

}  // namespace

void tomlCheckFailed(const char* check) noexcept {
  if (g_toml_check_failed == nullptr) g_toml_check_failed = check;
}

RouteSpec parseRoute(const std::string& toml_text, const std::string& source) {
  const ErrorContext ctx(source);
  checkTextShape(toml_text, source);
  toml::table root;
  g_toml_check_failed = nullptr;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    if (g_toml_check_failed == nullptr) {
      std::ostringstream msg;
      msg << source << ':' << e.source().begin.line << ": TOML syntax: " << e.description();
      throw RouteError(msg.str());
    }
  }
  if (g_toml_check_failed != nullptr) {
    throw RouteError(source + ": TOML syntax: malformed (the parser's check " +
                     g_toml_check_failed + " failed)");
  }
  rejectUnknownKeys(ctx, root,
                    {"name", "cruise_altitude_m", "cruise_speed_mps", "tube_radius_m", "dwell_s",
                     "max_accel_mps2", "max_climb_mps", "forecast_wind_east_mps",
                     "forecast_wind_north_mps", "stop"},
                    "");
  RouteSpec spec;
  spec.name = readString(ctx, root, "name", "");
  spec.cruise_altitude_m = readNumber(ctx, root, "cruise_altitude_m", "", 100.0);
  spec.cruise_speed_mps = readNumber(ctx, root, "cruise_speed_mps", "", 50.0);
  spec.tube_radius_m = readNumber(ctx, root, "tube_radius_m", "", 50.0);
  spec.dwell_s = readNumber(ctx, root, "dwell_s", "", 30.0);
  spec.max_accel_mps2 = readNumber(ctx, root, "max_accel_mps2", "", 2.0);
  spec.max_climb_mps = readNumber(ctx, root, "max_climb_mps", "", 5.0);
  requirePositive(ctx, root, "cruise_altitude_m", spec.cruise_altitude_m, false);
  requirePositive(ctx, root, "cruise_speed_mps", spec.cruise_speed_mps, false);
  requirePositive(ctx, root, "tube_radius_m", spec.tube_radius_m, false);
  requirePositive(ctx, root, "dwell_s", spec.dwell_s, true);
  requirePositive(ctx, root, "max_accel_mps2", spec.max_accel_mps2, false);
  requirePositive(ctx, root, "max_climb_mps", spec.max_climb_mps, false);
  const std::pair<const char*, double*> forecast[] = {
      {"forecast_wind_east_mps", &spec.forecast_wind_east_mps},
      {"forecast_wind_north_mps", &spec.forecast_wind_north_mps}};
  for (const auto& [key, value] : forecast) {
    *value = readNumber(ctx, root, key, "", 0.0);
    if (std::fabs(*value) > 60) {
      ctx.fail(root.get(key), key, "must be within +-60 m/s, got " + std::to_string(*value));
    }
  }

  const toml::array* stops = root["stop"].as_array();
  if (stops == nullptr) ctx.failTop("no [[stop]] tables: a route needs at least two stops");
  if (stops->size() < 2) {
    ctx.fail(root.get("stop"), "stop",
             "a route needs at least two stops, found " + std::to_string(stops->size()));
  }
  for (std::size_t i = 0; i < stops->size(); ++i) {
    const std::string prefix = "stop[" + std::to_string(i) + "].";
    const toml::table* t = (*stops)[i].as_table();
    if (t == nullptr) ctx.fail(&(*stops)[i], "stop", "each stop must be a table");
    rejectUnknownKeys(ctx, *t, {"name", "lat_deg", "lon_deg", "ground_alt_m", "via"}, prefix);
    Stop stop;
    stop.name = readString(ctx, *t, "name", prefix);
    stop.lat_deg = readNumber(ctx, *t, "lat_deg", prefix, std::nullopt);
    stop.lon_deg = readNumber(ctx, *t, "lon_deg", prefix, std::nullopt);
    stop.ground_alt_m = readNumber(ctx, *t, "ground_alt_m", prefix, 0.0);
    checkLatLon(ctx, *t, prefix, stop.lat_deg, stop.lon_deg);
    if (const toml::node* via_node = t->get("via")) {
      const toml::array* via = via_node->as_array();
      if (via == nullptr) ctx.fail(via_node, prefix + "via", "must be an array of inline tables");
      for (std::size_t j = 0; j < via->size(); ++j) {
        const std::string vprefix = prefix + "via[" + std::to_string(j) + "].";
        const toml::table* vt = (*via)[j].as_table();
        if (vt == nullptr) ctx.fail(&(*via)[j], prefix + "via", "each via point must be a table");
        rejectUnknownKeys(ctx, *vt, {"lat_deg", "lon_deg", "alt_m"}, vprefix);
        ViaPoint p;
        p.lat_deg = readNumber(ctx, *vt, "lat_deg", vprefix, std::nullopt);
        p.lon_deg = readNumber(ctx, *vt, "lon_deg", vprefix, std::nullopt);
        checkLatLon(ctx, *vt, vprefix, p.lat_deg, p.lon_deg);
        if (vt->get("alt_m") != nullptr) {
          p.alt_m = readNumber(ctx, *vt, "alt_m", vprefix, std::nullopt);
          if (*p.alt_m <= 0) ctx.fail(vt->get("alt_m"), vprefix + "alt_m", "must be positive");
        }
        stop.via.push_back(p);
      }
    }
    if (!spec.stops.empty()) {
      const Stop& prev = spec.stops.back();
      // About 1 m at these latitudes: the same place twice in a row is an input mistake.
      if (std::abs(prev.lat_deg - stop.lat_deg) < 1e-5 &&
          std::abs(prev.lon_deg - stop.lon_deg) < 1e-5 && stop.via.empty()) {
        ctx.fail(t, prefix + "lat_deg",
                 "stop '" + stop.name + "' is at the same place as the stop before it ('" +
                     prev.name + "')");
      }
    }
    spec.stops.push_back(std::move(stop));
  }
  return spec;
}

RouteSpec readRouteFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw RouteError(path + ": cannot open the route file");
  std::ostringstream text;
  text << in.rdbuf();
  return parseRoute(text.str(), path);
}

}  // namespace airtube::route
