find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per module, from tests/<module>/*_test.cpp.
foreach(mod core surface tetmesh hexmesh)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/*_test.cpp)
  if(srcs)
    add_executable(${mod}_tests ${srcs})
    target_link_libraries(${mod}_tests PRIVATE tthex::${mod} GTest::gtest_main tthex_warnings)
    target_include_directories(${mod}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${mod}_tests PRIVATE
      TTHEX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
    gtest_discover_tests(${mod}_tests DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "TTHEX_PROGRESS=0")
  endif()
endforeach()
# core's tests build their hex grids with hexmesh's generator (box_mesh).
target_link_libraries(core_tests PRIVATE tthex::hexmesh)

# End-to-end CLI tests and cross-checks with independent software: every
# tests/cli/*.sh and tests/cli/*.py is one ctest case, run with the built
# tthex on PATH.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh
  ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.py)
list(FILTER cli_tests EXCLUDE REGEX "/lib\\.sh$")  # the helpers the scripts source
foreach(t ${cli_tests})
  get_filename_component(n ${t} NAME)
  if(n MATCHES "\\.py$")
    set(cmd /usr/bin/python3 ${t})
  else()
    set(cmd bash ${t})
  endif()
  add_test(NAME cli/${n} COMMAND ${cmd})
  set_tests_properties(cli/${n} PROPERTIES
    ENVIRONMENT "TTHEX=$<TARGET_FILE:tthex>;TTHEX_SRC=${PROJECT_SOURCE_DIR};TTHEX_BUILD=${PROJECT_BINARY_DIR};TTHEX_PROGRESS=0"
    TIMEOUT 900)
endforeach()

# tthex view (docs/view.md): the API without a browser, then the page in
# Debian's headless chromium driven by playwright-core (view/web's npm ci).
if(TARGET tthex_view)
  set(view_env "TTHEX=$<TARGET_FILE:tthex>;TTHEX_SRC=${PROJECT_SOURCE_DIR};TTHEX_BUILD=${PROJECT_BINARY_DIR};TTHEX_PROGRESS=0")
  add_test(NAME view/api COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/view/api_test.py)
  set_tests_properties(view/api PROPERTIES ENVIRONMENT "${view_env}" TIMEOUT 600)
  if(TARGET view_web)
    add_test(NAME view/browser COMMAND ${TTHEX_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view/browser_test.mjs)
    set_tests_properties(view/browser PROPERTIES ENVIRONMENT "${view_env}" TIMEOUT 900)
  endif()
endif()

# The Python module (python/, docs/python.md) with Debian's pytest, when it
# was built (pybind11 found).
if(TARGET tthex_python)
  set(python_env "PYTHONPATH=${TTHEX_PYTHON_DIR};TTHEX=$<TARGET_FILE:tthex>;TTHEX_SRC=${PROJECT_SOURCE_DIR};TTHEX_PROGRESS=0")
  if(TTHEX_SANITIZE)
    # An instrumented extension in an uninstrumented interpreter: the ASan
    # runtime must be loaded first, and libstdc++ with it (python3 does not
    # link it, and ASan's __cxa_throw interceptor then finds no real one: the
    # first C++ exception, inside CGAL's filtered predicates, aborted); the
    # interpreter's own never-freed allocations are not ours to report.
    foreach(lib libasan.so libstdc++.so)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${lib}
        OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE)
      list(APPEND preload ${path})
    endforeach()
    string(REPLACE ";" " " preload "${preload}")
    list(APPEND python_env "LD_PRELOAD=${preload}"
      "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  add_test(NAME python/pytest COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python/pytest PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 900)
endif()
