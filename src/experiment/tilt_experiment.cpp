// cargoslip experiment: reading tilting-box experiment files (see tilt_experiment.h).
#include "experiment/tilt_experiment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/files.h"
#include "experiment/toml_reader.h"

namespace cs::experiment {
using dem::Vec3;

// ---------------------------------------------------------------- the tilt
double TiltProfile::angle(double tau) const {
  if (!(tau > 0)) return 0;
  return std::min(rate * tau, max_tilt);
}

double TiltProfile::angular_rate(double tau) const {
  if (!(tau > 0) || rate * tau >= max_tilt) return 0;
  return rate;
}

// ---------------------------------------------------------------- helpers
namespace {
// [box] and [grating].
geometry::TiltBoxDimensions read_box_and_grating(TableReader& root) {
  geometry::TiltBoxDimensions d;
  {
    auto t = root.table("box");
    d.length = t.number("length");
    d.width = t.number("width");
    d.height = t.number("height");
    t.finish();
  }
  auto t = root.table("grating");
  d.opening = t.number("opening");
  d.depth = t.number("depth");
  d.bar_width = t.number("bar_width");
  t.finish();
  geometry::validate(d);
  return d;
}

// [fill]: the pour's rate, charge, velocity and region, and the strike-off's phase.
TiltFill read_fill(TableReader t) {
  TiltFill f;
  f.mass_rate = t.number("mass_rate");
  f.charge_mass = t.number("charge_mass");
  f.velocity = t.vec3("velocity");
  f.region_height = t.number("region_height");
  f.clearance = t.number("clearance");
  f.max_region_bottom = t.number("max_region_bottom");
  f.batch_period = t.number("batch_period");
  f.max_attempts = t.integer("max_attempts");
  f.bed_speed = t.number("bed_speed");
  f.bed_packing = t.number("bed_packing");
  f.strike_phase = t.string("strike_phase");
  t.finish();
  require_positive(f.mass_rate, "fill.mass_rate");
  require_positive(f.charge_mass, "fill.charge_mass");
  require_positive(f.region_height, "fill.region_height");
  require(f.clearance >= 0, "fill.clearance", f.clearance, "must be >= 0");
  require_positive(f.batch_period, "fill.batch_period");
  require(f.max_attempts > 0, "fill.max_attempts", f.max_attempts, "must be positive");
  require_positive(f.bed_speed, "fill.bed_speed");
  require(f.bed_packing > 0 && f.bed_packing < 0.75, "fill.bed_packing", f.bed_packing,
          "must be in (0, 0.75) (spheres pack at most 0.74)");
  require(f.velocity.norm() > f.bed_speed, "fill.bed_speed", f.bed_speed,
          "must be below the pour's speed |fill.velocity| = " + number_text(f.velocity.norm()) +
              " m/s (a grain just poured must not count as the bed)");
  return f;
}

// [tilt]: rate and range (degrees at the edge). Zero or negative rates are refused.
TiltProfile read_tilt(TableReader t) {
  TiltProfile p;
  p.phase = t.string("phase");
  const double rate = t.number("rate_deg_s");
  const double top = t.number("max_tilt_deg");
  t.finish();
  require(rate > 0 && std::isfinite(rate), "tilt.rate_deg_s", rate, "must be positive (the box tilts up)");
  require(top > 0 && top < 90, "tilt.max_tilt_deg", top, "must be in (0, 90) degrees");
  p.rate = deg2rad(rate);
  p.max_tilt = deg2rad(top);
  return p;
}

// [slide]: the rule (fixed before any run), the search range, the rule-free measures' settings.
TiltSlideSpec read_slide(TableReader t) {
  TiltSlideSpec s;
  s.speed = t.number("speed");
  s.mass_fraction = t.number("mass_fraction");
  s.duration = t.number("duration");
  const auto range = t.pair("search_range_deg");
  s.moved_distance = t.number("moved_distance");
  const double every = t.number("profile_every_deg");
  const double read = t.number("read_to_deg");
  t.finish();
  require_positive(s.speed, "slide.speed");
  require(s.mass_fraction > 0 && s.mass_fraction < 1, "slide.mass_fraction", s.mass_fraction, "must be in (0, 1)");
  require(s.duration >= 0, "slide.duration", s.duration, "must be >= 0");
  require(range[0] >= 0 && range[1] > range[0], "slide.search_range_deg",
          "[" + number_text(range[0]) + ", " + number_text(range[1]) + "]", "must be [from, to] with 0 <= from < to");
  require_positive(s.moved_distance, "slide.moved_distance");
  require_positive(every, "slide.profile_every_deg");
  require_positive(read, "slide.read_to_deg");
  s.search_from = deg2rad(range[0]);
  s.search_to = deg2rad(range[1]);
  s.profile_every = deg2rad(every);
  s.read_to = deg2rad(read);
  return s;
}

std::string range_text(const TiltSlideSpec& s) {
  return "[" + number_text(rad2deg(s.search_from)) + ", " + number_text(rad2deg(s.search_to)) + "]";
}
}  // namespace

namespace {
// The phases: the strike-off's and the tilt's phases exist and come after the pour, the strike-off
// not after the tilt, no phase removes walls (the box is one group that stays), and the tilt phase
// lasts until the box has passed the top of the slide's search range by the rule's duration.
void check_phases(const TiltExperiment& x) {
  const Experiment& e = x.base;
  for (const auto& p : e.phases)
    require(p.remove_walls.empty(), "phases." + p.name + ".remove_walls", "[...]",
            "the tilting box has one wall group (\"box\"), which stays");
  int charge = 0;
  for (std::size_t i = 0; i < e.phases.size(); ++i)
    if (e.phases[i].until == "charge_in") charge = static_cast<int>(i);
  const int k = e.phase_index(x.tilt.phase);
  require(k >= 0, "tilt.phase", "\"" + x.tilt.phase + "\"", "no such phase in phases.sequence");
  require(k > charge, "tilt.phase", "\"" + x.tilt.phase + "\"", "must come after the pour (the charge_in phase)");
  const int s = e.phase_index(x.fill.strike_phase);
  require(s >= 0, "fill.strike_phase", "\"" + x.fill.strike_phase + "\"", "no such phase in phases.sequence");
  require(s > charge && s <= k, "fill.strike_phase", "\"" + x.fill.strike_phase + "\"",
          "must come after the pour and not after the tilt");
  const double need = x.tilt.time_at(x.slide.search_to) + x.slide.duration;
  require(e.phases[k].max_time >= need - 1e-9, "phases." + x.tilt.phase + ".max_time", e.phases[k].max_time,
          "must be at least " + number_text(need) +
              " s: the tilt must pass the top of the slide's search range (slide.search_range_deg = " +
              range_text(x.slide) + " at tilt.rate_deg_s) and the rule's duration after it");
}

// The tilt range covers the slide angle's search range.
void check_tilt_range(const TiltExperiment& x) {
  require(x.tilt.max_tilt >= x.slide.search_to - 1e-12, "tilt.max_tilt_deg", rad2deg(x.tilt.max_tilt),
          "is under the slide angle's search range (slide.search_range_deg = " + range_text(x.slide) +
              "): the box must tilt through the whole range");
}

// The box's corners (x, z in the box frame) turn about the hinge (x = z = 0) on arcs; each is
// checked level, at the top of the tilt and wherever its arc is furthest out within the tilt.
void check_domain_holds_the_tilt(const TiltExperiment& x) {
  const Experiment& e = x.base;
  const auto& b = x.box;
  const double A = x.tilt.max_tilt;
  for (const auto& q : {std::array<double, 2>{b.length, 0}, {b.length, b.height}, {0, b.height}}) {
    std::vector<double> angles = {0.0, A};
    const double phi = std::atan2(q[1], q[0]);  // a tilt a turns the polar angle to phi + a
    for (int k = -4; k <= 4; ++k) {
      const double a = k * 0.5 * kPi - phi;
      if (a > 0 && a < A) angles.push_back(a);
    }
    for (double a : angles) {
      const double wx = q[0] * std::cos(a) - q[1] * std::sin(a), wz = q[0] * std::sin(a) + q[1] * std::cos(a);
      std::ostringstream why;
      why << "must contain the box at every tilt up to " << rad2deg(A) << " deg (tilt.max_tilt_deg): the corner ("
          << q[0] << ", " << q[1] << ") reaches (" << wx << ", " << wz << ") at " << rad2deg(a) << " deg";
      require(wx >= e.domain.lo.x() && wx <= e.domain.hi.x() && wz >= e.domain.lo.z() && wz <= e.domain.hi.z() &&
                  e.domain.lo.y() <= 0 && e.domain.hi.y() >= b.width,
              "domain.lo/hi", vec_text(e.domain.lo) + " .. " + vec_text(e.domain.hi), why.str());
    }
  }
}

// The pour's region at its highest (bottom `clearance` above the rim) lies in the domain, a grain
// fits in the box and the region, and the region holds the grains that are in it at once.
void check_fill(const TiltExperiment& x) {
  const Experiment& e = x.base;
  const TiltFill& f = x.fill;
  const double d = e.particle.diameter;
  require(d < x.box.width && d < x.box.length && d < x.box.height - x.box.depth, "particle.diameter", d,
          "a grain must fit in the box above the grating");
  require(d <= f.region_height, "fill.region_height", f.region_height,
          "is smaller than the grain (particle.diameter = " + number_text(d) + " m)");
  require(f.max_region_bottom > x.box.height, "fill.max_region_bottom", f.max_region_bottom,
          "must be above the rim (box.height = " + number_text(x.box.height) + " m): the box is filled over it");
  const double top = f.max_region_bottom + f.region_height;
  require(e.domain.hi.z() >= top, "domain.hi", vec_text(e.domain.hi),
          "must reach the pour's region at its highest (fill.max_region_bottom + fill.region_height = " +
              number_text(top) + " m)");
  const double mp = e.particle.mass();
  require(f.charge_mass >= mp, "fill.charge_mass", f.charge_mass, "is less than one particle");
  const double per_batch = std::ceil(f.mass_rate * f.batch_period / mp);
  const double resident = std::ceil(feed_residence_time(e.feed, e.numerics.gravity) / f.batch_period) + 1;
  const double fraction = per_batch * resident * (mp / e.particle.density) / e.feed.region.volume();
  if (fraction > 0.3) {  // random placement jams above ~0.3
    std::ostringstream os;
    os << "fill.mass_rate = " << f.mass_rate << ": the pour's region (" << e.feed.region.volume()
       << " m^3) is too small for the rate: about " << resident * per_batch << " particles would share it (packing "
       << "fraction " << fraction << " > 0.3)";
    throw InputError(os.str());
  }
}

// The feed of the shared sequence: the pour's region over the box at its start (bottom `clearance`
// above the floor; the tilt run moves it up with the bed).
void set_feed_from_fill(TiltExperiment& x) {
  FeedSpec& f = x.base.feed;
  const TiltFill& F = x.fill;
  f.region = {Vec3(0, 0, F.clearance), Vec3(x.box.length, x.box.width, F.clearance + F.region_height)};
  f.mass_rate = F.mass_rate;
  f.charge_mass = F.charge_mass;
  f.velocity = F.velocity;
  f.angular_velocity = Vec3::Zero();
  f.batch_period = F.batch_period;
  f.max_attempts = F.max_attempts;
}
}  // namespace

TiltExperiment parse_tilt_experiment(const std::string& text, const std::string& source_name) {
  TiltExperiment x;
  Experiment& e = x.base;
  e.table = parse_toml(text, source_name);
  TableReader root(e.table, "");
  read_file_head(root, e, "tilt_box", "a tilting-box experiment must have kind = \"tilt_box\"");
  x.reductions = read_reductions(root, {"fast_tilt", "coarse", "small_box"});
  x.box = read_box_and_grating(root);
  e.domain = read_domain(root);
  read_particle_and_materials(root, e);
  x.fill = read_fill(root.table("fill"));
  e.numerics = read_numerics(root.table("numerics"));
  e.at_rest = read_at_rest(root.table("at_rest"), e.numerics.dt);
  e.phases = read_phase_sequence(root.table("phases"));
  x.tilt = read_tilt(root.table("tilt"));
  x.slide = read_slide(root.table("slide"));
  read_output_and_run(root, e);
  root.finish();

  set_feed_from_fill(x);
  check_tilt_range(x);
  check_phases(x);
  check_domain_holds_the_tilt(x);
  check_fill(x);
  return x;
}

TiltExperiment read_tilt_experiment(const std::filesystem::path& path) {
  TiltExperiment x = parse_tilt_experiment(read_file(path, "experiment file"), path.string());
  x.base.source = path;
  return x;
}

nlohmann::json TiltExperiment::describe_case() const {
  const Experiment& e = base;
  const double d = e.particle.diameter;
  std::ostringstream what;
  what << (reductions.empty() ? "the Code's test as scaled" : "REDUCED case") << ": a box " << box.length * 1e3
       << " x " << box.width * 1e3 << " x " << box.height * 1e3 << " mm (" << box.height / d
       << " grains deep) with a floor grating of " << box.opening * 1e3 << " x " << box.opening * 1e3 << " x "
       << box.depth * 1e3 << " mm openings, " << d * 1e3 << " mm spheres poured at " << fill.mass_rate
       << " kg/s and struck level, tilted at " << rad2deg(tilt.rate) << " deg/s up to " << rad2deg(tilt.max_tilt)
       << " deg";
  return {{"name", e.name},
          {"code_scale", reductions.empty()},
          {"reductions", reductions},
          {"what", what.str()},
          {"grains_deep", box.height / d},
          {"description", e.description}};
}

}  // namespace cs::experiment
