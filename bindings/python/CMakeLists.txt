# The Python module `salient` (pybind11, Debian pybind11-dev). Built with -DSALIENT_PYTHON=ON, which
# also makes the libraries position-independent; tests/python/run.sh does so in a build of its own.
# Debian's python3 is preferred over another one on PATH (pyenv's): numpy and meshio are its packages.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(salient_python salient_module.cpp)
set_target_properties(salient_python PROPERTIES OUTPUT_NAME salient)
target_link_libraries(salient_python PRIVATE salient::encoder)
