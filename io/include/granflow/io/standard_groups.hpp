#pragma once
// The /scene and /provenance groups that every granflow HDF5 file carries.
#include "granflow/io/hdf5_file.hpp"
#include "granflow/io/provenance.hpp"
#include "granflow/io/scene.hpp"

namespace granflow::io {

// /scene: one attribute per scene value ("channel.width", ...) and the TOML text as "toml".
void write_scene_group(Hdf5Writer& out, const Scene& scene);
// Parses /scene@toml back into a scene (the attributes are for people and other tools).
Scene read_scene_group(const Hdf5Reader& in);

void write_provenance_group(Hdf5Writer& out, const Provenance& provenance);
Provenance read_provenance_group(const Hdf5Reader& in);

}  // namespace granflow::io
