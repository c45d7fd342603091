// cargoslip DEM: materials, and per pair of them the properties of the paper's Eqs. (15)-(17)
// (pair_properties.h) and the contact law's coefficients formed from them (ContactModel::from).
// Restitution, friction and rolling friction belong to a pair of materials (as in LIGGGHTS'
// peratomtypepair properties); by default a pair takes them from the first material.
#pragma once
#include <string>
#include <vector>

#include "dem/contact_model.h"
#include "dem/pair_properties.h"

namespace cs::dem {

struct Material {
  std::string name = "material";
  double youngs_modulus = 1e7;    // Y [Pa]
  double poisson_ratio = 0.3;     // nu [-], in [0, 0.5)
  double density = 4800.0;        // [kg/m^3] (walls: unused)
  double restitution = 0.3;       // e in (0, 1]
  double friction = 0.5;          // mu_s >= 0 (Coulomb)
  double rolling_friction = 0.0;  // mu_r >= 0 (EPSD2)
};

/// One material pair, precomputed once: its properties (Y*, G*, beta, e, mu, mu_r) and the contact
/// law's coefficients formed from them (each sub-model's own: contact_model.h).
struct PairCoefficients : PairProperties {
  ContactModel::Coefficients law;
};

/// All materials of a simulation and the coefficient table of every pair.
class MaterialTable {
 public:
  /// Validates the material (InputError naming the field) and returns its id.
  int add(const Material& m);
  /// Override restitution / friction / rolling friction for the pair (a, b) (symmetric).
  void set_pair(int a, int b, double restitution, double friction, double rolling_friction);
  const Material& material(int id) const { return materials_.at(id); }
  int size() const { return static_cast<int>(materials_.size()); }
  int find(const std::string& name) const;  // -1 if absent
  const PairCoefficients& pair(int a, int b) const { return table_[a * n_ + b]; }
  /// EPSD2's stored rolling torque for every pair: as LIGGGHTS 3.8 keeps it (false, the default)
  /// or turned into the contact's current tangent plane first (true; contact_model.h, Epsd2Rolling).
  void set_rolling_torque_in_tangent_plane(bool on);
  bool rolling_torque_in_tangent_plane() const { return rolling_tangent_plane_; }
  /// The relative rotation of a particle-wall contact (the rolling law's w_rel): the particle's
  /// own spin, as LIGGGHTS 3.8 takes it (false, the default: a wall's rotation is not seen, so a
  /// grain turning with a rotating wall winds its rolling spring), or its spin less the wall's
  /// (true: a grain at rest on a turning wall has no relative rotation). wall_contacts.cpp.
  void set_wall_spin_subtracted(bool on) { wall_spin_subtracted_ = on; }
  bool wall_spin_subtracted() const { return wall_spin_subtracted_; }

 private:
  void rebuild();
  std::vector<Material> materials_;
  struct Override { int a, b; double e, mu, mu_r; };
  std::vector<Override> overrides_;
  std::vector<PairCoefficients> table_;
  int n_ = 0;
  bool rolling_tangent_plane_ = false;
  bool wall_spin_subtracted_ = false;
};

void validate(const Material& m);

}  // namespace cs::dem
