ermcsi_stage(sim
  SOURCES
    reference.cpp
    noise.cpp
    controllers.cpp
    scenario.cpp
    metrics.cpp
    state_layout.cpp
    closed_loop_spec.cpp
    closed_loop.cpp
    eigen_linear_solver.cpp
    fast_serial_vector.cpp
    simulator.cpp
    step_info.cpp
  DEPS ermcsi_robot SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared fmt::fmt)
