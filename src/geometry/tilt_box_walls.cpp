// cargoslip geometry: builds the tilting box's walls (see tilt_box_walls.h).
#include "geometry/tilt_box_walls.h"

#include <cmath>

#include "common/error.h"

namespace cs::geometry {
using dem::Vec3;

namespace {
// Whole pitches in `extent` (0 when it is not a whole number of them).
int whole_pitches(double extent, double pitch) {
  const double n = extent / pitch;
  const double r = std::round(n);
  return std::fabs(n - r) <= 1e-9 * std::max(1.0, n) && r >= 1 ? static_cast<int>(r) : 0;
}

// An axis-aligned rectangle as two triangles of surface `s`: corners a, b, c, d in order.
void add_quad(std::vector<dem::WallTriangle>& tris, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int s) {
  tris.push_back({a, b, c, s});
  tris.push_back({a, c, d, s});
}
}  // namespace

int TiltBoxDimensions::cells_x() const { return whole_pitches(length, pitch()); }
int TiltBoxDimensions::cells_y() const { return whole_pitches(width, pitch()); }

void validate(const TiltBoxDimensions& d, const std::string& b, const std::string& g) {
  require(d.length > 0, b + ".length", d.length, "must be positive");
  require(d.width > 0, b + ".width", d.width, "must be positive");
  require(d.height > 0, b + ".height", d.height, "must be positive");
  require(d.opening > 0, g + ".opening", d.opening, "must be positive");
  require(d.bar_width > 0, g + ".bar_width", d.bar_width, "must be positive");
  require(d.depth > 0 && d.depth < d.height, g + ".depth", d.depth, "must be in (0, box.height)");
  require(d.cells_x() > 0, b + ".length", d.length,
          "must be a whole number of grating pitches (grating.opening + grating.bar_width = " +
              std::to_string(d.pitch()) + " m)");
  require(d.cells_y() > 0, b + ".width", d.width,
          "must be a whole number of grating pitches (grating.opening + grating.bar_width = " +
              std::to_string(d.pitch()) + " m)");
}

std::vector<double> bar_centres(double extent, double pitch) {
  const int n = whole_pitches(extent, pitch);
  std::vector<double> c;
  for (int k = 0; k <= n; ++k) c.push_back(k == n ? extent : k * pitch);
  return c;
}

namespace {
// The grating: bars along x (at each y centre line) and along y (at each x centre line), each bar
// its top face and the faces that look into the openings (a bar against a wall is half a bar, with
// one face). Bars cross: the overlapping parts of their tops lie in one plane and one surface, so a
// sphere on a crossing makes one contact.
std::vector<dem::WallTriangle> grating_mesh(const TiltBoxDimensions& d, int s) {
  std::vector<dem::WallTriangle> t;
  const double h = 0.5 * d.bar_width, z = d.depth;
  for (double yc : bar_centres(d.width, d.pitch())) {  // bars along x
    const double y0 = std::max(0.0, yc - h), y1 = std::min(d.width, yc + h);
    add_quad(t, Vec3(0, y0, z), Vec3(d.length, y0, z), Vec3(d.length, y1, z), Vec3(0, y1, z), s);
    if (y0 > 0) add_quad(t, Vec3(0, y0, 0), Vec3(d.length, y0, 0), Vec3(d.length, y0, z), Vec3(0, y0, z), s);
    if (y1 < d.width) add_quad(t, Vec3(0, y1, 0), Vec3(0, y1, z), Vec3(d.length, y1, z), Vec3(d.length, y1, 0), s);
  }
  for (double xc : bar_centres(d.length, d.pitch())) {  // bars along y
    const double x0 = std::max(0.0, xc - h), x1 = std::min(d.length, xc + h);
    add_quad(t, Vec3(x0, 0, z), Vec3(x1, 0, z), Vec3(x1, d.width, z), Vec3(x0, d.width, z), s);
    if (x0 > 0) add_quad(t, Vec3(x0, 0, 0), Vec3(x0, 0, z), Vec3(x0, d.width, z), Vec3(x0, d.width, 0), s);
    if (x1 < d.length) add_quad(t, Vec3(x1, 0, 0), Vec3(x1, d.width, 0), Vec3(x1, d.width, z), Vec3(x1, 0, z), s);
  }
  return t;
}
}  // namespace

dem::WallGroup build_tilt_box_walls(const TiltBoxDimensions& d, int wall_material) {
  validate(d);
  dem::WallGroup g;
  g.name = "box";
  g.material = wall_material;
  const double L = d.length, W = d.width, H = d.height;
  g.add_polygon({Vec3(0, 0, 0), Vec3(L, 0, 0), Vec3(L, W, 0), Vec3(0, W, 0)});  // floor
  g.add_polygon({Vec3(0, 0, 0), Vec3(0, W, 0), Vec3(0, W, H), Vec3(0, 0, H)});  // the low end (hinge)
  g.add_polygon({Vec3(L, 0, 0), Vec3(L, 0, H), Vec3(L, W, H), Vec3(L, W, 0)});  // the high end
  g.add_polygon({Vec3(0, 0, 0), Vec3(0, 0, H), Vec3(L, 0, H), Vec3(L, 0, 0)});  // side y = 0
  g.add_polygon({Vec3(0, W, 0), Vec3(L, W, 0), Vec3(L, W, H), Vec3(0, W, H)});  // side y = width
  g.add_mesh(grating_mesh(d, 0));
  return g;
}

std::vector<dem::WallTriangle> tilt_box_conforming_mesh(const TiltBoxDimensions& d) {
  validate(d);
  std::vector<dem::WallTriangle> t;
  const double L = d.length, W = d.width, H = d.height, z = d.depth, h = 0.5 * d.bar_width;
  // The box: the polygons of build_tilt_box_walls, each rectangle as two triangles.
  add_quad(t, Vec3(0, 0, 0), Vec3(L, 0, 0), Vec3(L, W, 0), Vec3(0, W, 0), 0);  // floor
  add_quad(t, Vec3(0, 0, 0), Vec3(0, W, 0), Vec3(0, W, H), Vec3(0, 0, H), 0);  // the low end (hinge)
  add_quad(t, Vec3(L, 0, 0), Vec3(L, 0, H), Vec3(L, W, H), Vec3(L, W, 0), 0);  // the high end
  add_quad(t, Vec3(0, 0, 0), Vec3(0, 0, H), Vec3(L, 0, H), Vec3(L, 0, 0), 0);  // side y = 0
  add_quad(t, Vec3(0, W, 0), Vec3(L, W, 0), Vec3(L, W, H), Vec3(0, W, H), 0);  // side y = width
  // The bars' extents across their centre lines (half bars against the walls).
  struct Span {
    double lo, hi;
  };
  auto spans = [h](double extent, double pitch) {
    std::vector<Span> v;
    for (double c : bar_centres(extent, pitch)) v.push_back({std::max(0.0, c - h), std::min(extent, c + h)});
    return v;
  };
  const std::vector<Span> xs = spans(L, d.pitch()), ys = spans(W, d.pitch());  // bars along y at xs, along x at ys
  auto top = [&](double x0, double x1, double y0, double y1) {
    add_quad(t, Vec3(x0, y0, z), Vec3(x1, y0, z), Vec3(x1, y1, z), Vec3(x0, y1, z), 0);
  };
  // Bar tops: the crossings, the bars along x between crossings, the bars along y between them.
  for (const Span& sx : xs)
    for (const Span& sy : ys) top(sx.lo, sx.hi, sy.lo, sy.hi);
  for (const Span& sy : ys)
    for (std::size_t k = 0; k + 1 < xs.size(); ++k) top(xs[k].hi, xs[k + 1].lo, sy.lo, sy.hi);
  for (const Span& sx : xs)
    for (std::size_t k = 0; k + 1 < ys.size(); ++k) top(sx.lo, sx.hi, ys[k].hi, ys[k + 1].lo);
  // Faces into the openings (facing -y at a bar's low side, +y at its high side; likewise in x),
  // one per opening they border.
  for (const Span& sy : ys)
    for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
      const double x0 = xs[k].hi, x1 = xs[k + 1].lo;
      if (sy.lo > 0) add_quad(t, Vec3(x0, sy.lo, 0), Vec3(x1, sy.lo, 0), Vec3(x1, sy.lo, z), Vec3(x0, sy.lo, z), 0);
      if (sy.hi < W) add_quad(t, Vec3(x0, sy.hi, 0), Vec3(x0, sy.hi, z), Vec3(x1, sy.hi, z), Vec3(x1, sy.hi, 0), 0);
    }
  for (const Span& sx : xs)
    for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
      const double y0 = ys[k].hi, y1 = ys[k + 1].lo;
      if (sx.lo > 0) add_quad(t, Vec3(sx.lo, y0, 0), Vec3(sx.lo, y0, z), Vec3(sx.lo, y1, z), Vec3(sx.lo, y1, 0), 0);
      if (sx.hi < L) add_quad(t, Vec3(sx.hi, y0, 0), Vec3(sx.hi, y1, 0), Vec3(sx.hi, y1, z), Vec3(sx.hi, y0, z), 0);
    }
  return t;
}

bool inside_box(const TiltBoxDimensions& d, const Vec3& x, double above_rim) {
  return x.x() >= 0 && x.x() <= d.length && x.y() >= 0 && x.y() <= d.width && x.z() >= 0 &&
         x.z() <= d.height + above_rim;
}

}  // namespace cs::geometry
