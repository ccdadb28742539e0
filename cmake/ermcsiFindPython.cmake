# The Python the module is built for. Unless Python_EXECUTABLE is given, it is the first python3
# on PATH that can import numpy (the module returns numpy arrays): FindPython alone takes the first
# python3 on PATH, which on a machine with pyenv or conda ahead of /usr/bin is often one without
# the Debian python3-numpy. Sets ermcsi_python_usable when a usable interpreter was found.
set(ermcsi_python_usable OFF)
if(NOT Python_EXECUTABLE)
  string(REPLACE ":" ";" ermcsi_path_dirs "$ENV{PATH}")
  foreach(dir IN LISTS ermcsi_path_dirs)
    if(EXISTS "${dir}/python3" AND NOT IS_DIRECTORY "${dir}/python3")
      execute_process(COMMAND "${dir}/python3" -c "import numpy" RESULT_VARIABLE rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(Python_EXECUTABLE "${dir}/python3" CACHE FILEPATH "Python interpreter of the module")
        break()
      endif()
    endif()
  endforeach()
endif()
if(Python_EXECUTABLE)
  find_package(Python 3 QUIET COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.6 QUIET CONFIG)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(ermcsi_python_usable ON)
  endif()
endif()
