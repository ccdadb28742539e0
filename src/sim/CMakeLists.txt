ermcsi_stage(sim
  SOURCES
    arm.cpp
    reference.cpp
    noise.cpp
    controllers.cpp
    scenario.cpp
    metrics.cpp
    closed_loop.cpp
    eigen_linear_solver.cpp
    fast_serial_vector.cpp
    simulator.cpp
    paper_reproduction.cpp
  DEPS ermcsi_design SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixdense_shared fmt::fmt)
