// cargoslip liggghts: the tilting box's LIGGGHTS 3.8 deck writer (see tilt_deck.h). The pieces
// follow the hold's deck (hold_deck.cpp): the insertion region re-created at the level the bed has
// reached (there the spout over the pile top, here the pour's layer over the bed's level), the mesh
// rotated by fix move/mesh `rotate` (it turns the mesh by omega x the time since the run's set-up
// from its position then, so chunked runs add up; unfix keeps the mesh where it is and zeroes its
// velocity), runs without a set-up unless a fix, region or dump changed (deck.h).
#include "liggghts/tilt_deck.h"

#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "common/version.h"
#include "experiment/sequence.h"
#include "experiment/tilt_run.h"
#include "geometry/tilt_box_walls.h"
#include "io/stl.h"

namespace cs::liggghts {
namespace fs = std::filesystem;
using experiment::Experiment;
using experiment::PhaseSpec;
using experiment::TiltExperiment;

namespace {

std::string num(double v) { return deck_number(v); }

// The tilt: a "time" phase; the rotation to max_tilt in whole steps at the rate that makes them
// turn exactly max_tilt (or, if the phase ends first, the file's rate to the phase's end).
int plan_tilt(TiltDeck& d, const TiltExperiment& x) {
  const Experiment& e = x.base;
  const double dt = e.numerics.dt;
  const int k = e.phase_index(x.tilt.phase);
  require(k >= 0, "tilt.phase", "\"" + x.tilt.phase + "\"", "no such phase in phases.sequence");
  const PhaseSpec& ph = e.phases[k];
  require(ph.until == "time", "phases." + ph.name + ".until", ph.until,
          "the LIGGGHTS deck tilts the box in a phase of fixed length: the tilt phase must be until = \"time\"");
  const std::int64_t phase_steps = experiment::steps_in(ph.max_time, dt);
  const std::int64_t to_max = experiment::steps_in(x.tilt.time_at(x.tilt.max_tilt), dt);
  if (to_max <= phase_steps) {
    d.tilt_steps = to_max;
    d.rate = x.tilt.max_tilt / (double(to_max) * dt);
  } else {
    d.tilt_steps = phase_steps;
    d.rate = x.tilt.rate;
  }
  return k;
}

// The box's walls and grating: one mesh, our engine's surfaces as a conforming mesh (no overlapping
// bar tops, no slivers: geometry::tilt_box_conforming_mesh).
void write_box_mesh(TiltDeck& d, const TiltExperiment& x, const fs::path& dir) {
  io::write_stl(dir / "box.stl", geometry::tilt_box_conforming_mesh(x.box), "box");
  d.meshes.push_back("box.stl");
}

void write_preamble(std::ostream& os, const TiltExperiment& x, const TiltDeck& d) {
  write_deck_head(os, x.base, "tilt_box", x.describe_case()["what"].get<std::string>(),
                  rising_feed_seed_note(d, "move of the pour"));
}

void write_walls(std::ostream& os, const TiltDeck& d) {
  os << "# the box (floor, ends, sides; no lid) and its floor grating as one mesh, in the box frame with the\n"
     << "# box level: x along the length from the hinge (the lower edge, along y through x = z = 0), z up\n";
  write_mesh_wall(os, d, "box.stl");
}

// Speeds for the at-rest rule; the bed's grains under the pour (for its level); thermo and dumps.
void write_probes(std::ostream& os, const TiltExperiment& x, const TiltDeck& d, const TiltDeckOptions& opt) {
  const auto& F = x.fill;
  write_speed_probes(os);
  os << "# the bed under the pour (as our engine): grains below the pour's region (its bottom v_rb) slower than\n"
     << "# fill.bed_speed; their volume over the floor at fill.bed_packing is the bed's level\n"
     << "variable rb equal " << num(F.clearance) << "\n"
     << "variable slow atom (v_vmag<" << num(F.bed_speed) << ")*(z<v_rb)\n"
     << "compute nbed all reduce sum v_slow\n";
  write_thermo_and_dumps(os, d, opt, "c_nbed");
}

// The pour: a layer over the box's footprint re-created every pour_batches batches; our engine's
// rule for its bottom: max(bottom, min(bed level + clearance, max_region_bottom)), the level =
// (slow grains below the region) x (a grain's volume) / (bed_packing x the floor's area).
RisingFeed pour_feed(const TiltExperiment& x, const TiltDeck& d) {
  const Experiment& e = x.base;
  const auto& f = e.feed;
  const auto& F = x.fill;
  RisingFeed r;
  r.marker = "CS_POUR";
  r.bottom = "rb";
  r.region = "region feed block " + num(f.region.lo.x()) + " " + num(f.region.hi.x()) + " " + num(f.region.lo.y()) +
             " " + num(f.region.hi.y()) + " ${rb} $(v_rb+" + num(F.region_height) + ") units box\n";
  const double grain_volume = 4.0 / 3.0 * kPi * std::pow(e.particle.radius(), 3);
  const double per_grain = grain_volume / (F.bed_packing * x.box.length * x.box.width);
  r.level = "c_nbed*" + num(per_grain) + "+" + num(F.clearance);
  r.highest = num(F.max_region_bottom);
  r.mass_rate = f.mass_rate;
  r.max_attempts = f.max_attempts;
  r.velocity = f.velocity;
  r.batches_per_move = d.pour_batches;
  return r;
}

// The strike-off (Appendix 2, 2.1: filled and struck level), as our engine does it: at the strike
// phase's start every grain whose centre lies above the rim (the box is level) is removed. Atom IDs
// are kept (compress no): the read-back follows grains by ID.
void write_strike_off(std::ostream& os, const TiltExperiment& x) {
  os << "# strike-off: every grain whose centre lies above the rim (z > " << num(x.box.height) << " m)\n"
     << "region strike block INF INF INF INF " << num(x.box.height) << " INF units box\n"
     << "variable nstruck equal count(all,strike)\n"
     << "print \"CS_STRUCK ${stepnow} ${nstruck}\"\n"
     << "delete_atoms region strike compress no\n"
     << "region strike delete\n"
     << kNeedSetup;
}

// The tilt phase: the rotation (fix move/mesh about the hinge, right-handed about -y so the end
// x = length rises) for tilt_steps, unfixed there (the mesh dumped), then held for the rest of the
// phase; the samples of a tilt-only run are dumped in it.
void write_tilt_phase(std::ostream& os, const TiltExperiment& x, const TiltDeck& d, const TiltDeckOptions& opt,
                      const std::string& pid, const std::string& name, std::int64_t phase_steps) {
  const RunEmitter run = [&os](std::int64_t n) { os << run_line(std::to_string(n)); };
  write_moving_phase_samples(os, d, opt);
  os << "# tilt: " << num(x.tilt.max_tilt * 180 / kPi) << " deg in " << d.tilt_steps << " steps at " << num(d.rate)
     << " rad/s (period 2 pi / rate) about the hinge, then held\n"
     << "fix tilt all move/mesh mesh " << d.mesh_fix << " rotate origin 0 0 0 axis 0 -1 0 period "
     << num(2 * kPi / d.rate) << "\n"
     << kNeedSetup;
  write_timed_steps(os, pid + "t", name, d.tilt_steps, d.chunk_steps, run);
  write_mesh_move_end(os, d, "tilt", "CS_TILT_END", "tilt_end");
  os << kNeedSetup;
  write_timed_steps(os, pid + "h", name, phase_steps - d.tilt_steps, d.chunk_steps, run);
  write_moving_phase_end(os, opt, name);
}

}  // namespace

TiltDeck write_tilt_deck(const TiltExperiment& x, const fs::path& dir, const TiltDeckOptions& opt) {
  const Experiment& e = x.base;
  // The same checks as our engine's scenario (time step, walls, materials).
  (void)experiment::build_tilt_scenario(x, 1, std::make_shared<double>(std::numeric_limits<double>::infinity()));
  check_mesh_deck(e, opt);

  TiltDeck d;
  d.pour_batches = set_up_mesh_deck(d, e, dir, opt, x.fill.batch_period);
  const int tilt_index = plan_tilt(d, x);
  write_box_mesh(d, x, dir);

  std::ostringstream os;
  write_preamble(os, x, d);
  write_walls(os, d);
  write_probes(os, x, d, opt);
  const DeckRuns runs{os};
  const int strike_index = e.phase_index(x.fill.strike_phase);
  require(strike_index >= 0, "fill.strike_phase", "\"" + x.fill.strike_phase + "\"",
          "no such phase in phases.sequence");
  MeshDeckPhases phases;
  phases.moving_index = tilt_index;
  phases.moving = [&](const PhaseSpec& ph, const std::string& pid, std::int64_t max_steps) {
    write_tilt_phase(os, x, d, opt, pid, ph.name, max_steps);
  };
  phases.charge = [&](const PhaseSpec& ph, const std::string& pid, std::int64_t max_steps) {
    write_rising_feed_phase(os, e, d, ph, pid, max_steps, pour_feed(x, d), runs);
  };
  phases.feed_word = "pour";
  phases.at_start = [&](std::size_t i) {
    if (static_cast<int>(i) == strike_index) write_strike_off(os, x);
  };
  write_mesh_deck_phases(os, d, e, phases, runs);
  finish_mesh_deck(os, d, runs);
  return d;
}

}  // namespace cs::liggghts
