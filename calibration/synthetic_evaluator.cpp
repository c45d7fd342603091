// cargoslip calibration: the analytic stand-in for the rig (see synthetic_evaluator.h).
// Model (angles in degrees, g(x, k) = 1 - exp(-x / k), a saturating rise):
//   alpha1 = 18 + 34 g(mu_s, 0.45) + 5 g(mu_r, 0.5)  + 4 (wall_friction - 0.3)
//   alpha2 = alpha1 - 1.2
//   beta1  = 12 + 10 g(mu_s, 0.35) + 16 g(mu_r, 0.4) - 3 (restitution - 0.3)
//   beta2  = beta1 + 0.6
//   middle_mass_kg   = 6250 (0.05 + 0.30 g(mu_s, 0.5) + 0.08 g(mu_r, 0.5))
//   discharge_time_s = 4 + 6 g(mu_s, 0.6) + 3 g(mu_r, 0.6)
//   settled_{left,right}_deg = 25 + 6 g(mu_s, 0.4) + 10 g(mu_r, 0.4)  (+0.3 on the right)
// Not the paper's numbers (Figure 10 gives none): only its trends.
#include "calibration/synthetic_evaluator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <thread>

#include "common/error.h"

namespace cs::calib {

// Calls set(key, number) for each "key=value" of a comma-separated option list; `what` names the
// list in errors (a value that is not a number, or below zero; set throws on an unknown key).
template <class Set>
static void parse_options(const std::string& spec, const std::string& what, Set&& set) {
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    auto eq = item.find('=');
    require(eq != std::string::npos, what, item, "expected key=value");
    std::string k = item.substr(0, eq), v = item.substr(eq + 1);
    double x = 0;
    try {
      x = std::stod(v);
    } catch (...) {
      throw InputError(what + " " + k + " = " + v + ": not a number");
    }
    set(k, x);
    require(x >= 0, what + " " + k, v, "must be >= 0");
  }
}

SyntheticConfig SyntheticConfig::parse(const std::string& spec) {
  SyntheticConfig c;
  parse_options(spec, "synthetic option", [&c](const std::string& k, double x) {
    if (k == "noise") c.noise_deg = x;
    else if (k == "mass_noise") c.mass_noise_kg = x;
    else if (k == "time_noise") c.time_noise_s = x;
    else if (k == "unmeasurable_below") c.unmeasurable_below = x;
    else if (k == "degenerate") c.degenerate = x != 0;
    else if (k == "delay_ms") c.delay_ms = x;
    else throw InputError("synthetic option = " + k + ": unknown (noise, mass_noise, time_noise, "
                          "unmeasurable_below, degenerate, delay_ms)");
  });
  return c;
}

std::string SyntheticConfig::canonical() const {
  std::ostringstream os;
  os.precision(17);
  os << "synthetic-v1 noise=" << noise_deg << " mass_noise=" << mass_noise_kg << " time_noise=" << time_noise_s
     << " unmeasurable_below=" << unmeasurable_below << " degenerate=" << degenerate;
  return os.str();  // delay_ms does not change the results, so it is not part of the hash
}

std::string SyntheticRigEvaluator::experiment_hash() const { return content_hash(cfg_.canonical()); }

static double g(double x, double k) { return 1.0 - std::exp(-x / k); }

std::map<std::string, double> SyntheticRigEvaluator::base_material() const {
  return {{"youngs_modulus", 1e7}, {"poisson_ratio", 0.3}, {"density", 4800.0}, {"restitution", 0.3},
          {"mu_s", 0.5},           {"mu_r", 0.5},          {"wall_friction", 0.3}};
}

std::map<std::string, double> SyntheticRigEvaluator::mean(const std::map<std::string, double>& p) const {
  const auto base = base_material();
  auto get = [&](const char* n) {
    auto it = p.find(n);
    return it == p.end() ? base.at(n) : it->second;
  };
  double ms = get("mu_s"), mr = get("mu_r"), e = get("restitution"), wf = get("wall_friction");
  if (cfg_.degenerate) ms = mr = 0.5 * (ms + mr);  // only the sum matters
  std::map<std::string, double> v;
  v["alpha1"] = 18 + 34 * g(ms, 0.45) + 5 * g(mr, 0.5) + 4 * (wf - 0.3);
  v["alpha2"] = v["alpha1"] - 1.2;
  v["beta1"] = 12 + 10 * g(ms, 0.35) + 16 * g(mr, 0.4) - 3 * (e - 0.3);
  v["beta2"] = v["beta1"] + 0.6;
  v["middle_mass_kg"] = 6250 * (0.05 + 0.30 * g(ms, 0.5) + 0.08 * g(mr, 0.5));
  v["discharge_time_s"] = 4 + 6 * g(ms, 0.6) + 3 * g(mr, 0.6);
  v["settled_left_deg"] = 25 + 6 * g(ms, 0.4) + 10 * g(mr, 0.4);
  v["settled_right_deg"] = v["settled_left_deg"] + 0.3;
  return v;
}

namespace {
// The noise's seed: the request's seed and point (a different run is a different packing), salted.
std::uint64_t noise_seed(const EvalRequest& req, std::uint64_t salt) {
  std::uint64_t h = 1469598103934665603ull ^ req.seed ^ salt;
  for (auto& [k, x] : req.params) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    for (char c : k) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}
// Why a stand-in refuses the request ("" when it does not: every parameter known and >= 0),
// after the configured delay (a stand-in for a run's wall time).
std::string refused_parameters(const EvalRequest& req, const std::vector<std::string>& allowed, double delay_ms) {
  for (auto& [k, x] : req.params) {
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) return "unknown parameter " + k;
    if (!(x >= 0)) return "parameter " + k + " negative";
  }
  if (delay_ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(delay_ms));
  return "";
}
}  // namespace

EvalResult SyntheticRigEvaluator::evaluate(const EvalRequest& req) {
  calls_++;
  auto t0 = std::chrono::steady_clock::now();
  EvalResult r;
  r.message = refused_parameters(req, parameter_names(), cfg_.delay_ms);
  if (!r.message.empty()) return r;
  // Noise depends on the seed and the point (a different run is a different packing).
  std::mt19937_64 rng(noise_seed(req, 0));
  std::normal_distribution<double> n01(0.0, 1.0);
  auto m = mean(req.params);
  for (auto& [k, x] : m) {
    double s = cfg_.noise_deg;
    if (k == "middle_mass_kg") s = cfg_.mass_noise_kg;
    if (k == "discharge_time_s") s = cfg_.time_noise_s;
    r.values[k] = x + s * n01(rng);
  }
  double ms = req.params.count("mu_s") ? req.params.at("mu_s") : 0.5;
  if (cfg_.unmeasurable_below > 0 && ms < cfg_.unmeasurable_below) {
    for (const char* k : {"alpha1", "alpha2"}) {
      r.values.erase(k);
      r.not_measurable[k] = "middle chamber emptied: no material left to fit a shear angle";
    }
  }
  r.status = EvalResult::Status::ok;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// ---------------------------------------------------------------- the tilting box's stand-in
SyntheticTiltConfig SyntheticTiltConfig::parse(const std::string& spec) {
  SyntheticTiltConfig c;
  parse_options(spec, "synthetic-tilt option", [&c](const std::string& k, double x) {
    if (k == "noise") c.noise_deg = x;
    else if (k == "delay_ms") c.delay_ms = x;
    else throw InputError("synthetic-tilt option = " + k + ": unknown (noise, delay_ms)");
  });
  return c;
}

std::string SyntheticTiltConfig::canonical() const {
  std::ostringstream os;
  os.precision(17);
  os << "synthetic-tilt-v1 noise=" << noise_deg;
  return os.str();
}

std::string SyntheticTiltEvaluator::experiment_hash() const { return content_hash(cfg_.canonical()); }

std::map<std::string, double> SyntheticTiltEvaluator::base_material() const {
  return SyntheticRigEvaluator().base_material();
}

std::map<std::string, double> SyntheticTiltEvaluator::mean(const std::map<std::string, double>& p) const {
  const auto base = base_material();
  auto get = [&](const char* n) {
    auto it = p.find(n);
    return it == p.end() ? base.at(n) : it->second;
  };
  const double ms = get("mu_s"), mr = get("mu_r"), wf = get("wall_friction");
  return {{"slide_deg", 22 + 30 * g(ms, 0.4) + 3 * g(mr, 0.5) + 2 * (wf - 0.3)}};
}

EvalResult SyntheticTiltEvaluator::evaluate(const EvalRequest& req) {
  calls_++;
  auto t0 = std::chrono::steady_clock::now();
  EvalResult r;
  r.message = refused_parameters(req, parameter_names(), cfg_.delay_ms);
  if (!r.message.empty()) return r;
  std::mt19937_64 rng(noise_seed(req, 0x7469'6c74'2d62'6f78ull));  // "tilt-box": its own stream
  std::normal_distribution<double> n01(0.0, 1.0);
  for (auto& [k, x] : mean(req.params)) r.values[k] = x + cfg_.noise_deg * n01(rng);
  r.status = EvalResult::Status::ok;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace cs::calib
