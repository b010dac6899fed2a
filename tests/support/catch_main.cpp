// Catch2's main for the cross builds (the host links Debian's prebuilt libCatch2WithMain, which
// is this same configuration: no benchmarks, none of the tests uses them).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
