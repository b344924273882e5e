#include "twistfit/batch/result.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace twistfit::batch {
namespace {

using Json = nlohmann::ordered_json;

void PutOpt(Json& j, const char* key, const std::optional<double>& v) {
  if (v) j[key] = *v;
}

std::optional<double> GetOpt(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

}  // namespace

std::string SummaryText(const SampleResult& r) {
  Json j;
  j["status"] = r.status;
  j["message"] = r.message;
  Json q = Json::object();
  for (std::size_t k = 0; k < kQuantities.size(); ++k) {
    const Estimate& e = r.estimates[k];
    if (!e.value) continue;
    Json x;
    PutOpt(x, "value", e.value);
    PutOpt(x, "lo", e.lo);
    PutOpt(x, "hi", e.hi);
    PutOpt(x, "se", e.se);
    q[kQuantities[k]] = x;
  }
  j["estimates"] = q;
  PutOpt(j, "sse", r.sse);
  if (r.n) j["n"] = *r.n;
  j["model"] = r.model;
  return j.dump();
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
