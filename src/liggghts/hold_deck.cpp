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
                  rising_feed_seed_note(d, "spout update"), h.periodic());
}

// The hold's mesh as the one wall, and the integrator.
void write_walls(std::ostream& os, const HoldExperiment& h, const HoldDeck& d) {
  os << "# the hold's walls (tank top, hoppers, side shell, topside tanks" << (h.periodic() ? "" : ", bulkheads")
     << ") as one mesh, rotated by fix move/mesh in the roll phase\n";
  write_mesh_wall(os, d, "hold.stl");
}

// Speeds for the at-rest rule; the pile top under the source for the spout; thermo and the dumps.
void write_probes(std::ostream& os, const HoldExperiment& h, const HoldDeck& d, const HoldDeckOptions& opt) {
  const Experiment& e = h.base;
  const auto& L = h.loading;
  const double r = e.particle.radius();
  write_speed_probes(os);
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
  write_thermo_and_dumps(os, d, opt, "c_ptop");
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
  write_moving_phase_samples(os, d, opt);
  os << kNeedSetup;  // the roll's fixes (and the sample dump)
  const std::string origin = "origin " + num(h.geometry.roll_axis_x) + " 0 " + num(h.geometry.roll_axis_z);
  write_roll_out(os, h, d, origin);
  write_timed_steps(os, pid + "o", name, d.out_steps, d.chunk_steps, run);
  write_mesh_move_end(os, d, "roll_out", "CS_ROLL_TURN", "roll_turn");
  write_roll_back(os, h, d, origin);
  os << kNeedSetup;  // roll_back
  write_timed_steps(os, pid + "b", name, d.back_steps, d.chunk_steps, run);
  write_mesh_move_end(os, d, "roll_back", "CS_ROLL_END", "roll_end");
  os << kNeedSetup;
  write_timed_steps(os, pid + "r", name, roll.steps - d.out_steps - d.back_steps, d.chunk_steps, run);
  write_moving_phase_end(os, opt, name);
}

// The loading stream: a region at the spout's height (round for a stream, a strip across the slice
// for a line) re-created every spout_batches batches; our engine's rule for its bottom:
// sb = max(sb, min(pile top + clearance, hatch - region height)).
RisingFeed spout_feed(const HoldExperiment& h, const HoldDeck& d) {
  const Experiment& e = h.base;
  const auto& L = h.loading;
  RisingFeed f;
  f.marker = "CS_SPOUT";
  f.bottom = "sb";
  const std::string ztop = "$(v_sb+" + num(L.region_height) + ")";
  if (L.source == "stream")
    f.region = "region feed cylinder z 0 0 " + num(L.stream_radius) + " ${sb} " + ztop + " units box\n";
  else
    f.region = "region feed block " + num(-L.line_half_width) + " " + num(L.line_half_width) + " " +
               num(e.domain.lo.y()) + " " + num(e.domain.hi.y()) + " ${sb} " + ztop + " units box\n";
  f.level = "c_ptop+" + num(L.clearance);
  f.highest = num(h.geometry.hatch_z - L.region_height);
  f.mass_rate = L.mass_rate;
  f.max_attempts = L.max_attempts;
  f.velocity = L.velocity;
  f.batches_per_move = d.spout_batches;
  return f;
}

}  // namespace

HoldDeck write_hold_deck(const HoldExperiment& h, const fs::path& dir, const HoldDeckOptions& opt) {
  const Experiment& e = h.base;
  // The same checks as our engine's scenario (time step, walls, materials).
  (void)experiment::build_hold_scenario(h, 1, std::make_shared<double>(std::numeric_limits<double>::infinity()));
  check_mesh_deck(e, opt);

  HoldDeck d;
  d.spout_batches = set_up_mesh_deck(d, e, dir, opt, h.loading.batch_period);
  const RollPhase roll = plan_roll(d, h);
  write_hold_mesh(d, h, dir);

  std::ostringstream os;
  write_preamble(os, h, d);
  write_walls(os, h, d);
  write_probes(os, h, d, opt);
  const DeckRuns runs{os, opt.stop_after_steps};
  MeshDeckPhases phases;
  phases.moving_index = roll.index;
  phases.moving = [&](const PhaseSpec& ph, const std::string& pid, std::int64_t) {
    write_roll_phase(os, h, d, opt, pid, ph.name, roll, runs);
  };
  phases.charge = [&](const PhaseSpec& ph, const std::string& pid, std::int64_t max_steps) {
    write_rising_feed_phase(os, e, d, ph, pid, max_steps, spout_feed(h, d), runs);
  };
  phases.feed_word = "feed";
  write_mesh_deck_phases(os, d, e, phases, runs);
  finish_mesh_deck(os, d, runs);
  return d;
}

}  // namespace cs::liggghts
