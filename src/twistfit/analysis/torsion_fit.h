// twistfit/analysis/torsion_fit.h — contact parameters from torsion tests: the torsion model
// (twistfit::model) fitted with the generic engine (twistfit::fit) to data read by twistfit::io.
//
// THE FIT
//   Data: one or more tests (curves), each with per-point twist beta_i [rad], torque M_i [N.m],
//   twist rate omega_i [rad/s] and normal force P_i [N]. Residuals r_i = M_i - M(beta_i; theta),
//   unweighted, in time order, one segment per test.
//   Model (torsion.h): M = mu P a f(x) + eta omega a^3 f'(x), x = G a^2 (beta - beta_0)/(mu P),
//   on the branch selected automatically per test:
//     virgin loading — the test starts at rest: beta_0 = beta of the first point (its moment is
//                      the model's, e.g. the viscous jump M_v(0));
//     Masing branch  — the test starts at a turning point (beta*, M*): |M*| >= 5 % of the range
//                      of M on the branch and M heads towards the opposite sign:
//                      M = M* + 2 M_e(x/2) + eta omega a^3 f'(x/2) (masing.h).
//   The branch is the first monotone run of beta (a reversal ends it).
//   Parameters mu [-], G [Pa], eta [Pa.s], a [m]; each estimated within bounds, fixed, or with a
//   Gaussian prior; with Hertz (HertzTie) a is not a parameter but a_i = (3 P_i R/(4 E*))^(1/3)
//   (E* given, or E* = 2 G/(1 - nu) for two identical spheres with the pair's G, and for a sphere
//   on a rigid plate alike). The solver sees log(theta) (all four are positive scales). A Masing
//   branch adds its turning-point moment M* as a nuisance parameter "torque0" (N.m).
//   Several tests: parameters are shared unless listed in per_test (then one per test, named
//   NAME_K, K = 1-based test number).
//
// IDENTIFIABILITY (../shared/docs/model.md)
//   From one curve with P known only three combinations are determined: the slip torque
//   M_max = 3 pi mu P a/16, the initial stiffness S0 = 16 G a^3/3 and the time constant eta/G.
//   (mu/l, G/l^3, eta/l^3, l a) gives the same curve for every l. So when a is free with no
//   prior and no Hertz tie, the fit is made at a = a_ref (fixed) and the result has status
//   not_identifiable: mu, G, eta get no interval, their range over a_bounds is reported, and the
//   three combinations (which do not depend on a_ref) get intervals. Other degeneracies are
//   detected from the singular values of the scaled Jacobian (fit::Identifiability). A static
//   ramp (|omega| tiny) cannot determine eta: the elastic model is chosen and a warning says so.
//
// MODEL CHOICE ("model no more than the scene needs")
//   kAuto fits the elastic (eta = 0) and the viscoelastic model and keeps the viscoelastic one
//   when its AICc is lower by more than 2, or when dropping eta moves mu, G or a by more than the
//   narrower of the two models' interval half-widths (G absorbs a viscous term that AICc cannot
//   see); the reason is reported. A dropped eta is not determined (not_determined: no value, and
//   eta/G has none either), never "0, fixed".
//
// HONEST INTERVALS (status not_identifiable, the parameter in not_determined with the reason)
//   mu or G whose interval spans more than ten decades, reaches 0 or ends at a bound the fit did
//   not sit on; a parameter whose Wald interval is far from linearity and whose profile failed;
//   G with fewer than 3 fitted points in the stick region (0 < x < 1); mu, for data that end
//   before slip (x < 1: profile intervals always), with an interval wider than a factor 2; and
//   fewer than 4 points in motion per estimated parameter (the whole fit).
//   The master curve is evaluated with `fast` (the exact curve to <= 4 ulp); the two-term series
//   is chosen instead when every point lies within its validity (x <= 33/128) and its largest
//   deviation from the exact curve at the fitted parameters is below sigma/10 (then it is the
//   simpler model that explains the data equally well), and the fit is repeated with it.
//
// DERIVED QUANTITIES: torque_max_Nm (with P = the mean normal force), stiffness0_Nm_per_rad,
//   time_constant_s, with delta-method intervals (value -+ t se, the lower end cut at 0) from the
//   engine's covariance, Student t with the degrees of freedom the parameters' Wald intervals use
//   (floor(n_eff) - p under the AR(1) correction), whatever --ci says; when mu, G, eta are not
//   identifiable, from the fit at a_ref. A quantity that depends on a parameter at its bound
//   gets that parameter's one-sided interval mapped through it (others at their estimates).
//
// Thread-safety: FitTorsion is a pure function of (tests, options).
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>  // ToJson's return type only: the full header costs ~3 s of CPU in every TU

#include "twistfit/analysis/lack_of_fit.h"
#include "twistfit/common/names.h"
#include "twistfit/analysis/torsion_intervals.h"
#include "twistfit/fit/least_squares.h"
#include "twistfit/model/master_curve.h"

namespace twistfit::analysis {

struct TorsionTest {
  std::string source;          // "file" or "file#step", for messages and the report
  std::vector<double> time_s;  // optional (may be empty)
  std::vector<double> beta_rad, torque_Nm, omega_rad_s, P_N;  // same length
  // Provenance, for the report (torsion_report.h): the export and step, and where P and omega
  // came from: P "channel" (the normal-force column) or "option" (--P); omega "channel" (the
  // velocity column), "derived" (by the reader from angle and time) or "none" (0: a static ramp).
  std::string file, step_name;
  int step_index = 0;
  std::string P_source = "channel", omega_source = "channel";
  // The normal-force channel when --P replaced it in P_N (empty otherwise, or without a
  // channel): the fit checks the stated load against it (checks.h).
  std::vector<double> P_channel_N;
};

// The fit's verdict (../shared/docs/cli.md; README "What ok means"): JSON `status`, the table's
// status line, a batch row's status. Only kOk is a result to use unattended (exit 0).
enum class TorsionStatus {
  kOk,
  kPoorFit,           // the model does not describe the data beyond their noise (lack_of_fit.h)
  kAtBound,           // a parameter ended at a bound
  kNotIdentifiable,   // a free a with nothing to pin it, a null direction, an interval not stood behind
  kNotConverged,      // the solver gave up or ran off to an asymptote
  kInconsistentData,  // the data contradict themselves or the options (checks.h)
  kOutsideValidity,   // an evaluator forced beyond its validity
  kEvaluationFailed,  // the model could not be evaluated at the start
  kInvalid,           // nothing was solved (the engine's invalid problem): bad usage, exit 2
};
inline constexpr Named<TorsionStatus> kTorsionStatuses[] = {
    {TorsionStatus::kOk, "ok"},
    {TorsionStatus::kPoorFit, "poor_fit"},
    {TorsionStatus::kAtBound, "at_bound"},
    {TorsionStatus::kNotIdentifiable, "not_identifiable"},
    {TorsionStatus::kNotConverged, "not_converged"},
    {TorsionStatus::kInconsistentData, "inconsistent_data"},
    {TorsionStatus::kOutsideValidity, "outside_validity"},
    {TorsionStatus::kEvaluationFailed, "evaluation_failed"},
    {TorsionStatus::kInvalid, "invalid"},
};
const char* ToString(TorsionStatus s);  // NameOf(kTorsionStatuses, s)
// A status against a spelling (tests, studies): the spelling must be one of kTorsionStatuses, else
// std::logic_error, so that a misspelt status cannot compare unequal silently.
bool operator==(TorsionStatus s, std::string_view name);
std::ostream& operator<<(std::ostream& os, TorsionStatus s);  // its spelling (gtest messages)

// The kind of a fitted branch (branches.h): the virgin loading from rest, or a Masing branch
// from a turning point (JSON `branches[].kind`, `tests[].branch`).
enum class BranchKind { kVirgin, kMasing };
inline constexpr Named<BranchKind> kBranchKinds[] = {{BranchKind::kVirgin, "virgin"}, {BranchKind::kMasing, "masing"}};
const char* ToString(BranchKind k);
bool operator==(BranchKind k, std::string_view name);  // as for TorsionStatus
std::ostream& operator<<(std::ostream& os, BranchKind k);

enum class ModelChoice { kAuto, kElastic, kViscoelastic };
// --model's names (common/names.h: ValueOf / ParseName / JoinNames on the table).
inline constexpr Named<ModelChoice> kModelChoices[] = {
    {ModelChoice::kAuto, "auto"}, {ModelChoice::kElastic, "elastic"}, {ModelChoice::kViscoelastic, "viscoelastic"}};
const char* ToString(ModelChoice m);  // NameOf(kModelChoices, m)

// Which part of a test's twist history is fitted (branches.h).
enum class BranchMode {
  kAuto,       // the whole history: virgin loading, then Masing branches at the data's turning points
  kLoading,    // the first monotone run only, a virgin loading from rest
  kUnloading,  // the first monotone run only, starting at a turning point (M* a nuisance parameter)
};
// --branch's names (common/names.h).
inline constexpr Named<BranchMode> kBranchModes[] = {
    {BranchMode::kAuto, "auto"}, {BranchMode::kLoading, "loading"}, {BranchMode::kUnloading, "unloading"}};
const char* ToString(BranchMode m);  // NameOf(kBranchModes, m)

// --window: the points whose time [s] (by_time) or twist [rad] lies in [lo, hi].
struct Window {
  bool by_time = true;
  double lo = 0, hi = 0;
};

struct ParameterSetting {
  std::optional<double> fixed;  // hold at this value
  std::optional<double> start;  // else from the data
  std::optional<double> lower, upper;  // else the physical defaults (DefaultBounds)
  std::optional<double> prior_sd;      // with `start`/`fixed` value as prior mean: see a
};

// a from the load by Hertz (hertz.h): a = (3 P R/(4 E*))^(1/3). With Estar given (e.g. from a
// compression test) a is known at every point and mu, G become identifiable. Without it, E* is
// taken from the pair's G as E* = 2 G/(1 - nu); then M depends on mu and G only through
// mu G^(-1/3) (a ~ G^(-1/3)): mu and G stay confounded, and the fit says so (not_identifiable,
// with the null direction named) — Hertz alone does not replace a measured radius.
struct HertzTie {
  double R = 0;      // relative radius [m]
  double nu = 0;     // Poisson's ratio
  double Estar = 0;  // effective Young's modulus E* [Pa]; 0 = from G and nu
};

struct TorsionFitOptions {
  ModelChoice model = ModelChoice::kAuto;
  std::optional<model::Evaluator> evaluator;  // unset: fast, or series where adequate
  ParameterSetting mu, G, eta, a;
  std::optional<double> a_prior_mean, a_prior_sd;  // --a 5.6mm --a-sd 0.3mm
  std::optional<double> a_min, a_max;              // --a-bounds
  std::optional<HertzTie> hertz;
  std::vector<std::string> per_test;  // parameter names estimated per test
  BranchMode branch = BranchMode::kAuto;
  std::optional<Window> window;
  // Torque zero offset (--torque-offset): a nuisance parameter "torque_offset" [N.m] per test
  // that starts at rest. auto (the default): fitted, with its interval, wherever the data tell it
  // apart from the viscous jump and mu — points at rest before the twist (the model is 0 there),
  // a static test, or a turning point (the viscous moment changes sign, the offset does not); a
  // constant-rate record that starts with the motion cannot (the offset trades against eta and
  // mu along a valley whose Wald intervals cover mu in about half the fits), so there it is
  // taken as 0 and a warning says that it goes into mu one to one. none: absent (the torque was
  // zeroed). fixed: held at torque_offset_value.
  enum class Offset { kAuto, kNone, kFixed };
  Offset torque_offset = Offset::kAuto;
  double torque_offset_value = 0;
  fit::FitOptions engine;             // interval method, level, starts, seed, ...
  // With Wald intervals (the default), check them (torsion_intervals.h) and switch to profile
  // intervals where they are far from linearity. false: the user chose the method (--ci).
  bool intervals_auto = true;
};

// Physical default bounds (SI): mu [1e-3, 5], G [1e2, 1e11] Pa, eta [0, 1e9] Pa.s
// (eta > 0 strictly on a log scale: [1e-6, 1e9]), a [1e-5, 0.2] m: the parameter table
// (parameters.h, kParameters), where DefaultBounds is defined; a name not in it gets a's bounds.
struct Bounds {
  double lower, upper;
};
Bounds DefaultBounds(const std::string& name);

struct DerivedQuantity {
  double value = 0;
  std::optional<double> standard_error;
  std::optional<fit::Interval> ci;
  std::string note;
};

struct TorsionFitResult {
  TorsionStatus status = TorsionStatus::kInvalid;
  std::vector<std::string> warnings;
  std::string model_name;  // "elastic" | "viscoelastic"
  model::Evaluator evaluator = model::Evaluator::kFast;
  std::string model_reason;
  fit::FitResult core;  // the chosen fit, parameters in the order mu, G, eta, a (+ per test)
  // Ranges of mu, G, eta over the a bounds when they are not identifiable, or along the family
  // (mu l, G l^3, eta l^3) within the bounds under Hertz with E* from G (hertz_fit.h).
  struct Range {
    std::string name;
    double lo, hi;
  };
  std::vector<Range> ranges;
  std::optional<double> a_reference;  // the a the fit was made at when a is not identifiable
  // a from Hertz with E* given, at the mean normal force, with its interval (hertz_fit.h).
  std::optional<DerivedQuantity> hertz_a;
  DerivedQuantity torque_max, stiffness0, time_constant;
  // A joint fit with per-test parameters: each test's own quantities (its parameters, its mean P).
  struct TestDerived {
    int test = 0;  // 0-based
    DerivedQuantity torque_max, stiffness0, time_constant;
  };
  std::vector<TestDerived> derived_per_test;  // empty unless a parameter is per test
  struct Branch {
    BranchKind kind = BranchKind::kVirgin;
    std::size_t first = 0, last = 0;  // indices in the test's arrays (inclusive)
    double beta0 = 0, torque0 = 0;    // where the branch starts: twist, and M* of a free turning point
    std::size_t points = 0;           // points fitted on this branch
    int test = 0;                     // 0-based test index
  };
  std::vector<Branch> branches;  // every branch of every test, in test and time order
  std::vector<std::size_t> points_per_test;  // fitted points of each test
  std::vector<double> fitted;    // model torque at the fitted points, concatenated over tests
  std::vector<double> fitted_beta;
  std::vector<double> fitted_torque;
  int restarts = 0;  // deterministic restarts tried after the data start (0: it looked right)
  LackOfFit lack_of_fit;  // the checks of lack_of_fit.h (zero when they could not run)
  WaldCheck wald_check;   // the Wald intervals' linearity check (torsion_intervals.h)
  // Parameters the data do not determine: eta dropped by the model choice (no value), or a mu,
  // G, eta whose interval cannot be stood behind (the value stays, without an interval; status
  // not_identifiable). The JSON, the table and the plot report them as "not determined" with
  // the reason; core.parameters keeps what the engine returned (eta 0 fixed when dropped).
  struct NotDetermined {
    std::string name;    // parameter name ("eta", "G", "mu_2", ...)
    std::string reason;  // why, in words
    bool has_value = false;  // false: no value at all (a term the chosen model does not have)
  };
  std::vector<NotDetermined> not_determined;
  const NotDetermined* FindNotDetermined(const std::string& name) const {
    for (const auto& d : not_determined)
      if (d.name == name) return &d;
    return nullptr;
  }
  std::string interval_method = "wald";  // what the parameters' intervals are: wald, profile, bootstrap
  // Exit 0 (../shared/docs/cli.md): only `ok` is a result to use unattended.
  bool usable() const { return status == TorsionStatus::kOk; }
};

// Fits. Throws UsageError for contradictory options (e.g. --a and --hertz together) and for
// tests with too few points; all numerical outcomes are in the result.
TorsionFitResult FitTorsion(const std::vector<TorsionTest>& tests, const TorsionFitOptions& options);

// The JSON report of ../shared/docs/cli.md ("schema": "twistfit.fit/1").
nlohmann::ordered_json ToJson(const TorsionFitResult& r, const std::vector<std::string>& files);

}  // namespace twistfit::analysis
