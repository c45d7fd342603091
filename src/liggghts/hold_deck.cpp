// cargoslip liggghts: the hold's LIGGGHTS 3.8 deck writer (see hold_deck.h). Syntax checked against
// LIGGGHTS-PUBLIC 3.8 (fix_move_mesh.cpp, mesh_mover.cpp: `rotate` turns the mesh by omega x the
// time since the run's setup from its position then, so chunked runs add up, and unfix keeps the
// mesh where it is and zeroes its velocity; `rotate/variable` integrates omega(step) x dt) and
// against /usr/bin/liggghts by small decks (results/liggghts/hold/README.md).
#include "liggghts/hold_deck.h"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "common/version.h"
#include "experiment/hold_run.h"
#include "experiment/sequence.h"
#include "geometry/hold_walls.h"
#include "io/stl.h"

namespace cs::liggghts {
namespace fs = std::filesystem;
using experiment::Experiment;
using experiment::HoldExperiment;
using experiment::PhaseSpec;

namespace {

std::string num(double v) { return deck_number(v); }

// The dump of the time-series samples (every check interval).
std::string sample_dump(const HoldDeck& d) {
  return "dump samp all custom " + std::to_string(d.sample_steps) + " " + d.sample_pattern + " " + kDumpColumns +
         "\n";
}

// The deck's `run`s: plain, or, with stop_after_steps set (an acceptance check), capped there and
// followed by a jump to the deck's end once the cap is reached.
struct DeckRuns {
  std::ostream& os;
  std::int64_t stop_after_steps;
  bool stopping() const { return stop_after_steps >= 0; }
  // A run of `expr` steps (a formula), capped at stop_after_steps when that is set.
  void of_formula(const std::string& expr) const {
    if (!stopping()) {
      os << run_line("$(" + expr + ")");
      return;
    }
    const std::string S = std::to_string(stop_after_steps);
    os << run_line("$(" + deck_min(expr, S + "-v_stepnow") + ")")
       << "if \"${stepnow} >= " << S << "\" then \"jump SELF cs_stop\"\n";
  }
  void of(std::int64_t n) const {
    if (!stopping())
      os << run_line(std::to_string(n));
    else
      of_formula(std::to_string(n));
  }
  RunEmitter emitter() const {
    return [this](std::int64_t n) { of(n); };
  }
};

// The deck's folder and the step counts of its batches, checks, snapshots, samples, spout updates
// and "time" chunks.
void set_up_deck(HoldDeck& d, const HoldExperiment& h, const fs::path& dir, const HoldDeckOptions& opt) {
  const Experiment& e = h.base;
  const double dt = e.numerics.dt;
  d.dir = dir;
  d.input = dir / "in.cargoslip";
  fs::create_directories(dir);
  if (opt.snapshots) fs::create_directories(dir / "snapshots");
  if (opt.samples) fs::create_directories(dir / "samples");
  d.batch_steps = experiment::steps_in(h.loading.batch_period, dt);
  d.check_steps = experiment::steps_in(e.at_rest.check_interval, dt);
  d.snapshot_steps = experiment::steps_in(e.snapshot_interval, dt);
  d.sample_steps = d.check_steps;
  d.spout_batches = std::max<std::int64_t>(1, std::llround(opt.chunk_interval / h.loading.batch_period));
  d.chunk_steps = std::max(d.check_steps, experiment::steps_in(opt.chunk_interval, dt));
  d.insert_seed = liggghts_seed(e.seed);
}

// The roll phase: its index in the sequence and its length in steps.
struct RollPhase {
  int index = -1;
  std::int64_t steps = 0;
};

// The roll: a "time" phase holding both legs (the mesh is moved by fixes defined in it). Sets the
// legs' steps and rates in d.
RollPhase plan_roll(HoldDeck& d, const HoldExperiment& h) {
  const Experiment& e = h.base;
  const double dt = e.numerics.dt;
  RollPhase roll;
  roll.index = e.phase_index(h.roll.phase);
  require(roll.index >= 0, "roll.phase", h.roll.phase, "no such phase");
  const PhaseSpec& roll_ph = e.phases[roll.index];
  require(roll_ph.until == "time", "phases." + roll_ph.name + ".until", roll_ph.until,
          "the LIGGGHTS deck moves the hold in a phase of fixed length: the roll phase must be until = \"time\"");
  roll.steps = experiment::steps_in(roll_ph.max_time, dt);
  d.out_steps = experiment::steps_in(h.roll.out_time, dt);
  d.back_steps = experiment::steps_in(h.roll.back_time, dt);
  require(d.out_steps + d.back_steps <= roll.steps + 1, "phases." + roll_ph.name + ".max_time", roll_ph.max_time,
          "the LIGGGHTS deck needs the roll out and back inside the roll phase (max_time >= roll.out_time + "
          "roll.back_time = " + num(h.roll.out_time + h.roll.back_time) + " s)");
  d.back_steps = std::min(d.back_steps, roll.steps - d.out_steps);
  // Each leg turns exactly the amplitude over its whole steps.
  d.rate_out = h.roll.amplitude / (double(d.out_steps) * dt);
  d.rate_back = h.roll.amplitude / (double(d.back_steps) * dt);
  return roll;
}

// The hold's walls: one mesh. A periodic slice's walls span the periodic length exactly (their
// images across y tile the plane; checked: no doubled contact at the seam).
void write_hold_mesh(HoldDeck& d, const HoldExperiment& h, const fs::path& dir) {
  const Experiment& e = h.base;
  const dem::WallGroup walls = geometry::build_hold_walls(h.geometry, 1, e.domain.lo.y(), e.domain.hi.y());
  require(walls.planes.empty(), "geometry", "(hold walls)", "the deck writes the hold's walls as one mesh");
  io::write_stl(dir / "hold.stl", walls.triangles, "hold");
  d.meshes.push_back("hold.stl");
}

// The header comments, the box (periodic in y for a slice), the neighbour settings and the material.
void write_preamble(std::ostream& os, const HoldExperiment& h, const HoldDeck& d) {
  write_deck_head(os, h.base, "hold", h.describe_case()["what"].get<std::string>(),
                  "LIGGGHTS insertion seeds: successive primes from " + std::to_string(d.insert_seed) +
                      ", one per spout update",
                  h.periodic());
}

// The hold's mesh as the one wall, and the integrator.
void write_walls(std::ostream& os, const HoldExperiment& h, const HoldDeck& d) {
  os << "# the hold's walls (tank top, hoppers, side shell, topside tanks" << (h.periodic() ? "" : ", bulkheads")
     << ") as one mesh, rotated by fix move/mesh in the roll phase\n"
     << "fix " << d.mesh_fix << " all mesh/surface file hold.stl type 2\n"
     << "fix meshwalls all wall/gran " << kContactModel << " mesh n_meshes 1 meshes " << d.mesh_fix << "\n"
     << "\nfix integr all nve/sphere\n\n";
}

// Speeds for the at-rest rule; the pile top under the source for the spout; thermo and the dumps.
void write_probes(std::ostream& os, const HoldExperiment& h, const HoldDeck& d, const HoldDeckOptions& opt) {
  const Experiment& e = h.base;
  const auto& L = h.loading;
  const double r = e.particle.radius();
  os << "variable vmag atom sqrt(vx*vx+vy*vy+vz*vz)\n"
     << "compute vmax all reduce max v_vmag\ncompute vmean all reduce ave v_vmag\n"
     << "variable stepnow equal step\nvariable nbelow equal 0\n";
  os << "# pile top under the source (as our engine): the highest slow particle (speed <= 1 m/s) below the\n"
     << "# loading region whose centre is in the source's footprint; the spout's bottom v_sb follows it\n";
  os << "variable sb equal " << num(L.clearance) << "\n";
  if (L.source == "stream")
    os << "region pilecol cylinder z 0 0 " << num(L.stream_radius) << " " << num(e.domain.lo.z()) << " "
       << num(e.domain.hi.z()) << " units box\n";
  else
    os << "region pilecol block " << num(-L.line_half_width) << " " << num(L.line_half_width) << " INF INF "
       << num(e.domain.lo.z()) << " " << num(e.domain.hi.z()) << " units box\n";
  os << "variable ztop atom (v_vmag<=1)*(z<v_sb)*(z+" << num(r) << ")\n"
     << "compute ptop all reduce/region pilecol max v_ztop\n";
  // c_ptop is in the thermo output, so it is current at the end of every run.
  os << "thermo_style custom step atoms ke c_vmean c_vmax c_ptop\nthermo_modify lost ignore norm no\n"
     << "thermo " << d.check_steps << "\n";
  if (opt.snapshots)
    os << "dump snap all custom " << d.snapshot_steps << " " << d.snapshot_pattern << " " << kDumpColumns << "\n";
  if (opt.samples && opt.samples_all_phases) os << sample_dump(d);
  os << "\n";
}

// The roll out's fix move/mesh. Positive roll = anticlockwise looking forward (+y) = right-handed
// about -y (starboard up).
void write_roll_out(std::ostream& os, const HoldExperiment& h, const HoldDeck& d, const std::string& origin) {
  const double dt = h.base.numerics.dt, A = h.roll.amplitude;
  if (h.roll.profile == "constant") {
    os << "# roll out: " << num(h.roll.amplitude * 180 / dem::kPi) << " deg in " << d.out_steps << " steps at "
       << num(d.rate_out) << " rad/s (period 2 pi / rate)\n"
       << "fix roll_out all move/mesh mesh " << d.mesh_fix << " rotate " << origin << " axis 0 -1 0 period "
       << num(2 * dem::kPi / d.rate_out) << "\n";
  } else {
    // theta(n) = A (1 - cos(pi (n - s0) / N)) / 2 after n steps: omega at step n is
    // (theta(n) - theta(n-1)) / dt, so the sum of omega dt is theta exactly (telescoping).
    os << "# roll out (sinusoid): theta = A (1 - cos(pi tau / T)) / 2, omega per step = its increment / dt\n"
       << "variable roll_s0 equal ${stepnow}\n"
       << "variable roll_wo equal " << num(0.5 * A) << "*(cos(PI*(step-1-v_roll_s0)/" << d.out_steps
       << ")-cos(PI*(step-v_roll_s0)/" << d.out_steps << "))/" << num(dt) << "\n"
       << "fix roll_out all move/mesh mesh " << d.mesh_fix << " rotate/variable " << origin
       << " axis 0 -1 0 omega v_roll_wo\n";
  }
}

// The roll back's fix move/mesh: to upright.
void write_roll_back(std::ostream& os, const HoldExperiment& h, const HoldDeck& d, const std::string& origin) {
  const double dt = h.base.numerics.dt, A = h.roll.amplitude;
  if (h.roll.profile == "constant") {
    os << "# roll back: to upright in " << d.back_steps << " steps at " << num(d.rate_back) << " rad/s\n"
       << "fix roll_back all move/mesh mesh " << d.mesh_fix << " rotate " << origin << " axis 0 1 0 period "
       << num(2 * dem::kPi / d.rate_back) << "\n";
  } else {
    os << "variable roll_s1 equal ${stepnow}\n"
       << "variable roll_wb equal " << num(0.5 * A) << "*(cos(PI*(step-v_roll_s1)/" << d.back_steps
       << ")-cos(PI*(step-1-v_roll_s1)/" << d.back_steps << "))/" << num(dt) << "\n"
       << "fix roll_back all move/mesh mesh " << d.mesh_fix << " rotate/variable " << origin
       << " axis 0 -1 0 omega v_roll_wb\n";
  }
}

// The roll phase: out, back (each leg's fix unfixed at its end, the mesh dumped), then upright for
// the rest of the phase; the samples of a roll-only run are dumped in it.
void write_roll_phase(std::ostream& os, const HoldExperiment& h, const HoldDeck& d, const HoldDeckOptions& opt,
                      const std::string& pid, const std::string& name, const RollPhase& roll, const DeckRuns& runs) {
  const RunEmitter run = runs.emitter();
  if (opt.samples && !opt.samples_all_phases) os << sample_dump(d);
  os << kNeedSetup;  // the roll's fixes (and the sample dump)
  const std::string origin = "origin " + num(h.geometry.roll_axis_x) + " 0 " + num(h.geometry.roll_axis_z);
  write_roll_out(os, h, d, origin);
  write_timed_steps(os, pid + "o", name, d.out_steps, d.chunk_steps, run);
  os << "unfix roll_out\n"
     << "print \"CS_ROLL_TURN ${stepnow}\"\n"
     << "write_dump all mesh/stl roll_turn*.stl " << d.mesh_fix << "\n";
  write_roll_back(os, h, d, origin);
  os << kNeedSetup;  // roll_back
  write_timed_steps(os, pid + "b", name, d.back_steps, d.chunk_steps, run);
  os << "unfix roll_back\nprint \"CS_ROLL_END ${stepnow}\"\n"
     << "write_dump all mesh/stl roll_end*.stl " << d.mesh_fix << "\n" << kNeedSetup;
  write_timed_steps(os, pid + "r", name, roll.steps - d.out_steps - d.back_steps, d.chunk_steps, run);
  if (opt.samples && !opt.samples_all_phases) os << "undump samp\n" << kNeedSetup;
  os << "print \"CS_PHASE_END " << name << " time ${stepnow}\"\n";
}

// The insertion seeds of the spout's updates (an index variable): successive primes from the
// deck's insertion seed, one per chunk.
void write_spout_seeds(std::ostream& os, const std::string& pid, std::int64_t insert_seed, std::int64_t chunks) {
  os << prime_seed_index(pid + "_s", insert_seed, chunks);
}

// The insertion region at the spout's height and its fix insert/rate/region for what is left of
// the charge.
void write_spout_insertion(std::ostream& os, const HoldExperiment& h, const std::string& pid, std::int64_t B) {
  const Experiment& e = h.base;
  const auto& L = h.loading;
  const std::string ztop = "$(v_sb+" + num(L.region_height) + ")";
  if (L.source == "stream")
    os << "region feed cylinder z 0 0 " << num(L.stream_radius) << " ${sb} " << ztop << " units box\n";
  else
    os << "region feed block " << num(-L.line_half_width) << " " << num(L.line_half_width) << " "
       << num(e.domain.lo.y()) << " " << num(e.domain.hi.y()) << " ${sb} " << ztop << " units box\n";
  os << "fix ins all insert/rate/region seed ${" << pid << "_s} distributiontemplate pdd verbose no"
     << " nparticles $(" << e.charge_particles() << "-v_nbase) massrate " << num(L.mass_rate) << " insert_every " << B
     << " overlapcheck yes all_in yes maxattempt " << std::max<std::int64_t>(1, L.max_attempts)
     << " vel constant " << num(L.velocity.x()) << " " << num(L.velocity.y()) << " " << num(L.velocity.z())
     << " omega constant 0 0 0 region feed ntry_mc 100000\n"
     << kNeedSetup;
}

// One spout update's chunk of up to KB batches of B steps each, out of total_batches.
void write_spout_chunk(std::ostream& os, const HoldExperiment& h, const std::string& pid, std::int64_t B,
                       std::int64_t KB, std::int64_t total_batches, const DeckRuns& runs) {
  const Experiment& e = h.base;
  const std::size_t n_charge = e.charge_particles();
  const std::string left = std::to_string(total_batches) + "-v_nbat";
  os << "variable " << pid << "_kb equal $(" << deck_min(std::to_string(KB), left) << ")\n";
  // A chunk that cannot complete the charge (more left than its batches can insert at most:
  // LIGGGHTS rounds the batch's mean count up or down at random) runs as one `run`; otherwise
  // batch by batch, checked after each batch's first step (which inserts it), so the charge
  // is in at the step it went in, as on our engine.
  const double per_batch = h.loading.mass_rate * double(B) * e.numerics.dt / e.particle.mass();
  const std::int64_t most_per_batch = static_cast<std::int64_t>(std::floor(per_batch)) + 1;
  os << "if \"$(" << n_charge << "-v_nbase) <= $(v_" << pid << "_kb*" << most_per_batch << ")\" then \"jump SELF "
     << pid << "_batches\"\n";
  runs.of_formula("v_" + pid + "_kb*" + std::to_string(B));
  os << "jump SELF " << pid << "_chunkend\n"
     << "label " << pid << "_batches\n"
     << "variable " << pid << "_b loop ${" << pid << "_kb}\n"
     << "label " << pid << "_bl\n";
  runs.of(1);
  os << "if \"$(v_nbase+f_ins[1]) >= " << n_charge << "\" then \"jump SELF " << pid << "_charged\"\n";
  if (B > 1) runs.of(B - 1);
  os << "next " << pid << "_b\njump SELF " << pid << "_bl\n";
}

// The loading phase (until = "charge_in"): batches of one insertion period; every spout_batches
// batches the insertion region is re-created at the spout's new height (fix insert/rate/region
// has a fixed region), until the charge is in or the phase's max_time.
void write_charge_phase(std::ostream& os, const HoldExperiment& h, const HoldDeck& d, const PhaseSpec& ph,
                        const std::string& pid, std::int64_t max_steps, const DeckRuns& runs) {
  const Experiment& e = h.base;
  const auto& L = h.loading;
  const std::string& name = ph.name;
  os << "fix pts all particletemplate/sphere 15485863 atom_type 1 density constant " << num(e.particle.density)
     << " radius constant " << num(e.particle.radius()) << "\n"
     << "fix pdd all particledistribution/discrete 32452843 1 pts 1.0\n";
  const std::int64_t B = d.batch_steps, KB = d.spout_batches;
  const std::int64_t total_batches = (max_steps + B - 1) / B;
  const std::int64_t chunks = (total_batches + KB - 1) / KB;
  os << "variable nbase equal 0\nvariable nbat equal 0\n";
  write_spout_seeds(os, pid, d.insert_seed, chunks);
  os << "label " << pid << "_loop\n"
     << "print \"CS_SPOUT ${stepnow} ${sb}\"\n";
  write_spout_insertion(os, h, pid, B);
  write_spout_chunk(os, h, pid, B, KB, total_batches, runs);
  os << "label " << pid << "_chunkend\n"
     << "variable nbase equal $(v_nbase+f_ins[1])\n"
     << "variable nbat equal $(v_nbat+v_" << pid << "_kb)\n"
     << "unfix ins\nregion feed delete\n"
     << kNeedSetup;
  // Our engine's rule: sb = max(sb, min(pile top + clearance, hatch - region height)).
  const std::string highest = num(h.geometry.hatch_z - L.region_height);
  os << "variable sb equal $(" << deck_max("v_sb", deck_min("c_ptop+" + num(L.clearance), highest)) << ")\n"
     << "next " << pid << "_s\njump SELF " << pid << "_loop\n"
     << "print \"CS_PHASE_END " << name << " max_time ${stepnow}\"\n"
     << "jump SELF " << pid << "_end\n"
     << "label " << pid << "_charged\n"
     << "variable nbase equal $(v_nbase+f_ins[1])\n"
     << "unfix ins\nregion feed delete\n"
     << kNeedSetup << "print \"CS_CHARGE_IN " << name << " ${stepnow}\"\n";
  const std::int64_t extra = std::llround(ph.extra_time / e.numerics.dt);
  if (extra > 0) runs.of(extra);
  os << "print \"CS_PHASE_END " << name << " charge_in ${stepnow}\"\n"
     << "label " << pid << "_end\n"
     << "print \"CS_INSERTED ${nbase}\"\n";
}

// The phases in order, each ending with the dump of its end state (named in d.phase_dumps).
void write_phases(std::ostream& os, HoldDeck& d, const HoldExperiment& h, const HoldDeckOptions& opt,
                  const RollPhase& roll, const DeckRuns& runs) {
  const Experiment& e = h.base;
  const double dt = e.numerics.dt;
  bool feed_used = false;
  for (std::size_t i = 0; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    const std::string pid = "ph" + std::to_string(i);
    const std::string& name = ph.name;
    os << "# ---- phase " << i << " \"" << name << "\" (until " << ph.until << ")\n";
    os << "print \"CS_PHASE_START " << name << " ${stepnow}\"\n";
    const std::int64_t max_steps = experiment::steps_in(ph.max_time, dt);
    const std::int64_t min_steps = std::llround(ph.min_time / dt);
    if (static_cast<int>(i) == roll.index) {
      write_roll_phase(os, h, d, opt, pid, name, roll, runs);
    } else if (ph.until == "charge_in") {
      require(!feed_used, "phases." + name + ".until", "charge_in",
              "the LIGGGHTS deck has one feed: only one phase may feed the charge");
      feed_used = true;
      write_charge_phase(os, h, d, ph, pid, max_steps, runs);
    } else {
      write_plain_phase(os, ph, pid, max_steps, min_steps, d.check_steps, d.chunk_steps, e.at_rest, runs.emitter());
    }
    write_phase_end_state(os, name, d.phase_dumps);
  }
}

}  // namespace

HoldDeck write_hold_deck(const HoldExperiment& h, const fs::path& dir, const HoldDeckOptions& opt) {
  const Experiment& e = h.base;
  // The same checks as our engine's scenario (time step, walls, materials).
  (void)experiment::build_hold_scenario(h, 1, std::make_shared<double>(std::numeric_limits<double>::infinity()));
  require(!e.phases.empty(), "phases.sequence", "[]", "no phases");
  require(opt.chunk_interval > 0, "chunk_interval", opt.chunk_interval, "must be positive");

  HoldDeck d;
  set_up_deck(d, h, dir, opt);
  const RollPhase roll = plan_roll(d, h);
  write_hold_mesh(d, h, dir);

  std::ostringstream os;
  write_preamble(os, h, d);
  write_walls(os, h, d);
  write_probes(os, h, d, opt);
  const DeckRuns runs{os, opt.stop_after_steps};
  write_phases(os, d, h, opt, roll, runs);
  if (runs.stopping()) os << "label cs_stop\n";
  os << "print \"CS_DONE ${stepnow}\"\n";
  d.text = os.str();
  write_file_atomic(d.input, d.text);
  return d;
}

}  // namespace cs::liggghts
