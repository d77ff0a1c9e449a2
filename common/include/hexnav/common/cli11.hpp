#pragma once

// CLI11, for every hexnav command line. GCC 12 at -O2 reports a false -Wnull-dereference inside
// CLI11's own string splitting (inlined into our code, so the system-header exemption does not
// apply); the one place that says so.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <CLI/CLI.hpp>
#pragma GCC diagnostic pop
