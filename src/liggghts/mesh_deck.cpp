// cargoslip liggghts: the pieces of the one-mesh decks (see mesh_deck.h).
#include "liggghts/mesh_deck.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/files.h"
#include "experiment/sequence.h"

namespace cs::liggghts {
namespace fs = std::filesystem;
using experiment::Experiment;
using experiment::PhaseSpec;

namespace {

std::string num(double v) { return deck_number(v); }

// The insertion region at the feed's bottom and its fix insert/rate/region for what is left of
// the charge (seeded from the index variable <pid>_s), in batches of B steps.
void write_feed_insertion(std::ostream& os, const Experiment& e, const RisingFeed& feed, const std::string& pid,
                          std::int64_t B) {
  os << feed.region;
  os << "fix ins all insert/rate/region seed ${" << pid << "_s} distributiontemplate pdd verbose no"
     << " nparticles $(" << e.charge_particles() << "-v_nbase) massrate " << num(feed.mass_rate) << " insert_every "
     << B << " overlapcheck yes all_in yes maxattempt " << std::max<std::int64_t>(1, feed.max_attempts)
     << " vel constant " << num(feed.velocity.x()) << " " << num(feed.velocity.y()) << " " << num(feed.velocity.z())
     << " omega constant 0 0 0 region feed ntry_mc 100000\n"
     << kNeedSetup;
}

// One chunk of up to KB batches of B steps each, out of total_batches. A chunk that cannot complete
// the charge (more left than its batches can insert at most: LIGGGHTS rounds a batch's mean count
// up or down at random) runs as one `run`; otherwise batch by batch, checked after each batch's
// first step (which inserts it), so the charge is in at the step it went in, as on our engine.
void write_feed_chunk(std::ostream& os, const Experiment& e, const RisingFeed& feed, const std::string& pid,
                      std::int64_t B, std::int64_t KB, std::int64_t total_batches, const DeckRuns& runs) {
  const std::size_t n_charge = e.charge_particles();
  const std::string left = std::to_string(total_batches) + "-v_nbat";
  os << "variable " << pid << "_kb equal $(" << deck_min(std::to_string(KB), left) << ")\n";
  const double per_batch = feed.mass_rate * double(B) * e.numerics.dt / e.particle.mass();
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

}  // namespace

void DeckRuns::of_formula(const std::string& expr) const {
  if (!stopping()) {
    os << run_line("$(" + expr + ")");
    return;
  }
  const std::string S = std::to_string(stop_after_steps);
  os << run_line("$(" + deck_min(expr, S + "-v_stepnow") + ")")
     << "if \"${stepnow} >= " << S << "\" then \"jump SELF cs_stop\"\n";
}

void DeckRuns::of(std::int64_t n) const {
  if (!stopping())
    os << run_line(std::to_string(n));
  else
    of_formula(std::to_string(n));
}

void check_mesh_deck(const Experiment& e, const MeshDeckOptions& opt) {
  require(!e.phases.empty(), "phases.sequence", "[]", "no phases");
  require(opt.chunk_interval > 0, "chunk_interval", opt.chunk_interval, "must be positive");
}

std::int64_t set_up_mesh_deck(MeshDeck& d, const Experiment& e, const fs::path& dir, const MeshDeckOptions& opt,
                              double batch_period) {
  const double dt = e.numerics.dt;
  d.dir = dir;
  d.input = dir / "in.cargoslip";
  fs::create_directories(dir);
  if (opt.snapshots) fs::create_directories(dir / "snapshots");
  if (opt.samples) fs::create_directories(dir / "samples");
  d.batch_steps = experiment::steps_in(batch_period, dt);
  d.check_steps = experiment::steps_in(e.at_rest.check_interval, dt);
  d.snapshot_steps = experiment::steps_in(e.snapshot_interval, dt);
  d.sample_steps = d.check_steps;
  d.chunk_steps = std::max(d.check_steps, experiment::steps_in(opt.chunk_interval, dt));
  d.insert_seed = liggghts_seed(e.seed);
  return std::max<std::int64_t>(1, std::llround(opt.chunk_interval / batch_period));
}

std::string rising_feed_seed_note(const MeshDeck& d, const std::string& move) {
  return "LIGGGHTS insertion seeds: successive primes from " + std::to_string(d.insert_seed) + ", one per " + move;
}

void write_mesh_wall(std::ostream& os, const MeshDeck& d, const std::string& stl) {
  os << "fix " << d.mesh_fix << " all mesh/surface file " << stl << " type 2\n"
     << "fix meshwalls all wall/gran " << kContactModel << " mesh n_meshes 1 meshes " << d.mesh_fix << "\n"
     << "\nfix integr all nve/sphere\n\n";
}

void write_speed_probes(std::ostream& os) {
  os << "variable vmag atom sqrt(vx*vx+vy*vy+vz*vz)\n"
     << "compute vmax all reduce max v_vmag\ncompute vmean all reduce ave v_vmag\n"
     << "variable stepnow equal step\nvariable nbelow equal 0\n";
}

void write_thermo_and_dumps(std::ostream& os, const MeshDeck& d, const MeshDeckOptions& opt,
                            const std::string& column) {
  os << "thermo_style custom step atoms ke c_vmean c_vmax " << column << "\nthermo_modify lost ignore norm no\n"
     << "thermo " << d.check_steps << "\n";
  if (opt.snapshots)
    os << "dump snap all custom " << d.snapshot_steps << " " << d.snapshot_pattern << " " << kDumpColumns << "\n";
  if (opt.samples && opt.samples_all_phases) os << sample_dump(d);
  os << "\n";
}

std::string sample_dump(const MeshDeck& d) {
  return "dump samp all custom " + std::to_string(d.sample_steps) + " " + d.sample_pattern + " " + kDumpColumns +
         "\n";
}

void write_moving_phase_samples(std::ostream& os, const MeshDeck& d, const MeshDeckOptions& opt) {
  if (opt.samples && !opt.samples_all_phases) os << sample_dump(d);
}

void write_mesh_move_end(std::ostream& os, const MeshDeck& d, const std::string& fix, const std::string& marker,
                         const std::string& stl_prefix) {
  os << "unfix " << fix << "\n"
     << "print \"" << marker << " ${stepnow}\"\n"
     << "write_dump all mesh/stl " << stl_prefix << "*.stl " << d.mesh_fix << "\n";
}

void write_moving_phase_end(std::ostream& os, const MeshDeckOptions& opt, const std::string& name) {
  if (opt.samples && !opt.samples_all_phases) os << "undump samp\n" << kNeedSetup;
  os << "print \"CS_PHASE_END " << name << " time ${stepnow}\"\n";
}

void write_rising_feed_phase(std::ostream& os, const Experiment& e, const MeshDeck& d, const PhaseSpec& ph,
                             const std::string& pid, std::int64_t max_steps, const RisingFeed& feed,
                             const DeckRuns& runs) {
  const std::string& name = ph.name;
  os << "fix pts all particletemplate/sphere 15485863 atom_type 1 density constant " << num(e.particle.density)
     << " radius constant " << num(e.particle.radius()) << "\n"
     << "fix pdd all particledistribution/discrete 32452843 1 pts 1.0\n";
  const std::int64_t B = d.batch_steps, KB = feed.batches_per_move;
  const std::int64_t total_batches = (max_steps + B - 1) / B;
  const std::int64_t chunks = (total_batches + KB - 1) / KB;
  os << "variable nbase equal 0\nvariable nbat equal 0\n" << prime_seed_index(pid + "_s", d.insert_seed, chunks);
  os << "label " << pid << "_loop\n"
     << "print \"" << feed.marker << " ${stepnow} ${" << feed.bottom << "}\"\n";
  write_feed_insertion(os, e, feed, pid, B);
  write_feed_chunk(os, e, feed, pid, B, KB, total_batches, runs);
  os << "label " << pid << "_chunkend\n"
     << "variable nbase equal $(v_nbase+f_ins[1])\n"
     << "variable nbat equal $(v_nbat+v_" << pid << "_kb)\n"
     << "unfix ins\nregion feed delete\n"
     << kNeedSetup;
  // Our engine's rule: bottom = max(bottom, min(level, highest)).
  const std::string v = "v_" + feed.bottom;
  os << "variable " << feed.bottom << " equal $(" << deck_max(v, deck_min(feed.level, feed.highest)) << ")\n"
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

void write_mesh_deck_phases(std::ostream& os, MeshDeck& d, const Experiment& e, const MeshDeckPhases& phases,
                            const DeckRuns& runs) {
  const double dt = e.numerics.dt;
  bool feed_used = false;
  for (std::size_t i = 0; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    const std::string pid = "ph" + std::to_string(i);
    write_phase_start(os, i, ph);
    if (phases.at_start) phases.at_start(i);
    const std::int64_t max_steps = experiment::steps_in(ph.max_time, dt);
    const std::int64_t min_steps = std::llround(ph.min_time / dt);
    if (static_cast<int>(i) == phases.moving_index) {
      phases.moving(ph, pid, max_steps);
    } else if (ph.until == "charge_in") {
      require(!feed_used, "phases." + ph.name + ".until", "charge_in",
              "the LIGGGHTS deck has one " + phases.feed_word + ": only one phase may feed the charge");
      feed_used = true;
      phases.charge(ph, pid, max_steps);
    } else {
      write_plain_phase(os, ph, pid, max_steps, min_steps, d.check_steps, d.chunk_steps, e.at_rest, runs.emitter());
    }
    write_phase_end_state(os, ph.name, d.phase_dumps);
  }
}

void finish_mesh_deck(std::ostringstream& os, MeshDeck& d, const DeckRuns& runs) {
  if (runs.stopping()) os << "label cs_stop\n";
  os << "print \"CS_DONE ${stepnow}\"\n";
  d.text = os.str();
  write_file_atomic(d.input, d.text);
}

}  // namespace cs::liggghts
