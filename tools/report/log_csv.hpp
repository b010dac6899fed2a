#pragma once
/// @file
/// Every channel of an LCM log as CSV, for spreadsheets, pandas or PlotJuggler without LCM
/// bindings: one file per channel (CHANNEL.csv), one column per field (arrays flattened as
/// name_0, name_1, ...; the signature as auth_sender, auth_timestamp, auth_tag), the unit of
/// every column in its header ("position_m_0 [m]"). A message's type is recognised by its LCM
/// fingerprint (the first 8 bytes), so any prefix works and a channel of a foreign type is
/// listed as skipped, never guessed.
#include <cstdint>
#include <string>
#include <vector>

#include "airtube/firmware/link/signature.hpp"
#include "airtube/hil/key_ring.hpp"
#include "airtube/hil/lcm_bus.hpp"

namespace airtube::report {

struct CsvChannel {
  std::string channel;
  std::string type;  ///< the LCM type, e.g. airtube.vehicle_state_t ("" for a foreign type)
  std::string file;  ///< the CSV written ("" when skipped)
  std::int64_t rows = 0;
  std::int64_t undecodable = 0;  ///< our fingerprint but a truncated or malformed body
  std::int64_t skipped = 0;      ///< messages of a type we do not know
  int columns = 0;
};

struct CsvExport {
  std::vector<CsvChannel> channels;  ///< in order of first appearance in the log
  std::int64_t events = 0;
};

/// Writes DIR/CHANNEL.csv for every channel of `log_path` (DIR is created). With `keys`, every
/// row also gets a `signature` column: the verdict a receiver would have given the message
/// ("accepted", "unsigned", "bad signature", "wrong sender", "replayed", ...), so that a
/// forged message in the record is visible, not silently mixed in. False with `error` on an
/// unreadable log or an unwritable folder.
bool exportLogCsv(const std::string& log_path, const std::string& dir, const hil::KeyRing* keys,
                  const hil::Channels& channels, CsvExport& out, std::string& error);

}  // namespace airtube::report
