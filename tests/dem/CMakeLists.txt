granflow_test(sphere_bin_volume_test SOURCES sphere_bin_volume_test.cpp LIBS granflow_dem)
granflow_test(q6_test SOURCES q6_test.cpp LIBS granflow_dem)
granflow_test(coarse_grain_test SOURCES coarse_grain_test.cpp LIBS granflow_dem)
granflow_test(steady_state_test SOURCES steady_state_test.cpp LIBS granflow_dem)
