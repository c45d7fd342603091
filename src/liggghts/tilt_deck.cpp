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

std::string sample_dump(const TiltDeck& d) {
  return "dump samp all custom " + std::to_string(d.sample_steps) + " " + d.sample_pattern + " " + kDumpColumns +
         "\n";
}

// The deck's folder and the step counts of its batches, checks, snapshots, samples, pour moves and
// "time" chunks; the tilt's steps and rate.
void set_up_deck(TiltDeck& d, const TiltExperiment& x, const fs::path& dir, const TiltDeckOptions& opt) {
  const Experiment& e = x.base;
  const double dt = e.numerics.dt;
  d.dir = dir;
  d.input = dir / "in.cargoslip";
  fs::create_directories(dir);
  if (opt.snapshots) fs::create_directories(dir / "snapshots");
  if (opt.samples) fs::create_directories(dir / "samples");
  d.batch_steps = experiment::steps_in(x.fill.batch_period, dt);
  d.check_steps = experiment::steps_in(e.at_rest.check_interval, dt);
  d.snapshot_steps = experiment::steps_in(e.snapshot_interval, dt);
  d.sample_steps = d.check_steps;
  d.pour_batches = std::max<std::int64_t>(1, std::llround(opt.chunk_interval / x.fill.batch_period));
  d.chunk_steps = std::max(d.check_steps, experiment::steps_in(opt.chunk_interval, dt));
  d.insert_seed = liggghts_seed(e.seed);
}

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
                  "LIGGGHTS insertion seeds: successive primes from " + std::to_string(d.insert_seed) +
                      ", one per move of the pour");
}

void write_walls(std::ostream& os, const TiltDeck& d) {
  os << "# the box (floor, ends, sides; no lid) and its floor grating as one mesh, in the box frame with the\n"
     << "# box level: x along the length from the hinge (the lower edge, along y through x = z = 0), z up\n"
     << "fix " << d.mesh_fix << " all mesh/surface file box.stl type 2\n"
     << "fix meshwalls all wall/gran " << kContactModel << " mesh n_meshes 1 meshes " << d.mesh_fix << "\n"
     << "\nfix integr all nve/sphere\n\n";
}

// Speeds for the at-rest rule; the bed's grains under the pour (for its level); thermo and dumps.
void write_probes(std::ostream& os, const TiltExperiment& x, const TiltDeck& d, const TiltDeckOptions& opt) {
  const auto& F = x.fill;
  os << "variable vmag atom sqrt(vx*vx+vy*vy+vz*vz)\n"
     << "compute vmax all reduce max v_vmag\ncompute vmean all reduce ave v_vmag\n"
     << "variable stepnow equal step\nvariable nbelow equal 0\n";
  os << "# the bed under the pour (as our engine): grains below the pour's region (its bottom v_rb) slower than\n"
     << "# fill.bed_speed; their volume over the floor at fill.bed_packing is the bed's level\n"
     << "variable rb equal " << num(F.clearance) << "\n"
     << "variable slow atom (v_vmag<" << num(F.bed_speed) << ")*(z<v_rb)\n"
     << "compute nbed all reduce sum v_slow\n";
  // c_nbed is in the thermo output, so it is current at the end of every run.
  os << "thermo_style custom step atoms ke c_vmean c_vmax c_nbed\nthermo_modify lost ignore norm no\n"
     << "thermo " << d.check_steps << "\n";
  if (opt.snapshots)
    os << "dump snap all custom " << d.snapshot_steps << " " << d.snapshot_pattern << " " << kDumpColumns << "\n";
  if (opt.samples && opt.samples_all_phases) os << sample_dump(d);
  os << "\n";
}

// The pour's layer at the region's bottom v_rb and its fix insert/rate/region for what is left of
// the charge.
void write_pour_insertion(std::ostream& os, const TiltExperiment& x, const std::string& pid, std::int64_t B) {
  const Experiment& e = x.base;
  const auto& f = e.feed;
  os << "region feed block " << num(f.region.lo.x()) << " " << num(f.region.hi.x()) << " " << num(f.region.lo.y())
     << " " << num(f.region.hi.y()) << " ${rb} $(v_rb+" << num(x.fill.region_height) << ") units box\n";
  os << "fix ins all insert/rate/region seed ${" << pid << "_s} distributiontemplate pdd verbose no"
     << " nparticles $(" << e.charge_particles() << "-v_nbase) massrate " << num(f.mass_rate) << " insert_every " << B
     << " overlapcheck yes all_in yes maxattempt " << std::max<std::int64_t>(1, f.max_attempts) << " vel constant "
     << num(f.velocity.x()) << " " << num(f.velocity.y()) << " " << num(f.velocity.z())
     << " omega constant 0 0 0 region feed ntry_mc 100000\n"
     << kNeedSetup;
}

// One chunk of up to KB batches of B steps each, out of total_batches: one run, or (when the chunk
// could complete the charge) batch by batch, checked after each batch's first step (which inserts
// it), so the charge is in at the step it went in, as on our engine.
void write_pour_chunk(std::ostream& os, const TiltExperiment& x, const std::string& pid, std::int64_t B,
                      std::int64_t KB, std::int64_t total_batches) {
  const Experiment& e = x.base;
  const std::size_t n_charge = e.charge_particles();
  const std::string left = std::to_string(total_batches) + "-v_nbat";
  os << "variable " << pid << "_kb equal $(" << deck_min(std::to_string(KB), left) << ")\n";
  // LIGGGHTS rounds a batch's mean count up or down at random.
  const double per_batch = x.fill.mass_rate * double(B) * e.numerics.dt / e.particle.mass();
  const std::int64_t most_per_batch = static_cast<std::int64_t>(std::floor(per_batch)) + 1;
  os << "if \"$(" << n_charge << "-v_nbase) <= $(v_" << pid << "_kb*" << most_per_batch << ")\" then \"jump SELF "
     << pid << "_batches\"\n";
  os << run_line("$(v_" + pid + "_kb*" + std::to_string(B) + ")");
  os << "jump SELF " << pid << "_chunkend\n"
     << "label " << pid << "_batches\n"
     << "variable " << pid << "_b loop ${" << pid << "_kb}\n"
     << "label " << pid << "_bl\n";
  os << run_line("1");
  os << "if \"$(v_nbase+f_ins[1]) >= " << n_charge << "\" then \"jump SELF " << pid << "_charged\"\n";
  if (B > 1) os << run_line(std::to_string(B - 1));
  os << "next " << pid << "_b\njump SELF " << pid << "_bl\n";
}

// The pour (until = "charge_in"): batches of one insertion period; every pour_batches batches the
// region is re-created with its bottom fill.clearance above the bed's level (never lower than
// before, never above fill.max_region_bottom), until the charge is in or the phase's max_time.
void write_pour_phase(std::ostream& os, const TiltExperiment& x, const TiltDeck& d, const PhaseSpec& ph,
                      const std::string& pid, std::int64_t max_steps) {
  const Experiment& e = x.base;
  const auto& F = x.fill;
  const std::string& name = ph.name;
  os << "fix pts all particletemplate/sphere 15485863 atom_type 1 density constant " << num(e.particle.density)
     << " radius constant " << num(e.particle.radius()) << "\n"
     << "fix pdd all particledistribution/discrete 32452843 1 pts 1.0\n";
  const std::int64_t B = d.batch_steps, KB = d.pour_batches;
  const std::int64_t total_batches = (max_steps + B - 1) / B;
  const std::int64_t chunks = (total_batches + KB - 1) / KB;
  os << "variable nbase equal 0\nvariable nbat equal 0\n" << prime_seed_index(pid + "_s", d.insert_seed, chunks);
  os << "label " << pid << "_loop\n"
     << "print \"CS_POUR ${stepnow} ${rb}\"\n";
  write_pour_insertion(os, x, pid, B);
  write_pour_chunk(os, x, pid, B, KB, total_batches);
  os << "label " << pid << "_chunkend\n"
     << "variable nbase equal $(v_nbase+f_ins[1])\n"
     << "variable nbat equal $(v_nbat+v_" << pid << "_kb)\n"
     << "unfix ins\nregion feed delete\n"
     << kNeedSetup;
  // Our engine's rule: bottom = max(bottom, min(bed level + clearance, max_region_bottom)), the
  // level = (slow grains below the region) x (a grain's volume) / (bed_packing x the floor's area).
  const double grain_volume = 4.0 / 3.0 * kPi * std::pow(e.particle.radius(), 3);
  const double per_grain = grain_volume / (F.bed_packing * x.box.length * x.box.width);
  const std::string level = "c_nbed*" + num(per_grain) + "+" + num(F.clearance);
  os << "variable rb equal $(" << deck_max("v_rb", deck_min(level, num(F.max_region_bottom))) << ")\n"
     << "next " << pid << "_s\njump SELF " << pid << "_loop\n"
     << "print \"CS_PHASE_END " << name << " max_time ${stepnow}\"\n"
     << "jump SELF " << pid << "_end\n"
     << "label " << pid << "_charged\n"
     << "variable nbase equal $(v_nbase+f_ins[1])\n"
     << "unfix ins\nregion feed delete\n"
     << kNeedSetup << "print \"CS_CHARGE_IN " << name << " ${stepnow}\"\n";
  const std::int64_t extra = std::llround(ph.extra_time / e.numerics.dt);
  if (extra > 0) os << run_line(std::to_string(extra));
  os << "print \"CS_PHASE_END " << name << " charge_in ${stepnow}\"\n"
     << "label " << pid << "_end\n"
     << "print \"CS_INSERTED ${nbase}\"\n";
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
  if (opt.samples && !opt.samples_all_phases) os << sample_dump(d);
  os << "# tilt: " << num(x.tilt.max_tilt * 180 / kPi) << " deg in " << d.tilt_steps << " steps at " << num(d.rate)
     << " rad/s (period 2 pi / rate) about the hinge, then held\n"
     << "fix tilt all move/mesh mesh " << d.mesh_fix << " rotate origin 0 0 0 axis 0 -1 0 period "
     << num(2 * kPi / d.rate) << "\n"
     << kNeedSetup;
  write_timed_steps(os, pid + "t", name, d.tilt_steps, d.chunk_steps, run);
  os << "unfix tilt\n"
     << "print \"CS_TILT_END ${stepnow}\"\n"
     << "write_dump all mesh/stl tilt_end*.stl " << d.mesh_fix << "\n"
     << kNeedSetup;
  write_timed_steps(os, pid + "h", name, phase_steps - d.tilt_steps, d.chunk_steps, run);
  if (opt.samples && !opt.samples_all_phases) os << "undump samp\n" << kNeedSetup;
  os << "print \"CS_PHASE_END " << name << " time ${stepnow}\"\n";
}

// The phases in order, each ending with the dump of its end state (named in d.phase_dumps).
void write_phases(std::ostream& os, TiltDeck& d, const TiltExperiment& x, const TiltDeckOptions& opt, int tilt_index) {
  const Experiment& e = x.base;
  const double dt = e.numerics.dt;
  const RunEmitter run = [&os](std::int64_t n) { os << run_line(std::to_string(n)); };
  const int strike_index = e.phase_index(x.fill.strike_phase);
  require(strike_index >= 0, "fill.strike_phase", "\"" + x.fill.strike_phase + "\"", "no such phase in phases.sequence");
  bool feed_used = false;
  for (std::size_t i = 0; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    const std::string pid = "ph" + std::to_string(i);
    const std::string& name = ph.name;
    os << "# ---- phase " << i << " \"" << name << "\" (until " << ph.until << ")\n";
    os << "print \"CS_PHASE_START " << name << " ${stepnow}\"\n";
    if (static_cast<int>(i) == strike_index) write_strike_off(os, x);
    const std::int64_t max_steps = experiment::steps_in(ph.max_time, dt);
    const std::int64_t min_steps = std::llround(ph.min_time / dt);
    if (static_cast<int>(i) == tilt_index) {
      write_tilt_phase(os, x, d, opt, pid, name, max_steps);
    } else if (ph.until == "charge_in") {
      require(!feed_used, "phases." + name + ".until", "charge_in",
              "the LIGGGHTS deck has one pour: only one phase may feed the charge");
      feed_used = true;
      write_pour_phase(os, x, d, ph, pid, max_steps);
    } else {
      write_plain_phase(os, ph, pid, max_steps, min_steps, d.check_steps, d.chunk_steps, e.at_rest, run);
    }
    write_phase_end_state(os, name, d.phase_dumps);
  }
}

}  // namespace

TiltDeck write_tilt_deck(const TiltExperiment& x, const fs::path& dir, const TiltDeckOptions& opt) {
  const Experiment& e = x.base;
  // The same checks as our engine's scenario (time step, walls, materials).
  (void)experiment::build_tilt_scenario(x, 1, std::make_shared<double>(std::numeric_limits<double>::infinity()));
  require(!e.phases.empty(), "phases.sequence", "[]", "no phases");
  require(opt.chunk_interval > 0, "chunk_interval", opt.chunk_interval, "must be positive");

  TiltDeck d;
  set_up_deck(d, x, dir, opt);
  const int tilt_index = plan_tilt(d, x);
  write_box_mesh(d, x, dir);

  std::ostringstream os;
  write_preamble(os, x, d);
  write_walls(os, d);
  write_probes(os, x, d, opt);
  write_phases(os, d, x, opt, tilt_index);
  os << "print \"CS_DONE ${stepnow}\"\n";
  d.text = os.str();
  write_file_atomic(d.input, d.text);
  return d;
}

}  // namespace cs::liggghts
