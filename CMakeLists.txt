cmake_minimum_required(VERSION 3.25)
project(granbeam VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

add_compile_options(-Wall -Wextra)
# IEEE-reproducible arithmetic: no -ffast-math and no FMA contraction, so the vectorised contact
# kernel gives the bits of the scalar reference path and results do not depend on the compiler's
# choice of contractions.
add_compile_options(-ffp-contract=off)
# The explicitly vectorised kernels (sim/core/simd.hpp) use 8 lanes with AVX-512 and 4 with
# AVX2. GRANBEAM_ARCH=auto (the default) builds for x86-64-v4 (AVX-512) when the build machine
# runs it and for the portable AVX2 baseline x86-64-v3 otherwise; a binary meant for other
# machines: -DGRANBEAM_ARCH=x86-64-v3. GRANBEAM_NATIVE tunes for the build machine;
# GRANBEAM_ARCH= (empty) builds the portable scalar fallback. Every choice gives the same bits.
option(GRANBEAM_NATIVE "Compile with -march=native" OFF)
set(GRANBEAM_ARCH "auto" CACHE STRING
    "-march baseline: auto (x86-64-v4 where the build machine has AVX-512, else x86-64-v3), x86-64-v3 (AVX2), x86-64-v4, or empty (compiler default)")
if(GRANBEAM_ARCH STREQUAL "auto")
  # Ask the CPU (once per build folder), not the compiler: the result must run here.
  if(NOT DEFINED GRANBEAM_HOST_V4)
    try_run(GRANBEAM_V4_RUN GRANBEAM_V4_COMPILE SOURCES ${CMAKE_SOURCE_DIR}/cmake/check_x86_64_v4.cpp)
    if(GRANBEAM_V4_COMPILE AND GRANBEAM_V4_RUN EQUAL 0)
      set(GRANBEAM_HOST_V4 ON CACHE INTERNAL "build machine runs x86-64-v4")
    else()
      set(GRANBEAM_HOST_V4 OFF CACHE INTERNAL "build machine runs x86-64-v4")
    endif()
  endif()
  if(GRANBEAM_HOST_V4)
    set(GRANBEAM_ARCH_RESOLVED "x86-64-v4")
  else()
    set(GRANBEAM_ARCH_RESOLVED "x86-64-v3")
  endif()
  message(STATUS "granbeam: GRANBEAM_ARCH=auto -> -march=${GRANBEAM_ARCH_RESOLVED}")
else()
  set(GRANBEAM_ARCH_RESOLVED "${GRANBEAM_ARCH}")
endif()
if(GRANBEAM_NATIVE)
  add_compile_options(-march=native)
elseif(GRANBEAM_ARCH_RESOLVED)
  add_compile_options(-march=${GRANBEAM_ARCH_RESOLVED})
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# --- dependencies: Debian 12 packages only (see `make deps`) ---
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(GTest REQUIRED)

# Version for provenance: `git describe` read at every build, not only at configure time (a
# pull followed by a build without a reconfigure recorded the old commit), into a generated
# header that changes only when the version does.
set(GRANBEAM_GENERATED_DIR ${CMAKE_BINARY_DIR}/generated)
add_custom_target(granbeam_git_version
                  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR}
                          -DOUT=${GRANBEAM_GENERATED_DIR}/granbeam_git_version.hpp
                          -P ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake
                  BYPRODUCTS ${GRANBEAM_GENERATED_DIR}/granbeam_git_version.hpp
                  VERBATIM)

# --- the engine library ---
file(GLOB_RECURSE GRANBEAM_SIM_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/sim/core/*.cpp ${CMAKE_SOURCE_DIR}/sim/contact/*.cpp
     ${CMAKE_SOURCE_DIR}/sim/neighbors/*.cpp ${CMAKE_SOURCE_DIR}/sim/boundaries/*.cpp
     ${CMAKE_SOURCE_DIR}/sim/integrate/*.cpp ${CMAKE_SOURCE_DIR}/sim/effects/*.cpp
     ${CMAKE_SOURCE_DIR}/sim/membrane/*.cpp ${CMAKE_SOURCE_DIR}/sim/io/*.cpp
     ${CMAKE_SOURCE_DIR}/sim/engine/*.cpp ${CMAKE_SOURCE_DIR}/sim/scene/*.cpp)
add_library(granbeam_sim STATIC ${GRANBEAM_SIM_SOURCES})
target_include_directories(granbeam_sim PUBLIC ${CMAKE_SOURCE_DIR} ${HDF5_INCLUDE_DIRS}
                                                ${GRANBEAM_GENERATED_DIR})
add_dependencies(granbeam_sim granbeam_git_version)
target_compile_definitions(granbeam_sim PUBLIC GRANBEAM_VERSION="${PROJECT_VERSION}")
target_link_libraries(granbeam_sim PUBLIC OpenMP::OpenMP_CXX ${HDF5_C_LIBRARIES} Eigen3::Eigen
                      fmt::fmt spdlog::spdlog PkgConfig::TOMLPP)

# --- executables ---
add_executable(granbeam-run sim/apps/granbeam_run.cpp)
target_link_libraries(granbeam-run PRIVATE granbeam_sim CLI11::CLI11)
add_executable(granbeam-inspect sim/apps/granbeam_inspect.cpp)
target_link_libraries(granbeam-inspect PRIVATE granbeam_sim CLI11::CLI11)
# The pipeline's sweep expansion (docs/pipeline.md): profile -> cases, stage configs, cases.mk.
add_executable(granbeam-sweep pipeline/sweep/granbeam_sweep.cpp)
target_link_libraries(granbeam-sweep PRIVATE granbeam_sim CLI11::CLI11)
# The beam stages (issue 5, docs/stages.md): beam config, scene translators, common main().
file(GLOB GRANBEAM_STAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sim/stages/*.cpp)
add_library(granbeam_stages STATIC ${GRANBEAM_STAGE_SOURCES})
target_link_libraries(granbeam_stages PUBLIC granbeam_sim CLI11::CLI11)
foreach(stage prepare jam bend)
  add_executable(granbeam-${stage} sim/apps/granbeam_${stage}.cpp)
  target_link_libraries(granbeam-${stage} PRIVATE granbeam_stages)
endforeach()

# --- tests ---
enable_testing()
include(GoogleTest)
function(granbeam_test_suite name label extra_property extra_value)
  file(GLOB srcs CONFIGURE_DEPENDS ${ARGN})
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE granbeam_sim GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GRANBEAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             GRANBEAM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  # One OpenMP thread per test process unless a test asks for more: ctest -j runs processes side by
  # side, and spinning OpenMP teams on an oversubscribed machine slow everything down.
  # gtest_add_tests scans the sources at configure time, so list-valued properties (several
  # labels, several variables) can be set on the tests it returns.
  gtest_add_tests(TARGET ${name} SOURCES ${srcs} TEST_LIST tests)
  set_tests_properties(${tests} PROPERTIES LABELS "${label}"
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive"
                       ${extra_property} ${extra_value})
endfunction()
granbeam_test_suite(granbeam_unit_tests unit TIMEOUT 600 ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp)
file(GLOB GRANBEAM_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/validation/test_*.cpp)
list(FILTER GRANBEAM_VALIDATION_SOURCES EXCLUDE REGEX "test_threads_")
granbeam_test_suite(granbeam_validation_tests validation TIMEOUT 1200 ${GRANBEAM_VALIDATION_SOURCES})
# Tests that run OpenMP teams of several threads: never side by side with other tests.
granbeam_test_suite(granbeam_threads_tests validation RUN_SERIAL TRUE
                    ${CMAKE_SOURCE_DIR}/tests/validation/test_threads_*.cpp)
# Stability suite (issue 8): hard cases stay finite and bounded.
granbeam_test_suite(granbeam_stability_tests stability TIMEOUT 1200
                    ${CMAKE_SOURCE_DIR}/tests/stability/test_*.cpp)
if(TARGET granbeam_stability_tests)
  # The friction and largest-dt cases run the stage executables.
  add_dependencies(granbeam_stability_tests granbeam-run granbeam-prepare granbeam-jam granbeam-bend)
endif()
# Membrane tests (issue 4), label "membrane" (the suite function takes one label: a list would be
# split into property pairs by gtest_discover_tests); the long hold and mold tests are slow_*.cpp.
granbeam_test_suite(granbeam_membrane_tests "membrane;validation" TIMEOUT 1200
                    ${CMAKE_SOURCE_DIR}/tests/membrane/test_*.cpp)
granbeam_test_suite(granbeam_membrane_threads_tests "membrane;validation" RUN_SERIAL TRUE
                    ${CMAKE_SOURCE_DIR}/tests/membrane/threads_*.cpp)
granbeam_test_suite(granbeam_membrane_slow_tests "membrane;validation;slow" TIMEOUT 1200
                    ${CMAKE_SOURCE_DIR}/tests/membrane/slow_*.cpp)
if(TARGET granbeam_membrane_tests)
  add_dependencies(granbeam_membrane_tests granbeam-run)
endif()
if(TARGET granbeam_validation_tests)
  add_dependencies(granbeam_validation_tests granbeam-run granbeam-inspect)
endif()

# --- analysis library, granbeam-analyze and their tests (issue 7; docs/analysis.md) ---
file(GLOB GRANBEAM_ANALYSIS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/analysis/*.cpp)
# Eigen's dense AVX-512 code trips GCC 12's -Wmaybe-uninitialized inside GCC's own intrinsics
# (GCC bug 105593, fixed in GCC 13); the analysis sources that use Eigen's dense algebra are built
# for the AVX2 baseline instead (they include no explicitly vectorised kernel).
if(GRANBEAM_ARCH_RESOLVED STREQUAL "x86-64-v4" AND NOT GRANBEAM_NATIVE)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/analysis/d2min.cpp
                              ${CMAKE_SOURCE_DIR}/analysis/strength_fit.cpp
                              PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3")
endif()
add_library(granbeam_analysis STATIC ${GRANBEAM_ANALYSIS_SOURCES})
target_link_libraries(granbeam_analysis PUBLIC granbeam_sim voro++)  # voro++ has no CMake config
add_dependencies(granbeam_analysis granbeam_git_version)  # analysis/table.cpp
# granbeam-analyze: the orchestrator and its commands, one file each (analysis/apps/commands/
# registry.cpp lists them).
file(GLOB GRANBEAM_ANALYZE_COMMANDS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/analysis/apps/commands/*.cpp)
add_executable(granbeam-analyze analysis/apps/granbeam_analyze.cpp ${GRANBEAM_ANALYZE_COMMANDS})
target_link_libraries(granbeam-analyze PRIVATE granbeam_analysis CLI11::CLI11)
target_link_libraries(granbeam_unit_tests PRIVATE granbeam_analysis)  # tests/unit/test_analysis_*
granbeam_test_suite(granbeam_analysis_tests analysis TIMEOUT 600
                    ${CMAKE_SOURCE_DIR}/tests/analysis/test_*.cpp)
if(TARGET granbeam_analysis_tests)
  target_link_libraries(granbeam_analysis_tests PRIVATE granbeam_analysis)
  add_dependencies(granbeam_analysis_tests granbeam-analyze)
endif()
# Every figure script renders on synthetic tables (figures/check.sh).
add_test(NAME FiguresRender COMMAND sh ${CMAKE_SOURCE_DIR}/figures/check.sh ${CMAKE_BINARY_DIR}/figures-check
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(FiguresRender PROPERTIES LABELS analysis TIMEOUT 300)
# Stage tests (issue 5), label "stages": the smoke beam through prepare, jam and bend.
granbeam_test_suite(granbeam_stage_tests "stages;validation" TIMEOUT 1200
                    ${CMAKE_SOURCE_DIR}/tests/stages/test_*.cpp)
if(TARGET granbeam_stage_tests)
  target_link_libraries(granbeam_stage_tests PRIVATE granbeam_stages)
  add_dependencies(granbeam_stage_tests granbeam-prepare granbeam-jam granbeam-bend)
endif()
# The pipeline's sweep expansion on the shipped profiles and on broken ones (docs/pipeline.md).
add_test(NAME PipelineSweep
         COMMAND sh ${CMAKE_SOURCE_DIR}/tests/pipeline/sweep_expansion.sh $<TARGET_FILE:granbeam-sweep>
                 ${CMAKE_BINARY_DIR}/pipeline-sweep-check
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(PipelineSweep PROPERTIES LABELS unit TIMEOUT 120)
# run_stage.sh's resume rules, with a stand-in stage (docs/pipeline.md, "Interrupted runs").
add_test(NAME PipelineResumeKey
         COMMAND sh ${CMAKE_SOURCE_DIR}/tests/pipeline/run_stage_resume.sh
                 ${CMAKE_BINARY_DIR}/pipeline-resume-check
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(PipelineResumeKey PROPERTIES LABELS unit TIMEOUT 60)
# make ONLY=<filter>, a partial sweep, planned on the smoke profile in a scratch folder
# (docs/pipeline.md, "Partial sweeps"): exact plans, the filter's grammar and errors, status and
# cost, the heatmaps' empty cells; no stage runs.
add_test(NAME PipelineOnly
         COMMAND sh ${CMAKE_SOURCE_DIR}/tests/pipeline/only_filter.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_BINARY_DIR}/pipeline-only-check
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(PipelineOnly PROPERTIES LABELS unit TIMEOUT 120)
# The accuracy study's aggregation over seeds on synthetic per-case rows (docs/accuracy.md).
add_test(NAME PipelineAccuracyAggregate
         COMMAND sh ${CMAKE_SOURCE_DIR}/tests/pipeline/accuracy_aggregate.sh
                 ${CMAKE_BINARY_DIR}/pipeline-accuracy-check
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(PipelineAccuracyAggregate PROPERTIES LABELS unit TIMEOUT 60)
# make check-findings' report on synthetic tables with known answers (docs/analysis.md, "Findings").
add_test(NAME PipelineCheckFindings
         COMMAND sh ${CMAKE_SOURCE_DIR}/tests/pipeline/check_findings.sh
                 ${CMAKE_BINARY_DIR}/pipeline-findings-check
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(PipelineCheckFindings PROPERTIES LABELS "unit;analysis" TIMEOUT 60)
# The layer order of docs/architecture.md: no source includes a header of a higher layer; and the
# check itself fails on an order that the tree breaks (effects placed below membrane).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Architecture.NoIncludeRunsFromALowerLayerToAHigherOne
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/architecture/check_layers.py
                 ${CMAKE_SOURCE_DIR})
add_test(NAME Architecture.LayerCheck_FailsOnAnOrderTheIncludesBreak
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/architecture/check_layers.py
                 --order "core < neighbors < integrate < engine < contact < boundaries < effects < membrane < io < scene < stages < analysis < apps"
                 ${CMAKE_SOURCE_DIR})
set_tests_properties(Architecture.NoIncludeRunsFromALowerLayerToAHigherOne
                     Architecture.LayerCheck_FailsOnAnOrderTheIncludesBreak PROPERTIES LABELS unit TIMEOUT 60)
set_tests_properties(Architecture.LayerCheck_FailsOnAnOrderTheIncludesBreak PROPERTIES WILL_FAIL TRUE)
# The XDMF sidecars in ParaView (label "paraview", docs/checkpoint-format.md): small outputs of
# every kind opened with ParaView's default reader for .xdmf and the legacy one, checked against
# the HDF5. Needs pvpython (make deps-viz); without it the test reports itself skipped.
find_program(GRANBEAM_PVPYTHON pvpython)
if(GRANBEAM_PVPYTHON)
  add_test(NAME ParaviewSidecars
           COMMAND ${GRANBEAM_PVPYTHON} ${CMAKE_SOURCE_DIR}/tests/paraview/check_sidecars.py
                   ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_BINARY_DIR}/paraview-check ${CMAKE_SOURCE_DIR})
else()
  add_test(NAME ParaviewSidecars
           COMMAND sh -c "echo 'ParaviewSidecars skipped: no pvpython at configure time (make deps-viz)'; exit 77")
endif()
set_tests_properties(ParaviewSidecars PROPERTIES LABELS paraview TIMEOUT 300 SKIP_RETURN_CODE 77)
# analysis/python/plot_bending.py on the tiny beam's bending file (label "python",
# docs/outputs.md): a valid PNG, and a summary whose numbers are the file's (read with h5py).
# Runs Debian's Python, which has h5py, numpy and matplotlib after make deps (a python3 earlier on
# PATH may lack them); without them the test reports itself skipped.
set(GRANBEAM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with h5py, numpy and matplotlib (label python)")
if(EXISTS ${GRANBEAM_PYTHON})
  add_test(NAME PythonPlotBending
           COMMAND ${GRANBEAM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/python/check_plot_bending.py
                   ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${CMAKE_BINARY_DIR}/python-check ${CMAKE_SOURCE_DIR})
else()
  add_test(NAME PythonPlotBending
           COMMAND sh -c "echo 'PythonPlotBending skipped: no ${GRANBEAM_PYTHON} (make deps)'; exit 77")
endif()
set_tests_properties(PythonPlotBending PROPERTIES LABELS python TIMEOUT 300 SKIP_RETURN_CODE 77)
# The published galleries in a browser (label "browser", make test-browser): headless Chromium
# opens every docs/gallery/*/index.html and */*/index.html (a profile's archive/ page); every
# image must load and every link resolve (tests/browser/check_gallery.py). Needs chromium (make
# deps-viz); without it the test reports itself skipped.
find_program(GRANBEAM_CHROMIUM NAMES chromium chromium-browser)
if(GRANBEAM_CHROMIUM AND EXISTS ${GRANBEAM_PYTHON})
  add_test(NAME BrowserGallery
           COMMAND ${GRANBEAM_PYTHON} ${CMAKE_SOURCE_DIR}/tests/browser/check_gallery.py
                   --chromium ${GRANBEAM_CHROMIUM} ${CMAKE_SOURCE_DIR}/docs/gallery)
else()
  add_test(NAME BrowserGallery
           COMMAND sh -c "echo 'BrowserGallery skipped: no chromium at configure time (make deps-viz)'; exit 77")
endif()
set_tests_properties(BrowserGallery PROPERTIES LABELS browser TIMEOUT 300 SKIP_RETURN_CODE 77)
# The fuzz suite (label "fuzz"): bad inputs per family (scene, beam, HDF5 damage, CLI, signals,
# analyses) fail cleanly, nothing is left behind and no existing file changes.
granbeam_test_suite(granbeam_fuzz_tests fuzz TIMEOUT 600 ${CMAKE_SOURCE_DIR}/tests/fuzz/test_*.cpp)
if(TARGET granbeam_fuzz_tests)
  target_link_libraries(granbeam_fuzz_tests PRIVATE granbeam_stages)
  add_dependencies(granbeam_fuzz_tests granbeam-run granbeam-prepare granbeam-jam granbeam-bend
                   granbeam-inspect granbeam-analyze)
endif()
