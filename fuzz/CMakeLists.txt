# libFuzzer harnesses (HOT_FUZZ=ON, clang; `make fuzz` builds and runs them, fuzz/run.sh). One per reader, in
# memory through io_detail's entry points (read_mesh_bytes, parse_sol, parse_tetgen: the parsing read_mesh
# runs, without the file system), and one that runs mesh_stats and the writers on whatever mesh parsed.
# Everything (hot_core and hot_io included) is built with ASan + UBSan and coverage instrumentation (top CMakeLists.txt).
function(hot_fuzzer name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src/io ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE hot::io)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${name} PRIVATE ${HOT_WARNINGS})
  target_compile_definitions(${name} PRIVATE ${ARGN})
  list(APPEND HOT_FUZZERS ${name})
  set(HOT_FUZZERS ${HOT_FUZZERS} PARENT_SCOPE)
endfunction()

set(HOT_FUZZERS "")
foreach(format mesh msh vtu off obj ply stl node)
  hot_fuzzer(fuzz_${format} read_fuzzer.cpp HOT_FUZZ_FILE="fuzz.${format}")
endforeach()
hot_fuzzer(fuzz_sol sol_fuzzer.cpp)
hot_fuzzer(fuzz_tetgen tetgen_fuzzer.cpp)
hot_fuzzer(fuzz_stats stats_fuzzer.cpp)
hot_fuzzer(fuzz_poly poly_fuzzer.cpp)

# Writes a mesh in every writable format: turns the CGAL demo meshes into .mesh/.sol/.node/.ele seeds.
add_executable(fuzz_seed_convert seed_convert.cpp)
target_link_libraries(fuzz_seed_convert PRIVATE hot::io)
target_compile_options(fuzz_seed_convert PRIVATE ${HOT_WARNINGS})

add_custom_target(fuzzers DEPENDS ${HOT_FUZZERS} fuzz_seed_convert)
