// cargoslip experiment: the end of a tilting-box run (see tilt_report.h).
#include "experiment/tilt_report.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/pile_shape.h"
#include "analysis/tilt_slide.h"
#include "common/files.h"
#include "common/version.h"
#include "experiment/run_files.h"
#include "geometry/tilt_box_walls.h"

namespace cs::experiment {
namespace fs = std::filesystem;
using analysis::Vec3;

analysis::SlipRule tilt_slide_rule(const TiltExperiment& x, double content_mass) {
  return {x.slide.speed, x.slide.mass_fraction * content_mass, x.slide.duration};
}

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The slide detector over the series: the monitor's samples are the time series' rows.
analysis::SlipMonitor detector(const TiltOutcome& out) {
  analysis::SlipMonitor m(tilt_slide_rule(out.experiment, out.content_mass));
  std::vector<double> t, a;
  std::array<std::vector<double>, 3> mass;
  for (const auto& r : out.series) {
    t.push_back(r.time);
    a.push_back(r.angle);
    mass[0].push_back(r.moving_mass_half);
    mass[1].push_back(r.moving_mass);
    mass[2].push_back(r.moving_mass_double);
  }
  m.restore(std::move(t), std::move(a), std::move(mass));
  return m;
}

// The box's content at the tilt's start (the grains inside it, the box level, those standing up to a
// grain diameter over the rim of the bed struck level included), the kinetic energy
// then, the particle-steps, and the status.
void measure_tilt_start(TiltOutcome& out, const TiltRunRecord& rec) {
  const TiltExperiment& x = out.experiment;
  out.tilt_start = rec.tilt_start;
  if (rec.before) {
    const auto& b = *rec.before;
    for (std::size_t i = 0; i < b.x.size(); ++i)
      if (geometry::inside_box(x.box, b.x[i], x.base.particle.diameter)) out.content_mass += b.mass[i], ++out.particles;
    out.kinetic_energy_at_tilt_start = b.kinetic_energy;
  }
  for (const auto& r : out.phases) out.particle_steps += r.particle_steps;
}

// The search window in time: the box between the search range's angles.
std::array<double, 2> search_window(const TiltOutcome& out) {
  const TiltExperiment& x = out.experiment;
  return {out.tilt_start + x.tilt.time_at(x.slide.search_from), out.tilt_start + x.tilt.time_at(x.slide.search_to)};
}

nlohmann::json slide_json(const TiltOutcome& out) {
  const TiltExperiment& x = out.experiment;
  nlohmann::json j = out.slide.to_json();
  j.erase("roll_angle_deg");
  if (out.slide.found) {
    j["tilt_angle_deg"] = rad2deg(out.slide.angle);
    j["read_deg"] = rad2deg(analysis::read_angle(out.slide.angle, x.slide.read_to));
    j["seconds_after_tilt_start"] = out.slide.time - out.tilt_start;
  }
  return j;
}

nlohmann::json slide_rule_json(const TiltOutcome& out) {
  const TiltExperiment& x = out.experiment;
  return {{"speed_relative_to_box_m_s", x.slide.speed},
          {"mass_fraction_of_content", x.slide.mass_fraction},
          {"mass_kg", x.slide.mass_fraction * out.content_mass},
          {"duration_s", x.slide.duration},
          {"search_range_deg", {rad2deg(x.slide.search_from), rad2deg(x.slide.search_to)}},
          {"sampled_every_s", x.base.at_rest.check_interval},
          {"rule", "slide = first time, with the box between the search range's angles, at which the mass of grains "
                   "moving faster than speed_relative_to_box_m_s relative to the tilting box (|v - omega x (x - "
                   "hinge)|) exceeds mass_kg (mass_fraction_of_content of the box's content at the tilt's start) "
                   "and stays above it for duration_s; the slide angle is the box top's angle to the horizontal "
                   "then (IMSBC Code, Appendix 2, 2.1). Fixed in the experiment file before any run."}};
}

// Rule-free: the tilt at which the displaced mass (moved more than slide.moved_distance relative to
// the box since the tilt's start) first reaches a fraction of the content; the surface's
// inclination to the box top at each profile.
nlohmann::json rule_free_json(const TiltOutcome& out) {
  const TiltExperiment& x = out.experiment;
  std::vector<double> t, a, dm;
  for (const auto& r : out.series) t.push_back(r.time), a.push_back(r.angle), dm.push_back(r.displaced_mass);
  nlohmann::json at = nlohmann::json::object();
  for (double f : {0.01, 0.05, 0.10, 0.25, 0.5}) {
    const double ang = analysis::angle_at_displaced_fraction(t, a, dm, out.content_mass, f, out.tilt_start);
    std::ostringstream k;
    k << f;
    at[k.str()] = std::isfinite(ang) ? nlohmann::json(rad2deg(ang)) : nlohmann::json(nullptr);
  }
  nlohmann::json prof = nlohmann::json::array();
  for (const auto& p : out.profiles) {
    double mean = 0;
    for (const auto& b : p.bins) mean += b.z;
    mean = p.bins.empty() ? std::numeric_limits<double>::quiet_NaN() : mean / p.bins.size();
    prof.push_back({rad2deg(p.angle), number_or_null(rad2deg(analysis::profile_slope(p.bins))), number_or_null(mean)});
  }
  return {{"displaced_distance_m", x.slide.moved_distance},
          {"tilt_deg_at_displaced_fraction", at},
          {"displaced_fraction_at_end",
           out.content_mass > 0 && !out.series.empty() ? out.series.back().displaced_mass / out.content_mass : 0.0},
          {"surface", prof},
          {"surface_columns", "tilt_deg, slope_to_box_top_deg (least squares through the median column tops along "
                              "the length; negative: falling towards the hinge), mean_height_m (box frame)"},
          {"curves", "timeseries.csv: displaced_mass_kg and moving_mass_kg against tilt_deg; surface_profile.csv: "
                     "the free surface along the box (box frame) every slide.profile_every_deg of tilt"}};
}

// Spin beside motion: up to the slide (or the tilt's end), the fastest grain's spin and the kinetic
// energy against its translational part relative to the box. EPSD2 as LIGGGHTS codes it keeps the
// stored rolling torque in the plane it was formed in; as the box turns every contact's normal turns
// with it, and the part of the stored torque along the new normal twists a grain with one bearing
// contact about that normal, which nothing resists: such grains spin up while the bed stands still.
nlohmann::json spin_json(const TiltOutcome& out) {
  double spin = 0, ke = 0, ke_box = 0;
  const double t_end = out.slide.found ? out.slide.time : std::numeric_limits<double>::infinity();
  for (const auto& r : out.series)
    if (r.time >= out.tilt_start && r.time <= t_end) {
      spin = std::max(spin, r.max_spin);
      ke = std::max(ke, r.kinetic_energy);
      ke_box = std::max(ke_box, r.kinetic_energy_box);
    }
  return {{"until", out.slide.found ? "the slide" : "the tilt's end"},
          {"max_spin_rad_s", spin},
          {"max_kinetic_energy_J", ke},
          {"max_translational_kinetic_energy_relative_to_box_J", ke_box},
          {"columns", "timeseries.csv: kinetic_energy_J (all), kinetic_energy_relative_to_box_J (translational), "
                      "max_spin_rad_s"}};
}

nlohmann::json charge_json(const TiltOutcome& out, const TiltRunRecord& rec) {
  const TiltExperiment& x = out.experiment;
  const Experiment& e = x.base;
  return {{"charge_mass_kg", x.fill.charge_mass},
          {"charge_particles", e.charge_particles()},
          {"inserted", rec.inserted},
          {"struck_off", out.struck_off},
          {"in_box_at_tilt_start", out.particles},
          {"content_mass_kg", out.content_mass},
          {"lost", rec.lost},
          {"in_box_at_end", out.series.empty() ? 0 : out.series.back().in_box}};
}

void write_tilt_summary(TiltOutcome& out, const TiltRunRecord& rec, const analysis::SlipMonitor& m) {
  const TiltExperiment& x = out.experiment;
  const Experiment& e = x.base;
  const auto w = search_window(out);
  nlohmann::json& j = out.summary;
  j["cargoslip_version"] = version();
  j["experiment"] = {{"name", e.name}, {"kind", e.kind}, {"file", e.source.string()}};
  j["case"] = x.describe_case();
  j["status"] = out.status;
  j["slide_angle_deg"] = out.slide.found ? nlohmann::json(rad2deg(out.slide.angle)) : nlohmann::json(nullptr);
  j["slide_angle_read_deg"] =
      out.slide.found ? nlohmann::json(rad2deg(analysis::read_angle(out.slide.angle, x.slide.read_to))) : nullptr;
  j["slide"] = slide_json(out);
  j["slide_rule"] = slide_rule_json(out);
  j["slide_angle_sensitivity"] = std::isfinite(out.tilt_start) ? analysis::slide_rule_grid(m, w[0], w[1]) : nullptr;
  j["kinetic_energy_at_tilt_start_J"] = out.kinetic_energy_at_tilt_start;
  j["particles"] = out.particles;
  j["particle_steps"] = out.particle_steps;
  j["wall_seconds"] = out.wall_seconds;
  j["particle_steps_per_s"] = out.wall_seconds > 0 ? out.particle_steps / out.wall_seconds : 0.0;
  j["parameters"] = run_parameters_json(e);
  j["time_step"] = {{"dt_s", e.numerics.dt},
                    {"rayleigh_time_s", rec.time_step.rayleigh},
                    {"fraction_of_rayleigh", rec.time_step.fraction_rayleigh()}};
  j["seed"] = e.seed;
  j["threads"] = e.threads;
  j["charge"] = charge_json(out, rec);
  j["tilt"] = {{"phase", x.tilt.phase},
               {"rate_deg_s", rad2deg(x.tilt.rate)},
               {"max_tilt_deg", rad2deg(x.tilt.max_tilt)},
               {"start_time_s", number_or_null(out.tilt_start)},
               {"axis", "the box's lower edge at its low end (x = z = 0 of the box frame, along y); positive raises "
                        "the end x = box.length"}};
  j["phases"] = nlohmann::json::array();
  for (const auto& r : out.phases) j["phases"].push_back(r.to_json());
  j["rule_free"] = rule_free_json(out);
  j["spin_before_slide"] = spin_json(out);
  j["checkpoints"] = rec.checkpoints;
  if (!rec.engine.is_null()) j["engine"] = rec.engine;
}

std::string timeseries_csv(const std::vector<TiltSample>& series) {
  std::ostringstream os;
  os << "time_s,phase,tilt_deg,tilt_rate_deg_s,particles,in_box,kinetic_energy_J,moving_mass_speed_x0.5_kg,"
        "moving_mass_kg,moving_mass_speed_x2_kg,displaced_mass_kg,kinetic_energy_relative_to_box_J,max_spin_rad_s\n";
  for (const auto& r : series)
    os << csv_number(r.time) << "," << r.phase << "," << csv_number(rad2deg(r.angle)) << ","
       << csv_number(rad2deg(r.rate)) << "," << r.particles << "," << r.in_box << "," << csv_number(r.kinetic_energy)
       << "," << csv_number(r.moving_mass_half) << "," << csv_number(r.moving_mass) << ","
       << csv_number(r.moving_mass_double) << "," << csv_number(r.displaced_mass) << ","
       << csv_number(r.kinetic_energy_box) << "," << csv_number(r.max_spin) << "\n";
  return os.str();
}

std::string profile_csv(const std::vector<TiltProfileSample>& profiles) {
  std::ostringstream os;
  os << "tilt_deg,time_s,x_m,z_median_m,z_top_m,columns\n";
  for (const auto& p : profiles)
    for (const auto& b : p.bins)
      os << csv_number(rad2deg(p.angle)) << "," << csv_number(p.time) << "," << csv_number(b.x) << ","
         << csv_number(b.z) << "," << csv_number(b.z_top) << "," << b.columns << "\n";
  return os.str();
}

void write_tilt_files(RunFolder& folder, TiltOutcome& out, const TiltRunRecord& rec,
                      std::unique_ptr<SnapshotSeries> series, bool plots) {
  const fs::path d = folder.dir();
  nlohmann::json& j = out.summary;
  write_file_atomic(d / "timeseries.csv", timeseries_csv(out.series));
  write_file_atomic(d / "surface_profile.csv", profile_csv(out.profiles));
  write_frame_file(d / "final.h5", *rec.final_particles, rec.final_time);
  j["files"] = {{"experiment", "experiment.toml"}, {"summary", "summary.json"}, {"timeseries", "timeseries.csv"},
                {"surface_profile", "surface_profile.csv"}, {"final", "final.h5"}};
  if (!rec.notes.empty()) {
    write_file_atomic(d / "README.md", rec.notes);
    j["files"]["notes"] = "README.md";
  }
  out.run_folder = close_run_folder(folder, j, rec.extra_files, std::move(series), plots, "plot_tilt.py",
                                    {"tilt_slide.png", "surface_profile.png"});
}

}  // namespace

void finish_tilt_run(TiltOutcome& out, const TiltRunRecord& rec, const TiltOptions& opt, RunFolder* folder,
                     std::unique_ptr<SnapshotSeries> series, std::chrono::steady_clock::time_point t_wall0) {
  measure_tilt_start(out, rec);
  const analysis::SlipMonitor m = detector(out);
  if (std::isfinite(out.tilt_start)) {
    const auto w = search_window(out);
    out.slide = analysis::find_slide(m, w[0], w[1]);
  }
  if (!rec.before) out.status = "no_tilt";
  else if (!out.slide.found && out.status == "ok") out.status = "no_slide_detected";
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall0).count();
  write_tilt_summary(out, rec, m);
  if (folder) write_tilt_files(*folder, out, rec, std::move(series), opt.plots);
}

}  // namespace cs::experiment
