cmake_minimum_required(VERSION 3.22)
project(hot VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Every static library goes into the Python extension (a shared object) and may go into users' shared
# libraries: position-independent code throughout.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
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
option(HOT_BUILD_PYTHON "Build the Python module hot (pybind11; python/)" ON)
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

# An instrumented extension cannot be loaded into Debian's uninstrumented python3, and an installed package of
# instrumented libraries would not link into an uninstrumented consumer: no Python module, no package test.
if(HOT_SANITIZE AND HOT_BUILD_PYTHON)
  message(STATUS "HOT_SANITIZE: the Python module and the package test are not built")
  set(HOT_BUILD_PYTHON OFF)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
include(GNUInstallDirs)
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

# hot::core — mesh, geometry and predicates, energies, DEC, analytic and polygon domains, sizing fields,
# statistics, the dual cells. No CGAL here (it compiles slowly), and no file I/O (hot::io).
add_library(hot_core STATIC
  src/core/mesh/mesh.cpp src/core/mesh/mesh_defects.cpp src/core/mesh/transfer_references.cpp
  src/core/geometry/simplex.cpp src/core/geometry/complex.cpp src/core/geometry/primal_dual.cpp
  src/core/geometry/regularity.cpp src/core/geometry/flips.cpp src/core/geometry/dihedral.cpp src/core/geometry/mesh_geometry.cpp
  src/core/energy/hot22.cpp src/core/energy/hot11.cpp src/core/energy/hot11_transport.cpp
  src/core/energy/hot_energy.cpp src/core/energy/stard_weights.cpp src/core/energy/isa/dispatch.cpp
  src/core/dec/exterior_derivative.cpp src/core/dec/laplacian.cpp src/core/dec/factorization.cpp
  src/core/dec/condition.cpp src/core/dec/hodge_errors.cpp
  src/core/domain/analytic_domains.cpp src/core/domain/exact_predicates_2d.cpp src/core/domain/planar_faces.cpp
  src/core/domain/polygon_domain.cpp src/core/domain/lattice_sampling.cpp
  src/core/domain/feature_curves.cpp src/core/domain/mesh_fit.cpp src/core/domain/graded_sampling.cpp src/core/domain/sample_elimination.cpp
  src/core/stats/stats.cpp src/core/stats/quality_fields.cpp
  src/core/sizing/sizing.cpp src/core/sizing/expression.cpp src/core/sizing/background_mesh.cpp src/core/sizing/point_sizing.cpp
  src/core/dual/dual_cells.cpp src/core/parallel/threads.cpp)
add_library(hot::core ALIAS hot_core)
target_include_directories(hot_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# CHOLMOD: in the installed package hotConfig.cmake finds it again and defines hot::cholmod.
target_link_libraries(hot_core PUBLIC Eigen3::Eigen TBB::tbb nlohmann_json::nlohmann_json Threads::Threads
                                      $<BUILD_INTERFACE:hot_cholmod> $<INSTALL_INTERFACE:hot::cholmod>)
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

# hot::io — every reader and writer: the mesh formats, the polygon domain files (.poly, .xy), feature polylines,
# background meshes (--size bg.mesh) and the dual's files, on one set of parsing helpers (src/io/io_internal.hpp).
add_library(hot_io STATIC
  src/io/io.cpp src/io/common.cpp src/io/medit.cpp src/io/obj.cpp src/io/off.cpp src/io/ply.cpp src/io/stl.cpp
  src/io/tetgen.cpp src/io/vtu.cpp src/io/vtu_writer.cpp src/io/vtu_reader.cpp src/io/gmsh.cpp
  src/io/poly.cpp src/io/polylines.cpp src/io/sizing_field.cpp src/io/dual_export.cpp src/io/voronoi_files.cpp src/io/mpas_export.cpp)
add_library(hot::io ALIAS hot_io)
target_link_libraries(hot_io PUBLIC hot_core PRIVATE ZLIB::ZLIB)
target_compile_definitions(hot_io PRIVATE HOT_VERSION="${PROJECT_VERSION}")  # MPAS files name it
# The MPAS export of the dual (src/io/mpas_export.cpp) writes netCDF: optional, on when Debian's libnetcdf-dev
# is there (scripts/install-deps.sh installs it).
find_package(netCDF CONFIG QUIET)
if(netCDF_FOUND)
  target_link_libraries(hot_io PRIVATE netCDF::netcdf)
  target_compile_definitions(hot_io PRIVATE HOT_HAVE_NETCDF)
endif()
target_compile_options(hot_io PRIVATE ${HOT_WARNINGS})

# hot::cgal — the CGAL translation units behind plain-array interfaces: regular triangulations, surface
# domains, make_domain.
add_library(hot_cgal STATIC
  src/cgal/triangulation/regular_triangulation.cpp src/cgal/triangulation/regular_triangulation_2.cpp
  src/cgal/triangulation/regular_triangulation_3.cpp src/cgal/triangulation/spatial_order.cpp
  src/cgal/triangulation/cgal_circumcenter.cpp src/cgal/triangulation/cgal_info.cpp
  src/cgal/triangulation/exude_3.cpp
  src/cgal/surface_domain.cpp src/cgal/surface_grid.cpp src/cgal/surface_regions.cpp
  src/cgal/make_domain.cpp)
add_library(hot::cgal ALIAS hot_cgal)
target_link_libraries(hot_cgal PUBLIC hot_core hot_io PRIVATE CGAL::CGAL)
target_compile_options(hot_cgal PRIVATE ${HOT_WARNINGS})

# hot::optimize — the optimiser pipeline (HOT, CVT, ODT), the restricted regular triangulation, the weight
# solvers.
add_library(hot_optimize STATIC
  src/optimize/optimizer.cpp src/optimize/block_stepper.cpp src/optimize/refinement_stage.cpp
  src/optimize/stages.cpp src/optimize/restricted_triangulation.cpp src/optimize/meshing_job.cpp
  src/optimize/fixed_weights.cpp src/optimize/keep_regular.cpp src/optimize/improve_weights.cpp)
add_library(hot::optimize ALIAS hot_optimize)
target_link_libraries(hot_optimize PUBLIC hot_core hot_io hot_cgal)
target_compile_options(hot_optimize PRIVATE ${HOT_WARNINGS})

# ---- The C++ package: `cmake --install build --prefix P` installs the four static libraries, the public
# headers, the `hot` tool and P/lib/cmake/hot/hotConfig.cmake, so that a consumer's CMake project needs only
# find_package(hot REQUIRED) and target_link_libraries(app PRIVATE hot::optimize) (examples/).
set_target_properties(hot_core PROPERTIES EXPORT_NAME core)
set_target_properties(hot_io PROPERTIES EXPORT_NAME io)
set_target_properties(hot_cgal PROPERTIES EXPORT_NAME cgal)
set_target_properties(hot_optimize PROPERTIES EXPORT_NAME optimize)
install(TARGETS hot_core hot_io hot_cgal hot_optimize EXPORT hotTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/hot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hotTargets NAMESPACE hot:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hot)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/hotConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/hotConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hot)
# 0.x: minor versions may break the interface
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hotConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hotConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/hotConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hot)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/hot)

# ---- Applications (apps/), on the public headers only.

# Reporting for people: SVG pictures of 2D meshes and charts.
add_library(hot_report STATIC apps/report/svg.cpp apps/report/plot.cpp)
target_include_directories(hot_report PUBLIC apps)
target_link_libraries(hot_report PUBLIC hot_core)
target_compile_options(hot_report PRIVATE ${HOT_WARNINGS})

# Progress bar, signal handling and -q / -v of the command-line tools (`hot`, hot_experiments).
add_library(hot_cli_progress STATIC apps/cli/progress.cpp)
target_include_directories(hot_cli_progress PUBLIC apps)
target_compile_options(hot_cli_progress PRIVATE ${HOT_WARNINGS})

# The paper's experiments (Section 5) with their baselines: a library (tests/apps unit-test its helpers) and
# the executable hot_experiments NAME. Not installed, like hot_mesh3 (the CGAL Mesh_3 baselines that sphere
# and tetweights run): it reproduces docs/results.md from this source tree (make experiments / results; CGAL's
# demo data in data/external). The installed package is the library and the `hot` tool.
add_library(hot_experiments_lib STATIC
  apps/experiments/registry.cpp apps/experiments/common.cpp apps/experiments/experiments_2d.cpp
  apps/experiments/condition.cpp apps/experiments/convergence.cpp apps/experiments/laplace.cpp
  apps/experiments/stars.cpp apps/experiments/sphere.cpp apps/experiments/tetweights.cpp
  apps/experiments/mesh3_3d.cpp)
target_include_directories(hot_experiments_lib PUBLIC apps)
target_link_libraries(hot_experiments_lib PUBLIC hot_optimize hot_report)
target_compile_options(hot_experiments_lib PRIVATE ${HOT_WARNINGS})
add_executable(hot_experiments apps/experiments/main.cpp)
target_link_libraries(hot_experiments PRIVATE hot_experiments_lib hot_cli_progress CLI11::CLI11)
target_compile_options(hot_experiments PRIVATE ${HOT_WARNINGS})

# Command-line tool.
add_executable(hot
  apps/cli/main.cpp apps/cli/triangulate_command.cpp apps/cli/optimize_command.cpp
  apps/cli/weights_command.cpp apps/cli/stats_command.cpp apps/cli/energy_command.cpp apps/cli/convert_command.cpp
  apps/cli/dual_command.cpp)
target_link_libraries(hot PRIVATE hot_optimize hot_report hot_cli_progress CLI11::CLI11)
target_compile_options(hot PRIVATE ${HOT_WARNINGS})
install(TARGETS hot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- The Python module `hot` (python/): the extension hot._hot over hot::optimize, and the package's pure
# Python part (meshio interop, hot.stats), assembled in build/python/hot (PYTHONPATH=build/python) and
# installed by `cmake --install` into HOT_PYTHON_INSTALL_DIR (relative to the prefix; README, "Python").
if(HOT_BUILD_PYTHON)
  # Debian's interpreter, whose python3-numpy / -scipy / -meshio / -pytest the module and its tests use, rather
  # than whichever python3 comes first in PATH (pyenv shims, virtualenvs): -DPython_EXECUTABLE=... overrides.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  # NO_EXTRAS: no LTO of the module (its static libraries are not LTO objects; saves a serial LTO link)
  pybind11_add_module(hot_python MODULE NO_EXTRAS python/hot_module.cpp)
  set_target_properties(hot_python PROPERTIES OUTPUT_NAME _hot LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python/hot)
  target_link_libraries(hot_python PRIVATE hot_optimize)
  target_compile_definitions(hot_python PRIVATE HOT_VERSION="${PROJECT_VERSION}")
  target_compile_options(hot_python PRIVATE ${HOT_WARNINGS})
  set(HOT_PYTHON_FILES python/hot/__init__.py python/hot/__init__.pyi python/hot/_hot.pyi python/hot/py.typed)
  set(HOT_PYTHON_COPIES "")
  foreach(f ${HOT_PYTHON_FILES})
    get_filename_component(name ${f} NAME)
    add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/python/hot/${name}
                       COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${f}
                               ${CMAKE_CURRENT_BINARY_DIR}/python/hot/${name}
                       DEPENDS ${f})
    list(APPEND HOT_PYTHON_COPIES ${CMAKE_CURRENT_BINARY_DIR}/python/hot/${name})
  endforeach()
  add_custom_target(hot_python_package ALL DEPENDS ${HOT_PYTHON_COPIES})
  add_dependencies(hot_python hot_python_package)
  execute_process(COMMAND ${Python_EXECUTABLE} -c
                          "import sys; print('lib/python%d.%d/%s-packages' % (sys.version_info[0], sys.version_info[1], 'dist' if 'dist-packages' in ' '.join(sys.path) else 'site'))"
                  OUTPUT_VARIABLE HOT_DEFAULT_PYTHON_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(HOT_PYTHON_INSTALL_DIR ${HOT_DEFAULT_PYTHON_DIR} CACHE STRING
      "Where cmake --install puts the Python package hot, relative to the prefix (or absolute)")
  install(TARGETS hot_python LIBRARY DESTINATION ${HOT_PYTHON_INSTALL_DIR}/hot)
  install(FILES ${HOT_PYTHON_FILES} DESTINATION ${HOT_PYTHON_INSTALL_DIR}/hot)
endif()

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
  # Tests of core code on meshes made without CGAL (tests/test_meshes.hpp: jittered grids, gift-wrapped regular
  # triangulations).
  hot_test_executable(hot_core_tests hot::core tests/core/dec_test.cpp tests/core/mesh_defects_test.cpp
    tests/core/sizing_test.cpp tests/core/geometry_test.cpp tests/core/regularity_test.cpp tests/core/energy_test.cpp
    tests/core/threads_test.cpp
    tests/core/energy_integration_test.cpp tests/core/hot11_test.cpp tests/core/hot11_transport_test.cpp
    tests/core/scale_invariance_test.cpp tests/core/precision_test.cpp tests/core/dual_test.cpp)
  # the __float128 reference of tests/core/precision_test.cpp (GCC's libquadmath)
  target_link_libraries(hot_core_tests PRIVATE quadmath)
  hot_test_executable(hot_io_tests hot::io tests/io/io_test.cpp tests/io/formats_test.cpp tests/io/sizing_files_test.cpp
    tests/io/domain_files_test.cpp tests/io/dual_files_test.cpp)
  target_include_directories(hot_io_tests PRIVATE src/io)
  # What needs CGAL: its regular triangulations and circumcentres (and the core tests' references against
  # them), the surface domains, make_domain.
  hot_test_executable(hot_cgal_tests hot::cgal
    tests/cgal/triangulation_test.cpp tests/cgal/regularity_test.cpp tests/cgal/reference_test.cpp
    tests/cgal/domain_test.cpp tests/cgal/exude_test.cpp)
  hot_test_executable(hot_optimize_tests hot::optimize
    tests/optimize/optimize_test.cpp tests/optimize/optimize_stages_test.cpp tests/optimize/features_test.cpp tests/optimize/stard_weights_test.cpp
    tests/optimize/degeneracy_test.cpp tests/optimize/sizing_optimize_test.cpp tests/optimize/meshing_job_test.cpp)
  # The applications' tests run the `hot` binary.
  hot_test_executable(hot_apps_tests hot_experiments_lib
    tests/apps/cli_test.cpp tests/apps/cli_formats_test.cpp tests/apps/hostile_input_test.cpp tests/apps/experiments_test.cpp
    tests/apps/experiments3d_test.cpp)
  # ... and hot_experiments (tests/apps/experiments_test.cpp).
  target_compile_definitions(hot_apps_tests PRIVATE HOT_BINARY="$<TARGET_FILE:hot>"
                                                    HOT_EXPERIMENTS_BINARY="$<TARGET_FILE:hot_experiments>")
  add_dependencies(hot_apps_tests hot hot_experiments)
  set(HOT_ISA_OBJECTS "")
  foreach(isa ${HOT_ISAS})
    list(APPEND HOT_ISA_OBJECTS $<TARGET_OBJECTS:hot_isa_${isa}>)
  endforeach()
  # hot dual's files read by VTK (python3-vtk9) and scipy's netCDF reader, with Debian's Python (not one
  # that PATH may put first); exit 77 = a module is missing: skipped.
  find_program(HOT_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(HOT_SYSTEM_PYTHON)
    add_test(NAME DualFiles.ReadByVtkAndScipy
             COMMAND ${HOT_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/scripts/dual_readers.py $<TARGET_FILE:hot>
                     ${CMAKE_BINARY_DIR}/test-dual-readers)
    set_tests_properties(DualFiles.ReadByVtkAndScipy PROPERTIES SKIP_RETURN_CODE 77)
    add_test(NAME DualFiles.MpasTriskReconstructionAtTheWall
             COMMAND ${HOT_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/scripts/mpas_trisk.py $<TARGET_FILE:hot>
                     ${CMAKE_BINARY_DIR}/test-mpas-trisk)
    set_tests_properties(DualFiles.MpasTriskReconstructionAtTheWall PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  if(HOT_BUILD_PYTHON)
    # tests/python: the module against the `hot` binary's JSON, DEC identities, meshio round trips, errors,
    # the optimiser's callback and Ctrl-C; and the Python examples (examples/python).
    add_test(NAME python.pytest
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests/python)
    set_tests_properties(python.pytest PROPERTIES TIMEOUT 900
                         ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}/python;HOT_BINARY=$<TARGET_FILE:hot>;HOT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  # The C++ package as a user gets it: cmake --install into build/_install, then examples/ (a consumer
  # project calling only find_package(hot REQUIRED)) configured, built and run against it, and the Python
  # examples run against the installed module.
  if(NOT HOT_SANITIZE)
    add_test(NAME package.InstallAndBuildExamples
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/tests/scripts/package_examples.sh ${CMAKE_CURRENT_BINARY_DIR}
                     ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_COMMAND} "$<IF:$<BOOL:${HOT_BUILD_PYTHON}>,${Python_EXECUTABLE},>"
                     "${HOT_PYTHON_INSTALL_DIR}")
    set_tests_properties(package.InstallAndBuildExamples PROPERTIES TIMEOUT 1200 RUN_SERIAL TRUE)
  endif()
  add_test(NAME IsaObjects.ExportOnlyTheirOwnSymbols COMMAND sh ${CMAKE_SOURCE_DIR}/tests/scripts/isa_symbols.sh ${HOT_ISA_OBJECTS})
  # The house style (.clang-format): every C++ file follows it (scripts/check-format.sh --fix reformats).
  add_test(NAME Style.ClangFormat COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/check-format.sh)
  # ... and no function of the library, the applications or the Python module is over 80 lines (tables aside).
  add_test(NAME Style.FunctionLengths COMMAND python3 ${CMAKE_SOURCE_DIR}/scripts/function_lengths.py --limit 80
                                              ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/apps ${CMAKE_SOURCE_DIR}/python)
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
