// cargoslip experiment: reading hold experiment files and material files (see hold_experiment.h).
#include "experiment/hold_experiment.h"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "common/error.h"
#include "common/files.h"
#include "experiment/toml_reader.h"

namespace cs::experiment {
using dem::Vec3;

// ---------------------------------------------------------------- roll profile
double RollProfile::angle(double tau) const {
  if (!(tau > 0) || tau >= out_time + back_time) return 0;
  if (profile == "sinusoid") {
    if (tau < out_time) return 0.5 * amplitude * (1 - std::cos(dem::kPi * tau / out_time));
    return 0.5 * amplitude * (1 + std::cos(dem::kPi * (tau - out_time) / back_time));
  }
  if (tau < out_time) return amplitude * tau / out_time;
  return amplitude * (1 - (tau - out_time) / back_time);
}

double RollProfile::rate(double tau) const {
  if (!(tau > 0) || tau >= out_time + back_time) return 0;
  if (profile == "sinusoid") {
    if (tau < out_time) return 0.5 * amplitude * dem::kPi / out_time * std::sin(dem::kPi * tau / out_time);
    return -0.5 * amplitude * dem::kPi / back_time * std::sin(dem::kPi * (tau - out_time) / back_time);
  }
  return tau < out_time ? amplitude / out_time : -amplitude / back_time;
}

// ---------------------------------------------------------------- helpers

static geometry::HoldDimensions read_hold_geometry(TableReader t, double* slice_length) {
  geometry::HoldDimensions d;
  d.length = t.number("length");
  d.breadth = t.number("breadth");
  d.tank_top_width = t.number("tank_top_width");
  d.hopper_top_z = t.number("hopper_top_z");
  d.side_top_z = t.number("side_top_z");
  d.hatch_z = t.number("hatch_z");
  d.hatch_width = t.number("hatch_width");
  d.roll_axis_x = t.number("roll_axis_x");
  d.roll_axis_z = t.number("roll_axis_z");
  const std::string fa = t.string("fore_aft");
  if (fa == "bulkheads") {
    d.bulkheads = true;
    *slice_length = 0;
  } else if (fa == "periodic") {
    d.bulkheads = false;
    *slice_length = t.number("slice_length");
    require_positive(*slice_length, "geometry.slice_length");
    require(*slice_length <= d.length, "geometry.slice_length", *slice_length, "must not exceed geometry.length");
  } else {
    throw InputError("geometry.fore_aft = \"" + fa + "\": must be \"bulkheads\" or \"periodic\"");
  }
  t.finish();
  geometry::validate(d, "geometry");
  return d;
}

bool is_hold_experiment_text(const std::string& text) {
  try {
    toml::table t = toml::parse(text);
    auto k = t["kind"].value<std::string>();
    return k && *k == "hold";
  } catch (...) {
    return false;
  }
}

// [loading]: the source (stream or line) and the stream's rate, charge, velocity and region. The
// geometry (hatch, fore-aft) and the particle are read before it.
static HoldLoading read_loading(TableReader t, const HoldExperiment& h) {
  HoldLoading L;
  L.source = t.string("source");
  if (L.source == "stream") {
    L.stream_radius = t.number("stream_radius");
    require_positive(L.stream_radius, "loading.stream_radius");
  } else if (L.source == "line") {
    L.line_half_width = t.number("line_half_width");
    require_positive(L.line_half_width, "loading.line_half_width");
  } else {
    throw InputError("loading.source = \"" + L.source + "\": must be \"stream\" or \"line\"");
  }
  L.mass_rate = t.number("mass_rate");
  L.charge_mass = t.number("charge_mass");
  L.velocity = t.vec3("velocity");
  L.region_height = t.number("region_height");
  L.clearance = t.number("clearance");
  L.batch_period = t.number("batch_period");
  L.max_attempts = t.integer("max_attempts");
  t.finish();
  require_positive(L.mass_rate, "loading.mass_rate");
  require_positive(L.charge_mass, "loading.charge_mass");
  require_positive(L.region_height, "loading.region_height");
  require(L.clearance >= 0, "loading.clearance", L.clearance, "must be >= 0");
  require_positive(L.batch_period, "loading.batch_period");
  require(L.max_attempts > 0, "loading.max_attempts", L.max_attempts, "must be positive");
  require(L.clearance + L.region_height <= h.geometry.hatch_z, "loading.clearance", L.clearance,
          "clearance + region_height must not exceed the hatch (geometry.hatch_z = " +
              std::to_string(h.geometry.hatch_z) + ")");
  if (L.source == "line")
    require(h.periodic(), "loading.source", "\"line\"", "a line source needs geometry.fore_aft = \"periodic\"");
  // A grain must fit in the stream (the source's half width for a line): its centre is kept a
  // radius inside the stream's edge.
  const double d = h.base.particle.diameter;
  if (L.source == "stream")
    require(d <= L.stream_radius, "loading.stream_radius", L.stream_radius,
            "is smaller than the grain (particle.diameter = " + number_text(d) + " m): a grain must fit in the stream");
  else
    require(d <= L.line_half_width, "loading.line_half_width", L.line_half_width,
            "is smaller than the grain (particle.diameter = " + number_text(d) +
                " m): a grain must fit in the line source");
  return L;
}

// [roll]: the profile, amplitude and legs; its phase must follow the loading phase and be long
// enough for the roll out.
static RollProfile read_roll(TableReader t, const Experiment& e) {
  RollProfile r;
  r.phase = t.string("phase");
  r.profile = t.string("profile");
  require(r.profile == "constant" || r.profile == "sinusoid", "roll.profile", "\"" + r.profile + "\"",
          "must be \"constant\" or \"sinusoid\"");
  const double a = t.number("amplitude_deg");
  require(a > 0 && a < 60, "roll.amplitude_deg", a, "must be in (0, 60) degrees");
  r.amplitude = dem::deg2rad(a);
  r.out_time = t.number("out_time");
  r.back_time = t.number("back_time");
  t.finish();
  require_positive(r.out_time, "roll.out_time");
  require_positive(r.back_time, "roll.back_time");
  const int k = e.phase_index(r.phase);
  require(k >= 0, "roll.phase", "\"" + r.phase + "\"", "no such phase in phases.sequence");
  int charge_index = 0;
  for (std::size_t i = 0; i < e.phases.size(); ++i)
    if (e.phases[i].until == "charge_in") charge_index = static_cast<int>(i);
  require(k > charge_index, "roll.phase", "\"" + r.phase + "\"", "must come after the loading phase");
  require(e.phases[k].max_time >= r.out_time, "phases." + r.phase + ".max_time", e.phases[k].max_time,
          "must be at least roll.out_time (the roll out must finish)");
  return r;
}

// [slip]: the slip rule and the failure surface's distance.
static HoldSlipSpec read_slip(TableReader t) {
  HoldSlipSpec s;
  s.speed = t.number("speed");
  s.mass_fraction = t.number("mass_fraction");
  s.duration = t.number("duration");
  s.moved_distance = t.number("moved_distance");
  t.finish();
  require_positive(s.speed, "slip.speed");
  require(s.mass_fraction > 0 && s.mass_fraction < 1, "slip.mass_fraction", s.mass_fraction, "must be in (0, 1)");
  require(s.duration >= 0, "slip.duration", s.duration, "must be >= 0");
  require_positive(s.moved_distance, "slip.moved_distance");
  return s;
}

// The feed of the shared sequence: the loading region at its start (bottom `clearance` above the
// tank top; the hold run moves it up with the pile).
static void set_feed_from_loading(HoldExperiment& h) {
  Experiment& e = h.base;
  const HoldLoading& L = h.loading;
  FeedSpec& f = e.feed;
  const double z0 = L.clearance, z1 = L.clearance + L.region_height;
  if (L.source == "stream")
    f.region = {Vec3(-L.stream_radius, -L.stream_radius, z0), Vec3(L.stream_radius, L.stream_radius, z1)};
  else
    f.region = {Vec3(-L.line_half_width, e.domain.lo.y(), z0), Vec3(L.line_half_width, e.domain.hi.y(), z1)};
  f.mass_rate = L.mass_rate;
  f.charge_mass = L.charge_mass;
  f.velocity = L.velocity;
  f.angular_velocity = Vec3::Zero();
  f.batch_period = L.batch_period;
  f.max_attempts = L.max_attempts;
}

// The walls are the section's edges (tank top, hoppers, side shell, topside tanks up to the hatch
// coaming) swept along y; a point of the section turns on an arc about the roll axis, so each
// corner is checked at both ends of the roll (+-amplitude), upright, and wherever its arc is
// furthest out in x or z within the roll (the angle at which it passes level with the axis or
// straight above or below it).
static void check_domain_holds_the_roll(const HoldExperiment& h) {
  const Experiment& e = h.base;
  const auto& g = h.geometry;
  const double A = h.roll.amplitude;
  const Vec3 p(g.roll_axis_x, 0, g.roll_axis_z);
  for (const auto& q : geometry::hold_section(g)) {
    const double rx = q[0] - p.x(), rz = q[1] - p.z();
    std::vector<double> angles = {-A, 0.0, A};
    if (rx != 0 || rz != 0) {
      // Rotating by a about -y (anticlockwise looking forward) turns the corner's polar angle
      // phi = atan2(rz, rx) into phi + a: extremes in x at phi + a = 0, pi; in z at +-pi/2.
      const double phi = std::atan2(rz, rx);
      for (int k = -4; k <= 4; ++k) {
        const double a = k * 0.5 * dem::kPi - phi;
        if (a > -A && a < A) angles.push_back(a);
      }
    }
    for (double a : angles) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(a, -Vec3::UnitY()).toRotationMatrix();
      const Vec3 w = R * (Vec3(q[0], 0, q[1]) - p) + p;
      std::ostringstream why;
      why << "must contain the hold's section at every roll angle up to +-" << dem::rad2deg(A)
          << " deg (roll.amplitude_deg): the wall corner (" << q[0] << ", " << q[1] << ") reaches (" << w.x() << ", "
          << w.z() << ") at " << dem::rad2deg(a) << " deg";
      require(w.x() >= e.domain.lo.x() && w.x() <= e.domain.hi.x() && w.z() >= e.domain.lo.z() &&
                  w.z() <= e.domain.hi.z(),
              "domain.lo/hi", vec_text(e.domain.lo) + " .. " + vec_text(e.domain.hi), why.str());
    }
  }
}

// Cross-checks: the domain holds the hold at every roll angle, and the slice is the domain.
static void check_domain(const HoldExperiment& h) {
  const Experiment& e = h.base;
  const auto& g = h.geometry;
  if (h.periodic()) {
    const double ly = e.domain.hi.y() - e.domain.lo.y();
    require(std::fabs(ly - h.slice_length) < 1e-9 * std::max(1.0, ly), "domain.hi", vec_text(e.domain.hi),
            "a periodic slice's domain must span y over geometry.slice_length = " + std::to_string(h.slice_length));
  } else {
    require(e.domain.lo.y() <= -0.5 * g.length && e.domain.hi.y() >= 0.5 * g.length, "domain.lo/hi",
            vec_text(e.domain.lo) + " .. " + vec_text(e.domain.hi),
            "must contain the bulkheads at y = +-geometry.length/2");
  }
  check_domain_holds_the_roll(h);
}

// The loading region at its highest (top at the hatch) is inside the domain, the stream falls on
// the tank top, and the region holds the particles that are in it at once.
static void check_loading_region(const HoldExperiment& h) {
  const Experiment& e = h.base;
  const auto& g = h.geometry;
  const HoldLoading& L = h.loading;
  require(e.domain.hi.z() >= g.hatch_z, "domain.hi", vec_text(e.domain.hi), "must reach the hatch (geometry.hatch_z)");
  require(L.source == "line" || (L.stream_radius < 0.5 * g.tank_top_width), "loading.stream_radius", L.stream_radius,
          "the stream must fall on the tank top");
  // The region must hold the particles that are in it at once (random placement jams above ~0.3).
  const double mp = e.particle.mass();
  require(L.charge_mass >= mp, "loading.charge_mass", L.charge_mass, "is less than one particle");
  const double per_batch = std::ceil(L.mass_rate * L.batch_period / mp);
  const double residence = feed_residence_time(e.feed, e.numerics.gravity);
  const double resident = std::ceil(residence / L.batch_period) + 1;
  const double region_volume = L.source == "stream" ? dem::kPi * L.stream_radius * L.stream_radius * L.region_height
                                                    : e.feed.region.volume();
  const double fraction = per_batch * resident * (mp / e.particle.density) / region_volume;
  if (fraction > 0.3) {
    std::ostringstream os;
    os << "loading.mass_rate = " << L.mass_rate << ": the loading region (" << region_volume
       << " m^3) is too small for the rate: about " << resident * per_batch
       << " particles would share it (packing fraction " << fraction << " > 0.3)";
    throw InputError(os.str());
  }
}

HoldExperiment parse_hold_experiment(const std::string& text, const std::string& source_name) {
  HoldExperiment h;
  Experiment& e = h.base;
  e.table = parse_toml(text, source_name);
  TableReader root(e.table, "");
  read_file_head(root, e, "hold", "a hold experiment must have kind = \"hold\"");
  h.reductions = read_reductions(root, {"slice", "coarse", "fast_fill"});
  h.geometry = read_hold_geometry(root.table("geometry"), &h.slice_length);
  e.domain = read_domain(root);
  read_particle_and_materials(root, e);
  h.loading = read_loading(root.table("loading"), h);
  e.numerics = read_numerics(root.table("numerics"));
  e.at_rest = read_at_rest(root.table("at_rest"), e.numerics.dt);
  e.phases = read_phase_sequence(root.table("phases"));
  for (const auto& p : e.phases)
    require(p.remove_walls.empty(), "phases." + p.name + ".remove_walls", "[...]",
            "the hold has one wall group (\"hold\"), which stays");
  h.roll = read_roll(root.table("roll"), e);
  h.slip = read_slip(root.table("slip"));
  read_output_and_run(root, e);
  root.finish();

  set_feed_from_loading(h);
  check_domain(h);
  check_loading_region(h);
  return h;
}

HoldExperiment read_hold_experiment(const std::filesystem::path& path) {
  HoldExperiment h = parse_hold_experiment(read_file(path, "experiment file"), path.string());
  h.base.source = path;
  return h;
}

nlohmann::json HoldExperiment::describe_case() const {
  const Experiment& e = base;
  const double tph = loading.mass_rate * 3.6;  // kg/s -> t/h
  double settle = 0;
  bool after_load = false;
  for (const auto& p : e.phases) {
    if (p.until == "charge_in") {
      after_load = true;
      continue;
    }
    if (after_load && p.name != roll.phase) settle += p.max_time;
    if (p.name == roll.phase) break;
  }
  std::ostringstream what;
  what << (reductions.empty() ? "full case" : "REDUCED case") << ": " << e.charge_particles() << " spheres of "
       << e.particle.diameter * 1e3 << " mm (" << loading.charge_mass / 1e3 << " t), ";
  if (periodic())
    what << "a periodic fore-aft slice " << slice_length << " m long of the " << geometry.length
         << " m hold, fed by a line source (a ridge pile)";
  else
    what << "the whole " << geometry.length << " m hold with bulkheads, fed by a stream of radius "
         << loading.stream_radius << " m";
  what << ", loading at " << tph << " t/h, settle " << settle << " s, roll " << dem::rad2deg(roll.amplitude)
       << " deg in " << roll.out_time << " s and back in " << roll.back_time << " s (" << roll.profile << ")";
  nlohmann::json red = nlohmann::json::array();
  for (const auto& r : reductions) {
    if (r == "slice")
      red.push_back("slice: periodic fore-aft slice of " + std::to_string(slice_length) +
                    " m with a line source (the paper: the whole 20 m hold, central stream)");
    else if (r == "coarse")
      red.push_back("coarse: " + std::to_string(e.particle.diameter * 1e3) +
                    " mm spheres of the same mass per metre (the paper: 50 mm)");
    else if (r == "fast_fill")
      red.push_back("fast_fill: " + std::to_string(tph) + " t/h per " +
                    (periodic() ? "slice" : std::string("hold")) + ", settle " + std::to_string(settle) +
                    " s (the paper: 16,000 t/h for the hold, settle 5 s)");
  }
  return {{"name", e.name},
          {"full_scale", reductions.empty()},
          {"reductions", red},
          {"what", what.str()},
          {"description", e.description}};
}

// ---------------------------------------------------------------- material file
MaterialFile parse_material_file(const std::string& text, const std::string& source_name) {
  MaterialFile m;
  m.source = source_name;
  toml::table t = parse_toml(text, source_name);
  try {
    TableReader root(t, "");
    auto mat = root.table("material");
    {
      auto p = mat.table("particle");
      m.particle.name = "particle";
      m.particle.youngs_modulus = p.number("youngs_modulus");
      m.particle.poisson_ratio = p.number("poisson_ratio");
      m.density = p.number("density");
      m.particle.restitution = p.number("restitution");
      m.particle.friction = p.number("friction");
      m.particle.rolling_friction = p.number("rolling_friction");
      p.finish();
      require_positive(m.density, "material.particle.density");
      m.particle.density = m.density;
      dem::validate(m.particle);
    }
    {
      auto w = mat.table("wall");
      m.wall_friction = w.number("friction");
      m.wall_rolling_friction = w.number("rolling_friction");
      w.finish();
      require(m.wall_friction >= 0, "material.wall.friction", m.wall_friction, "must be >= 0");
      require(m.wall_rolling_friction >= 0, "material.wall.rolling_friction", m.wall_rolling_friction,
              "must be >= 0");
    }
    mat.finish();
    if (root.has("calibration")) {
      // Information only (how the material was obtained): kept as JSON, its keys free-form.
      (void)root.table("calibration");
      std::ostringstream os;
      os << toml::json_formatter{*t["calibration"].as_table()};
      m.calibration = nlohmann::json::parse(os.str());
    }
    root.finish();  // unknown keys are errors
  } catch (const InputError& err) {
    throw InputError("material file " + source_name + ": " + err.what());
  }
  return m;
}

MaterialFile read_material_file(const std::filesystem::path& path) {
  return parse_material_file(read_file(path, "material file"), path.string());
}

void apply_material(HoldExperiment& h, const MaterialFile& m) {
  Experiment& e = h.base;
  e.particle_material.youngs_modulus = m.particle.youngs_modulus;
  e.particle_material.poisson_ratio = m.particle.poisson_ratio;
  e.particle_material.restitution = m.particle.restitution;
  e.particle_material.friction = m.particle.friction;
  e.particle_material.rolling_friction = m.particle.rolling_friction;
  e.particle.density = m.density;
  e.particle_material.density = m.density;
  e.wall_material.density = m.density;
  e.wall_material.friction = m.wall_friction;
  e.wall_material.rolling_friction = m.wall_rolling_friction;
  e.wall_rolling_from_particle = false;
  set_table_number(e, "materials.particle.youngs_modulus", m.particle.youngs_modulus);
  set_table_number(e, "materials.particle.poisson_ratio", m.particle.poisson_ratio);
  set_table_number(e, "materials.particle.restitution", m.particle.restitution);
  set_table_number(e, "materials.particle.friction", m.particle.friction);
  set_table_number(e, "materials.particle.rolling_friction", m.particle.rolling_friction);
  set_table_number(e, "particle.density", m.density);
  set_table_number(e, "materials.wall.friction", m.wall_friction);
  set_table_number(e, "materials.wall.rolling_friction", m.wall_rolling_friction);
}

}  // namespace cs::experiment
