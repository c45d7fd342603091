// cargoslip io: restart files. Saves a complete cs::dem::EngineState (all particle arrays,
// positions at the last neighbour build, contact histories, wall switches, counters) to HDF5
// and loads it back bit for bit; the file is written to a temporary name, then renamed.
#pragma once
#include <filesystem>
#include <string>

#include "dem/simulation.h"

namespace cs::io {

/// Write `s` to `path` atomically. `attachment`, if not empty, is kept beside the state as bytes
/// (dataset /attachment): a checkpoint stores the run sequence's own state there (JSON).
void save_state(const std::filesystem::path& path, const cs::dem::EngineState& s,
                const std::string& attachment = {});
/// Read a state written by save_state (InputError for a missing or foreign file); the
/// attachment, if asked for, is returned in *attachment (empty if the file has none).
cs::dem::EngineState load_state(const std::filesystem::path& path, std::string* attachment = nullptr);
/// True when `path` is an HDF5 file written by save_state.
bool is_state_file(const std::filesystem::path& path);

}  // namespace cs::io
