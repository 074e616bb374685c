granflow_test(scene_test SOURCES scene_test.cpp LIBS granflow_io)
granflow_test(hdf5_formats_test SOURCES hdf5_formats_test.cpp LIBS granflow_io)
granflow_test(atomic_file_test SOURCES atomic_file_test.cpp LIBS granflow_io)
granflow_test(scene_comparison_test SOURCES scene_comparison_test.cpp LIBS granflow_io)
