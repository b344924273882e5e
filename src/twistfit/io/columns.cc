// Column names -> quantities, the step builder (the velocity derivative: velocity.cc).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "twistfit/common/error.h"
#include "twistfit/common/heap.h"
#include "twistfit/io/internal.h"
#include "twistfit/io/number.h"
#include "twistfit/io/number_scan.h"

namespace twistfit::io {
namespace {

struct NameEntry {
  std::string_view name;  // normalised
  Quantity q;
  int rank;
};

// Spellings seen in exports (../shared/docs/formats.md sections 5-6) plus the French and German
// translations of RheoCompass. Rank: 0 the measured channel, 1 a step-relative variant, 2 an
// oscillation or global variant, 3 transducer readings. "(cmd)" adds 10 (set-point values).
constexpr NameEntry kNames[] = {
    {"torque", Quantity::kTorque, 0},
    {"couple", Quantity::kTorque, 0},
    {"drehmoment", Quantity::kTorque, 0},
    {"torque (step)", Quantity::kTorque, 1},
    {"torque (sample)", Quantity::kTorque, 1},
    {"oscillation torque", Quantity::kTorque, 2},
    {"oscillation torque (sample)", Quantity::kTorque, 3},
    {"torque_nm", Quantity::kTorque, 0},
    {"displacement", Quantity::kAngle, 0},
    {"angular displacement", Quantity::kAngle, 0},
    {"deflection angle", Quantity::kAngle, 0},
    {"angle", Quantity::kAngle, 0},
    {"twist", Quantity::kAngle, 0},
    {"twist angle", Quantity::kAngle, 0},
    {"angle de déflexion", Quantity::kAngle, 0},
    {"angle de deflexion", Quantity::kAngle, 0},
    {"déplacement angulaire", Quantity::kAngle, 0},
    {"auslenkwinkel", Quantity::kAngle, 0},
    {"auslenkung", Quantity::kAngle, 1},
    {"displacement (step)", Quantity::kAngle, 1},
    {"oscillation displacement", Quantity::kAngle, 2},
    {"x-ducer displacement", Quantity::kAngle, 3},
    {"angle_rad", Quantity::kAngle, 0},
    {"velocity", Quantity::kAngularVelocity, 0},
    {"angular velocity", Quantity::kAngularVelocity, 0},
    {"speed", Quantity::kAngularVelocity, 0},
    {"rotational speed", Quantity::kAngularVelocity, 0},
    {"vitesse", Quantity::kAngularVelocity, 0},
    {"vitesse angulaire", Quantity::kAngularVelocity, 0},
    {"vitesse de rotation", Quantity::kAngularVelocity, 0},
    {"drehzahl", Quantity::kAngularVelocity, 0},
    {"winkelgeschwindigkeit", Quantity::kAngularVelocity, 0},
    {"velocity (step)", Quantity::kAngularVelocity, 1},
    {"angular_velocity_rad_s", Quantity::kAngularVelocity, 0},
    {"axial force", Quantity::kNormalForce, 0},
    {"normal force", Quantity::kNormalForce, 0},
    {"force normale", Quantity::kNormalForce, 0},
    {"force axiale", Quantity::kNormalForce, 0},
    {"normalkraft", Quantity::kNormalForce, 0},
    {"axialkraft", Quantity::kNormalForce, 0},
    {"normal_force_n", Quantity::kNormalForce, 0},
    {"step time", Quantity::kTime, 0},
    {"interval time", Quantity::kTime, 0},
    {"intervalle temps", Quantity::kTime, 0},
    {"temps d'intervalle", Quantity::kTime, 0},
    {"intervallzeit", Quantity::kTime, 0},
    {"time (action)", Quantity::kTime, 0},
    {"t_seg", Quantity::kTime, 0},
    {"segment time", Quantity::kTime, 0},
    {"time_s", Quantity::kTime, 0},
    {"time", Quantity::kTime, 1},
    {"temps", Quantity::kTime, 1},
    {"zeit", Quantity::kTime, 1},
    {"t", Quantity::kTime, 1},
    {"time (sequence)", Quantity::kTime, 2},
    {"run time", Quantity::kTime, 2},
    {"total time", Quantity::kTime, 2},
};

// HAAKE RheoWin symbols (only for rheowin files: a bare "n" or "M" means nothing elsewhere).
constexpr NameEntry kSymbols[] = {
    {"m", Quantity::kTorque, 0},   {"md", Quantity::kTorque, 1},
    {"phi", Quantity::kAngle, 0},  {"φ", Quantity::kAngle, 0},
    {"n", Quantity::kAngularVelocity, 0},
    {"fn", Quantity::kNormalForce, 0}, {"f_n", Quantity::kNormalForce, 0},
};

const char* kQuantityNames[] = {"torque", "angle", "angular_velocity", "normal_force", "time", "other"};
const char* kOptionNames[] = {"--torque-column", "--angle-column", "--velocity-column",
                              "--normal-force-column", "--time-column"};

bool IEq(std::string_view a, std::string_view b) { return NormalizeName(a) == NormalizeName(b); }

std::string Quote(std::string_view s) { return "\"" + std::string(s) + "\""; }

}  // namespace

std::string_view QuantityName(Quantity q) { return kQuantityNames[static_cast<int>(q)]; }

Dimension QuantityDimension(Quantity q) {
  switch (q) {
    case Quantity::kTorque: return Dimension::kTorque;
    case Quantity::kAngle: return Dimension::kAngle;
    case Quantity::kAngularVelocity: return Dimension::kAngularVelocity;
    case Quantity::kNormalForce: return Dimension::kForce;
    case Quantity::kTime: return Dimension::kTime;
    case Quantity::kOther: break;
  }
  return Dimension::kDimensionless;
}

std::string NormalizeName(std::string_view name) {
  std::string out;
  out.reserve(name.size());
  bool space = false;
  for (char c : name) {
    if (c == ' ' || c == '\t') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  }
  return out;
}

std::optional<NameMatch> MatchColumnName(std::string_view raw, bool symbols) {
  std::string n = NormalizeName(raw);
  int penalty = 0;
  constexpr std::string_view kCmd = " (cmd)";
  if (n.size() > kCmd.size() && n.compare(n.size() - kCmd.size(), kCmd.size(), kCmd) == 0) {
    n.resize(n.size() - kCmd.size());
    penalty = 10;
  }
  for (const auto& e : kNames)
    if (e.name == n) return NameMatch{e.q, e.rank + penalty};
  if (symbols)
    for (const auto& e : kSymbols)
      if (e.name == n) return NameMatch{e.q, e.rank + penalty};
  return std::nullopt;
}

bool SplitTrailingUnit(std::string_view h, std::string* name, std::string* unit) {
  std::string_view t = TrimView(h);
  if (t.size() < 2) return false;
  const char close = t.back();
  const char open = close == ')' ? '(' : close == ']' ? '[' : 0;
  if (!open) return false;
  const std::size_t pos = t.rfind(open);
  if (pos == std::string_view::npos || pos == 0) return false;
  *name = std::string(TrimView(t.substr(0, pos)));
  *unit = std::string(TrimView(t.substr(pos + 1, t.size() - pos - 2)));
  return !name->empty();
}

std::string ReadContext::DialectText() const {
  std::string d = delimiter == '\t' ? "TAB" : std::string("'") + delimiter + "'";
  return " [dialect: " + ds.format + ", " + ds.encoding + ", delimiter " + d + ", decimal '" + decimal + "']";
}

void ReadContext::Fail(std::uint64_t line, std::uint64_t col, const std::string& what) const {
  throw InputError({ds.path, line, col}, what + DialectText());
}

bool ReadContext::Wanted(int index, std::string_view name) const {
  if (opt.metadata_only) return false;
  if (opt.step.empty()) return true;
  if (opt.step == std::to_string(index)) return true;
  return opt.step == name;
}

const std::string& ReadContext::OverrideFor(Quantity q) const {
  switch (q) {
    case Quantity::kTorque: return opt.torque_column;
    case Quantity::kAngle: return opt.angle_column;
    case Quantity::kAngularVelocity: return opt.velocity_column;
    case Quantity::kNormalForce: return opt.normal_force_column;
    default: return opt.time_column;
  }
}

StepBuilder::StepBuilder(ReadContext& ctx, int index, std::string name, std::uint64_t first_line)
    : ctx_(ctx) {
  step_.index = index;
  step_.name = std::move(name);
  step_.first_line = first_line;
  keep_ = ctx.Wanted(index, step_.name);
  stream_ = keep_ && ctx.opt.sink;
  step_.has_data = keep_ && !stream_;
  step_.streamed = stream_;
}

void StepBuilder::SetColumns(const std::vector<std::string>& names, const std::vector<std::string>& units,
                             std::uint64_t units_line, bool symbols, const std::vector<int>& skip) {
  nfields_ = names.size();
  step_.columns.clear();
  for (std::size_t i = 0; i < names.size(); ++i) {
    ColumnInfo c;
    c.name = names[i].empty() ? "column" + std::to_string(i + 1) : names[i];  // bad-input #14
    c.unit = i < units.size() ? units[i] : std::string();
    c.field = static_cast<int>(i + 1);
    const auto& overrides = ctx_.opt.column_units;
    ctx_.unit_matched.resize(overrides.size());
    ctx_.unit_replaced_said.resize(overrides.size());
    for (std::size_t k = 0; k < overrides.size(); ++k) {
      const auto eq = overrides[k].find('=');
      if (eq == std::string::npos || !IEq(overrides[k].substr(0, eq), c.name)) continue;
      ctx_.unit_matched[k] = true;
      const std::string given = overrides[k].substr(eq + 1);
      if (!c.unit.empty() && NormalizeUnit(c.unit) != NormalizeUnit(given) && !ctx_.unit_replaced_said[k]) {
        ctx_.unit_replaced_said[k] = true;
        ctx_.Warn("--unit " + overrides[k] + ": replaces the file's own unit \"" + c.unit + "\" of column \"" + c.name + "\"");
      }
      c.unit = given;
    }
    step_.columns.push_back(std::move(c));
  }
  SelectColumns(units_line, symbols, skip);
}

// Torque and angle must be the same kind of quantity: both oscillation amplitudes ("Oscillation
// torque", "Oscillation displacement") or both plain readings. When one of them exists only as an
// amplitude (a TRIOS LIMS frequency sweep has "Torque" but only "Oscillation displacement"),
// the other is taken as an amplitude too, and a warning says which pair was chosen.
void StepBuilder::PairOscillationKinds(std::vector<std::optional<NameMatch>>& matches) {
  if (!ctx_.OverrideFor(Quantity::kTorque).empty() || !ctx_.OverrideFor(Quantity::kAngle).empty()) return;
  auto is_osc = [&](std::size_t i) { return NormalizeName(step_.columns[i].name).rfind("oscillation", 0) == 0; };
  bool plain[2] = {false, false}, osc[2] = {false, false};  // [torque, angle]
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (!matches[i] || matches[i]->rank >= 10) continue;  // set points never pair
    const int q = static_cast<int>(matches[i]->quantity);
    if (q > 1) continue;
    (is_osc(i) ? osc : plain)[q] = true;
  }
  const bool amplitudes = osc[0] && osc[1] && (!plain[0] || !plain[1]);
  if (!amplitudes) {
    if ((plain[0] && !osc[0] && osc[1] && !plain[1]) || (plain[1] && !osc[1] && osc[0] && !plain[0]))
      ctx_.Warn("step " + std::to_string(step_.index) + " (" + step_.name + "): the " +
                (osc[0] ? "torque" : "angle") + " is an oscillation amplitude but the " + (osc[0] ? "angle" : "torque") +
                " is not: they are different kinds of quantity; name the pair with --torque-column and --angle-column");
    return;
  }
  std::string names[2];
  for (std::size_t i = 0; i < matches.size(); ++i) {
    if (!matches[i] || static_cast<int>(matches[i]->quantity) > 1) continue;
    if (!is_osc(i)) matches[i]->rank += 100;  // below every amplitude column
    else if (names[static_cast<int>(matches[i]->quantity)].empty() && matches[i]->rank < 10)
      names[static_cast<int>(matches[i]->quantity)] = step_.columns[i].name;
  }
  ctx_.Warn("step " + std::to_string(step_.index) + " (" + step_.name + "): torque and angle are both oscillation "
            "amplitudes (" + Quote(names[0]) + ", " + Quote(names[1]) + "), since " +
            (plain[0] ? "the angle" : "the torque") + " is given only as an amplitude; " +
            "name others with --torque-column and --angle-column");
}

void StepBuilder::SelectColumns(std::uint64_t units_line, bool symbols, const std::vector<int>& skip) {
  auto skipped = [&](std::size_t i) {
    return std::find(skip.begin(), skip.end(), static_cast<int>(i)) != skip.end();
  };
  std::vector<std::optional<NameMatch>> matches(step_.columns.size());
  for (std::size_t i = 0; i < step_.columns.size(); ++i) {
    if (skipped(i)) continue;
    ColumnInfo& c = step_.columns[i];
    matches[i] = MatchColumnName(c.name, symbols);
    if (matches[i]) {
      const auto scale = UnitScale(c.unit, QuantityDimension(matches[i]->quantity));
      if (scale) {
        c.quantity = matches[i]->quantity;
        c.scale = *scale;
        c.si_unit = std::string(SiUnitName(QuantityDimension(c.quantity)));
      }
    }
  }
  PairOscillationKinds(matches);
  for (int q = 0; q < kNumQuantities; ++q) {
    const Quantity quantity = static_cast<Quantity>(q);
    const std::string& ov = ctx_.OverrideFor(quantity);
    int chosen = -1;
    if (!ov.empty()) {
      std::vector<int> hits;
      if (ov.size() > 1 && ov[0] == '#') {
        const int k = std::atoi(ov.c_str() + 1);
        if (k >= 1 && static_cast<std::size_t>(k) <= step_.columns.size()) hits.push_back(k - 1);
      } else {
        for (std::size_t i = 0; i < step_.columns.size(); ++i)
          if (IEq(step_.columns[i].name, ov)) hits.push_back(static_cast<int>(i));
      }
      if (hits.size() > 1) {
        std::string list;
        for (int h : hits) list += (list.empty() ? "" : ", ") + std::to_string(h + 1);
        ctx_.Fail(units_line, 0,
                  std::string("expected one column named ") + Quote(ov) + " for " + kOptionNames[q] +
                      ", found columns " + list + "; select one by index, e.g. " + kOptionNames[q] + " '#" +
                      std::to_string(hits[0] + 1) + "'");
      }
      if (hits.empty()) continue;  // this step has no such column
      chosen = hits[0];
      ctx_.override_matched[static_cast<std::size_t>(q)] = true;
    } else {
      int best_rank = 1 << 30;
      for (std::size_t i = 0; i < matches.size(); ++i) {
        if (!matches[i] || matches[i]->quantity != quantity) continue;
        if (matches[i]->rank < best_rank) {
          best_rank = matches[i]->rank;
          chosen = static_cast<int>(i);
        }
      }
      if (chosen < 0) continue;
      for (std::size_t i = static_cast<std::size_t>(chosen) + 1; i < matches.size(); ++i) {
        if (matches[i] && matches[i]->quantity == quantity && matches[i]->rank == best_rank &&
            IEq(step_.columns[i].name, step_.columns[static_cast<std::size_t>(chosen)].name)) {
          ctx_.Warn("step " + std::to_string(step_.index) + ": column " + Quote(step_.columns[i].name) +
                    " appears more than once (fields " + std::to_string(chosen + 1) + " and " +
                    std::to_string(i + 1) + "); using field " + std::to_string(chosen + 1));
          break;
        }
      }
    }
    ColumnInfo& c = step_.columns[static_cast<std::size_t>(chosen)];
    const Dimension dim = QuantityDimension(quantity);
    const auto scale = UnitScale(c.unit, dim);
    if (!scale) {
      ctx_.Fail(units_line, static_cast<std::uint64_t>(chosen + 1),
                std::string("expected a ") + (q == 2 ? "angular velocity" : q == 3 ? "normal force" : kQuantityNames[q]) +
                    " unit for column " + Quote(c.name) + " (accepted: " + AcceptedUnits(dim) + "), found " +
                    (c.unit.empty() ? std::string("no unit") : Quote(c.unit)) +
                    (c.unit.empty() ? "; give one with --unit NAME=UNIT" : ""));
    }
    c.quantity = quantity;
    c.scale = *scale;
    c.si_unit = std::string(SiUnitName(dim));
    c.used = true;
    used_field_[q] = chosen;
    scale_[q] = *scale;
    // -183.214 uN.m is -1.83214e-4 N.m: dividing by 1e6 rounds once, multiplying by 1e-6 (inexact) twice.
    const double inv = std::round(1.0 / *scale);
    divisor_[q] = *scale < 1 && inv * *scale == 1.0 && inv <= 1e18 ? inv : 0.0;
  }
  std::vector<double>* chans[kNumQuantities] = {&step_.torque_Nm, &step_.angle_rad, &step_.angular_velocity_rad_s,
                                                &step_.normal_force_N, &step_.time_s};
  for (int q = 0; q < kNumQuantities; ++q) channel_[q] = used_field_[q] >= 0 && keep_ ? chans[q] : nullptr;
  nused_ = 0;
  for (int q = 0; q < kNumQuantities; ++q)
    if (used_field_[q] >= 0) used_q_[nused_++] = q;
  const int a = static_cast<int>(Quantity::kAngle), t = static_cast<int>(Quantity::kTime),
            w = static_cast<int>(Quantity::kAngularVelocity);
  derive_ = used_field_[w] < 0 && used_field_[a] >= 0 && used_field_[t] >= 0;
  step_.angular_velocity_derived = derive_;
  if (stream_)
    for (auto* ch : channel_)
      if (ch) ch->reserve(kChunkRows);
}

// Streaming: rows [held_, end) of the buffer go to the sink. A derived velocity needs the two
// rows after each (and the two before: held_ of them stay as context), so the last two wait for
// the next chunk unless this is the end of the step; the values are those of the whole-step
// DeriveVelocity, window by window.
void StepBuilder::Emit(bool last) {
  const std::size_t end = last || !derive_ ? buffered_ : buffered_ - 2;
  auto at = [&](Quantity q) -> const double* {
    const auto* ch = channel_[static_cast<int>(q)];
    return ch ? ch->data() + held_ : nullptr;
  };
  if (end > held_) {
    const double* velocity = at(Quantity::kAngularVelocity);
    if (derive_) {
      velocity_.resize(end - held_);
      DeriveVelocity(step_.time_s.data(), step_.angle_rad.data(), buffered_, held_, end, velocity_.data());
      velocity = velocity_.data();
    }
    ctx_.opt.sink->Rows({step_, emitted_, end - held_, at(Quantity::kTime), at(Quantity::kAngle), velocity,
                         at(Quantity::kTorque), at(Quantity::kNormalForce)});
    emitted_ += end - held_;
  }
  const std::size_t keep = last ? 0 : buffered_ - (derive_ ? end - 2 : end);  // context + waiting rows
  for (auto* ch : channel_)
    if (ch) ch->erase(ch->begin(), ch->end() - static_cast<std::ptrdiff_t>(keep));
  held_ = derive_ && !last ? 2 : 0;
  buffered_ = keep;
}

void StepBuilder::AddRow(const std::vector<std::string_view>& fields, std::uint64_t line, bool last_line_hint) {
  if (fields.size() != nfields_) {
    bool ok = false;
    if (fields.size() > nfields_) {
      ok = true;
      for (std::size_t i = nfields_; i < fields.size(); ++i)
        if (!TrimView(fields[i]).empty()) { ok = false; break; }
    } else {
      ok = allow_short_;
    }
    if (!ok) {
      if (ctx_.opt.skip_bad_rows) {
        ++bad_rows_;
        if (bad_lines_.size() < 5) bad_lines_.push_back(line);
        return;
      }
      ctx_.Fail(line, 0,
                "expected " + std::to_string(nfields_) + " fields, saw " + std::to_string(fields.size()) +
                    (fields.size() < nfields_ && last_line_hint && ctx_.src.AtEnd() ? " (file may be truncated)" : ""));
    }
  }
  double values[kNumQuantities];
  bool any_used = false, any_value = false;
  // Read once: the stores below may alias them for the compiler, which then reloads them per cell.
  const std::string_view* const cells = fields.data();
  const std::size_t ncells = fields.size();
  const bool point = ctx_.decimal != ',';
  // A row with a value is kept, so the ranges take the values as they are parsed; missing cells
  // are counted below, once the row is known to be kept (a row of missing cells is dropped).
  auto extend = [this](int q, double x) {
    ChannelRange& r = step_.range[q];
    if (!(x >= r.min)) r.min = x;
    if (!(x <= r.max)) r.max = x;
  };
  bool any_missing = false;
  any_used = nused_ > 0;
  for (int u = 0; u < nused_; ++u) {  // the used quantities only, in the order of Quantity
    const int q = used_q_[u];
    const int f = used_field_[q];
    const std::string_view cell = static_cast<std::size_t>(f) < ncells ? cells[static_cast<std::size_t>(f)] : std::string_view();
    double v = 0;
    // (the common cell in line, without a call: number_scan.h)
    const bool plain = point && internal::ScanDecimal(cell.data(), cell.data() + cell.size(), &v);
    switch (plain ? NumberStatus::kOk : ParseNumber(cell, ctx_.decimal, &v)) {
      case NumberStatus::kOk:
        values[q] = divisor_[q] != 0 ? v / divisor_[q] : v * scale_[q];
        extend(q, values[q]);
        any_value = true;
        break;
      case NumberStatus::kUnderflow:
        values[q] = v * scale_[q];
        extend(q, values[q]);
        any_value = true;
        ++underflow_;
        break;
      case NumberStatus::kMissing:
        values[q] = std::numeric_limits<double>::quiet_NaN();
        any_missing = true;
        break;
      case NumberStatus::kNonFinite:
        ctx_.Fail(line, static_cast<std::uint64_t>(f + 1),
                  "expected a finite number in column " + Quote(step_.columns[static_cast<std::size_t>(f)].name) +
                      " (" + kQuantityNames[q] + "), found " + Quote(cell));
      case NumberStatus::kBad: {
        std::string hint;
        if (ctx_.decimal == '.' && cell.find(',') != std::string_view::npos) hint = " (decimal comma? use --decimal ,)";
        if (ctx_.decimal == ',' && cell.find('.') != std::string_view::npos) hint = " (decimal point? use --decimal .)";
        ctx_.Fail(line, static_cast<std::uint64_t>(f + 1),
                  "expected a number in column " + Quote(step_.columns[static_cast<std::size_t>(f)].name) + " (" +
                      kQuantityNames[q] + "), found " + Quote(cell) + hint);
      }
    }
  }
  if (any_used && !any_value) {  // a row with no value in any used channel is not a data point
    ++dropped_;
    return;
  }
  if (!any_used) {
    bool blank = true;
    for (auto f : fields)
      if (!TrimView(f).empty()) { blank = false; break; }
    if (blank) return;
  }
  // The rows of the file from the second row's length: the first is often the test's zero row
  // (time 0, angle 0), half as long as the rest, and from it the channels were reserved twice too
  // large; the gaps between them were then zeroed with the 2 MiB pages they share (a 100k-point
  // fit in a fresh process: peak RSS 32.4 -> 28.4 MiB, ~0.5 ms CPU).
  if (step_.rows == 1 && size_hint_ && keep_ && !stream_ && !fields.empty()) {
    const std::size_t line_bytes = static_cast<std::size_t>(fields.back().data() + fields.back().size() - fields.front().data()) + 1;
    const std::size_t estimate = std::min<std::size_t>(size_hint_ / line_bytes + size_hint_ / line_bytes / 4 + 16, std::size_t{1} << 27);
    for (auto* ch : channel_)
      if (ch) {
        ch->reserve(estimate);
        // (MBs each when every step is kept: in 2 MiB pages where the kernel gives them)
        AdviseHugePages(ch->data(), ch->capacity() * sizeof(double));
      }
  }
  if (keep_ && !any_missing) {  // the common row: every used cell a value (channel_[q] is set for them)
    for (int u = 0; u < nused_; ++u) channel_[used_q_[u]]->push_back(values[used_q_[u]]);
  } else if (any_missing) {
    for (int u = 0; u < nused_; ++u) {
      const int q = used_q_[u];
      if (std::isnan(values[q])) {
        ++missing_[q];
        if (missing_lines_.size() < 5 && (missing_lines_.empty() || missing_lines_.back() != line)) missing_lines_.push_back(line);
      }
      if (channel_[q]) channel_[q]->push_back(values[q]);
    }
  }
  ++step_.rows;
  if (stream_ && ++buffered_ >= kChunkRows) Emit(false);
}

Step StepBuilder::Finish() {
  const std::string tag = "step " + std::to_string(step_.index) + " (" + step_.name + "): ";
  auto lines = [](const std::vector<std::uint64_t>& v) {
    std::string s;
    for (auto l : v) s += (s.empty() ? "" : ", ") + std::to_string(l);
    return s;
  };
  for (int q = 0; q < kNumQuantities; ++q) {
    if (missing_[q] == 0) continue;
    ctx_.Warn(tag + std::to_string(missing_[q]) + " missing " + kQuantityNames[q] + " value(s) kept as NaN (column " +
              Quote(step_.columns[static_cast<std::size_t>(used_field_[q])].name) + "; first lines " +
              lines(missing_lines_) + ")");
  }
  if (underflow_) ctx_.Warn(tag + std::to_string(underflow_) + " value(s) below the smallest double, read as 0 or subnormal");
  if (bad_rows_) ctx_.Warn(tag + "skipped " + std::to_string(bad_rows_) + " row(s) with a wrong field count (first lines " + lines(bad_lines_) + ")");
  if (dropped_) ctx_.Warn(tag + std::to_string(dropped_) + " row(s) with no value in any used column skipped");
  if (stream_) {
    Emit(true);
    for (auto* ch : channel_)
      if (ch) *ch = {};
  }
  const int a = static_cast<int>(Quantity::kAngle), t = static_cast<int>(Quantity::kTime);
  if (derive_) {
    if (keep_ && !stream_) step_.angular_velocity_rad_s = DeriveVelocity(step_.time_s, step_.angle_rad);
    ctx_.Warn(tag + "angular velocity derived from " + Quote(step_.columns[static_cast<std::size_t>(used_field_[a])].name) +
              " and " + Quote(step_.columns[static_cast<std::size_t>(used_field_[t])].name) +
              " (least-squares slope over a centred 5-point window)");
  }
  return std::move(step_);
}

char SniffDecimal(const std::vector<std::vector<std::string>>& rows, bool* mixed, std::string* ex_dot,
                  std::string* ex_comma) {
  std::size_t dots = 0, commas = 0;
  for (const auto& r : rows) {
    for (const auto& cell : r) {
      const std::string_view c = TrimView(cell);
      // [+-]? digits [.,] digits ([eE][+-]?digits)?
      std::size_t i = 0;
      if (i < c.size() && (c[i] == '+' || c[i] == '-')) ++i;
      const std::size_t d0 = i;
      while (i < c.size() && c[i] >= '0' && c[i] <= '9') ++i;
      if (i == d0 || i >= c.size() || (c[i] != '.' && c[i] != ',')) continue;
      const char sep = c[i++];
      const std::size_t f0 = i;
      while (i < c.size() && c[i] >= '0' && c[i] <= '9') ++i;
      if (i == f0) continue;
      if (i < c.size() && (c[i] == 'e' || c[i] == 'E')) {
        ++i;
        if (i < c.size() && (c[i] == '+' || c[i] == '-')) ++i;
        const std::size_t e0 = i;
        while (i < c.size() && c[i] >= '0' && c[i] <= '9') ++i;
        if (i == e0) continue;
      }
      if (i != c.size()) continue;
      if (sep == '.') { if (!dots++ && ex_dot) *ex_dot = std::string(c); }
      else { if (!commas++ && ex_comma) *ex_comma = std::string(c); }
    }
  }
  *mixed = dots > 0 && commas > 0;
  if (dots && !commas) return '.';
  if (commas && !dots) return ',';
  if (dots && commas) return dots >= commas ? '.' : ',';
  return 0;
}

}  // namespace twistfit::io
