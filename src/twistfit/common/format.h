// twistfit/common/format.h — numbers for machines.
//
// Contract: FormatDouble(v) is the shortest decimal string that std::from_chars parses back to
// exactly v (std::to_chars, shortest round-trip). Non-finite values print as "nan", "inf", "-inf".
#pragma once

#include <string>

namespace twistfit {

std::string FormatDouble(double v);

}  // namespace twistfit
