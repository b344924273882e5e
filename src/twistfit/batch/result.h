// twistfit/batch/result.h — what one sample of a batch leaves behind, and its serialisation.
//
// Contract: a SampleResult is a pure function of (file bytes, effective options, command). It is
// stored in the results store (store.h) as text (SummaryText: a compact JSON of the summary
// fields; the command's own JSON report verbatim) and a curve BLOB, and every output file is
// regenerated from that text, so a result read back is byte-for-byte the result computed.
// Numbers go through nlohmann::json, which prints the shortest round-trip form.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace twistfit::batch {

// The per-sample quantities of summary.csv, in column order (../shared/docs/cli.md, batch).
inline constexpr std::array<const char*, 7> kQuantities = {
    "mu", "G", "eta", "a", "torque_max_Nm", "stiffness0_Nm_per_rad", "time_constant_s"};

struct Estimate {
  std::optional<double> value, lo, hi, se;  // lo/hi: the interval at the command's level
};

// Up to a few hundred points of the fitted curve (twist, measured and fitted torque), for the
// group plot. Decimated evenly by index when longer (see kMaxCurvePoints).
struct Curve {
  std::vector<double> beta_rad, torque_Nm, fitted_Nm;
};
inline constexpr std::size_t kMaxCurvePoints = 200;

// The one spelling of a usable result, shared by every command's status table (fit:
// analysis::kTorsionStatuses; slip's "ok"): what the batch compares a row's status with.
inline constexpr std::string_view kStatusOk = "ok";

struct SampleResult {
  // kStatusOk, or the command's status ("not_converged", "poor_fit", ...), or one of the batch's
  // own: "unreadable" (the file cannot be read or parsed), "invalid_input" (the data do not make a
  // test: no torque column, too few points, options that contradict the data), "error".
  std::string status = "error";
  std::string message;  // why, when not ok (the command's warnings joined by "; ")
  std::array<Estimate, kQuantities.size()> estimates;
  std::optional<double> sse;
  std::optional<std::int64_t> n;
  std::string model;
  std::string report;  // the command's JSON report (compact); empty when it did not run
  Curve curve;
  // Not stored (timing for the benchmark breakdown): seconds spent reading and in the command.
  double read_s = 0, work_s = 0;
};

// Compact JSON of status, message, estimates, sse, n, model (no report, no curve). Throws
// std::runtime_error for a text that is not UTF-8 (FirstNonUtf8).
std::string SummaryText(const SampleResult& r);
// Inverse of SummaryText (throws std::runtime_error on a malformed text: a damaged store).
SampleResult ParseSummaryText(std::string_view text);
// The result exactly as the store gives it back, ParseSummaryText(SummaryText(r)), without the
// text: what SummaryText cannot carry is dropped as the round trip drops it. JSON has no NaN or
// infinity (nlohmann writes null, read back as absent), so a non-finite number becomes absent;
// a quantity without a value is written without its interval and se; report, curve and timings
// are not part of the text. Every finite double comes back with the same bits (shortest
// round-trip digits), -0 and subnormals included; strings (valid UTF-8) unchanged. The batch
// hands a fresh result over in this form, a reused one as parsed: the same rows either way
// (tests/batch/test_batch_lib.cc, Summary.FreshRowEqualsTheStoredRow).
SampleResult AsStored(const SampleResult& r);

// Where `s` stops being UTF-8 (npos: it all is). Strict (RFC 3629: no overlong forms, no
// surrogates, nothing past U+10FFFF), as JSON's writers are: the manifest is checked with it, so
// that a name is refused with its line, not halfway through a batch.
std::size_t FirstNonUtf8(std::string_view s);

// Curve as a BLOB of doubles (native byte order: the store is not meant to move between
// architectures) and back.
std::string CurveBlob(const Curve& c);
Curve ParseCurveBlob(std::string_view blob);
// Evenly spaced decimation to at most kMaxCurvePoints points, first and last kept.
Curve Decimate(const std::vector<double>& beta, const std::vector<double>& torque, const std::vector<double>& fitted);

}  // namespace twistfit::batch
