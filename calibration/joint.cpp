// cargoslip calibration: joining measured files (see joint.h).
#include "calibration/joint.h"

#include <algorithm>
#include <map>

#include "calibration/evaluator.h"
#include "common/error.h"

namespace cs::calib {
namespace fs = std::filesystem;

std::string experiment_identity(const std::string& experiment) {
  if (is_analytic_experiment(experiment) || experiment.empty()) return experiment;
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(experiment), ec);
  if (ec) p = fs::absolute(experiment).lexically_normal();
  return p.generic_string();
}

std::size_t JointMeasured::experiment_of(const std::string& name) const {
  for (auto& t : targets)
    if (t.name == name) return t.experiment;
  return static_cast<std::size_t>(-1);
}

namespace {

std::string file_name(const fs::path& p) { return p.empty() ? std::string("(text)") : p.string(); }

// A short name for an experiment: the file's stem, the analytic model's name without its options.
std::string base_label(const std::string& experiment) {
  if (is_analytic_experiment(experiment)) return experiment.substr(0, experiment.find(':'));
  return fs::path(experiment).stem().string();
}

}  // namespace

JointMeasured join_measured(std::vector<MeasuredAngles> files) {
  require(!files.empty(), "MEASURED", "(none)", "at least one measured file is needed");
  JointMeasured j;
  std::map<std::string, std::size_t> by_identity;
  std::vector<std::size_t> exp_of_file;
  for (auto& m : files) {
    const std::string e = m.experiment_path.string();
    const std::string id = experiment_identity(e);
    auto it = by_identity.find(id);
    if (it == by_identity.end()) {
      it = by_identity.emplace(id, j.experiments.size()).first;
      j.experiments.push_back({e, m.kind, "", {}});
    }
    JointExperiment& x = j.experiments[it->second];
    if (x.kind.empty()) x.kind = m.kind;
    if (!m.kind.empty() && m.kind != x.kind)
      throw InputError("measured file = " + file_name(m.source) + ": experiment = " + e + ": its kind (\"" + m.kind +
                       "\") differs from that of the same experiment in " + file_name(x.files.front()));
    x.files.push_back(m.source);
    exp_of_file.push_back(it->second);
  }
  // Labels: with several experiments, each target is named "label/quantity".
  if (j.experiments.size() > 1) {
    std::map<std::string, int> used;
    for (auto& x : j.experiments) {
      std::string l = base_label(x.experiment);
      if (l.empty()) l = "experiment";
      std::string cand = l;
      for (int n = 2; used.count(cand); ++n) cand = l + "-" + std::to_string(n);
      used[cand] = 1;
      x.label = cand;
    }
  }
  // The targets, keyed by (experiment, quantity): one file each.
  std::map<std::pair<std::size_t, std::string>, std::size_t> seen;  // -> file index
  std::vector<JointTarget> all;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const std::size_t e = exp_of_file[f];
    for (auto& [q, t] : files[f].targets) {
      auto key = std::make_pair(e, q);
      if (auto s = seen.find(key); s != seen.end())
        throw InputError("measured files = " + file_name(files[s->second].source) + " and " +
                         file_name(files[f].source) + ": both give target " + q + " of experiment = " +
                         j.experiments[e].experiment + " (a target is measured once: give it in one file)");
      seen[key] = f;
      JointTarget jt;
      jt.experiment = e;
      jt.quantity = q;
      jt.name = j.experiments[e].label.empty() ? q : j.experiments[e].label + "/" + q;
      jt.target = t;
      jt.file = files[f].source;
      all.push_back(jt);
    }
  }
  // Experiment by experiment, each in its kind's canonical order (then any other name, sorted).
  for (std::size_t e = 0; e < j.experiments.size(); ++e) {
    std::vector<std::string> order;
    const std::string& kind = j.experiments[e].kind;
    if (kind == "rig" || kind == "tilt_box" || kind.empty()) order = quantities_of_kind(kind.empty() ? "rig" : kind);
    for (auto& q : order)
      for (auto& t : all)
        if (t.experiment == e && t.quantity == q) j.targets.push_back(t);
    std::vector<JointTarget> rest;
    for (auto& t : all)
      if (t.experiment == e && std::find(order.begin(), order.end(), t.quantity) == order.end()) rest.push_back(t);
    std::sort(rest.begin(), rest.end(), [](auto& a, auto& b) { return a.quantity < b.quantity; });
    j.targets.insert(j.targets.end(), rest.begin(), rest.end());
  }
  // The merged view.
  if (files.size() == 1) {
    j.merged = files.front();
  } else {
    MeasuredAngles& m = j.merged;
    m.experiment = files.front().experiment;
    m.experiment_path = files.front().experiment_path;
    m.source = files.front().source;
    m.kind = j.experiments.size() == 1 ? j.experiments.front().kind : std::string();
    m.targets_section = j.experiments.size() == 1 && files.front().targets_section;
    for (auto& t : j.targets) m.targets[t.name] = t.target;
    std::optional<Truth> truth;
    std::size_t truth_file = 0;
    bool same_seed = true;
    for (std::size_t f = 0; f < files.size(); ++f) {
      if (!files[f].truth) continue;
      if (!truth) {
        truth = files[f].truth;
        truth_file = f;
        continue;
      }
      for (auto& [k, v] : files[f].truth->params) {
        auto it = truth->params.find(k);
        if (it == truth->params.end()) truth->params[k] = v;
        else
          require(it->second == v,
                  "measured files = " + file_name(files[truth_file].source) + " and " + file_name(files[f].source) +
                      ": truth." + k,
                  v, "the files' known answers differ (" + std::to_string(it->second) + " in the first)");
      }
      if (files[f].truth->seed != truth->seed) same_seed = false;
    }
    if (truth && !same_seed) truth->seed.reset();
    m.truth = truth;
  }
  j.files = std::move(files);
  return j;
}

Objective make_objective(const JointMeasured& j, const std::vector<std::string>& targets, Scatter scatter) {
  if (!j.joint()) {
    Objective o = make_objective(j.merged, targets, std::move(scatter));
    o.experiment.assign(o.quantities.size(), 0);
    return o;
  }
  Objective o;
  o.scatter = std::move(scatter);
  std::vector<const JointTarget*> chosen;
  if (targets.empty()) {
    for (auto& t : j.targets) chosen.push_back(&t);
  } else {
    for (auto& n : targets) {
      std::vector<const JointTarget*> match;
      for (auto& t : j.targets)
        if (t.name == n || t.quantity == n) match.push_back(&t);
      if (match.empty()) {
        std::string known;
        for (auto& t : j.targets) known += (known.empty() ? "" : ", ") + t.name;
        throw InputError("targets = " + n + ": not given in any measured file (given: " + known + ")");
      }
      for (auto* t : match) {
        require(std::find(chosen.begin(), chosen.end(), t) == chosen.end(), "targets", n, "named twice");
        chosen.push_back(t);
      }
    }
  }
  for (auto* t : chosen) {
    o.quantities.push_back(t->name);
    o.targets.push_back(t->target);
    o.experiment.push_back(t->experiment);
  }
  require(!o.quantities.empty(), "targets", "(none)", "at least one target is needed");
  return o;
}

}  // namespace cs::calib
