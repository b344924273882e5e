// twistfit/dem/writer_common.h — pieces the code writers share (private to the dem layer).
#pragma once

#include <string>

#include "twistfit/dem/export.h"

namespace twistfit::dem::detail {

// "3.42e+06 Pa (95 % interval 3.40e+06 .. 3.44e+06, between-fruit sd ...)" for comments.
std::string Describe(const Estimate& v, const char* unit, double level);
// The header every writer starts with: source, mapping, material with intervals, prefixed.
std::string Header(const Export& e, const std::string& comment, const std::string& title);

}  // namespace twistfit::dem::detail
