granflow_test(cli_test SOURCES cli_test.cpp LIBS granflow_io)
add_dependencies(cli_test granflow)
granflow_test(plot_test SOURCES plot_test.cpp LIBS granflow_io)
add_dependencies(plot_test granflow)
