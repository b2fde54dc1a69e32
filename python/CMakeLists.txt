# The Python module (docs/python.md): `import tthex` for Debian's python3,
# built with Debian's pybind11 (pybind11-dev, python3-dev). Optional, like
# tthex view: without them the rest builds and this says so. Debian's
# python3 is the default interpreter because the one first on PATH may be
# another (a pyenv's) without NumPy: -DPython3_EXECUTABLE=... picks one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module: no (install pybind11-dev python3-dev)")
  return()
endif()
message(STATUS "Python module: yes (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")

# build/python is the package's parent: PYTHONPATH=build/python
set(TTHEX_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "")
file(GLOB py_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(tthex_python MODULE ${py_srcs})
target_include_directories(tthex_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tthex_python PRIVATE tthex::tthex tthex_warnings)
set_target_properties(tthex_python PROPERTIES OUTPUT_NAME _tthex
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tthex)
# the pure-Python part beside it, copied at every build
file(GLOB py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tthex/*.py)
add_custom_command(TARGET tthex_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${py_files}
    ${CMAKE_CURRENT_BINARY_DIR}/tthex/)

# Installed where Debian's python3 looks under the prefix: lib/, never a
# multiarch libdir (/usr/local/lib/python3.11/dist-packages for the default
# prefix /usr/local; another prefix needs PYTHONPATH, docs/python.md).
set(TTHEX_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where cmake --install puts the tthex package (relative to the prefix)")
install(TARGETS tthex_python LIBRARY DESTINATION ${TTHEX_PYTHON_INSTALL_DIR}/tthex)
install(FILES ${py_files} DESTINATION ${TTHEX_PYTHON_INSTALL_DIR}/tthex)
