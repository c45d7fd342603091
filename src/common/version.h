// cargoslip: version and source locations. version() is "0.1.0+gCOMMIT" (the git commit the
// binary was built from, ".dirty" when its code differed from that commit; "+unknown" outside a
// git checkout): written into every run database record, summary and experiment copy, so each
// result names the engine that made it. Generated at build time by cmake/build_info.cmake.
#pragma once
namespace cs {
const char* version();
inline const char* scripts_dir() { return CARGOSLIP_SCRIPTS_DIR; }
inline const char* source_dir() { return CARGOSLIP_SOURCE_DIR; }
}  // namespace cs
