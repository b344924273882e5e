// tests/shared_data.h — tests that read ../shared (NIST files, vendor samples, the 25-digit
// master-curve table) must not pass by skipping when it is missing.
//
// Decision: a missing shared input is a test FAILURE naming the path and what to do. Outside CI
// a developer without ../shared may set TWISTFIT_ALLOW_MISSING_SHARED=1 to have those tests
// skip instead (with the same message); under CI (the environment variable CI set to anything
// but "", "0" or "false") the opt-out is ignored, so CI never goes green on a missing folder.
// The folder is TWISTFIT_SHARED_DIR (CMake cache variable, default <source>/../shared).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

namespace twistfit::testing_shared {

inline bool InCi() {
  const char* ci = std::getenv("CI");
  if (ci == nullptr) return false;
  const std::string_view v(ci);
  return !v.empty() && v != "0" && v != "false";
}

// True when a missing shared input may skip (opted out, and not in CI).
inline bool MissingSharedMaySkip() {
  const char* allow = std::getenv("TWISTFIT_ALLOW_MISSING_SHARED");
  return !InCi() && allow != nullptr && std::string_view(allow) == "1";
}

inline std::string MissingSharedMessage(const std::string& path, std::string_view what) {
  return "missing shared test data: " + std::string(what) + " at " + path +
         " (the project's shared folder is TWISTFIT_SHARED_DIR = " TWISTFIT_SHARED_DIR
         "; check it out beside the repository or reconfigure with "
         "-DTWISTFIT_SHARED_DIR=...; outside CI, TWISTFIT_ALLOW_MISSING_SHARED=1 skips instead)";
}

}  // namespace twistfit::testing_shared

// Fails (or, when allowed, skips) the current test when `path` does not exist. `what` names
// the input for the message ("NIST StRD files", "vendor sample", ...). Usable in a test body or
// in SetUp() (a fatal failure there keeps the body from running).
#define TWISTFIT_REQUIRE_SHARED(path, what)                                                  \
  do {                                                                                       \
    const std::string twistfit_shared_path_ = (path);                                       \
    if (!std::filesystem::exists(twistfit_shared_path_)) {                                   \
      const std::string twistfit_shared_msg_ =                                               \
          ::twistfit::testing_shared::MissingSharedMessage(twistfit_shared_path_, (what));   \
      if (::twistfit::testing_shared::MissingSharedMaySkip()) GTEST_SKIP() << twistfit_shared_msg_; \
      FAIL() << twistfit_shared_msg_;                                                        \
    }                                                                                        \
  } while (0)
