cmake_minimum_required(VERSION 3.20)
project(terrell VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The libraries go into the Python module (a shared object) as well as the executables.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TERRELL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TERRELL_TESTS "Build the test suite" ON)
option(TERRELL_FUZZ "Build the libFuzzer targets in tests/fuzz (Clang only)" OFF)

# Every dependency comes from Debian 12 (README.md, "Dependencies").
find_package(embree 3 CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)   # Debian ships it as a shared library
find_package(TBB CONFIG REQUIRED)
find_package(PNG REQUIRED)
# OpenColorIO's CMake config is broken on Debian 12 (it points at /include): use pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO)
# Little CMS 2: CIELAB and CIEDE2000 for `terrell compare` (io/image_compare.cpp).
pkg_check_modules(LCMS2 REQUIRED IMPORTED_TARGET lcms2)

if(TERRELL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# --- Build flags (measured in docs/development.md 3, "Build flags") ----------------------------
# -fno-semantic-interposition: the code is position-independent (it goes into the Python module
#   too), and without this GCC must assume that any exported function may be replaced when the
#   program is loaded, so it neither inlines nor clones one inside its own file.
# -fno-math-errno: maths functions need not set errno (nothing here reads errno after one), so
#   sqrt and its kin are single instructions with no library call for the error case. Every result
#   stays IEEE and the images bit for bit the same: no -ffast-math, and no -fno-trapping-math
#   (measured: more instructions, not fewer).
add_compile_options(-fno-semantic-interposition -fno-math-errno)
# Link-time optimisation, in Release builds only: not under the sanitizers (RelWithDebInfo) nor
# in the fuzzer's build. No -march: the binary runs on any x86-64, and what wants AVX2 chooses it
# at run time (core/visibility/group_tree.cpp).
option(TERRELL_LTO "Link-time optimisation in Release builds" ON)
if(TERRELL_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT TERRELL_SANITIZE AND NOT TERRELL_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT TERRELL_IPO OUTPUT TERRELL_IPO_ERROR LANGUAGES CXX)
  if(TERRELL_IPO)
    # Also what pybind11 follows for the Python module, instead of its own -flto.
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  else()
    message(STATUS "No link-time optimisation: ${TERRELL_IPO_ERROR}")
  endif()
endif()

# --- The floors ---------------------------------------------------------------------------------
# The sources are stacked in floors, each a library that may use only the floors below it:
#   util → spectral → core → io → apps/job → apps/cli (terrell) and python (the module).
# An include that climbs a floor fails the build: each floor compiles against an include root
# of its own in the build tree (floors/NAME), holding links to its own folder and the folders
# below it only, and the source tree itself is not on its include path. So `#include
# "core/scene.h"` in spectral/ is "No such file or directory". (The test suite and the fuzzer
# include from the source tree: they test every floor.)
set(TERRELL_FLOORS ${CMAKE_BINARY_DIR}/floors)
# terrell_floor(NAME FOLDER...): ${TERRELL_FLOORS}/NAME/FOLDER -> the source folder, for each.
function(terrell_floor name)
  foreach(folder ${ARGN})
    set(link ${TERRELL_FLOORS}/${name}/${folder})
    get_filename_component(parent ${link} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(CREATE_LINK ${CMAKE_SOURCE_DIR}/${folder} ${link} SYMBOLIC)
  endforeach()
endfunction()
terrell_floor(util util)
terrell_floor(spectral util spectral)
terrell_floor(core util spectral core)
terrell_floor(io util spectral core io)
terrell_floor(job util spectral core io apps/job)
terrell_floor(cli util spectral core io apps/job apps/cli)
terrell_floor(python util spectral core io apps/job python)
# terrell_on_floor(TARGET NAME): TARGET's sources see floor NAME and the system's headers only.
function(terrell_on_floor target name)
  target_include_directories(${target} PRIVATE ${TERRELL_FLOORS}/${name})
endfunction()
# A header that climbs and is only ever included from above would pass the roots (the including
# floor's root finds it), so the rule is also read from the sources, whenever one changes.
file(GLOB_RECURSE TERRELL_FLOOR_FILES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/util/*.[hc]* ${CMAKE_SOURCE_DIR}/spectral/*.[hc]* ${CMAKE_SOURCE_DIR}/core/*.[hc]*
  ${CMAKE_SOURCE_DIR}/io/*.[hc]* ${CMAKE_SOURCE_DIR}/apps/*.[hc]* ${CMAKE_SOURCE_DIR}/python/*.[hc]*)
add_custom_command(OUTPUT ${TERRELL_FLOORS}/checked
  COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_floors.sh ${CMAKE_SOURCE_DIR} ${TERRELL_FLOORS}/checked
  DEPENDS ${TERRELL_FLOOR_FILES} ${CMAKE_SOURCE_DIR}/tools/check_floors.sh
  COMMENT "Checking that no include climbs a floor")
add_custom_target(floors DEPENDS ${TERRELL_FLOORS}/checked)

file(GLOB TERRELL_UTIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/util/*.cpp)
add_library(terrell_util STATIC ${TERRELL_UTIL_SOURCES})
terrell_on_floor(terrell_util util)
add_dependencies(terrell_util floors)
# util/data_path.h: the shipped data in the source tree, the generated table in the build tree.
target_compile_definitions(terrell_util PUBLIC
  TERRELL_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  TERRELL_GENERATED_DIR="${CMAKE_BINARY_DIR}/data")

# spectral/ is two libraries: colour matching and wavelength sampling (terrell_cie) stand alone,
# so the table optimiser below does not have to be rebuilt (and the table recomputed) whenever
# the rest changes.
set(TERRELL_CIE_SOURCES ${CMAKE_SOURCE_DIR}/spectral/cie.cpp ${CMAKE_SOURCE_DIR}/spectral/wavelengths.cpp)
add_library(terrell_cie STATIC ${TERRELL_CIE_SOURCES})
terrell_on_floor(terrell_cie spectral)
target_link_libraries(terrell_cie PUBLIC terrell_util)
file(GLOB TERRELL_SPECTRAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/spectral/*.cpp)
list(REMOVE_ITEM TERRELL_SPECTRAL_SOURCES ${TERRELL_CIE_SOURCES})
add_library(terrell_spectral STATIC ${TERRELL_SPECTRAL_SOURCES})
terrell_on_floor(terrell_spectral spectral)
target_link_libraries(terrell_spectral PUBLIC terrell_cie)

# The energy-conserving glTF model's albedo table (physics.md 14.2), computed by quadrature at
# build time (a tenth of a second) and compiled into the library, instead of at every start.
set(TERRELL_GGX_ALBEDO_QUADRATURE ${CMAKE_SOURCE_DIR}/core/bsdf/ggx_albedo_quadrature.cpp)
add_executable(ggx_albedo_table apps/ggx_albedo_table.cpp ${TERRELL_GGX_ALBEDO_QUADRATURE})
terrell_on_floor(ggx_albedo_table core)
target_link_libraries(ggx_albedo_table PRIVATE TBB::tbb)
set(TERRELL_GENERATED_SOURCES ${CMAKE_BINARY_DIR}/generated)
set(TERRELL_GGX_ALBEDO_TABLE ${TERRELL_GENERATED_SOURCES}/ggx_albedo_table.inc)
add_custom_command(OUTPUT ${TERRELL_GGX_ALBEDO_TABLE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TERRELL_GENERATED_SOURCES}
  COMMAND ggx_albedo_table ${TERRELL_GGX_ALBEDO_TABLE}
  DEPENDS ggx_albedo_table
  COMMENT "Tabulating the GGX lobe's albedo")

file(GLOB TERRELL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*.cpp ${CMAKE_SOURCE_DIR}/core/*/*.cpp)
list(REMOVE_ITEM TERRELL_CORE_SOURCES ${TERRELL_GGX_ALBEDO_QUADRATURE})
add_library(terrell_core STATIC ${TERRELL_CORE_SOURCES} ${TERRELL_GGX_ALBEDO_TABLE})
terrell_on_floor(terrell_core core)
target_include_directories(terrell_core PRIVATE ${TERRELL_GENERATED_SOURCES})
target_link_libraries(terrell_core PUBLIC terrell_spectral embree TBB::tbb)
# The group tree's SIMD tests promise the bits of its scalar test; a fused multiply-add (which
# GCC forms wherever the target has FMA, e.g. -march=native) in one but not the other breaks it.
# The watertight triangle test (core/watertight_triangle.h, in core/bvh.cpp) needs each edge
# function rounded the same way in both triangles of an edge, which a contraction breaks too.
# When the target has FMA they also stay out of link-time optimisation: GCC inlines across files
# there, and a function of these files inlined into one built with contraction is contracted
# (with -march=x86-64-v3 and LTO the group tree's bit-for-bit test failed). The baseline x86-64
# has no FMA, so nothing can be contracted and they are optimised with the rest.
set(TERRELL_CONTRACT_OFF -ffp-contract=off)
if(CMAKE_INTERPROCEDURAL_OPTIMIZATION)
  include(CheckCXXSourceCompiles)
  check_cxx_source_compiles("#if !defined(__FMA__) && !defined(__FMA4__)\n#error no FMA\n#endif\nint main() {}"
    TERRELL_TARGET_HAS_FMA)
  if(TERRELL_TARGET_HAS_FMA)
    list(APPEND TERRELL_CONTRACT_OFF -fno-lto)
  endif()
endif()
set_source_files_properties(core/visibility/group_tree.cpp core/bvh.cpp tests/test_watertight.cpp
  PROPERTIES COMPILE_OPTIONS "${TERRELL_CONTRACT_OFF}")

file(GLOB TERRELL_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/io/*.cpp ${CMAKE_SOURCE_DIR}/io/*/*.cpp)
add_library(terrell_io STATIC ${TERRELL_IO_SOURCES})
terrell_on_floor(terrell_io io)
target_link_libraries(terrell_io PUBLIC terrell_core
  OpenEXR::OpenEXR TinyGLTF::TinyGLTF PNG::PNG PkgConfig::OCIO PkgConfig::LCMS2)

# The Jakob & Hanika 2019 RGB -> spectrum coefficient table, computed by our own optimiser
# at build time (~20 s on 2 cores) instead of shipping a 9 MB binary in the repository.
add_executable(rgb2spec_opt apps/rgb2spec_opt.cpp)
terrell_on_floor(rgb2spec_opt spectral)
target_link_libraries(rgb2spec_opt PRIVATE terrell_cie TBB::tbb)
set(TERRELL_RGB2SPEC_TABLE ${CMAKE_BINARY_DIR}/data/rgb2spec_srgb.bin)
add_custom_command(OUTPUT ${TERRELL_RGB2SPEC_TABLE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/data
  COMMAND rgb2spec_opt ${TERRELL_RGB2SPEC_TABLE}
  DEPENDS rgb2spec_opt
  COMMENT "Optimising the RGB -> spectrum sigmoid table")
add_custom_target(rgb2spec_table ALL DEPENDS ${TERRELL_RGB2SPEC_TABLE})

# What the programs share: one render as a user asks for it (apps/job/render_job.h), for the
# command line and the Python module alike.
file(GLOB TERRELL_JOB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/job/*.cpp)
add_library(terrell_job STATIC ${TERRELL_JOB_SOURCES})
terrell_on_floor(terrell_job job)
target_link_libraries(terrell_job PUBLIC terrell_io)

file(GLOB TERRELL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/cli/*.cpp
  ${CMAKE_SOURCE_DIR}/apps/cli/*/*.cpp)
add_executable(terrell apps/terrell.cpp ${TERRELL_CLI_SOURCES})
terrell_on_floor(terrell cli)
target_compile_definitions(terrell PRIVATE TERRELL_VERSION="${PROJECT_VERSION}")
target_link_libraries(terrell PRIVATE terrell_job)
add_dependencies(terrell rgb2spec_table)

if(TERRELL_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  file(GLOB TERRELL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  add_executable(terrell_tests ${TERRELL_TEST_SOURCES} ${TERRELL_GGX_ALBEDO_QUADRATURE})
  # The tests reach every floor, from the source tree.
  target_include_directories(terrell_tests PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(terrell_tests PRIVATE terrell_job GTest::gtest GTest::gtest_main)
  target_compile_definitions(terrell_tests PRIVATE
    TERRELL_CLI="$<TARGET_FILE:terrell>"
    TERRELL_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
    TERRELL_TEST_OUT="${CMAKE_BINARY_DIR}/test-out")
  add_dependencies(terrell_tests rgb2spec_table terrell)
  gtest_discover_tests(terrell_tests
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600)
  add_subdirectory(tests/regression)
  # The study charts (apps/study_plot.py) with Debian's python3 and matplotlib.
  add_test(NAME StudyPlot.ChartsAndErrors
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/study_plot_test.sh ${CMAKE_SOURCE_DIR}/apps/study_plot.py
            ${CMAKE_SOURCE_DIR}/data/cie1931_2deg_360_830_1nm.csv)
  set_tests_properties(StudyPlot.ChartsAndErrors PROPERTIES TIMEOUT 300)
  # An include that climbs a floor is "No such file or directory" in every floor's root.
  add_test(NAME Floors.AClimbingIncludeIsNotFound
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/floors/check.sh ${CMAKE_CXX_COMPILER} ${TERRELL_FLOORS})
  # `terrell bench` at tiny sizes: bench.json parses and has every section (no timings checked).
  add_test(NAME Bench.JsonSmoke
    COMMAND bash ${CMAKE_SOURCE_DIR}/tools/bench_smoke.sh $<TARGET_FILE:terrell> ${CMAKE_SOURCE_DIR})
  set_tests_properties(Bench.JsonSmoke PROPERTIES TIMEOUT 60)
endif()

# --- Blender add-on (blender/render_terrell), driven headless in Debian's Blender -------------
# Labelled integration: it tests Blender's exporter and our Python, no C++ the sanitizers see.
if(TERRELL_TESTS)
  add_test(NAME Blender.AddonRendersAMovingBody
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/blender/run.sh $<TARGET_FILE:terrell>)
  set_tests_properties(Blender.AddonRendersAMovingBody PROPERTIES LABELS integration TIMEOUT 600)
endif()
# --- end of the Blender add-on's test ----------------------------------------------------------

# A one-node Slurm cluster started and stopped by the test (tests/slurm/run.sh) for `terrell farm`.
if(TERRELL_TESTS)
  foreach(case "merge;FarmMergesToTheSingleProcessRender" "requeue;RequeuedTaskResumesItsPart")
    list(GET case 0 scenario)
    list(GET case 1 what)
    set(name Slurm.${what})
    add_test(NAME ${name}
      COMMAND bash ${CMAKE_SOURCE_DIR}/tests/slurm/run.sh $<TARGET_FILE:terrell> ${CMAKE_SOURCE_DIR} ${scenario})
    # One cluster at a time: both would share the machine's two cores and slurmd's node name.
    set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT 400 RESOURCE_LOCK slurm)
  endforeach()
endif()

# --- Python module: import terrell (python/CMakeLists.txt) ---
add_subdirectory(python)
# --- end of the Python module ---

if(TERRELL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
