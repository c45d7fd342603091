// cargoslip engines: the engine names and the runs behind them (see engines.h).
#include "engines/engines.h"

#include <optional>

#include "common/error.h"
#include "liggghts/hold_liggghts.h"
#include "liggghts/rig_liggghts.h"
#include "liggghts/tilt_liggghts.h"

namespace cs::engines {

namespace {

struct NamedEngine {
  const char* name;
  EngineKind kind;
};
constexpr NamedEngine kEngines[] = {{"cargoslip", EngineKind::cargoslip}, {"liggghts", EngineKind::liggghts}};

// LIGGGHTS runs cannot be checkpointed or resumed (its runs are one mpirun each).
void require_no_checkpoints(const Engine& e, const std::optional<double>& checkpoint_every, bool resume) {
  require(!checkpoint_every && !resume, "--engine", e.name,
          "checkpoints (--checkpoint-every, --resume) are for our engine only");
}

}  // namespace

const std::vector<std::string>& engine_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& e : kEngines) v.push_back(e.name);
    return v;
  }();
  return names;
}

Engine engine(const std::string& name, const EngineOptions& options) {
  for (const auto& e : kEngines)
    if (name == e.name) return Engine{name, e.kind, options};
  std::string known;
  for (const auto& n : engine_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("--engine = " + name + ": unknown engine (known: " + known + ")");
}

std::string Engine::run_folder_suffix() const { return kind == EngineKind::cargoslip ? "" : "-" + name; }

experiment::RigOutcome Engine::run_rig(const experiment::Experiment& e, const experiment::RigOverrides& o,
                                       const experiment::RunOptions& opt) const {
  if (kind == EngineKind::liggghts) {
    require_no_checkpoints(*this, opt.checkpoint_every, opt.resume);
    return liggghts::run_rig_liggghts(e, o, opt, {options.np, true});
  }
  return experiment::run_rig(e, o, opt);
}

experiment::HoldOutcome Engine::run_hold(const experiment::HoldExperiment& e, const experiment::RigOverrides& o,
                                         const experiment::HoldOptions& opt) const {
  if (kind == EngineKind::liggghts) {
    require_no_checkpoints(*this, opt.checkpoint_every, opt.resume);
    liggghts::HoldDeckOptions deck;
    deck.samples_all_phases = options.hold_samples_all_phases;
    return liggghts::run_hold_liggghts(e, o, opt, {options.np, true}, deck);
  }
  return experiment::run_hold(e, o, opt);
}

experiment::TiltOutcome Engine::run_tilt(const experiment::TiltExperiment& e, const experiment::RigOverrides& o,
                                         const experiment::TiltOptions& opt) const {
  if (kind == EngineKind::liggghts) {
    require_no_checkpoints(*this, opt.checkpoint_every, opt.resume);
    liggghts::TiltDeckOptions deck;
    deck.samples_all_phases = options.tilt_samples_all_phases;
    return liggghts::run_tilt_liggghts(e, o, opt, {options.np, true}, deck);
  }
  return experiment::run_tilt(e, o, opt);
}

}  // namespace cs::engines
