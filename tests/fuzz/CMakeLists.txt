# libFuzzer target for the scene loader. Added from the top level with
#   option(TERRELL_FUZZ "Build the libFuzzer targets (Clang only)" OFF)
#   if(TERRELL_FUZZ) add_subdirectory(tests/fuzz) endif()
# and run by tests/fuzz/run.sh BUILD_DIR SECONDS.
#
# The loader's own sources are compiled straight into the fuzzer with the fuzzer and sanitizer
# flags, rather than reusing the floors' libraries (terrell_io and below), so the code under
# test is instrumented whatever TERRELL_SANITIZE says. tinygltf itself is Debian's shared
# library (not instrumented).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "TERRELL_FUZZ needs Clang (libFuzzer); fuzz_loader is not built with "
                  "${CMAKE_CXX_COMPILER_ID}. Configure with CC=clang CXX=clang++.")
  return()
endif()

set(TERRELL_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                       -fno-omit-frame-pointer)

# The loader: io/gltf_loader.cpp, its tinygltf side in io/gltf/, and the format-agnostic pieces
# it shares (extras, messages, the scene-folder rule, the node tree and its velocities, the
# environment map's image decoders and the star list it may name, and util/'s CSV reader).
file(GLOB TERRELL_FUZZ_LOADER_STAGES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/io/gltf/*.cpp)
add_executable(fuzz_loader
  ${CMAKE_CURRENT_LIST_DIR}/fuzz_loader.cpp
  ${CMAKE_SOURCE_DIR}/io/gltf_loader.cpp
  ${TERRELL_FUZZ_LOADER_STAGES}
  ${CMAKE_SOURCE_DIR}/io/extras.cpp
  ${CMAKE_SOURCE_DIR}/io/environment_image.cpp
  ${CMAKE_SOURCE_DIR}/io/exr_reader.cpp
  ${CMAKE_SOURCE_DIR}/io/star_list.cpp
  ${CMAKE_SOURCE_DIR}/io/messages.cpp
  ${CMAKE_SOURCE_DIR}/io/scene_folder.cpp
  ${CMAKE_SOURCE_DIR}/io/scene_nodes.cpp
  ${CMAKE_SOURCE_DIR}/core/scene_desc.cpp
  ${CMAKE_SOURCE_DIR}/core/world_line.cpp
  ${CMAKE_SOURCE_DIR}/core/lorentz.cpp
  ${CMAKE_SOURCE_DIR}/spectral/cie.cpp
  ${CMAKE_SOURCE_DIR}/spectral/photometry.cpp
  ${CMAKE_SOURCE_DIR}/spectral/rgb2spec.cpp
  ${CMAKE_SOURCE_DIR}/spectral/rgb_sampled.cpp
  ${CMAKE_SOURCE_DIR}/spectral/spectrum.cpp
  ${CMAKE_SOURCE_DIR}/spectral/wavelengths.cpp
  ${CMAKE_SOURCE_DIR}/util/csv.cpp)
target_include_directories(fuzz_loader PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(fuzz_loader PRIVATE
  TERRELL_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  TERRELL_GENERATED_DIR="${CMAKE_BINARY_DIR}/data")
# -O1 -g for readable stacks; -UNDEBUG keeps assert() live, so a failed assertion is a finding.
target_compile_options(fuzz_loader PRIVATE ${TERRELL_FUZZ_FLAGS} -O1 -g -UNDEBUG)
target_link_options(fuzz_loader PRIVATE ${TERRELL_FUZZ_FLAGS})
target_link_libraries(fuzz_loader PRIVATE TinyGLTF::TinyGLTF TBB::tbb OpenEXR::OpenEXR PNG::PNG)
# RGB colours become spectra through the generated sigmoid table; without it every RGB scene
# would stop at an InputError ("rgb2spec table ... not found") and the RGB paths go unfuzzed.
add_dependencies(fuzz_loader rgb2spec_table)
# Same place whether this file is add_subdirectory()'d or include()'d (run.sh's fallback).
set_target_properties(fuzz_loader PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests/fuzz)
