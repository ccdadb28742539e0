# One small campaign as 1 process, 1 process with 2 threads, and 2 MPI ranks on loopback: the
# --json summaries must be byte-identical. Run by ctest as
#   cmake -DTOOL=ermcsi-tune -DMPIEXEC=mpirun -DWORK=dir -P compare_mpi_campaign.cmake
set(args campaign --scenario paper-noise --duration 0.3 --samples 6 --controller type1,pid
         --require iae=0.002 --json)
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${TOOL} ${args} --threads 1 OUTPUT_VARIABLE one RESULT_VARIABLE rc1)
execute_process(COMMAND ${TOOL} ${args} --threads 2 OUTPUT_VARIABLE two RESULT_VARIABLE rc2)
execute_process(COMMAND ${MPIEXEC} --allow-run-as-root --oversubscribe -np 2
                        ${TOOL} ${args} --threads 1 --results ${WORK}/ranks.jsonl
                OUTPUT_VARIABLE ranks RESULT_VARIABLE rc3)
foreach(rc rc1 rc2 rc3)
  if(NOT ${rc} EQUAL 0)
    message(FATAL_ERROR "${rc}: exit ${${rc}}")
  endif()
endforeach()
if(NOT one STREQUAL two)
  message(FATAL_ERROR "1 thread and 2 threads differ")
endif()
if(NOT one STREQUAL ranks)
  file(WRITE ${WORK}/one.json "${one}")
  file(WRITE ${WORK}/ranks.json "${ranks}")
  message(FATAL_ERROR "1 process and 2 MPI ranks differ: see ${WORK}/one.json, ranks.json")
endif()
# The results file has all 12 tasks (rank 0 writes every line, whichever rank ran it).
file(STRINGS ${WORK}/ranks.jsonl lines)
list(LENGTH lines n)
if(NOT n EQUAL 13)
  message(FATAL_ERROR "results file has ${n} lines, expected 1 + 12")
endif()
string(LENGTH "${one}" bytes)
message(STATUS "identical summaries (${bytes} bytes) for 1 process, 2 threads, 2 ranks")

# The same with every kind of uncertain quantity (link inertial scales, damping, noise sigma,
# initial posture, sample rate) from a config file.
file(WRITE ${WORK}/all.toml [=[
[scenario]
base = "paper-noise"
[[campaign.uncertainty.link_mass_scale]]
link = 2
lower = 0.8
upper = 1.2
[campaign.uncertainty.link_com_scale]
link = 1
lower = 0.9
upper = 1.1
[campaign.uncertainty.link_inertia_scale]
link = 2
distribution = "normal"
mean = 1.0
sd = 0.05
[campaign.uncertainty.joint_damping]
joint = 1
lower = 0.0
upper = 0.5
[campaign.uncertainty.velocity_noise_sigma]
lower = 0.3
upper = 0.8
[campaign.uncertainty.initial_theta_offset]
joint = 2
lower = -0.05
upper = 0.05
[campaign.uncertainty.sample_rate]
distribution = "choice"
values = [0, 1000]
[campaign.uncertainty.noise_seed]
first = 3
]=])
set(args2 campaign --config ${WORK}/all.toml --duration 0.3 --samples 4 --controller type1,pid
          --json)
execute_process(COMMAND ${TOOL} ${args2} --threads 1 OUTPUT_VARIABLE one2 RESULT_VARIABLE rc4)
execute_process(COMMAND ${TOOL} ${args2} --threads 2 OUTPUT_VARIABLE two2 RESULT_VARIABLE rc5)
execute_process(COMMAND ${MPIEXEC} --allow-run-as-root --oversubscribe -np 2
                        ${TOOL} ${args2} --threads 1 OUTPUT_VARIABLE ranks2 RESULT_VARIABLE rc6)
foreach(rc rc4 rc5 rc6)
  if(NOT ${rc} EQUAL 0)
    message(FATAL_ERROR "${rc} (all quantities): exit ${${rc}}")
  endif()
endforeach()
if(NOT one2 STREQUAL two2 OR NOT one2 STREQUAL ranks2)
  file(WRITE ${WORK}/one2.json "${one2}")
  file(WRITE ${WORK}/two2.json "${two2}")
  file(WRITE ${WORK}/ranks2.json "${ranks2}")
  message(FATAL_ERROR "all quantities: 1 process, 2 threads and 2 ranks differ: see ${WORK}")
endif()
foreach(q "link_mass_scale[2]" "joint_damping[1]" "velocity_noise_sigma"
          "initial_theta_offset[2]" "sample_rate")
  string(FIND "${one2}" "\"${q}\"" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "all quantities: '${q}' is not in the summary")
  endif()
endforeach()
message(STATUS "identical summaries with every uncertain quantity")
