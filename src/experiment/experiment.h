// cargoslip experiment: the experiment file (TOML) and its in-memory form. One readable file
// per experiment holds every number of the run: domain, geometry, particles, materials, feed,
// numerics, the at-rest rule, the phase sequence and output. `kind` selects the geometry
// section's schema ("rig" here; "hold" later uses the same reader for everything else).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "dem/material.h"
#include "dem/vec.h"
#include "common/rig_dimensions.h"

namespace cs::experiment {

inline constexpr std::int64_t kSchemaVersion = 1;

struct Box {
  dem::Vec3 lo = dem::Vec3::Zero(), hi = dem::Vec3::Zero();
  double volume() const { return (hi - lo).prod(); }
  bool contains(const dem::Vec3& p) const { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }
  bool contains(const Box& b) const { return contains(b.lo) && contains(b.hi); }
};

struct ParticleSpec {
  double diameter = 0.05;  // [m], mono-sized
  double density = 4800;   // [kg/m^3]
  double radius() const { return 0.5 * diameter; }
  double mass() const;     // rho pi d^3 / 6
};

/// Particles appear at random non-overlapping positions in `region` (whole spheres inside it)
/// in batches every `batch_period`, at `mass_rate`, until `charge_mass` is in.
struct FeedSpec {
  Box region;
  double mass_rate = 200;     // [kg/s]
  double charge_mass = 6250;  // [kg]
  dem::Vec3 velocity = dem::Vec3(0, 0, -1), angular_velocity = dem::Vec3::Zero();
  double batch_period = 0.05;  // [s]
  std::int64_t max_attempts = 1000;  // random placement tries per particle before giving up
};

struct Numerics {
  double dt = 5e-5;     // [s]
  double skin = -1;     // [m]; < 0: engine default
  dem::Vec3 gravity = dem::Vec3(0, 0, -9.81);
  bool allow_unsafe_dt = false;
};

/// At rest: mean particle speed below mean_speed and no particle faster than max_speed,
/// checked every check_interval of simulated time.
struct AtRestRule {
  double mean_speed = 0.005, max_speed = 0.05;  // [m/s]
  double check_interval = 0.01;                 // [s]
};

/// One phase of the sequence. until: "charge_in" (feed until the charge is in, then
/// extra_time), "at_rest" (at least min_time, then until the at-rest rule holds), "time"
/// (exactly max_time). max_time bounds every phase. remove_walls: wall groups switched off
/// at the phase's start.
struct PhaseSpec {
  std::string name, until;
  double min_time = 0, max_time = 0, extra_time = 0;
  std::vector<std::string> remove_walls;
};

struct Experiment {
  std::int64_t schema = kSchemaVersion;
  std::string kind, name, description;
  std::filesystem::path source;  // the file it was read from ("" if from text)
  toml::table table;             // the file as parsed (overrides are written back into it)

  Box domain;
  RigDimensions rig;             // kind == "rig"
  ParticleSpec particle;
  dem::Material particle_material;  // particle-particle: restitution, friction mu_s, rolling mu_r
  dem::Material wall_material;      // its restitution/friction/rolling are the particle-wall pair's
  bool wall_rolling_from_particle = true;
  bool rolling_torque_in_tangent_plane = false;  // [materials] rolling_torque_frame = "tangent-plane"
  bool wall_spin_subtracted = false;             // [materials] rolling_at_walls = "relative-spin"
  FeedSpec feed;
  Numerics numerics;
  AtRestRule at_rest;
  std::vector<PhaseSpec> phases;
  double snapshot_interval = 0.5;  // [s]
  std::uint64_t seed = 1;
  int threads = 0;

  /// Particles in the charge: round(charge_mass / particle mass).
  std::size_t charge_particles() const;
  int phase_index(const std::string& name) const;  // -1 if absent
};

/// Parse an experiment from TOML text (InputError naming the key on any problem).
Experiment parse_experiment(const std::string& text, const std::string& source_name = "experiment");
/// Read an experiment file.
Experiment read_experiment(const std::filesystem::path& path);
/// The experiment as TOML (its table, with any overrides applied), with a header comment.
std::string to_toml(const Experiment& e, const std::string& header_comment = "");
/// Set a number in the experiment's table at a dotted key path (for writing overrides).
void set_table_number(Experiment& e, const std::string& dotted_path, double value);

/// Residence time of a particle in the feed region: time to fall through the region's
/// height from the feed velocity under gravity (infinite if it never leaves).
double feed_residence_time(const FeedSpec& f, const dem::Vec3& gravity);

// Readers of the sections every experiment kind shares (used by parse_experiment and by the
// readers of other kinds, e.g. experiment/hold_experiment.h).
class TableReader;
/// The file's head: schema (this cargoslip's), kind (`kind`, else an InputError saying `kind_rule`),
/// name (not empty) and description.
void read_file_head(TableReader& root, Experiment& e, const std::string& kind, const std::string& kind_rule);
/// The file's reductions (none if absent), each one of `known`.
std::vector<std::string> read_reductions(TableReader& root, const std::vector<std::string>& known);
/// The [domain] table: lo < hi.
Box read_domain(TableReader& root);
/// A box from two vec3 keys (lo < hi in every component).
Box read_box(TableReader& t, const std::string& lo_key, const std::string& hi_key);
/// A [materials.X] table; with allow_particle_rolling, rolling_friction may be "particle".
dem::Material read_material(TableReader t, const std::string& name, bool allow_particle_rolling,
                            bool* rolling_from_particle);
/// A [phases.X] table.
PhaseSpec read_phase(TableReader t, const std::string& name);
/// The [numerics] table.
Numerics read_numerics(TableReader t);
/// The [at_rest] table (its check interval at least dt).
AtRestRule read_at_rest(TableReader t, double dt);
/// The [phases] table: the sequence and one [phases.X] per name in it, in order; exactly one
/// phase feeds until the charge is in.
std::vector<PhaseSpec> read_phase_sequence(TableReader t);
/// The [particle] and [materials] tables (particle and wall materials) into e.
void read_particle_and_materials(TableReader& root, Experiment& e);
/// The [output] and [run] tables (snapshot interval, seed, threads) into e.
void read_output_and_run(TableReader& root, Experiment& e);

}  // namespace cs::experiment
