// cargoslip calibration: reading and writing the measured-angles TOML file (see measured.h).
#include "calibration/measured.h"

#include <algorithm>
#include <sstream>
#include <toml++/toml.h>

#include "calibration/evaluator.h"
#include "common/error.h"
#include "common/files.h"

namespace cs::calib {
namespace {

double number(const toml::node& n, const std::string& field) {
  if (auto v = n.value<double>()) return *v;
  throw InputError(field + ": expected a number");
}

Target read_target(const toml::node& node, const std::string& field, const char* vkey, const char* ukey) {
  const toml::table* t = node.as_table();
  if (!t) throw InputError(field + ": expected a table { " + vkey + " = .., " + ukey + " = .. }");
  Target out;
  bool have_v = false, have_u = false;
  for (auto& [k, v] : *t) {
    std::string key(k.str());
    if (key == vkey) {
      out.value = number(v, field + "." + key);
      have_v = true;
    } else if (key == ukey) {
      out.uncertainty = number(v, field + "." + key);
      have_u = true;
    } else {
      throw InputError(field + "." + key + ": unknown key (expected " + vkey + ", " + ukey + ")");
    }
  }
  if (!have_v) throw InputError(field + "." + vkey + ": missing");
  if (!have_u) throw InputError(field + "." + ukey + ": missing");
  require(out.uncertainty >= 0, field + "." + ukey, out.uncertainty, "uncertainty must not be negative");
  return out;
}

}  // namespace

MeasuredAngles parse_measured(const std::string& text, const std::filesystem::path& source) {
  toml::table root;
  const std::string where = source.empty() ? std::string("measured") : source.string();
  try {
    root = toml::parse(text, source.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "measured file = " << where << ": TOML error: " << e.description() << " (line "
       << e.source().begin.line << ")";
    throw InputError(os.str());
  }
  MeasuredAngles m;
  m.source = source;
  for (auto& [k, v] : root) {
    std::string key(k.str());
    if (key == "experiment") {
      auto s = v.value<std::string>();
      if (!s) throw InputError("experiment: expected a string (path of the experiment file, or \"synthetic\")");
      m.experiment = *s;
    } else if (key == "angles" || key == "extra" || key == "truth") {
      if (!v.is_table()) throw InputError(key + ": expected a table [" + key + "]");
    } else {
      throw InputError("measured file key = " + key + ": unknown (expected experiment, [angles], [extra], [truth])");
    }
  }
  if (const toml::table* a = root["angles"].as_table()) {
    for (auto& [k, v] : *a) {
      std::string key(k.str());
      if (!is_angle(key)) throw InputError("angles." + key + ": unknown angle (expected alpha1, alpha2, beta1, beta2)");
      m.targets[key] = read_target(v, "angles." + key, "deg", "uncertainty_deg");
    }
  }
  for (const char* a : {"alpha1", "alpha2", "beta1", "beta2"})
    if (!m.targets.count(a))
      throw InputError(std::string("angles.") + a + ": missing (all four angles alpha1, alpha2, beta1, beta2 are required)");
  if (const toml::table* x = root["extra"].as_table()) {
    for (auto& [k, v] : *x) {
      std::string key(k.str());
      const auto& q = known_quantities();
      if (std::find(q.begin() + 4, q.end(), key) == q.end())
        throw InputError("extra." + key +
                         ": unknown (expected middle_mass_kg, discharge_time_s, settled_left_deg, settled_right_deg)");
      m.targets[key] = read_target(v, "extra." + key, "value", "uncertainty");
    }
  }
  if (const toml::table* t = root["truth"].as_table()) {
    Truth tr;
    for (auto& [k, v] : *t) {
      std::string key(k.str());
      if (key == "seed") {
        auto s = v.value<std::int64_t>();
        if (!s || *s < 0) throw InputError("truth.seed: expected a non-negative integer");
        tr.seed = static_cast<std::uint64_t>(*s);
      } else if (key == "mu_s" || key == "mu_r" || key == "restitution" || key == "wall_friction") {
        tr.params[key] = number(v, "truth." + key);
      } else {
        throw InputError("truth." + key + ": unknown parameter (expected mu_s, mu_r, restitution, wall_friction, seed)");
      }
    }
    m.truth = tr;
  }
  require(!m.experiment.empty(), "experiment", "(missing)", "the measured file must name its experiment");
  if (is_synthetic_experiment(m.experiment) || source.empty() || std::filesystem::path(m.experiment).is_absolute())
    m.experiment_path = m.experiment;
  else
    m.experiment_path = source.parent_path() / m.experiment;
  return m;
}

MeasuredAngles read_measured(const std::filesystem::path& path) {
  return parse_measured(read_file(path, "measured file"), path);
}

std::string format_measured(const MeasuredAngles& m) {
  std::ostringstream os;
  os.precision(10);
  os << "# measured angles (cargoslip calibration input)\n";
  os << "experiment = \"" << m.experiment << "\"\n\n[angles]\n";
  for (const auto& a : known_quantities()) {
    if (!is_angle(a)) continue;
    auto it = m.targets.find(a);
    if (it != m.targets.end())
      os << a << " = { deg = " << it->second.value << ", uncertainty_deg = " << it->second.uncertainty << " }\n";
  }
  bool extra = false;
  for (auto& [k, t] : m.targets) {
    if (is_angle(k)) continue;
    if (!extra) os << "\n[extra]\n";
    extra = true;
    os << k << " = { value = " << t.value << ", uncertainty = " << t.uncertainty << " }\n";
  }
  if (m.truth) {
    os << "\n[truth]\n";
    for (auto& [k, v] : m.truth->params) os << k << " = " << v << "\n";
    if (m.truth->seed) os << "seed = " << *m.truth->seed << "\n";
  }
  return os.str();
}

std::string experiment_relative_to(const std::string& experiment, const std::filesystem::path& measured_file) {
  namespace fs = std::filesystem;
  if (is_synthetic_experiment(experiment) || fs::path(experiment).is_absolute()) return experiment;
  const fs::path folder = fs::absolute(measured_file).lexically_normal().parent_path();
  return fs::absolute(experiment).lexically_normal().lexically_relative(folder).generic_string();
}

}  // namespace cs::calib
