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
