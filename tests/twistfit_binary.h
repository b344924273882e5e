// The twistfit binary that the CLI tests drive.
//
// $TWISTFIT_TEST_BINARY when set and non-empty, else this build tree's binary (TWISTFIT_BINARY,
// a compile definition of every test target). scripts/test.sh sets it to run the release build's
// CLI tests (ctest label `cli`) against the sanitizer build's binary: the test drivers only start
// the binary and read what it writes, so they need not be compiled a second time (CI time).
#pragma once

#include <cstdlib>
#include <string>

namespace twistfit::testing {

inline const std::string& TwistfitBinary() {
  static const std::string path = [] {
    const char* e = std::getenv("TWISTFIT_TEST_BINARY");
    return std::string(e != nullptr && *e != '\0' ? e : TWISTFIT_BINARY);
  }();
  return path;
}

}  // namespace twistfit::testing
