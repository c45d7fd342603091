// cargoslip DEM: the cell grid of the neighbour search. The domain is cut into cells at least
// one neighbour cutoff wide; binning a set of positions gives, for every cell, its particles in
// increasing index (a counting sort), which the list build scans and the cell sort uses as the
// new memory order.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem/domain_box.h"
#include "dem/vec.h"

namespace cs::dem {

class CellGrid {
 public:
  /// Cells at least `cutoff` wide on every axis (one at least, 1024 at most, per axis).
  void configure(const DomainBox& box, double cutoff);

  int cells(int axis) const { return cells_[axis]; }
  double cell_size(int axis) const { return cell_size_[axis]; }
  double lo(int axis) const { return lo_[axis]; }  // the grid's lower corner
  std::size_t cell_count() const { return static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2]; }

  /// The cell coordinates of x (clamped into the grid).
  void coords(const Vec3& x, int* k) const {
    for (int a = 0; a < 3; ++a)
      k[a] = std::clamp(static_cast<int>(std::floor((x[a] - lo_[a]) / cell_size_[a])), 0, cells_[a] - 1);
  }
  /// The index of the cell at coordinates k (x fastest, then y, then z).
  int index(int kx, int ky, int kz) const { return (kz * cells_[1] + ky) * cells_[0] + kx; }

  /// Bins the positions: afterwards cell c holds order()[start(c)] .. order()[start(c + 1) - 1],
  /// in increasing particle index.
  void bin(const std::vector<Vec3>& xs);
  std::uint32_t start(int c) const { return cell_start_[c]; }
  /// The particles in cell order (after bin()).
  const std::vector<std::uint32_t>& order() const { return order_; }

 private:
  std::array<int, 3> cells_{1, 1, 1};
  Vec3 cell_size_ = Vec3::Ones();
  Vec3 lo_ = Vec3::Zero();
  std::vector<std::uint32_t> cell_start_;  // first entry of each cell in order_ (and one past the last)
  std::vector<std::uint32_t> cell_of_;     // the cell of each particle
  std::vector<std::uint32_t> order_;       // particle indices sorted by cell
  std::vector<std::uint32_t> fill_;        // counting-sort scratch
};

}  // namespace cs::dem
