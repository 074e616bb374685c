granflow_test(validation_test SOURCES validation_test.cpp LIBS granflow_continuum)
granflow_test(continuum_test
  SOURCES cross_section_grid_test.cpp bagnold_profile_test.cpp wall_friction_test.cpp reductions_test.cpp
          mass_balance_test.cpp edge_cases_test.cpp transient_test.cpp solver_stats_test.cpp
  LIBS granflow_continuum granflow_fitting granflow_io)
granflow_test(order_field_test SOURCES order_field_test.cpp screened_poisson_test.cpp order_coupling_test.cpp LIBS granflow_continuum granflow_fitting granflow_io)
granflow_test(nonlocal_test SOURCES nonlocal_test.cpp nonlocal_flow_rule_test.cpp anderson_acceleration_test.cpp LIBS granflow_continuum granflow_fitting granflow_io)
granflow_test(momentum_balance_jacobian_test
  SOURCES momentum_balance_jacobian_test.cpp
  LIBS granflow_continuum granflow_fitting granflow_io)
granflow_test(continuum_large_grid_test SLOW
  SOURCES large_grid_test.cpp
  LIBS granflow_continuum granflow_fitting granflow_io)
granflow_test(predict_cli_test SOURCES predict_cli_test.cpp LIBS granflow_io)
add_dependencies(predict_cli_test granflow)
