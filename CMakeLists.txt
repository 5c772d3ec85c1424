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

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# CHOLMOD (SuiteSparse) ships no CMake package on Debian 12: find it by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(hot_cholmod INTERFACE)
target_include_directories(hot_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(hot_cholmod INTERFACE ${CHOLMOD_LIBRARY})

# -Wno-restrict: GCC 12 false positive on std::string concatenation (GCC bug 105651).
set(HOT_WARNINGS -Wall -Wextra -Wno-restrict)

# Core library: flat-array geometry, energies, I/O. No CGAL here (it compiles slowly).
file(GLOB HOT_CORE_SOURCES CONFIGURE_DEPENDS
  src/mesh/*.cpp src/geometry/*.cpp src/energy/*.cpp src/io/*.cpp src/report/*.cpp src/domain/*.cpp src/dec/*.cpp)
add_library(hot_core STATIC ${HOT_CORE_SOURCES})
target_include_directories(hot_core PUBLIC include)
target_link_libraries(hot_core PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json Threads::Threads hot_cholmod)
target_compile_options(hot_core PRIVATE ${HOT_WARNINGS})

# The packed HOT_{2,2} tetrahedron kernel, one object per instruction set, chosen at run time
# (src/energy/isa/hot22_tetrahedra.hpp). -ffp-contract=off: every instruction set performs the same IEEE
# operations (no FMA), so results are bitwise the same on every machine.
set(HOT_ISAS baseline)
set(HOT_ISA_FLAGS_baseline "")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  list(APPEND HOT_ISAS avx2 avx512)
  set(HOT_ISA_FLAGS_avx2 -mavx2)
  # -mfma only because Eigen's headers refuse AVX-512 without it; contraction stays off. GCC 12 warns
  # about an uninitialised variable inside its own avx512fintrin.h (used by <experimental/simd>).
  set(HOT_ISA_FLAGS_avx512 -mavx512f -mavx512dq -mavx512vl -mavx2 -mfma -Wno-uninitialized -Wno-maybe-uninitialized)
endif()
foreach(isa ${HOT_ISAS})
  add_library(hot_isa_${isa} OBJECT src/energy/isa/hot22_tetrahedra.cpp)
  target_include_directories(hot_isa_${isa} PRIVATE include)
  target_link_libraries(hot_isa_${isa} PRIVATE Eigen3::Eigen)
  target_compile_definitions(hot_isa_${isa} PRIVATE HOT_ISA=${isa})
  target_compile_options(hot_isa_${isa} PRIVATE ${HOT_WARNINGS} -ffp-contract=off ${HOT_ISA_FLAGS_${isa}})
  target_sources(hot_core PRIVATE $<TARGET_OBJECTS:hot_isa_${isa}>)
  string(TOUPPER ${isa} ISA)
  list(APPEND HOT_ISA_DEFINITIONS HOT_HAVE_${ISA})
endforeach()
target_sources(hot_core PRIVATE src/energy/isa/dispatch.cpp)
set_source_files_properties(src/energy/isa/dispatch.cpp PROPERTIES COMPILE_DEFINITIONS "${HOT_ISA_DEFINITIONS}")

# CGAL translation units, behind plain-array interfaces (include/hot/triangulation.hpp).
file(GLOB HOT_CGAL_SOURCES CONFIGURE_DEPENDS src/triangulation/*.cpp src/cgal/*.cpp)
add_library(hot_cgal STATIC ${HOT_CGAL_SOURCES})
target_include_directories(hot_cgal PUBLIC include)
target_link_libraries(hot_cgal PUBLIC hot_core PRIVATE CGAL::CGAL)
target_compile_options(hot_cgal PRIVATE ${HOT_WARNINGS})

# Mesh optimisation (needs the regular triangulation): HOT, CVT, ODT, closed-form weights.
file(GLOB HOT_OPTIMIZE_SOURCES CONFIGURE_DEPENDS src/optimize/*.cpp)
add_library(hot_optimize STATIC ${HOT_OPTIMIZE_SOURCES})
target_include_directories(hot_optimize PUBLIC include)
target_link_libraries(hot_optimize PUBLIC hot_core hot_cgal)
target_compile_options(hot_optimize PRIVATE ${HOT_WARNINGS})

# The paper's experiments (Section 5) with their baselines; `hot experiment NAME` runs them.
file(GLOB HOT_EXPERIMENT_SOURCES CONFIGURE_DEPENDS src/experiments/*.cpp)
add_library(hot_experiments STATIC ${HOT_EXPERIMENT_SOURCES})
target_include_directories(hot_experiments PUBLIC include)
target_link_libraries(hot_experiments PUBLIC hot_optimize)
target_compile_options(hot_experiments PRIVATE ${HOT_WARNINGS})

# Command-line tool.
file(GLOB HOT_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(hot ${HOT_CLI_SOURCES})
target_link_libraries(hot PRIVATE hot_experiments CLI11::CLI11)
target_compile_options(hot PRIVATE ${HOT_WARNINGS})

# CGAL Mesh_3 baselines (lloyd/odt/perturb/exude) for the experiments: its own target, not in `all`
# (one Mesh_3 translation unit takes ~80 s and 3 GB to compile). Build with `cmake --build build --target hot_mesh3`.
add_executable(hot_mesh3 EXCLUDE_FROM_ALL experiments/cgal_mesh3.cpp)
target_link_libraries(hot_mesh3 PRIVATE CGAL::CGAL)

if(HOT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB HOT_TEST_SOURCES CONFIGURE_DEPENDS tests/*_test.cpp)
  foreach(src ${HOT_TEST_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE tests)
    target_link_libraries(${name} PRIVATE hot_experiments GTest::gtest_main)
    target_compile_options(${name} PRIVATE ${HOT_WARNINGS})
    target_compile_definitions(${name} PRIVATE HOT_BINARY="$<TARGET_FILE:hot>"
                               HOT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_dependencies(${name} hot)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endforeach()
  set(HOT_ISA_OBJECTS "")
  foreach(isa ${HOT_ISAS})
    list(APPEND HOT_ISA_OBJECTS $<TARGET_OBJECTS:hot_isa_${isa}>)
  endforeach()
  add_test(NAME IsaObjects.ExportOnlyTheirOwnSymbols COMMAND sh ${CMAKE_SOURCE_DIR}/tests/scripts/isa_symbols.sh ${HOT_ISA_OBJECTS})
endif()

if(HOT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB HOT_BENCH_SOURCES CONFIGURE_DEPENDS bench/*.cpp)
  foreach(src ${HOT_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE hot_optimize benchmark::benchmark)
    target_compile_options(${name} PRIVATE ${HOT_WARNINGS})
  endforeach()
endif()
