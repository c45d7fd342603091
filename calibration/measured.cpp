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
    } else if (key == "angles" || key == "extra" || key == "truth" || key == "targets") {
      if (!v.is_table()) throw InputError(key + ": expected a table [" + key + "]");
    } else {
      throw InputError("measured file key = " + key +
                       ": unknown (expected experiment, [angles], [extra], [targets], [truth])");
    }
  }
  if (const toml::table* t = root["targets"].as_table()) {
    if (root["angles"] || root["extra"])
      throw InputError("measured file = " + where +
                       ": [targets] beside [angles]/[extra]: a measured file gives a rig's angles in [angles] and "
                       "[extra], another experiment's results in [targets], not both");
    m.targets_section = true;
    // An analytic experiment's kind is known here: a name it does not report is refused first.
    // (a rig's are refused as a whole below: its targets go in [angles]/[extra])
    const std::vector<std::string>* known =
        is_synthetic_tilt_experiment(m.experiment) ? &quantities_of_kind(experiment_kind(m.experiment)) : nullptr;
    for (auto& [k, v] : *t) {
      std::string key(k.str());
      if (known && std::find(known->begin(), known->end(), key) == known->end()) {
        std::string s;
        for (auto& n : *known) s += (s.empty() ? "" : ", ") + n;
        throw InputError("measured file = " + where + ": experiment = " + m.experiment + ": targets." + key +
                         ": unknown for this kind (expected " + s + ")");
      }
      const bool deg = key.size() > 4 && key.compare(key.size() - 4, 4, "_deg") == 0;
      m.targets[key] = read_target(v, "targets." + key, deg ? "deg" : "value", deg ? "uncertainty_deg" : "uncertainty");
    }
    if (m.targets.empty()) throw InputError("targets = (empty): [targets] must give at least one target");
  }
  if (const toml::table* a = root["angles"].as_table()) {
    for (auto& [k, v] : *a) {
      std::string key(k.str());
      if (!is_angle(key)) throw InputError("angles." + key + ": unknown angle (expected alpha1, alpha2, beta1, beta2)");
      m.targets[key] = read_target(v, "angles." + key, "deg", "uncertainty_deg");
    }
  }
  for (const char* a : {"alpha1", "alpha2", "beta1", "beta2"})
    if (!m.targets_section && !m.targets.count(a))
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
  if (is_analytic_experiment(m.experiment) || source.empty() || std::filesystem::path(m.experiment).is_absolute())
    m.experiment_path = m.experiment;
  else
    m.experiment_path = source.parent_path() / m.experiment;
  if (is_analytic_experiment(m.experiment)) check_kind(m, experiment_kind(m.experiment));
  return m;
}

MeasuredAngles read_measured(const std::filesystem::path& path) {
  return parse_measured(read_file(path, "measured file"), path);
}

void check_kind(MeasuredAngles& m, const std::string& kind) {
  const std::string where = "measured file = " + (m.source.empty() ? std::string("(text)") : m.source.string()) +
                            ": experiment = " + m.experiment + " (kind = \"" + kind + "\")";
  const auto& q = quantities_of_kind(kind);
  if (kind == "rig") {
    if (m.targets_section)
      throw InputError(where + ": [targets]: a rig's targets are given in [angles] (all four) and [extra]");
  } else {
    if (!m.targets_section)
      throw InputError(where + ": [angles]/[extra] are a rig's; this experiment's targets go in [targets] (" +
                       [&] {
                         std::string s;
                         for (auto& n : q) s += (s.empty() ? "" : ", ") + n;
                         return s;
                       }() + ")");
    for (auto& [name, t] : m.targets)
      if (std::find(q.begin(), q.end(), name) == q.end()) {
        std::string s;
        for (auto& n : q) s += (s.empty() ? "" : ", ") + n;
        throw InputError(where + ": targets." + name + ": unknown for this kind (expected " + s + ")");
      }
  }
  m.kind = kind;
}

MeasuredAngles read_measured_for_calibration(const std::filesystem::path& path, const std::string& experiment) {
  MeasuredAngles m = read_measured(path);
  std::string e = experiment.empty() ? m.experiment_path.string() : experiment;
  std::string kind;
  try {
    kind = experiment_kind(e);
  } catch (const InputError& err) {
    throw InputError("measured file = " + path.string() + ": " + err.what());
  }
  if (!experiment.empty()) {  // (parse_measured checked the file's own experiment)
    m.kind.clear();
    m.experiment_path = experiment;
  }
  check_kind(m, kind);
  return m;
}

std::string format_measured(const MeasuredAngles& m) {
  std::ostringstream os;
  os.precision(10);
  os << "# measured angles (cargoslip calibration input)\n";
  os << "experiment = \"" << m.experiment << "\"\n\n";
  if (m.targets_section) {
    os << "[targets]\n";
    for (auto& [k, t] : m.targets) {
      const bool deg = k.size() > 4 && k.compare(k.size() - 4, 4, "_deg") == 0;
      os << k << " = { " << (deg ? "deg" : "value") << " = " << t.value << ", "
         << (deg ? "uncertainty_deg" : "uncertainty") << " = " << t.uncertainty << " }\n";
    }
  }
  if (!m.targets_section) os << "[angles]\n";
  for (const auto& a : known_quantities()) {
    if (m.targets_section) break;
    if (!is_angle(a)) continue;
    auto it = m.targets.find(a);
    if (it != m.targets.end())
      os << a << " = { deg = " << it->second.value << ", uncertainty_deg = " << it->second.uncertainty << " }\n";
  }
  bool extra = false;
  for (auto& [k, t] : m.targets) {
    if (is_angle(k) || m.targets_section) continue;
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
  if (is_analytic_experiment(experiment) || fs::path(experiment).is_absolute()) return experiment;
  const fs::path folder = fs::absolute(measured_file).lexically_normal().parent_path();
  return fs::absolute(experiment).lexically_normal().lexically_relative(folder).generic_string();
}

}  // namespace cs::calib
