# cmake -P script behind the "install: import ermcsi from the installed prefix" test: install this
# build into a fresh prefix, then import ermcsi with nothing but that prefix's site-packages
# directory on PYTHONPATH, from a directory outside the build and source trees, and call it.
cmake_minimum_required(VERSION 3.20)
set(prefix ${WORK_DIR}/python-prefix)
file(REMOVE_RECURSE ${prefix})
set(config_args "")
if(BUILD_TYPE)
  set(config_args --config ${BUILD_TYPE})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${ERMCSI_BUILD_DIR} --prefix ${prefix} ${config_args}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}):\n${err}")
endif()
set(site ${prefix}/${PYTHON_INSTALL_DIR})
file(GLOB module ${site}/ermcsi/_ermcsi*.so)
if(NOT EXISTS ${site}/ermcsi/__init__.py OR NOT module)
  message(FATAL_ERROR "not installed: ${PYTHON_INSTALL_DIR}/ermcsi/{__init__.py,_ermcsi*.so}")
endif()
# The check: ermcsi comes from the prefix (not the build tree) and works.
set(script [=[
import os, sys
import numpy as np
import ermcsi
prefix = os.path.realpath(sys.argv[1])
where = os.path.realpath(ermcsi.__file__)
assert where.startswith(prefix + os.sep), f"ermcsi imported from {where}, not from {prefix}"
P = ermcsi.lyap(np.array([[0.0, 1.0], [-4.0, -4.0]]), np.eye(2))
assert abs(P[0, 0] - 1.125) < 1e-13, P
print(f"ermcsi {ermcsi.__version__} from {os.path.dirname(where)}: lyap ok")
]=])
file(MAKE_DIRECTORY ${WORK_DIR}/python-cwd)
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} PYTHONNOUSERSITE=1
                        ${PYTHON_EXECUTABLE} -c "${script}" ${prefix}
                WORKING_DIRECTORY ${WORK_DIR}/python-cwd
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import ermcsi from ${site} failed (${rc}):\n${out}\n${err}")
endif()
message("${out}")
file(REMOVE_RECURSE ${prefix} ${WORK_DIR}/python-cwd)
