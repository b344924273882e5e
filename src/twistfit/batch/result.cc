#include "twistfit/batch/result.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "twistfit/common/format.h"

namespace twistfit::batch {
namespace {

using Json = nlohmann::ordered_json;

std::optional<double> GetOpt(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

// A JSON string (RFC 8259: '"', '\\' and the control characters escaped, the rest as it is).
void PutString(std::string& out, std::string_view s) {
  if (FirstNonUtf8(s) != std::string_view::npos)
    throw std::runtime_error("results store: a text that is not UTF-8 cannot be stored: " + std::string(s.substr(0, 80)));
  out += '"';
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\', out += ch;
    } else if (c < 0x20) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\u%04x", unsigned(c));
      out += esc;
    } else {
      out += ch;
    }
  }
  out += '"';
}

// A JSON number that reads back as the same double (shortest round-trip digits, always with a
// '.' or an exponent: "-0" would read back as the integer 0); null when not finite (JSON has no
// NaN or infinity), which reads back as absent.
void PutNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[kFormatDoubleChars];
  char* const end = FormatDoubleTo(buf, v);
  out.append(buf, end);
  if (std::find_if(buf, end, [](char c) { return c == '.' || c == 'e'; }) == end) out += ".0";
}

void PutField(std::string& out, const char* key, const std::optional<double>& v, bool& first) {
  if (!v) return;
  if (!first) out += ',';
  first = false;
  out += '"', out += key, out += "\":";
  PutNumber(out, *v);
}

}  // namespace

std::size_t FirstNonUtf8(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  for (std::size_t i = 0; i < s.size();) {
    const unsigned c = p[i];
    std::size_t len = 1;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) len = 1;
    else if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) len = 3, lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4) len = 4, lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
    else return i;
    if (i + len > s.size()) return i;
    for (std::size_t k = 1; k < len; ++k)
      if (p[i + k] < (k == 1 ? lo : 0x80) || p[i + k] > (k == 1 ? hi : 0xBF)) return i;
    i += len;
  }
  return std::string_view::npos;
}


// Written directly (it was an nlohmann::ordered_json tree and its dump: 3.7 % of a sample's
// instructions); ParseSummaryText reads it with nlohmann's parser.
std::string SummaryText(const SampleResult& r) {
  std::string out;
  out.reserve(600);
  out += "{\"status\":";
  PutString(out, r.status);
  out += ",\"message\":";
  PutString(out, r.message);
  out += ",\"estimates\":{";
  bool first_q = true;
  for (std::size_t k = 0; k < kQuantities.size(); ++k) {
    const Estimate& e = r.estimates[k];
    if (!e.value) continue;
    if (!first_q) out += ',';
    first_q = false;
    out += '"', out += kQuantities[k], out += "\":{";
    bool first = true;
    PutField(out, "value", e.value, first);
    PutField(out, "lo", e.lo, first);
    PutField(out, "hi", e.hi, first);
    PutField(out, "se", e.se, first);
    out += '}';
  }
  out += '}';
  bool first = false;
  PutField(out, "sse", r.sse, first);
  if (r.n) out += ",\"n\":", out += std::to_string(*r.n);
  out += ",\"model\":";
  PutString(out, r.model);
  out += '}';
  return out;
}

SampleResult ParseSummaryText(std::string_view text) {
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("status"))
    throw std::runtime_error("results store: a damaged summary record");
  SampleResult r;
  r.status = j.at("status").get<std::string>();
  r.message = j.value("message", "");
  if (const auto it = j.find("estimates"); it != j.end())
    for (std::size_t k = 0; k < kQuantities.size(); ++k)
      if (const auto q = it->find(kQuantities[k]); q != it->end())
        r.estimates[k] = {GetOpt(*q, "value"), GetOpt(*q, "lo"), GetOpt(*q, "hi"), GetOpt(*q, "se")};
  r.sse = GetOpt(j, "sse");
  if (const auto it = j.find("n"); it != j.end() && it->is_number_integer()) r.n = it->get<std::int64_t>();
  r.model = j.value("model", "");
  return r;
}

namespace {

std::optional<double> Finite(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? v : std::nullopt;
}

}  // namespace

SampleResult AsStored(const SampleResult& r) {
  SampleResult s;
  s.status = r.status;
  s.message = r.message;
  for (std::size_t k = 0; k < kQuantities.size(); ++k) {
    const Estimate& e = r.estimates[k];
    if (e.value) s.estimates[k] = {Finite(e.value), Finite(e.lo), Finite(e.hi), Finite(e.se)};
  }
  s.sse = Finite(r.sse);
  s.n = r.n;
  s.model = r.model;
  return s;
}

std::string CurveBlob(const Curve& c) {
  const std::size_t n = c.beta_rad.size();
  std::string out(3 * n * sizeof(double), '\0');
  if (n == 0) return out;  // memcpy from an empty vector's data() (null) is undefined (UBSan)
  char* p = out.data();
  for (const auto* v : {&c.beta_rad, &c.torque_Nm, &c.fitted_Nm}) {
    std::memcpy(p, v->data(), n * sizeof(double));
    p += n * sizeof(double);
  }
  return out;
}

Curve ParseCurveBlob(std::string_view blob) {
  Curve c;
  if (blob.size() % (3 * sizeof(double)) != 0) throw std::runtime_error("results store: a damaged curve record");
  const std::size_t n = blob.size() / (3 * sizeof(double));
  if (n == 0) return c;  // a failed sample stores no curve; blob.data() may be null
  const char* p = blob.data();
  for (auto* v : {&c.beta_rad, &c.torque_Nm, &c.fitted_Nm}) {
    v->resize(n);
    std::memcpy(v->data(), p, n * sizeof(double));
    p += n * sizeof(double);
  }
  return c;
}

Curve Decimate(const std::vector<double>& beta, const std::vector<double>& torque, const std::vector<double>& fitted) {
  Curve c;
  const std::size_t n = std::min({beta.size(), torque.size(), fitted.size()});
  const std::size_t m = std::min(n, kMaxCurvePoints);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = m == 1 ? 0 : k * (n - 1) / (m - 1);
    c.beta_rad.push_back(beta[i]);
    c.torque_Nm.push_back(torque[i]);
    c.fitted_Nm.push_back(fitted[i]);
  }
  return c;
}

}  // namespace twistfit::batch
