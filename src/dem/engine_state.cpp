// cargoslip DEM: the engine's state saved and restored (see engine_state.h).
#include <algorithm>
#include <string>

#include "common/error.h"
#include "dem/simulation.h"

namespace cs::dem {

EngineState Simulation::save_state() const {
  EngineState s;
  s.time = time_;
  s.step = step_;
  s.next_id = next_id_;
  s.particles = particles_;
  s.builds = builds_;
  s.lost = lost_;
  s.wall_time_at_build = wall_time_at_build_;
  for (const auto& g : walls_) s.wall_active.push_back(g.active ? 1 : 0);
  const PairList& pl = list_.pairs;
  if (need_build_) {
    // x_at_build stays empty: the next step builds afresh (particles were added or removed, or
    // walls switched). The contact histories still travel, by particle ids: from the last list,
    // or, if no list was built since a load, those the loaded state brought.
    if (pl.second.empty() && wall_contacts_.slot_of.empty()) {
      s.contacts = list_.saved;
      return s;
    }
  } else {
    s.x_at_build = list_.x_at_build;
    s.skin_at_build = list_.skins.share;
  }
  const std::vector<std::int64_t>& ids = list_.build_ids;
  for (std::size_t k = 0; k < pl.second.size(); ++k) {
    const ContactHistory& h = pl.history[k];
    if (h.is_zero()) continue;
    s.contacts.push_back({ids[pl.first[k]], ids[pl.second[k]], h});
  }
  wall_contacts_.for_each_slots([&](std::size_t i, const WallSlots& si) {
    for (const auto& c : si)
      if (c.key >= 0) s.contacts.push_back({ids[i], -(c.key + 1), c.h});
  });
  return s;
}

void Simulation::load_state(const EngineState& s) {
  require(s.wall_active.size() == walls_.size(), "restart state wall groups", s.wall_active.size(),
          "do not match the experiment's " + std::to_string(walls_.size()) + " wall groups");
  time_ = s.time;
  step_ = s.step;
  next_id_ = s.next_id;
  particles_ = s.particles;
  builds_ = s.builds;
  lost_ = s.lost;
  wall_time_at_build_ = s.wall_time_at_build;
  for (std::size_t g = 0; g < walls_.size(); ++g) walls_[g].active = s.wall_active[g] != 0;
  list_.clear(particles_.size(), s.contacts);
  wall_contacts_.clear_slots();
  need_build_ = true;
  dt_checked_ = false;
  forces_valid_ = s.step > 0;  // the saved forces are those of the saved positions
  if (!s.x_at_build.empty()) {
    require(s.x_at_build.size() == particles_.size(), "restart state x_at_build", s.x_at_build.size(),
            "does not match the particle count");
    list_.x_at_build = s.x_at_build;
    reconstruct_ = true;
    // The skin, the cell grid and the skin shares must be those of the saved run.
    list_.configure(particles_, settings_, box_, true);
    list_.skins.restore(s.skin_at_build, particles_.size(), list_.skin);
  }
  moved_walls_.update(walls_, time_);
}

}  // namespace cs::dem
