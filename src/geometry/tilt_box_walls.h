// cargoslip geometry: the IMSBC Code's tilting box (Appendix 2, 2.1) as walls: an open box (floor,
// two end walls, two side walls; no lid) with a floor grating of square openings, so the material
// cannot slide along the floor. All in the box frame: x along the length (the hinge, the box's lower
// edge about which it tilts, along y through x = z = 0), y across the width, z up from the floor.
// One rigid wall group that the tilt run rotates about the hinge.
#pragma once
#include <string>
#include <vector>

#include "dem/walls.h"

namespace cs::geometry {

/// The box and its grating; key names are those of the experiment file's [box] and [grating].
struct TiltBoxDimensions {
  double length = 1.8, width = 1.2, height = 0.6;  // inside [m]: x in [0, length], y in [0, width]
  double opening = 0.09;   // grating: square openings this wide [m] ...
  double depth = 0.075;    // ... between bars this tall [m] (Appendix 2, 2.1: 30 x 30 x 25 mm) ...
  double bar_width = 0.01; // ... and this thick [m] (the Code gives no thickness)
  double pitch() const { return opening + bar_width; }
  /// Openings along x and along y (the box's length and width are whole pitches).
  int cells_x() const;
  int cells_y() const;
};

/// Throws InputError naming `prefix`.<key> if the dimensions are inconsistent (a length or width
/// that is not a whole number of grating pitches, a grating as tall as the box, ...).
void validate(const TiltBoxDimensions& d, const std::string& box_prefix = "box",
              const std::string& grating_prefix = "grating");

/// The centre lines of the grating's bars across one side of the box (0, pitch, 2 pitch, ...,
/// extent): the first and last are half bars against the walls.
std::vector<double> bar_centres(double extent, double pitch);

/// The box's walls as one wall group named "box" (reference = level): the floor and the four walls
/// as polygons, and the grating as one mesh (bar tops and the bars' faces into the openings).
dem::WallGroup build_tilt_box_walls(const TiltBoxDimensions& d, int wall_material);

/// The same surfaces as build_tilt_box_walls (floor, ends, sides, the grating's bar tops and the
/// bars' faces into the openings) as one conforming triangle mesh, for a LIGGGHTS mesh wall: the
/// bar tops cut at every crossing (a crossing's square once, the bars' tops between crossings beside
/// it, sharing its edges) and the faces cut between crossings, so no two triangles overlap and no
/// triangle is a sliver (LIGGGHTS refuses elements whose smallest angle is below its curvature,
/// 0.26 deg, as a 1.8 m bar 5 mm wide cut in two triangles is; and it would count a grain on a
/// crossing once per overlapping bar top, where our engine's one surface counts it once). The parts
/// of the faces inside a crossing bar, which no grain can reach, are left out.
std::vector<dem::WallTriangle> tilt_box_conforming_mesh(const TiltBoxDimensions& d);

/// Is the box-frame point inside the box: between its walls, above its floor and below its rim by
/// up to `above_rim` over it (a grain of a bed struck level may stand a little above the rim)?
bool inside_box(const TiltBoxDimensions& d, const dem::Vec3& x_box, double above_rim = 0);

}  // namespace cs::geometry
