# granflow_io: the formats every module shares — scene files, profiles, fields, HDF5, provenance.
add_library(granflow_io
  src/atomic_file.cpp
  src/field_file.cpp
  src/hdf5_file.cpp
  src/profiles_file.cpp
  src/provenance.cpp
  src/scene.cpp
  src/standard_groups.cpp)
target_include_directories(granflow_io PUBLIC include)
target_include_directories(granflow_io SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(granflow_io PUBLIC Eigen3::Eigen ${HDF5_LIBRARIES} PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(granflow_io PRIVATE GRANFLOW_VERSION_STRING="${GRANFLOW_VERSION_STRING}")
