cmake_minimum_required(VERSION 3.22)
project(hot VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(HOT_BUILD_TESTS "Build the test suite" ON)
option(HOT_BUILD_BENCH "Build the benchmarks" ON)
option(HOT_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (make sanitize)" OFF)
option(HOT_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only; make fuzz); implies HOT_SANITIZE" OFF)

# libFuzzer: coverage instrumentation everywhere, the fuzzer's main only in the harnesses (fuzz/CMakeLists.txt);
# the sanitizers are what turn a bad input into a finding.
if(HOT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "HOT_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(HOT_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Sanitizers apply to every target (our code, and the header-only Eigen/CGAL/nlohmann code it instantiates);
# the prebuilt TBB, OpenBLAS, CHOLMOD and GMP are not instrumented. Every UB finding aborts
# (-fno-sanitize-recover). GCC's -fsanitize=undefined leaves float-cast-overflow out (a NaN or an out-of-range
# double converted to an integer, which clang's includes): it is asked for explicitly.
if(HOT_SANITIZE)
  set(HOT_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND HOT_SANITIZE_FLAGS -fsanitize=float-cast-overflow)
  endif()
  add_compile_options(${HOT_SANITIZE_FLAGS})
  add_link_options(${HOT_SANITIZE_FLAGS})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)

# CHOLMOD (SuiteSparse) ships no CMake package on Debian 12: find it by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(hot_cholmod INTERFACE)
target_include_directories(hot_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(hot_cholmod INTERFACE ${CHOLMOD_LIBRARY})

# -Wno-restrict: GCC 12 false positive on std::string concatenation (GCC bug 105651).
set(HOT_WARNINGS -Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND HOT_WARNINGS -Wno-restrict)
endif()

# ---- Library modules: one folder = one header group (include/hot/<module>/) = one target with an alias =
# one test executable that links only it (tests/<module>/). Explicit source lists.

# hot::core — mesh, geometry and predicates, energies, DEC, I/O, analytic and polygon domains, statistics.
# No CGAL here (it compiles slowly).
add_library(hot_core STATIC
  src/core/mesh/mesh.cpp src/core/mesh/mesh_defects.cpp src/core/mesh/transfer_references.cpp
  src/core/geometry/simplex.cpp src/core/geometry/complex.cpp src/core/geometry/primal_dual.cpp
  src/core/geometry/regularity.cpp src/core/geometry/dihedral.cpp src/core/geometry/mesh_geometry.cpp
  src/core/energy/hot22.cpp src/core/energy/hot11.cpp src/core/energy/hot11_transport.cpp
  src/core/energy/hot_energy.cpp src/core/energy/stard_weights.cpp src/core/energy/isa/dispatch.cpp
  src/core/dec/exterior_derivative.cpp src/core/dec/laplacian.cpp src/core/dec/factorization.cpp
  src/core/dec/condition.cpp src/core/dec/hodge_errors.cpp
  src/core/io/io.cpp src/core/io/common.cpp src/core/io/medit.cpp src/core/io/obj.cpp src/core/io/off.cpp
  src/core/io/ply.cpp src/core/io/stl.cpp src/core/io/tetgen.cpp src/core/io/vtu.cpp
  src/core/io/vtu_writer.cpp src/core/io/vtu_reader.cpp src/core/io/gmsh.cpp
  src/core/domain/analytic_domains.cpp src/core/domain/polygon_domain.cpp src/core/domain/lattice_sampling.cpp
  src/core/stats/stats.cpp src/core/stats/quality_fields.cpp)
add_library(hot::core ALIAS hot_core)
target_include_directories(hot_core PUBLIC include)
target_link_libraries(hot_core PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json Threads::Threads hot_cholmod PRIVATE ZLIB::ZLIB)
target_compile_options(hot_core PRIVATE ${HOT_WARNINGS})

# The packed HOT_{2,2} tetrahedron kernel, one object per instruction set, chosen at run time
# (src/core/energy/isa/hot22_tetrahedra.hpp). -ffp-contract=off: every instruction set performs the same
# IEEE operations (no FMA), so results are bitwise the same on every machine.
set(HOT_ISAS baseline)
set(HOT_ISA_FLAGS_baseline "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  list(APPEND HOT_ISAS avx2 avx512)
  set(HOT_ISA_FLAGS_avx2 -mavx2)
  # -mfma only because Eigen's headers refuse AVX-512 without it; contraction stays off. GCC 12 warns
  # about an uninitialised variable inside its own avx512fintrin.h (used by <experimental/simd>).
  set(HOT_ISA_FLAGS_avx512 -mavx512f -mavx512dq -mavx512vl -mavx2 -mfma -Wno-uninitialized)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND HOT_ISA_FLAGS_avx512 -Wno-maybe-uninitialized)
  endif()
endif()
set(HOT_ISA_DEFINITIONS "")
foreach(isa ${HOT_ISAS})
  add_library(hot_isa_${isa} OBJECT src/core/energy/isa/hot22_tetrahedra.cpp)
  target_include_directories(hot_isa_${isa} PRIVATE include)
  target_link_libraries(hot_isa_${isa} PRIVATE Eigen3::Eigen)
  target_compile_definitions(hot_isa_${isa} PRIVATE HOT_ISA=${isa})
  target_compile_options(hot_isa_${isa} PRIVATE ${HOT_WARNINGS} -ffp-contract=off ${HOT_ISA_FLAGS_${isa}})
  target_sources(hot_core PRIVATE $<TARGET_OBJECTS:hot_isa_${isa}>)
  string(TOUPPER ${isa} ISA)
  list(APPEND HOT_ISA_DEFINITIONS HOT_HAVE_${ISA})
endforeach()
set_source_files_properties(src/core/energy/isa/dispatch.cpp PROPERTIES COMPILE_DEFINITIONS "${HOT_ISA_DEFINITIONS}")

# hot::cgal — the CGAL translation units behind plain-array interfaces: regular triangulations, surface
# domains, make_domain.
add_library(hot_cgal STATIC
  src/cgal/triangulation/regular_triangulation.cpp src/cgal/triangulation/regular_triangulation_2.cpp
  src/cgal/triangulation/regular_triangulation_3.cpp src/cgal/triangulation/spatial_order.cpp
  src/cgal/triangulation/cgal_circumcenter.cpp src/cgal/triangulation/cgal_info.cpp
  src/cgal/surface_domain.cpp src/cgal/make_domain.cpp)
add_library(hot::cgal ALIAS hot_cgal)
target_link_libraries(hot_cgal PUBLIC hot_core PRIVATE CGAL::CGAL)
target_compile_options(hot_cgal PRIVATE ${HOT_WARNINGS})

# hot::optimize — the optimiser pipeline (HOT, CVT, ODT), the restricted regular triangulation, the weight
# solvers.
add_library(hot_optimize STATIC
  src/optimize/optimizer.cpp src/optimize/stages.cpp src/optimize/restricted_triangulation.cpp
  src/optimize/fixed_weights.cpp src/optimize/keep_regular.cpp src/optimize/improve_weights.cpp)
add_library(hot::optimize ALIAS hot_optimize)
target_link_libraries(hot_optimize PUBLIC hot_core hot_cgal)
target_compile_options(hot_optimize PRIVATE ${HOT_WARNINGS})

# ---- Applications (apps/), on the public headers only.

# Reporting for people: SVG pictures of 2D meshes and charts.
add_library(hot_report STATIC apps/report/svg.cpp apps/report/plot.cpp)
target_include_directories(hot_report PUBLIC apps)
target_link_libraries(hot_report PUBLIC hot_core)
target_compile_options(hot_report PRIVATE ${HOT_WARNINGS})

# The paper's experiments (Section 5) with their baselines; `hot experiment NAME` runs them.
add_library(hot_experiments STATIC
  apps/experiments/registry.cpp apps/experiments/common.cpp apps/experiments/experiments_2d.cpp
  apps/experiments/condition.cpp apps/experiments/convergence.cpp apps/experiments/laplace.cpp
  apps/experiments/stars.cpp apps/experiments/sphere.cpp apps/experiments/tetweights.cpp
  apps/experiments/mesh3_3d.cpp)
target_include_directories(hot_experiments PUBLIC apps)
target_link_libraries(hot_experiments PUBLIC hot_optimize hot_report)
target_compile_options(hot_experiments PRIVATE ${HOT_WARNINGS})

# Command-line tool.
add_executable(hot
  apps/cli/main.cpp apps/cli/progress.cpp apps/cli/triangulate_command.cpp apps/cli/optimize_command.cpp
  apps/cli/weights_command.cpp apps/cli/stats_command.cpp apps/cli/convert_command.cpp
  apps/cli/experiment_command.cpp)
target_link_libraries(hot PRIVATE hot_experiments CLI11::CLI11)
target_compile_options(hot PRIVATE ${HOT_WARNINGS})

# CGAL Mesh_3 baselines (lloyd/odt/perturb/exude) for the experiments: its own target, not in `all`
# (one Mesh_3 translation unit takes ~80 s and 3 GB to compile). Build with `cmake --build build --target hot_mesh3`.
add_executable(hot_mesh3 EXCLUDE_FROM_ALL apps/mesh3/cgal_mesh3.cpp)
target_link_libraries(hot_mesh3 PRIVATE CGAL::CGAL)

# ---- Tests: one executable per module, linking only that module.
if(HOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  function(hot_test_executable name library)
    add_executable(${name} ${ARGN})
    target_include_directories(${name} PRIVATE tests)
    target_link_libraries(${name} PRIVATE ${library} GTest::gtest_main)
    target_compile_options(${name} PRIVATE ${HOT_WARNINGS})
    target_compile_definitions(${name} PRIVATE HOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endfunction()
  hot_test_executable(hot_core_tests hot::core tests/core/dec_test.cpp tests/core/io_test.cpp tests/core/mesh_defects_test.cpp
    tests/core/formats_test.cpp)
  target_include_directories(hot_core_tests PRIVATE src/core/io)
  hot_test_executable(hot_cgal_tests hot::cgal
    tests/cgal/triangulation_test.cpp tests/cgal/geometry_test.cpp tests/cgal/regularity_test.cpp
    tests/cgal/energy_test.cpp tests/cgal/energy_integration_test.cpp tests/cgal/hot11_test.cpp
    tests/cgal/hot11_transport_test.cpp tests/cgal/domain_test.cpp tests/cgal/scale_invariance_test.cpp
    tests/cgal/precision_test.cpp)
  # the __float128 reference of tests/cgal/precision_test.cpp (GCC's libquadmath)
  target_link_libraries(hot_cgal_tests PRIVATE quadmath)
  hot_test_executable(hot_optimize_tests hot::optimize
    tests/optimize/optimize_test.cpp tests/optimize/optimize_stages_test.cpp tests/optimize/stard_weights_test.cpp
    tests/optimize/degeneracy_test.cpp)
  # The applications' tests run the `hot` binary.
  hot_test_executable(hot_apps_tests hot_experiments
    tests/apps/cli_test.cpp tests/apps/cli_formats_test.cpp tests/apps/hostile_input_test.cpp tests/apps/experiments_test.cpp
    tests/apps/experiments3d_test.cpp)
  target_compile_definitions(hot_apps_tests PRIVATE HOT_BINARY="$<TARGET_FILE:hot>")
  add_dependencies(hot_apps_tests hot)
  set(HOT_ISA_OBJECTS "")
  foreach(isa ${HOT_ISAS})
    list(APPEND HOT_ISA_OBJECTS $<TARGET_OBJECTS:hot_isa_${isa}>)
  endforeach()
  add_test(NAME IsaObjects.ExportOnlyTheirOwnSymbols COMMAND sh ${CMAKE_SOURCE_DIR}/tests/scripts/isa_symbols.sh ${HOT_ISA_OBJECTS})
endif()

if(HOT_FUZZ)
  add_subdirectory(fuzz)
endif()

if(HOT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  foreach(name hot22_bench optimize_bench)
    add_executable(${name} bench/${name}.cpp)
    target_link_libraries(${name} PRIVATE hot::optimize benchmark::benchmark)
    target_compile_options(${name} PRIVATE ${HOT_WARNINGS})
  endforeach()
endif()
