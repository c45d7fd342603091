// cargoslip experiment: reading and checking experiment files (see experiment.h).
#include "experiment/experiment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "experiment/toml_reader.h"

namespace cs::experiment {
using dem::Vec3;

double ParticleSpec::mass() const { return density * dem::kPi * diameter * diameter * diameter / 6.0; }

std::size_t Experiment::charge_particles() const {
  return static_cast<std::size_t>(std::llround(feed.charge_mass / particle.mass()));
}

int Experiment::phase_index(const std::string& n) const {
  for (std::size_t i = 0; i < phases.size(); ++i)
    if (phases[i].name == n) return static_cast<int>(i);
  return -1;
}


void read_file_head(TableReader& root, Experiment& e, const std::string& kind, const std::string& kind_rule) {
  e.schema = root.integer("schema");
  require(e.schema == kSchemaVersion, "schema", e.schema, "this cargoslip reads schema " + std::to_string(kSchemaVersion));
  e.kind = root.string("kind");
  require(e.kind == kind, "kind", "\"" + e.kind + "\"", kind_rule);
  e.name = root.string("name");
  require(!e.name.empty(), "name", "\"\"", "must not be empty");
  e.description = root.string_or("description", "");
}

std::vector<std::string> read_reductions(TableReader& root, const std::vector<std::string>& known) {
  std::vector<std::string> reductions = root.strings_or("reductions", {});
  std::string listed;
  for (const auto& k : known) listed += std::string(listed.empty() ? "" : ", ") + "\"" + k + "\"";
  for (const auto& r : reductions)
    require(std::find(known.begin(), known.end(), r) != known.end(), "reductions", "\"" + r + "\"",
            "known reductions: " + listed);
  return reductions;
}

Box read_domain(TableReader& root) {
  auto t = root.table("domain");
  const Box b = read_box(t, "lo", "hi");
  t.finish();
  return b;
}

Box read_box(TableReader& t, const std::string& lo_key, const std::string& hi_key) {
  Box b{t.vec3(lo_key), t.vec3(hi_key)};
  for (int k = 0; k < 3; ++k)
    require(b.lo[k] < b.hi[k], t.path(hi_key), vec_text(b.hi),
            "must exceed " + t.path(lo_key) + " = " + vec_text(b.lo) + " in every component");
  return b;
}

dem::Material read_material(TableReader t, const std::string& name, bool allow_particle_rolling,
                                   bool* rolling_from_particle) {
  dem::Material m;
  m.name = name;
  m.youngs_modulus = t.number("youngs_modulus");
  m.poisson_ratio = t.number("poisson_ratio");
  m.restitution = t.number("restitution");
  m.friction = t.number("friction");
  if (allow_particle_rolling && t.is_string("rolling_friction")) {
    std::string s = t.string("rolling_friction");
    require(s == "particle", t.path("rolling_friction"), "\"" + s + "\"", "must be a number or \"particle\"");
    *rolling_from_particle = true;
    m.rolling_friction = 0;
  } else {
    m.rolling_friction = t.number("rolling_friction");
    if (rolling_from_particle) *rolling_from_particle = false;
  }
  t.finish();
  require_positive(m.youngs_modulus, t.path("youngs_modulus"));
  require(m.poisson_ratio >= 0 && m.poisson_ratio < 0.5, t.path("poisson_ratio"), m.poisson_ratio,
          "must be in [0, 0.5)");
  require(m.restitution > 0 && m.restitution <= 1, t.path("restitution"), m.restitution, "must be in (0, 1]");
  require(m.friction >= 0, t.path("friction"), m.friction, "must be >= 0");
  require(m.rolling_friction >= 0, t.path("rolling_friction"), m.rolling_friction, "must be >= 0");
  return m;
}

static RigDimensions read_rig_geometry(TableReader t) {
  RigDimensions d;
  d.x_left = t.number("x_left");
  d.x_right = t.number("x_right");
  d.y_front = t.number("y_front");
  d.y_back = t.number("y_back");
  d.z_floor = t.number("z_floor");
  d.z_middle_floor = t.number("z_middle_floor");
  d.z_middle_top = t.number("z_middle_top");
  d.gate_x = t.pair("gate_x");
  d.hopper_left_top = t.pair("hopper_left_top");
  d.hopper_left_bottom = t.pair("hopper_left_bottom");
  d.hopper_right_top = t.pair("hopper_right_top");
  d.hopper_right_bottom = t.pair("hopper_right_bottom");
  t.finish();
  validate(d, "geometry");
  return d;
}

double feed_residence_time(const FeedSpec& f, const Vec3& g) {
  const double h = f.region.hi.z() - f.region.lo.z();
  const double v = -f.velocity.z(), a = -g.z();  // downward speed and acceleration
  if (v < 0 || a < 0 || (v == 0 && a == 0)) return std::numeric_limits<double>::infinity();
  if (a == 0) return h / v;
  return (-v + std::sqrt(v * v + 2 * a * h)) / a;  // h = v t + a t^2 / 2
}

PhaseSpec read_phase(TableReader t, const std::string& name) {
  PhaseSpec p;
  p.name = name;
  p.until = t.string("until");
  p.max_time = t.number("max_time");
  require_positive(p.max_time, t.path("max_time"));
  p.remove_walls = t.strings_or("remove_walls", {});
  if (p.until == "charge_in") {
    p.extra_time = t.number_or("extra_time", 0.0);
    require(p.extra_time >= 0, t.path("extra_time"), p.extra_time, "must be >= 0");
  } else if (p.until == "at_rest") {
    p.min_time = t.number_or("min_time", 0.0);
    require(p.min_time >= 0 && p.min_time <= p.max_time, t.path("min_time"), p.min_time,
            "must be in [0, max_time]");
  } else if (p.until != "time") {
    throw InputError(t.path("until") + " = \"" + p.until + "\": must be \"charge_in\", \"at_rest\" or \"time\"");
  }
  t.finish();
  return p;
}

Numerics read_numerics(TableReader t) {
  Numerics n;
  n.dt = t.number("dt");
  n.skin = t.number("skin");
  n.gravity = t.vec3("gravity");
  n.allow_unsafe_dt = t.has("allow_unsafe_dt") ? t.boolean("allow_unsafe_dt") : false;
  t.finish();
  require_positive(n.dt, "numerics.dt");
  return n;
}

AtRestRule read_at_rest(TableReader t, double dt) {
  AtRestRule a;
  a.mean_speed = t.number("mean_speed");
  a.max_speed = t.number("max_speed");
  a.check_interval = t.number("check_interval");
  t.finish();
  require_positive(a.mean_speed, "at_rest.mean_speed");
  require_positive(a.max_speed, "at_rest.max_speed");
  require_positive(a.check_interval, "at_rest.check_interval");
  require(a.check_interval >= dt, "at_rest.check_interval", a.check_interval, "must be at least numerics.dt");
  return a;
}

void read_output_and_run(TableReader& root, Experiment& e) {
  {
    auto t = root.table("output");
    e.snapshot_interval = t.number("snapshot_interval");
    t.finish();
    require_positive(e.snapshot_interval, "output.snapshot_interval");
  }
  auto t = root.table("run");
  const std::int64_t seed = t.integer("seed");
  require(seed >= 0, "run.seed", seed, "must be >= 0");
  e.seed = static_cast<std::uint64_t>(seed);
  const std::int64_t th = t.integer("threads");
  require(th >= 0 && th <= 1024, "run.threads", th, "must be in [0, 1024] (0: OpenMP default)");
  e.threads = static_cast<int>(th);
  t.finish();
}

std::vector<PhaseSpec> read_phase_sequence(TableReader t) {
  std::vector<PhaseSpec> phases;
  auto seq = t.strings("sequence");
  require(!seq.empty(), "phases.sequence", "[]", "must name at least one phase");
  for (const auto& n : seq) {
    require(t.has(n), "phases.sequence", "\"" + n + "\"", "no table [phases." + n + "]");
    for (const auto& p : phases) require(p.name != n, "phases.sequence", "\"" + n + "\"", "named twice");
    phases.push_back(read_phase(t.table(n), n));
  }
  t.finish();  // a [phases.X] not in the sequence is an unknown key
  int charge_phases = 0;
  for (const auto& p : phases) charge_phases += p.until == "charge_in";
  require(charge_phases == 1, "phases.sequence", charge_phases, "exactly one phase must have until = \"charge_in\"");
  return phases;
}

// An optional key naming one of two choices: false for `first` (the default where the key is
// absent), true for `second`; anything else an InputError naming the key and both choices.
static bool second_of_two(TableReader& t, const std::string& key, const std::string& first,
                          const std::string& second) {
  const std::string v = t.string_or(key, first);
  require(v == first || v == second, t.path(key), "\"" + v + "\"",
          "must be \"" + first + "\" or \"" + second + "\"");
  return v == second;
}

void read_particle_and_materials(TableReader& root, Experiment& e) {
  {
    auto t = root.table("particle");
    e.particle.diameter = t.number("diameter");
    e.particle.density = t.number("density");
    t.finish();
    require_positive(e.particle.diameter, "particle.diameter");
    require_positive(e.particle.density, "particle.density");
  }
  auto mats = root.table("materials");
  e.particle_material = read_material(mats.table("particle"), "particle", false, nullptr);
  e.particle_material.density = e.particle.density;
  e.wall_material = read_material(mats.table("wall"), "wall", true, &e.wall_rolling_from_particle);
  e.wall_material.density = e.particle.density;  // unused by walls
  // EPSD2's stored rolling torque (src/dem/contact_model.h, Epsd2Rolling): "liggghts-3.8" keeps it
  // as stored (LIGGGHTS 3.8, the default); "tangent-plane" turns it into the contact's current
  // tangent plane first, so that a grain cannot spin up about a contact whose normal turns.
  e.rolling_torque_in_tangent_plane = second_of_two(mats, "rolling_torque_frame", "liggghts-3.8", "tangent-plane");
  // A particle-wall contact's relative rotation: "particle-spin" (LIGGGHTS 3.8, the default: the
  // particle's own spin, a wall's rotation unseen) or "relative-spin" (the particle's spin less the
  // wall's, so that a grain turning with a rotating hold or box does not wind its rolling spring).
  e.wall_spin_subtracted = second_of_two(mats, "rolling_at_walls", "particle-spin", "relative-spin");
  mats.finish();
}

Experiment parse_experiment(const std::string& text, const std::string& source_name) {
  Experiment e;
  e.table = parse_toml(text, source_name);
  TableReader root(e.table, "");
  read_file_head(root, e, "rig", "unknown experiment kind (known: \"rig\")");

  e.domain = read_domain(root);
  e.rig = read_rig_geometry(root.table("geometry"));
  read_particle_and_materials(root, e);
  {
    auto t = root.table("feed");
    e.feed.region = read_box(t, "region_lo", "region_hi");
    e.feed.mass_rate = t.number("mass_rate");
    e.feed.charge_mass = t.number("charge_mass");
    e.feed.velocity = t.vec3("velocity");
    e.feed.angular_velocity = t.vec3("angular_velocity");
    e.feed.batch_period = t.number("batch_period");
    e.feed.max_attempts = t.integer("max_attempts");
    t.finish();
    require_positive(e.feed.mass_rate, "feed.mass_rate");
    require_positive(e.feed.charge_mass, "feed.charge_mass");
    require_positive(e.feed.batch_period, "feed.batch_period");
    require(e.feed.max_attempts > 0, "feed.max_attempts", e.feed.max_attempts, "must be positive");
  }
  e.numerics = read_numerics(root.table("numerics"));
  e.at_rest = read_at_rest(root.table("at_rest"), e.numerics.dt);
  e.phases = read_phase_sequence(root.table("phases"));
  for (const auto& p : e.phases)
    for (const auto& w : p.remove_walls)
      require(w == "gate", "phases." + p.name + ".remove_walls", "\"" + w + "\"",
              "unknown wall group (the rig has \"gate\")");
  read_output_and_run(root, e);
  root.finish();

  // Cross-checks: everything inside the domain, the feed able to place its batches.
  const Box rig_box{Vec3(e.rig.x_left, e.rig.y_front, e.rig.z_floor),
                    Vec3(e.rig.x_right, e.rig.y_back, std::max(e.rig.hopper_left_top[1], e.rig.hopper_right_top[1]))};
  require(e.domain.contains(rig_box), "domain", vec_text(e.domain.lo) + " .. " + vec_text(e.domain.hi),
          "must contain the rig " + vec_text(rig_box.lo) + " .. " + vec_text(rig_box.hi));
  require(e.domain.contains(e.feed.region), "feed.region_lo/region_hi",
          vec_text(e.feed.region.lo) + " .. " + vec_text(e.feed.region.hi),
          "the insertion region lies outside the domain " + vec_text(e.domain.lo) + " .. " + vec_text(e.domain.hi));
  for (int k = 0; k < 3; ++k)
    require(e.feed.region.hi[k] - e.feed.region.lo[k] >= e.particle.diameter, "feed.region_hi",
            vec_text(e.feed.region.hi), "the insertion region must be at least one particle diameter wide in x, y and z");
  const double mp = e.particle.mass();
  require(e.feed.charge_mass >= mp, "feed.charge_mass", e.feed.charge_mass, "is less than one particle");
  const double batch_mass = e.feed.mass_rate * e.feed.batch_period;
  const double per_batch = std::ceil(batch_mass / mp);
  const double residence = feed_residence_time(e.feed, e.numerics.gravity);
  const double batches_total = std::ceil(e.feed.charge_mass / batch_mass);
  const double resident = std::min(batches_total, std::ceil(residence / e.feed.batch_period) + 1);
  const double vp = mp / e.particle.density;
  const double fraction = per_batch * resident * vp / e.feed.region.volume();
  // Random sequential addition of spheres jams near a packing fraction of 0.38; above 0.3
  // a batch cannot be placed reliably without overlap.
  if (fraction > 0.3) {
    std::ostringstream os;
    os << "feed.mass_rate = " << e.feed.mass_rate << ": the insertion region (" << e.feed.region.volume()
       << " m^3) is too small for the rate: batches of " << per_batch << " particles every " << e.feed.batch_period
       << " s stay about " << residence << " s in it, so about " << resident * per_batch
       << " particles would share it (packing fraction " << fraction
       << " > 0.3, the most random placement achieves without overlap)";
    throw InputError(os.str());
  }
  return e;
}

Experiment read_experiment(const std::filesystem::path& path) {
  Experiment e = parse_experiment(read_file(path, "experiment file"), path.string());
  e.source = path;
  return e;
}

std::string to_toml(const Experiment& e, const std::string& header) {
  std::ostringstream os;
  if (!header.empty()) {
    std::istringstream in(header);
    for (std::string line; std::getline(in, line);) os << "# " << line << "\n";
    os << "\n";
  }
  os << toml::toml_formatter{e.table};
  os << "\n";
  return os.str();
}

void set_table_number(Experiment& e, const std::string& dotted, double value) {
  toml::table* t = &e.table;
  std::size_t start = 0;
  for (;;) {
    std::size_t dot = dotted.find('.', start);
    std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      t->insert_or_assign(key, value);
      return;
    }
    toml::table* next = (*t)[key].as_table();
    if (!next) throw std::logic_error("set_table_number: no table " + key + " in " + dotted);
    t = next;
    start = dot + 1;
  }
}

}  // namespace cs::experiment
