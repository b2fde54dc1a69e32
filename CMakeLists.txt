cmake_minimum_required(VERSION 3.25)
project(tthex VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Graded all-hexahedral meshes from solids (TTH dicing and h-coarsening)")

option(TTHEX_BUILD_TESTS "Build the tests" ON)
option(TTHEX_BUILD_TOOLS "Build the tthex command line" ON)
option(TTHEX_BUILD_BENCH "Build the benchmarks" ON)
option(TTHEX_STRICT "Treat warnings as errors" OFF)
option(TTHEX_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# oneTBB (Debian libtbb-dev): every parallel loop runs through core/parallel.h
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenMesh REQUIRED CONFIG)
find_package(TetGen REQUIRED)
find_package(ZLIB REQUIRED)

add_library(tthex_warnings INTERFACE)
target_compile_options(tthex_warnings INTERFACE -Wall -Wextra
  $<$<BOOL:${TTHEX_STRICT}>:-Werror>)
if(TTHEX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# tthex_module(name [DIR dir] PUBLIC ... PRIVATE ...): a library from
# <dir>/*.cpp (dir defaults to name), exported as tthex::<name>; its headers
# are installed under include/tthex/<dir>/, except the private *_detail.h.
function(tthex_module name)
  cmake_parse_arguments(M "" "DIR" "PUBLIC;PRIVATE" ${ARGN})
  if(NOT M_DIR)
    set(M_DIR ${name})
  endif()
  file(GLOB srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${M_DIR}/*.cpp)
  file(GLOB hdrs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${M_DIR}/*.h)
  list(FILTER hdrs EXCLUDE REGEX "_detail\\.h$")
  add_library(tthex_${name} ${srcs})
  add_library(tthex::${name} ALIAS tthex_${name})
  set_target_properties(tthex_${name} PROPERTIES EXPORT_NAME ${name}
    OUTPUT_NAME tthex_${name})
  target_include_directories(tthex_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tthex>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(tthex_${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE}
    $<BUILD_INTERFACE:tthex_warnings>)
  install(FILES ${hdrs} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tthex/${M_DIR})
  install(TARGETS tthex_${name} EXPORT tthexTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# Modules; a module links only the ones listed before it (docs/architecture.md).
tthex_module(core PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE CGAL::CGAL TBB::tbb)
tthex_module(surface PUBLIC tthex::core PRIVATE CGAL::CGAL OpenMeshCore)
tthex_module(tetmesh PUBLIC tthex::core tthex::surface PRIVATE TetGen::TetGen CGAL::CGAL)
# Mesh_3's feature detection inlines Boost.Graph code that GCC 12 warns may
# use an uninitialised edge (a false positive in a system header): the one
# file that includes Mesh_3 compiles without that warning.
set_source_files_properties(${PROJECT_SOURCE_DIR}/tetmesh/mesh3_backend.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# Instrumented by the sanitizers, CGAL's templates take GCC 12 over 20
# minutes (remesh.cpp) and 14 (mesh3_backend.cpp) at -O2 -g, the CI's
# longest steps: -O1 with line tables only (what the sanitizers' stack traces
# need) compiles them in about a quarter of that.
if(TTHEX_SANITIZE)
  set_property(SOURCE ${PROJECT_SOURCE_DIR}/surface/remesh.cpp
    ${PROJECT_SOURCE_DIR}/tetmesh/mesh3_backend.cpp
    APPEND PROPERTY COMPILE_OPTIONS -O1 -g1)
endif()
# hexmesh/'s rooms, then hexmesh/ itself (dicing, generators), which also
# gathers the rooms so that tthex::hexmesh is the whole hex side.
tthex_module(hexmesh_element DIR hexmesh/element PUBLIC tthex::core)
tthex_module(hexmesh_quality DIR hexmesh/quality PUBLIC tthex::core)
tthex_module(hexmesh_io DIR hexmesh/io PUBLIC tthex::core tthex::tetmesh
  PRIVATE ZLIB::ZLIB tthex::hexmesh_element tthex::hexmesh_fem)
tthex_module(hexmesh_smooth DIR hexmesh/smooth PUBLIC tthex::core
  PRIVATE tthex::hexmesh_element tthex::hexmesh_quality)
tthex_module(hexmesh_coarsen DIR hexmesh/coarsen PUBLIC tthex::core
  PRIVATE tthex::hexmesh_element tthex::hexmesh_quality tthex::surface
  tthex::hexmesh_smooth)
tthex_module(hexmesh_fem DIR hexmesh/fem PUBLIC tthex::core
  PRIVATE tthex::hexmesh_element)
tthex_module(hexmesh PUBLIC tthex::core tthex::tetmesh tthex::hexmesh_element
  tthex::hexmesh_quality tthex::hexmesh_io tthex::hexmesh_smooth
  tthex::hexmesh_coarsen tthex::hexmesh_fem)
# Exodus II output (Debian libexodusii-dev): optional, found by hand (no
# CMake config); without it `tthex export x.exo` says so.
find_path(EXODUS_INCLUDE_DIR exodusII.h)
find_library(EXODUS_LIBRARY exoIIv2c)
find_library(NETCDF_LIBRARY netcdf)
if(EXODUS_INCLUDE_DIR AND EXODUS_LIBRARY AND NETCDF_LIBRARY)
  target_include_directories(tthex_hexmesh_fem PRIVATE ${EXODUS_INCLUDE_DIR})
  target_link_libraries(tthex_hexmesh_fem PRIVATE ${EXODUS_LIBRARY} ${NETCDF_LIBRARY})
  target_compile_definitions(tthex_hexmesh_fem PRIVATE TTHEX_HAVE_EXODUS)
  set(TTHEX_HAVE_EXODUS ON)
  message(STATUS "Exodus II output: yes (${EXODUS_LIBRARY})")
else()
  message(STATUS "Exodus II output: no (install libexodusii-dev)")
endif()

add_library(tthex_all INTERFACE)
add_library(tthex::tthex ALIAS tthex_all)
set_target_properties(tthex_all PROPERTIES EXPORT_NAME tthex)
target_link_libraries(tthex_all INTERFACE tthex::core tthex::surface
  tthex::tetmesh tthex::hexmesh)
install(TARGETS tthex_all tthex_warnings EXPORT tthexTargets)

if(TTHEX_BUILD_TOOLS)
  # tthex view's server and page (view/); optional, like Exodus output.
  add_subdirectory(view)
  file(GLOB tool_srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.cpp)
  add_executable(tthex ${tool_srcs})
  target_link_libraries(tthex PRIVATE tthex::tthex tthex_warnings)
  if(TTHEX_HAVE_EXODUS)  # `tthex export x.exo` refuses before reading without it
    target_compile_definitions(tthex PRIVATE TTHEX_HAVE_EXODUS)
  endif()
  # The version that `tthex --version` prints, from project(VERSION) above.
  configure_file(cmake/version.h.in ${PROJECT_BINARY_DIR}/generated/tthex_version.h @ONLY)
  target_include_directories(tthex PRIVATE ${PROJECT_BINARY_DIR}/generated)
  if(TARGET tthex_view)
    target_link_libraries(tthex PRIVATE tthex_view)
    target_compile_definitions(tthex PRIVATE TTHEX_HAVE_VIEW)
  endif()
  install(TARGETS tthex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The Python module (python/, docs/python.md): on when pybind11 and Debian's
# python3 are found; ./run.sh builds only the tthex target, so it needs
# neither.
option(TTHEX_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
if(TTHEX_BUILD_PYTHON)
  add_subdirectory(python)
endif()

include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/tthexConfig.cmake.in
  ${PROJECT_BINARY_DIR}/tthexConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tthex)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/tthexConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT tthexTargets NAMESPACE tthex::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tthex)
install(FILES ${PROJECT_BINARY_DIR}/tthexConfig.cmake
  ${PROJECT_BINARY_DIR}/tthexConfigVersion.cmake cmake/FindTetGen.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tthex)

if(TTHEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TTHEX_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()

# libFuzzer targets (clang only): cmake -DTTHEX_BUILD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++
option(TTHEX_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(TTHEX_BUILD_FUZZ AND EXISTS ${PROJECT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
