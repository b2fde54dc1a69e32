# libFuzzer targets, one per tet-mesh reader: fuzz_<format>, each run on a
# seed corpus in corpus/<format>/ by run_all.sh. Needs clang
# (cmake -DTTHEX_BUILD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TTHEX_BUILD_FUZZ needs clang++ (libFuzzer)")
endif()
# coverage feedback from the library code, not only from the harness
foreach(lib tthex_core tthex_tetmesh tthex_hexmesh)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()
foreach(fmt inp unv cdb ans medit vtk tetgen msh)
  add_executable(fuzz_${fmt} fuzz_tet_reader.cpp)
  target_compile_definitions(fuzz_${fmt} PRIVATE TTHEX_FUZZ_FORMAT=${fmt})
  target_compile_options(fuzz_${fmt} PRIVATE
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -g)
  target_link_options(fuzz_${fmt} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${fmt} PRIVATE tthex::tetmesh tthex::hexmesh tthex_warnings)
endforeach()
