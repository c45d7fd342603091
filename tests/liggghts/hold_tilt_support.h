// cargoslip tests: what the LIGGGHTS tests of the hold and the tilting box (test_hold_deck.cpp,
// test_tilt_deck.cpp, test_hold_liggghts.cpp, test_tilt_liggghts.cpp) share: their experiment files
// and scratch folders, text checks of a deck, the summary's keys, and the tilt of a dumped mesh.
#pragma once
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dem/vec.h"
#include "io/stl.h"

namespace cs::test {

/// experiments/<name>.toml of the source tree.
inline std::filesystem::path experiment_file(const std::string& name) {
  return std::filesystem::path(CARGOSLIP_SOURCE_DIR) / "experiments" / (name + ".toml");
}

/// The folder <tmp>/<stem>-<pid>, removed if it is there.
inline std::filesystem::path scratch_dir(const std::string& stem) {
  std::filesystem::path d = std::filesystem::temp_directory_path() / (stem + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

/// Whether the text t holds `what`.
inline bool has(const std::string& t, const std::string& what) { return t.find(what) != std::string::npos; }

/// Run boundaries (liggghts/deck.h): every run of the deck is "run N pre ${cs_pre} post no" followed
/// by "variable cs_pre string no", so it continues without a set-up unless a fix, region or dump changed.
inline void expect_runs_set_up_only_when_asked(const std::string& deck) {
  EXPECT_FALSE(std::regex_search(deck, std::regex("(^|\n)run [^\n]*\n(?!variable cs_pre string no\n)")));
  EXPECT_FALSE(std::regex_search(deck, std::regex("(^|\n)run (?![^\n]* pre \\$\\{cs_pre\\} post no\n)")));
}

/// The keys of a JSON object.
inline std::set<std::string> keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

/// A LIGGGHTS run's summary has our engine's keys plus "engine".
inline void expect_our_keys_plus_engine(const nlohmann::json& liggghts, const nlohmann::json& ours) {
  auto k = keys(liggghts);
  EXPECT_EQ(k.erase("engine"), 1u);
  EXPECT_EQ(k, keys(ours));
}

/// The unit normal of the first triangle of a mesh dump in `dir` (the last file there whose name
/// starts with `prefix`); none if there is no such file or it has no triangles.
inline std::optional<dem::Vec3> first_mesh_normal(const std::filesystem::path& dir, const std::string& prefix) {
  std::optional<std::filesystem::path> f;
  for (const auto& de : std::filesystem::directory_iterator(dir))
    if (de.path().filename().string().rfind(prefix, 0) == 0) f = de.path();
  if (!f) return std::nullopt;
  const auto tris = io::read_stl(*f);
  if (tris.empty()) return std::nullopt;
  return (tris[0].b - tris[0].a).cross(tris[0].c - tris[0].a).normalized();
}

/// The angle [deg] between a normal and the vertical (either way up).
inline double tilt_from_vertical_deg(const dem::Vec3& n) {
  return std::acos(std::min(1.0, std::fabs(n.z()))) * 180 / M_PI;
}

}  // namespace cs::test
