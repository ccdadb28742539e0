ermcsi_stage(sim
  SOURCES
    reference.cpp
    noise.cpp
    controllers.cpp
    mrac.cpp
    scenario.cpp
    metrics.cpp
    state_layout.cpp
    closed_loop_spec.cpp
    closed_loop.cpp
    eigen_linear_solver.cpp
    fast_serial_vector.cpp
    simulator.cpp
    step_info.cpp
  DEPS ermcsi_robot ${ERMCSI_SUNDIALS_LIBS} fmt::fmt)
if(TARGET ermcsi_cvode)  # CVODE compiled from source (cmake/ermcsiSundials.cmake)
  target_sources(ermcsi_sim PRIVATE $<TARGET_OBJECTS:ermcsi_cvode>)
endif()
