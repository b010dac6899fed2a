#pragma once
/// @file
/// Messages for the person running a node, on standard error.

#include <string>

namespace airtube::hil {

/// printf to standard error. A message that cannot be written (stderr closed or full) is not
/// retried: the node's records (the flight record, the step log) are checked where they are
/// written, this is the one place a failed write is let go.
[[gnu::format(printf, 1, 2)]] void printDiagnostic(const char* format, ...);

/// printf into a string of the size the text needs (nothing cut off).
[[nodiscard, gnu::format(printf, 1, 2)]] std::string formatText(const char* format, ...);

}  // namespace airtube::hil
