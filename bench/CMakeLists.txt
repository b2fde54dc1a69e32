# Google Benchmark executables: bench/*_bench.cpp, one executable each.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(b ${benches})
  get_filename_component(n ${b} NAME_WE)
  add_executable(${n} ${b})
  target_link_libraries(${n} PRIVATE tthex::hexmesh benchmark::benchmark tthex_warnings)
endforeach()
