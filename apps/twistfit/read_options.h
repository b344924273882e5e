// apps/twistfit/read_options.h — the reader options of every command that reads an export
// (inspect, convert, fit): --format, the column overrides, --unit, dialect overrides.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "twistfit/io/reader.h"

namespace twistfit::cli {

void AddReadOptions(CLI::App* sub, io::ReadOptions* r, std::string* delimiter, std::string* decimal);
// Checks and applies the text options after parsing (UsageError on a bad value).
void FinishReadOptions(io::ReadOptions* r, const std::string& delimiter, const std::string& decimal);
// The reader's warnings on stderr, "FILE: warning: ...".
void PrintWarnings(const io::Dataset& ds);

}  // namespace twistfit::cli
