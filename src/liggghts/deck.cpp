// cargoslip liggghts: the LIGGGHTS 3.8 deck writer (see deck.h).
#include "liggghts/deck.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "common/version.h"
#include "experiment/run_files.h"
#include "experiment/sequence.h"
#include "geometry/rig_walls.h"
#include "io/liggghts_dump.h"
#include "io/stl.h"

namespace cs::liggghts {
namespace fs = std::filesystem;
using experiment::Experiment;
using experiment::PhaseSpec;

std::vector<dem::WallGroup> experiment_walls(const Experiment& e) {
  if (e.kind == "rig") {
    auto w = geometry::build_rig_walls(e.rig, 1);
    return {w.walls, w.gate};
  }
  throw InputError("kind = \"" + e.kind + "\": the LIGGGHTS deck writer has no geometry for this kind (known: rig)");
}

static bool is_prime(std::int64_t n) {
  if (n < 2) return false;
  for (std::int64_t d = 2; d * d <= n; ++d)
    if (n % d == 0) return false;
  return true;
}

std::int64_t liggghts_seed(std::uint64_t seed) {
  // Bases 1000 apart: prime gaps below 2^31 are under 300, so distinct seeds get distinct primes.
  std::int64_t n = 1000003 + 1000 * static_cast<std::int64_t>(seed % 2000000ULL);
  while (!is_prime(n)) ++n;
  return n;
}

std::string phase_dump_name(const std::string& name) { return "phase_" + name + ".dump"; }

std::string deck_min(const std::string& a, const std::string& b) {
  return "((" + a + ")*((" + a + ")<=(" + b + "))+(" + b + ")*((" + a + ")>(" + b + ")))";
}
std::string deck_max(const std::string& a, const std::string& b) {
  return "((" + a + ")*((" + a + ")>=(" + b + "))+(" + b + ")*((" + a + ")<(" + b + ")))";
}

std::string prime_seed_index(const std::string& name, std::int64_t from, std::int64_t n) {
  std::string s = "variable " + name + " index";
  std::int64_t p = from;
  for (std::int64_t k = 0; k < n; ++k) {
    s += " " + std::to_string(p);
    for (++p; !is_prime(p); ++p) {
    }
  }
  return s + "\n";
}

std::string deck_number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}

const char* const kContactModel = "model hertz tangential history rolling_friction epsd2";
const char* const kDumpColumns = "id x y z vx vy vz omegax omegay omegaz radius";
const char* const kNeedSetup = "variable cs_pre string yes\n";

std::string run_line(const std::string& steps) {
  return "run " + steps + " pre ${cs_pre} post no\nvariable cs_pre string no\n";
}

std::string write_state_dump(const std::string& file) {
  return "write_dump all custom " + file + " " + kDumpColumns + "\n";
}

void write_material_section(std::ostream& os, const Experiment& e) {
  const auto& pm = e.particle_material;
  const auto& wm = e.wall_material;
  const double wall_mu_r = e.wall_rolling_from_particle ? pm.rolling_friction : wm.rolling_friction;
  require(pm.restitution > 0 && pm.restitution <= 1, "materials.particle.restitution", pm.restitution,
          "LIGGGHTS hertz needs a restitution in (0, 1]");
  require(wm.restitution > 0 && wm.restitution <= 1, "materials.wall.restitution", wm.restitution,
          "LIGGGHTS hertz needs a restitution in (0, 1]");
  require(!e.rolling_torque_in_tangent_plane, "materials.rolling_torque_frame", "\"tangent-plane\"",
          "LIGGGHTS 3.8's epsd2 keeps the stored rolling torque as stored: only \"liggghts-3.8\" runs on "
          "--engine liggghts");
  require(!e.wall_spin_subtracted, "materials.rolling_at_walls", "\"relative-spin\"",
          "LIGGGHTS 3.8 takes a wall contact's relative rotation as the particle's own spin: only "
          "\"particle-spin\" runs on --engine liggghts");
  auto num = deck_number;
  // Material: Table 2 / section 5.2 values from the experiment file.
  os << "# material (particle-particle from materials.particle, particle-wall from materials.wall)\n";
  os << "fix m1 all property/global youngsModulus peratomtype " << num(pm.youngs_modulus) << " "
     << num(wm.youngs_modulus) << "\n";
  os << "fix m2 all property/global poissonsRatio peratomtype " << num(pm.poisson_ratio) << " "
     << num(wm.poisson_ratio) << "\n";
  auto pair = [&](const char* id, const char* name, double pp, double pw) {
    os << "fix " << id << " all property/global " << name << " peratomtypepair 2 " << num(pp) << " " << num(pw) << " "
       << num(pw) << " " << num(pw) << "\n";
  };
  pair("m3", "coefficientRestitution", pm.restitution, wm.restitution);
  pair("m4", "coefficientFriction", pm.friction, wm.friction);
  pair("m5", "coefficientRollingFriction", pm.rolling_friction, wall_mu_r);
  os << "pair_style gran " << kContactModel << "\npair_coeff * *\n\n";
  os << "timestep " << num(e.numerics.dt) << "\n";
  const double g = e.numerics.gravity.norm();
  if (g > 0) {
    const dem::Vec3 u = e.numerics.gravity / g;
    os << "fix gravi all gravity " << num(g) << " vector " << num(u.x()) << " " << num(u.y()) << " " << num(u.z())
       << "\n";
  }
  os << "\n";
}

void write_deck_head(std::ostream& os, const Experiment& e, const std::string& kind, const std::string& case_what,
                     const std::string& seed_note, bool periodic_y) {
  const auto& pm = e.particle_material;
  os << "# LIGGGHTS 3.8 input deck written by cargoslip " << version() << "\n"
     << "# experiment: " << e.name << " (" << e.source.string() << "), kind " << kind << "\n";
  if (!case_what.empty()) os << "# case: " << case_what << "\n";
  os << "# mu_s = " << deck_number(pm.friction) << ", mu_r = " << deck_number(pm.rolling_friction)
     << ", seed = " << e.seed << " (" << seed_note << ")\n"
     << "# Run: mpirun -np N liggghts -in in.cargoslip\n"
     << "# Atom type 1: particles; type 2: walls. Markers CS_* in the log are read back by cargoslip.\n\n";
  os << "atom_style granular\natom_modify map array\nboundary f " << (periodic_y ? "p" : "f")
     << " f\nnewton off\ncommunicate single vel yes\nunits si\n";
  if (periodic_y) os << "processors * 1 *  # a thin periodic slice: no cut across y\n";
  os << "\n";
  write_domain_section(os, e);
  write_material_section(os, e);
}

void write_domain_section(std::ostream& os, const Experiment& e) {
  auto num = deck_number;
  os << "region domain block " << num(e.domain.lo.x()) << " " << num(e.domain.hi.x()) << " " << num(e.domain.lo.y())
     << " " << num(e.domain.hi.y()) << " " << num(e.domain.lo.z()) << " " << num(e.domain.hi.z()) << " units box\n"
     << "create_box 2 domain\n";
  const double skin = e.numerics.skin > 0 ? e.numerics.skin : 0.5 * e.particle.radius();
  os << "neighbor " << num(skin) << " bin\nneigh_modify delay 0\n\n";
  os << "# runs set LIGGGHTS up (pre yes) only after a fix/unfix/region/dump change (see deck.h)\n" << kNeedSetup
     << "\n";
}

void write_timed_steps(std::ostream& os, const std::string& loop_id, const std::string& phase_name,
                       std::int64_t steps, std::int64_t check_steps, const RunEmitter& run) {
  const std::int64_t chunks = steps / check_steps, rest = steps % check_steps;
  if (chunks > 0) {
    os << "variable " << loop_id << "_i loop " << chunks << "\n" << "label " << loop_id << "_loop\n";
    run(check_steps);
    os << "print \"CS_CHECK " << phase_name << " ${stepnow} ${nbelow}\"\n"
       << "next " << loop_id << "_i\njump SELF " << loop_id << "_loop\n";
  }
  if (rest > 0) run(rest);
}

void write_at_rest_loop(std::ostream& os, const std::string& pid, const std::string& phase_name,
                        std::int64_t max_steps, std::int64_t min_steps, std::int64_t check_steps,
                        const experiment::AtRestRule& rule, const RunEmitter& run) {
  const std::int64_t chunks = max_steps / check_steps, rest = max_steps % check_steps;
  const std::int64_t min_chunks = (min_steps + check_steps - 1) / check_steps;
  os << "variable " << pid << "_i loop " << std::max<std::int64_t>(chunks, 1) << "\n"
     << "label " << pid << "_loop\n";
  run(chunks > 0 ? check_steps : max_steps);
  os << "print \"CS_CHECK " << phase_name << " ${stepnow} ${nbelow}\"\n"
     << "if \"${" << pid << "_i} >= " << min_chunks << " && $(c_vmean) < " << deck_number(rule.mean_speed)
     << " && $(c_vmax) < " << deck_number(rule.max_speed) << "\" then \"jump SELF " << pid << "_rest\"\n"
     << "next " << pid << "_i\njump SELF " << pid << "_loop\n";
  if (chunks > 0 && rest > 0) {
    run(rest);
    os << "print \"CS_CHECK " << phase_name << " ${stepnow} ${nbelow}\"\n";
  }
  os << "print \"CS_PHASE_END " << phase_name << " max_time ${stepnow}\"\n"
     << "jump SELF " << pid << "_end\n"
     << "label " << pid << "_rest\n"
     << "print \"CS_PHASE_END " << phase_name << " at_rest ${stepnow}\"\n"
     << "label " << pid << "_end\n";
}

void write_plain_phase(std::ostream& os, const PhaseSpec& ph, const std::string& pid, std::int64_t max_steps,
                       std::int64_t min_steps, std::int64_t check_steps, std::int64_t chunk_steps,
                       const experiment::AtRestRule& rule, const RunEmitter& run) {
  if (ph.until == "at_rest") {
    write_at_rest_loop(os, pid, ph.name, max_steps, min_steps, check_steps, rule, run);
  } else if (ph.until == "time") {
    write_timed_steps(os, pid, ph.name, max_steps, chunk_steps, run);
    os << "print \"CS_PHASE_END " << ph.name << " time ${stepnow}\"\n";
  } else {
    throw InputError("phases." + ph.name + ".until = \"" + ph.until + "\": no LIGGGHTS form for this rule");
  }
}

void write_phase_start(std::ostream& os, std::size_t i, const PhaseSpec& ph) {
  os << "# ---- phase " << i << " \"" << ph.name << "\" (until " << ph.until << ")\n";
  os << "print \"CS_PHASE_START " << ph.name << " ${stepnow}\"\n";
}

void write_phase_end_state(std::ostream& os, const std::string& phase_name, std::vector<std::string>& dumps) {
  const std::string dump = phase_dump_name(phase_name);
  dumps.push_back(dump);
  os << write_state_dump(dump) << "\n";
}

// ---------------------------------------------------------------- reading a run back
void open_run_place(RunPlace& place, const std::optional<fs::path>& out_dir, const experiment::Experiment& e,
                    const fs::path& source) {
  if (out_dir) {
    place.folder.emplace(*out_dir);
    place.deck_dir = place.folder->dir() / "liggghts";
    std::ostringstream hdr;
    hdr << "experiment as run by cargoslip " << version() << " on LIGGGHTS (from " << source.string() << ")\n"
        << "overrides applied: mu_s = " << e.particle_material.friction
        << ", mu_r = " << e.particle_material.rolling_friction << ", seed = " << e.seed;
    write_file_atomic(place.folder->dir() / "experiment.toml", experiment::to_toml(e, hdr.str()));
  } else {
    place.scratch.emplace();
    place.deck_dir = place.scratch->path;
  }
}

LiggghtsRun::LiggghtsRun(bool quiet, const std::optional<fs::path>& out_dir, const Experiment& e,
                         const fs::path& source)
    : tools(find_tools()), progress(!quiet) {
  open_run_place(place, out_dir, e, source);
}

RunLog run_deck(const Tools& tools, int np, const RunPlace& place, const fs::path& input, const Progress& progress,
                const std::string& what, std::size_t phases, std::string* log_text) {
  progress.event("[liggghts] mpirun -np " + std::to_string(np) + " liggghts -in " + input.string());
  const fs::path log_file = place.deck_dir / "log.liggghts", out_file = place.deck_dir / "liggghts.out";
  const ProcessResult pr = run_liggghts(tools, np, input, log_file, out_file);
  RunLog lg;
  if (fs::exists(log_file)) {
    const std::string text = read_file(log_file, "LIGGGHTS log");
    lg = parse_run_log_text(text);
    if (log_text) *log_text = text;
  }
  if (pr.exit_code != 0 || !lg.done) {
    std::string kept;
    if (place.folder) {  // keep the deck and log for a look (the run folder itself is not committed)
      fs::path failed = place.folder->final_path();
      failed += ".liggghts-failed";
      std::error_code ec;
      fs::remove_all(failed, ec);
      fs::rename(place.deck_dir, failed, ec);
      if (!ec) kept = " (deck and log kept in " + failed.string() + ")";
    }
    throw std::runtime_error("liggghts: the " + what + " failed (exit status " + std::to_string(pr.exit_code) +
                             "): " + (!lg.error.empty() ? lg.error : pr.output_tail) + kept);
  }
  progress.event("[liggghts] done: " + std::to_string(lg.particle_steps) + " particle-steps in " +
                 std::to_string(lg.loop_seconds) + " s loop time");
  require(lg.phases.size() == phases, "liggghts log", log_file.string(),
          "has " + std::to_string(lg.phases.size()) + " phases, the experiment " + std::to_string(phases));
  return lg;
}

ScratchDir::ScratchDir() {
  static std::atomic<int> counter{0};
  std::random_device rd;
  path = fs::temp_directory_path() / ("cargoslip-liggghts-" + std::to_string(::getpid()) + "-" +
                                      std::to_string(counter++) + "-" + std::to_string(rd() % 100000));
  fs::create_directories(path);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path, ec);
}

dem::Particles to_particles(const io::ParticleFrame& f, double density) {
  dem::Particles p;
  p.reserve(f.size());
  for (std::size_t i = 0; i < f.size(); ++i)
    p.add(f.id[i], f.x[i], f.has_velocity() ? f.v[i] : dem::Vec3::Zero(),
          f.has_angular_velocity() ? f.omega[i] : dem::Vec3::Zero(), f.radius[i], density, 0);
  return p;
}

DumpState read_dump_state(const fs::path& f, double dt, double density) {
  const io::DumpFrame fr = io::read_liggghts_dump(f, -1, dt);
  return {to_particles(fr.frame, density), fr.timestep};
}

std::string phase_at_step(const RunLog& lg, const Experiment& e, std::int64_t step) {
  std::string phase;
  for (std::size_t i = 0; i < lg.phases.size(); ++i)
    if (step > lg.phases[i].start_step || i == 0) phase = e.phases[i].name;
  return phase;
}

experiment::PhasePoint point_of(const dem::Particles& p, double time) {
  experiment::PhasePoint pt;
  pt.time = time;
  pt.particles = p.size();
  double sum_v = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double v2 = p.v[i].squaredNorm();
    const double I = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
    pt.kinetic_energy += 0.5 * p.mass[i] * v2 + 0.5 * I * p.omega[i].squaredNorm();
    const double s = std::sqrt(v2);
    sum_v += s;
    pt.max_speed = std::max(pt.max_speed, s);
  }
  pt.mean_speed = p.size() ? sum_v / double(p.size()) : 0;
  return pt;
}

std::int64_t dump_step(const fs::path& f) {
  // <name>.<step>.dump
  const std::string s = f.stem().string();
  const auto dot = s.rfind('.');
  return std::stoll(dot == std::string::npos ? s : s.substr(dot + 1));
}

std::vector<fs::path> dumps_by_step(const fs::path& dir) {
  std::vector<fs::path> v;
  if (fs::is_directory(dir))
    for (const auto& de : fs::directory_iterator(dir))
      if (de.path().extension() == ".dump") v.push_back(de.path());
  std::sort(v.begin(), v.end(), [](const fs::path& x, const fs::path& y) { return dump_step(x) < dump_step(y); });
  return v;
}

void append_dump_frames(experiment::SnapshotSeries& series, const fs::path& dir, double dt, double density) {
  for (const fs::path& f : dumps_by_step(dir)) {
    const io::DumpFrame d = io::read_liggghts_dump(f, -1, dt);
    if (d.frame.size() == 0) continue;
    series.write(to_particles(d.frame, density), double(d.timestep) * dt);
  }
}

experiment::PhaseRecord log_phase_record(const PhaseSpec& ph, const LogPhase& lp, const experiment::PhasePoint& start,
                                         const experiment::PhasePoint& end, double dt) {
  experiment::PhaseRecord r;
  r.name = ph.name;
  r.until = ph.until;
  r.end_reason = lp.end_reason;
  r.start = start;
  r.end = end;
  r.steps = lp.end_step - lp.start_step;
  r.particle_steps = lp.particle_steps;
  r.wall_seconds = lp.loop_seconds;
  if (ph.until == "charge_in" && lp.charge_in_step >= 0) r.charge_in_time = double(lp.charge_in_step) * dt;
  return r;
}

std::unique_ptr<experiment::SnapshotSeries> tidy_run_folder(const RunFolder& folder, nlohmann::json& extra_files,
                                                            const fs::path& deck_dir, double dt, double density,
                                                            bool snapshots, bool keep_deck) {
  std::unique_ptr<experiment::SnapshotSeries> series;
  if (snapshots) {
    series = std::make_unique<experiment::SnapshotSeries>(folder.dir());
    append_dump_frames(*series, deck_dir / "snapshots", dt, density);
  }
  std::error_code ec;
  fs::remove_all(deck_dir / "snapshots", ec);
  fs::remove_all(deck_dir / "samples", ec);
  if (keep_deck)
    extra_files = {{"liggghts_deck", "liggghts/in.cargoslip"}, {"liggghts_log", "liggghts/log.liggghts"}};
  else
    fs::remove_all(deck_dir, ec);
  return series;
}

nlohmann::json engine_json(const RunLog& lg, int np, std::int64_t insert_seed) {
  return {{"name", "liggghts"},
          {"version", lg.version},
          {"np", np},
          {"command", "mpirun -np " + std::to_string(np) + " liggghts -in in.cargoslip"},
          {"insert_seed", insert_seed},
          {"loop_seconds", lg.loop_seconds},
          {"particle_steps_note", "sum over LIGGGHTS runs of steps x atoms at each run's end"}};
}

namespace {

std::string num(double v) { return deck_number(v); }
const char* const kModel = kContactModel;

// A LIGGGHTS identifier from a name (letters, digits, underscore).
std::string ident(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  return o;
}


// A primitive wall for an axis-aligned plane, or InputError.
std::string primitive_plane(const dem::WallPlane& p, const std::string& where) {
  const dem::Vec3 n = p.normal.normalized();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(std::abs(n[a]) - 1.0) < 1e-12) {
      static const char* names[] = {"xplane", "yplane", "zplane"};
      return std::string(names[a]) + " " + num(p.point[a]);
    }
  }
  std::ostringstream os;
  os << where << " plane normal = (" << n.x() << ", " << n.y() << ", " << n.z() << ")";
  throw InputError(os.str() + ": LIGGGHTS primitive walls are axis-aligned planes only; give it as a polygon");
}

// The deck's folder and the step counts of its batches, checks and snapshots.
void set_up_deck(Deck& d, const Experiment& e, const fs::path& dir, const DeckOptions& opt) {
  d.dir = dir;
  d.input = dir / "in.cargoslip";
  fs::create_directories(dir);
  if (opt.snapshots) fs::create_directories(dir / "snapshots");
  const double dt = e.numerics.dt;
  d.batch_steps = experiment::steps_in(e.feed.batch_period, dt);
  d.check_steps = experiment::steps_in(e.at_rest.check_interval, dt);
  d.snapshot_steps = experiment::steps_in(e.snapshot_interval, dt);
  d.insert_seed = liggghts_seed(e.seed);
}

// The header comments, the box, the neighbour settings and the material.
void write_preamble(std::ostream& os, const Experiment& e, const Deck& d) {
  write_deck_head(os, e, e.kind, "", "LIGGGHTS insertion seed " + std::to_string(d.insert_seed));
}

// The wall groups' fixes: per group, primitive planes and one mesh of all its polygons. LIGGGHTS
// allows one mesh wall/gran fix: all meshes in it; removing a group's mesh redefines it with the
// others (their wall contacts' tangential history starts afresh).
class DeckWalls {
 public:
  // Each group's primitive walls and mesh (its STL written into dir, named in d.meshes).
  void write_groups(std::ostream& os, const std::vector<dem::WallGroup>& groups, const fs::path& dir, Deck& d) {
    for (const auto& gr : groups) {
      require(!gr.motion.moving(), "wall group", gr.name, "moving walls are not written by this deck writer yet");
      const std::string gid = ident(gr.name);
      os << "# wall group \"" << gr.name << "\"\n";
      for (std::size_t k = 0; k < gr.planes.size(); ++k) {
        const std::string fid = gid + "_p" + std::to_string(k);
        os << "fix " << fid << " all wall/gran " << kModel << " primitive type 2 "
           << primitive_plane(gr.planes[k], "wall group " + gr.name) << "\n";
        group_fixes_[gr.name].push_back(fid);
      }
      if (!gr.triangles.empty()) {
        const std::string stl = gid + ".stl";
        io::write_stl(dir / stl, gr.triangles, gid);
        d.meshes.push_back(stl);
        os << "fix " << gid << "_mesh all mesh/surface file " << stl << " type 2\n";
        group_meshes_[gr.name] = gid + "_mesh";
      }
    }
  }
  // The one mesh wall/gran fix of the meshes left (none if there are none).
  void write_mesh_wall(std::ostream& os) const {
    if (group_meshes_.empty()) return;
    os << "fix meshwalls all wall/gran " << kModel << " mesh n_meshes " << group_meshes_.size() << " meshes";
    for (const auto& [g, m] : group_meshes_) os << " " << m;
    os << "\n";
  }
  // A phase's remove_walls: unfix each group's walls (the mesh wall redefined without its mesh).
  void remove(std::ostream& os, const PhaseSpec& ph) {
    bool meshes_changed = false;
    for (const auto& w : ph.remove_walls) {
      auto it = group_fixes_.find(w);
      auto im = group_meshes_.find(w);
      require(it != group_fixes_.end() || im != group_meshes_.end(), "phases." + ph.name + ".remove_walls", w,
              "no such wall group (or removed already)");
      if (it != group_fixes_.end()) {
        for (const auto& fid : it->second) os << "unfix " << fid << "\n";
        group_fixes_.erase(it);
      }
      if (im != group_meshes_.end()) {
        if (!meshes_changed) os << "unfix meshwalls\n";
        meshes_changed = true;
        os << "unfix " << im->second << "\n";
        group_meshes_.erase(im);
      }
    }
    if (meshes_changed) write_mesh_wall(os);
    if (!ph.remove_walls.empty()) os << kNeedSetup;
  }

 private:
  std::map<std::string, std::vector<std::string>> group_fixes_;  // group -> primitive wall fix IDs
  std::map<std::string, std::string> group_meshes_;               // group -> its mesh fix ID
};

// Speeds for the at-rest rule; the bottom chamber's count for the discharge time; thermo and the
// snapshot dump.
void write_probes(std::ostream& os, const Experiment& e, const Deck& d, const DeckOptions& opt) {
  os << "variable vmag atom sqrt(vx*vx+vy*vy+vz*vz)\n"
     << "compute vmax all reduce max v_vmag\ncompute vmean all reduce ave v_vmag\n"
     << "variable stepnow equal step\n";
  if (e.kind == "rig")
    os << "region below_middle block INF INF INF INF INF " << num(e.rig.z_middle_floor) << " units box\n"
       << "variable nbelow equal count(all,below_middle)\n";
  else
    os << "variable nbelow equal 0\n";
  os << "thermo_style custom step atoms ke c_vmean c_vmax\nthermo_modify lost ignore norm no\n"
     << "thermo " << d.check_steps << "\n";
  if (opt.snapshots)
    os << "dump snap all custom " << d.snapshot_steps << " " << d.snapshot_pattern << " " << kDumpColumns << "\n";
  os << "\n";
}

// The fill phase (until = "charge_in"): the feed's particle template, distribution, insertion
// region and fix insert/rate/region, run in chunks of one insertion period until the charge is in.
void write_charge_phase(std::ostream& os, const Experiment& e, const Deck& d, const PhaseSpec& ph,
                        const std::string& pid, std::int64_t max_steps, const RunEmitter& chunk_run) {
  const auto& f = e.feed;
  const std::size_t n_charge = e.charge_particles();
  const double r = e.particle.radius();
  os << "fix pts all particletemplate/sphere 15485863 atom_type 1 density constant " << num(e.particle.density)
     << " radius constant " << num(r) << "\n";
  os << "fix pdd all particledistribution/discrete 32452843 1 pts 1.0\n";
  os << "region feed block " << num(f.region.lo.x()) << " " << num(f.region.hi.x()) << " " << num(f.region.lo.y())
     << " " << num(f.region.hi.y()) << " " << num(f.region.lo.z()) << " " << num(f.region.hi.z()) << " units box\n";
  os << "fix ins all insert/rate/region seed " << d.insert_seed << " distributiontemplate pdd verbose no"
     << " nparticles " << n_charge << " massrate " << num(f.mass_rate) << " insert_every " << d.batch_steps
     << " overlapcheck yes all_in yes maxattempt " << std::max<std::int64_t>(1, f.max_attempts) << " vel constant "
     << num(f.velocity.x()) << " " << num(f.velocity.y()) << " " << num(f.velocity.z()) << " omega constant "
     << num(f.angular_velocity.x()) << " " << num(f.angular_velocity.y()) << " " << num(f.angular_velocity.z())
     << " region feed ntry_mc 100000\n";
  os << "variable ninserted equal f_ins[1]\n" << kNeedSetup;
  // Chunks of one insertion period: the k-th chunk's first step inserts batch k, so the
  // check after that step sees the charge in at the step it went in (as our engine does).
  const std::int64_t chunks = (max_steps + d.batch_steps - 1) / d.batch_steps;
  os << "variable " << pid << "_i loop " << chunks << "\n"
     << "label " << pid << "_loop\n";
  chunk_run(1);
  os << "if \"${ninserted} >= " << n_charge << "\" then \"jump SELF " << pid << "_charged\"\n";
  if (d.batch_steps > 1) chunk_run(d.batch_steps - 1);
  os << "next " << pid << "_i\njump SELF " << pid << "_loop\n"
     << "print \"CS_PHASE_END " << ph.name << " max_time ${stepnow}\"\n"
     << "jump SELF " << pid << "_end\n"
     << "label " << pid << "_charged\n"
     << "print \"CS_CHARGE_IN " << ph.name << " ${stepnow}\"\n";
  const std::int64_t extra = std::llround(ph.extra_time / e.numerics.dt);
  if (extra > 0) chunk_run(extra);
  os << "print \"CS_PHASE_END " << ph.name << " charge_in ${stepnow}\"\n"
     << "label " << pid << "_end\n"
     << "print \"CS_INSERTED ${ninserted}\"\n"
     << "unfix ins\n"
     << kNeedSetup;
}

// The phases in order: each one's wall removals, its stop rule, and the dump of its end state
// (named in d.phase_dumps).
void write_phases(std::ostream& os, Deck& d, const Experiment& e, DeckWalls& walls) {
  const double dt = e.numerics.dt;
  bool feed_used = false;
  const RunEmitter chunk_run = [&](std::int64_t n) { os << run_line(std::to_string(n)); };
  for (std::size_t i = 0; i < e.phases.size(); ++i) {
    const PhaseSpec& ph = e.phases[i];
    const std::string pid = "ph" + std::to_string(i);
    write_phase_start(os, i, ph);
    walls.remove(os, ph);
    const std::int64_t max_steps = experiment::steps_in(ph.max_time, dt);
    const std::int64_t min_steps = std::llround(ph.min_time / dt);
    if (ph.until == "charge_in") {
      require(!feed_used, "phases." + ph.name + ".until", "charge_in",
              "the LIGGGHTS deck has one feed: only one phase may feed the charge");
      feed_used = true;
      write_charge_phase(os, e, d, ph, pid, max_steps, chunk_run);
    } else {
      write_plain_phase(os, ph, pid, max_steps, min_steps, d.check_steps, d.check_steps, e.at_rest, chunk_run);
    }
    write_phase_end_state(os, ph.name, d.phase_dumps);
  }
}

// An acceptance check: the same set-up, then only the first steps of the first phase (its loop
// replaced by one short run).
std::string first_steps_only(const std::string& text, std::int64_t stop_after_steps) {
  const auto cut = text.find("# ---- phase 1 ");
  std::string head = text.substr(0, cut == std::string::npos ? text.size() : cut);
  const auto loop = head.find("variable ph0_i loop");
  if (loop != std::string::npos) head = head.substr(0, loop);
  head += run_line(std::to_string(stop_after_steps)) + "print \"CS_DONE ${stepnow}\"\n";
  return head;
}

}  // namespace

Deck write_deck(const Experiment& e, const fs::path& dir, const DeckOptions& opt) {
  // The same checks as our engine's scenario (time step, walls, materials).
  (void)experiment::build_scenario(e, 1);
  const auto groups = experiment_walls(e);
  require(!e.phases.empty(), "phases.sequence", "[]", "no phases");

  Deck d;
  set_up_deck(d, e, dir, opt);
  std::ostringstream os;
  write_preamble(os, e, d);
  DeckWalls walls;
  walls.write_groups(os, groups, dir, d);
  walls.write_mesh_wall(os);
  os << "\nfix integr all nve/sphere\n\n";
  write_probes(os, e, d, opt);
  write_phases(os, d, e, walls);
  os << "print \"CS_DONE ${stepnow}\"\n";
  d.text = os.str();
  if (opt.stop_after_steps >= 0) d.text = first_steps_only(d.text, opt.stop_after_steps);
  write_file_atomic(d.input, d.text);
  return d;
}

}  // namespace cs::liggghts
