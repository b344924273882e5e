// tests/fuzz/fuzz_harness.h — one input of the reader fuzzer, shared by the libFuzzer target
// (fuzz_reader.cc) and the regression replay in tests/io (FuzzCorpus.*), so every committed
// input runs in the ordinary test suite, including the ASan+UBSan CI build.
//
// Input layout: the whole buffer is the file, except that a last byte other than '\n', '\r' and
// NUL selects options (so raw exports, which end in a line break, are read with auto-detection):
//   bits 0-2: format override ("", trios-text, trios-csv, trios-lims, rheocompass, rspace, rheowin, csv)
//   bit 3: metadata_only   bit 4: skip_bad_rows   bit 5: decimal ','   bit 6: no_header
//   bit 7: also check ParseNumber on the buffer against strtod (differential oracle)
// Allowed outcomes: a Dataset, InputError or UsageError. Anything else (a crash, a sanitizer
// report, another exception, a broken Dataset invariant) is a bug.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "twistfit/common/error.h"
#include "twistfit/io/number.h"
#include "twistfit/io/reader.h"

namespace twistfit::fuzz {

inline void CheckInvariants(const io::Dataset& ds) {
  for (const auto& s : ds.steps) {
    for (const auto* v : {&s.time_s, &s.angle_rad, &s.angular_velocity_rad_s, &s.torque_Nm, &s.normal_force_N}) {
      if (!v->empty() && v->size() != s.rows) std::abort();  // dataset.h: empty or exactly `rows`
      for (double x : *v)
        if (std::isinf(x)) std::abort();  // infinities are errors, never data
    }
  }
}

inline void CheckNumber(std::string_view s) {
  if (s.size() > 64) s = s.substr(0, 64);
  double v = 0;
  if (io::ParseNumber(s, '.', &v) != io::NumberStatus::kOk) return;
  std::string buf(s);
  const double w = std::strtod(buf.c_str(), nullptr);
  if (!(v == w || (v == 0 && w == 0))) std::abort();
}

inline void RunOne(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  io::ReadOptions o;
  if (size > 0) {
    const std::uint8_t sel = data[size - 1];
    if (sel != '\n' && sel != '\r' && sel != 0) {
      static const char* kFormats[] = {"", "trios-text", "trios-csv", "trios-lims", "rheocompass", "rspace", "rheowin", "csv"};
      o.format = kFormats[sel & 7];
      o.metadata_only = sel & 8;
      o.skip_bad_rows = sel & 16;
      if (sel & 32) o.decimal = ',';
      o.no_header = sel & 64;
      if (sel & 128) CheckNumber(bytes.substr(0, size - 1));
      bytes.remove_suffix(1);
    }
  }
  try {
    CheckInvariants(io::ReadBuffer(bytes, "fuzz.txt", o));
  } catch (const InputError&) {
  } catch (const UsageError&) {
  }
}

}  // namespace twistfit::fuzz
