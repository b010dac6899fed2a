#pragma once
/// @file
/// Where a program finds the files airtube ships (routes, the plotting script): never through a
/// path compiled in, so that a build tree or an install can be moved.
///
///   1. $AIRTUBE_DATA_DIR, when it is set;
///   2. else the first `share/airtube` found walking up from the folder of the program itself:
///      `PREFIX/bin/../share/airtube` in an install; in a build tree, the build folder's
///      `share/airtube`, which CMake links to the checkout's files at configure time.

#include <string>

namespace airtube::cli {

/// The data folder as above; empty when there is none (then dataFile() gives a relative path
/// that will not be found, and the program's error names it).
[[nodiscard]] std::string dataDir();

/// The data folder's file `relative` (e.g. "routes/bay_area.toml").
[[nodiscard]] std::string dataFile(const std::string& relative);

}  // namespace airtube::cli
