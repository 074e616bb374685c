granflow_test(rheology_test SOURCES rheology_test.cpp LIBS granflow_fitting)
