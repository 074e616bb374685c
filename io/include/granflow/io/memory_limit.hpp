#pragma once
// The memory a run of a scene needs, estimated before it starts, against the machine's physical
// memory (sysconf): a scene that cannot fit is refused with the estimate, not ended by bad_alloc
// or the OOM killer half-way.
#include <cstdint>

#include "granflow/io/scene.hpp"

namespace granflow::io {

std::uint64_t dem_memory_bytes(const Scene& scene);        // the native DEM run with its measurement
std::uint64_t continuum_memory_bytes(const Scene& scene);  // the continuum solve on ny x nz
std::uint64_t physical_memory_bytes();

// Throws Error naming the scene, what (e.g. "the DEM run"), the estimate and the memory.
void check_memory(const Scene& scene, const char* what, std::uint64_t bytes);

}  // namespace granflow::io
