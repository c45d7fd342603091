// The tilting box's walls (geometry/tilt_box_walls.h): the Code's grating as bars centred on whole
// pitches (half bars against the walls), one mesh surface; a box whose length is not a whole number
// of pitches is refused naming the key.
#include <gtest/gtest.h>

#include "common/error.h"
#include "geometry/tilt_box_walls.h"

namespace {
using namespace cs::geometry;

TEST(TiltBoxWalls, GratingBarsOnWholePitchesWithHalfBarsAtTheWalls) {
  TiltBoxDimensions d;  // 1.8 x 1.2 x 0.6 m, openings 0.09 m, bars 0.01 m
  const auto c = bar_centres(d.length, d.pitch());
  ASSERT_EQ(c.size(), 19u);
  EXPECT_DOUBLE_EQ(c.front(), 0.0);
  EXPECT_DOUBLE_EQ(c.back(), 1.8);
  EXPECT_EQ(d.cells_x(), 18);
  EXPECT_EQ(d.cells_y(), 12);
  const cs::dem::WallGroup g = build_tilt_box_walls(d, 1);
  // Floor and four walls (2 triangles each) and the grating: 13 bars along x, 19 along y, each a top
  // (2 triangles) and two faces (4), the half bars at the walls one face.
  const std::size_t grating = (13 * 6 - 2 * 2) + (19 * 6 - 2 * 2);
  EXPECT_EQ(g.triangles.size(), 5 * 2 + grating);
  EXPECT_EQ(g.next_surface(), 6);  // five polygons and one grating mesh
  for (const auto& t : g.triangles) {
    EXPECT_TRUE(inside_box(d, t.a) && inside_box(d, t.b) && inside_box(d, t.c));
    EXPECT_GT((t.b - t.a).cross(t.c - t.a).norm(), 0.0);  // no degenerate triangle
  }
}

TEST(TiltBoxWalls, LengthNotAWholeNumberOfPitchesIsRefused) {
  TiltBoxDimensions d;
  d.length = 1.85;
  try {
    validate(d);
    FAIL() << "no error";
  } catch (const cs::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("box.length = 1.85: must be a whole number of grating pitches"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
