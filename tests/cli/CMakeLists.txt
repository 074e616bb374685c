granflow_test(cli_test SOURCES cli_test.cpp LIBS granflow_io)
add_dependencies(cli_test granflow)
