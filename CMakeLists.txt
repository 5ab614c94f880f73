# lnt: Leave No Trace, safe reset-free reinforcement learning in C++.
cmake_minimum_required(VERSION 3.18)
project(lnt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LNT_BUILD_TESTS "Build the GoogleTest suite" ON)
# A build from scratch (the README's, CI's) is a unity build: a few large
# translation units build in under half the time of one per source. For an
# edit-compile loop, configure with -DCMAKE_UNITY_BUILD=OFF (docs/architecture.md).
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON CACHE BOOL "Build each target from a few large translation units")
endif()
# CI builds the unit tests once more with AddressSanitizer and
# UndefinedBehaviorSanitizer (.ci/run); any finding fails the test.
option(LNT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(LNT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Torch REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(box2d REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Protobuf REQUIRED)
find_package(ONNX REQUIRED)
# The updates' hand-written passes call sgemm directly: OpenBLAS, the BLAS libtorch itself uses.
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
include(cmake/embed_model.cmake)

# The library: everything but the command line. Every source under src/ is
# part of it, and every MuJoCo model beside a task's code is compiled in, so a
# new task or algorithm is its own files plus one registration line.
file(GLOB_RECURSE LNT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB LNT_MODELS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/envs/mujoco/*.xml)
# The build's commit, type and compiler, written anew at every build (run summaries record them).
set(LNT_BUILD_INFO ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(lnt_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${LNT_BUILD_INFO}
          -DBUILD_TYPE=${CMAKE_BUILD_TYPE} "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${LNT_BUILD_INFO}
  COMMENT "Recording the build's commit")
add_library(lnt ${LNT_SOURCES} ${LNT_BUILD_INFO})
add_dependencies(lnt lnt_build_info)
set_source_files_properties(${LNT_BUILD_INFO} PROPERTIES GENERATED ON SKIP_UNITY_BUILD_INCLUSION ON
                            SKIP_PRECOMPILE_HEADERS ON)
add_library(lnt::lnt ALIAS lnt)
foreach(xml ${LNT_MODELS})
  get_filename_component(model ${xml} NAME_WE)
  lnt_embed_model(lnt ${model} ${xml})
endforeach()
target_include_directories(lnt PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Headers of the library's own, not installed (config/toml_fields.hpp).
target_include_directories(lnt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lnt PUBLIC torch nlohmann_json::nlohmann_json mujoco::mujoco
                          PRIVATE tomlplusplus::tomlplusplus OpenGL::EGL box2d::box2d ZLIB::ZLIB BLAS::BLAS onnx_proto
                                  ${CMAKE_DL_LIBS})
target_compile_options(lnt PRIVATE -Wall -Wextra)
# The updates' elementwise loops: vectorised (their square roots need no errno), outside the unity units;
# no fused multiply-adds, so that their AVX-512 clones give the numbers the plain ones give.
set_source_files_properties(src/agents/ensemble_pass.cpp src/agents/fused_adam.cpp src/agents/squashed_gaussian.cpp
  PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno;-ffp-contract=off" SKIP_UNITY_BUILD_INCLUSION ON
  SKIP_PRECOMPILE_HEADERS ON)
# glibc's vector maths (libmvec, x86-64, glibc 2.35 or later): SAC's squashed Gaussian calls its
# tanh, exp and log1p on 4, 8 or 16 values at a time; without it, the scalar functions
find_library(LNT_LIBMVEC mvec)
if(LNT_LIBMVEC AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LIBRARIES ${LNT_LIBMVEC})
  check_cxx_source_compiles("extern \"C\" void _ZGVdN8v_tanhf();
int main() { void (*f)() = &_ZGVdN8v_tanhf; return f ? 0 : 1; }" LNT_LIBMVEC_HAS_TANHF)
  unset(CMAKE_REQUIRED_LIBRARIES)
endif()
if(LNT_LIBMVEC_HAS_TANHF)
  set_property(SOURCE src/agents/squashed_gaussian.cpp APPEND PROPERTY COMPILE_DEFINITIONS LNT_HAVE_LIBMVEC)
  target_link_libraries(lnt PRIVATE ${LNT_LIBMVEC})
endif()
# LibTorch's headers dominate the build: parse them once per target.
target_precompile_headers(lnt PRIVATE <torch/torch.h>)
set_target_properties(lnt PROPERTIES POSITION_INDEPENDENT_CODE ON)
# A program linked with lnt exports lnt's symbols, as the lnt binary does: a plugin (built against
# lnt::plugin, with no copy of lnt) that it loads resolves its calls into the program's one copy.
target_link_options(lnt INTERFACE "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:LINKER:--export-dynamic>")

# The plot script ships with the library; the binary finds it beside itself
# (build tree) or under share/lnt (install tree).
set(LNT_PLOT_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/scripts/lnt_plot.py)
add_custom_target(lnt_share ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/lnt
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${LNT_PLOT_SCRIPT} ${CMAKE_BINARY_DIR}/share/lnt/lnt_plot.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/bench/sac_reference.py
          ${CMAKE_BINARY_DIR}/share/lnt/sac_reference.py
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/configs ${CMAKE_BINARY_DIR}/share/lnt/configs
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/experiments
          ${CMAKE_BINARY_DIR}/share/lnt/experiments
  COMMENT "Copying the plot script, configs and experiments beside the binary")
target_compile_definitions(lnt PRIVATE
  LNT_INSTALLED_PLOT_SCRIPT="${CMAKE_INSTALL_FULL_DATADIR}/lnt/lnt_plot.py")

# The command line: the library lnt::cli (lnt::cli_main, every subcommand),
# and the lnt binary, which is cli_main alone.
file(GLOB LNT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/lnt/*.cpp)
list(FILTER LNT_CLI_SOURCES EXCLUDE REGEX "apps/lnt/main\\.cpp$")
add_library(lnt_command_line ${LNT_CLI_SOURCES})
add_library(lnt::cli ALIAS lnt_command_line)
set_target_properties(lnt_command_line PROPERTIES EXPORT_NAME cli POSITION_INDEPENDENT_CODE ON)
target_link_libraries(lnt_command_line PUBLIC lnt PRIVATE CLI11::CLI11)
target_compile_options(lnt_command_line PRIVATE -Wall -Wextra)
target_compile_definitions(lnt_command_line PRIVATE LNT_VERSION="${PROJECT_VERSION}")
target_precompile_headers(lnt_command_line PRIVATE <torch/torch.h>)
add_executable(lnt_cli apps/lnt/main.cpp)
set_target_properties(lnt_cli PROPERTIES OUTPUT_NAME lnt RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_link_libraries(lnt_cli PRIVATE lnt_command_line)
# plugins (lnt --plugin) call into the binary: it holds all of lnt and exports its symbols
set_target_properties(lnt_cli PROPERTIES ENABLE_EXPORTS ON)
target_link_options(lnt_cli PRIVATE "LINKER:--whole-archive" "$<TARGET_FILE:lnt>" "LINKER:--no-whole-archive")
add_dependencies(lnt_cli lnt_share)

# What a plugin builds against: lnt's headers and their dependencies' headers, no copy of lnt
add_library(lnt_plugin_api INTERFACE)
add_library(lnt::plugin ALIAS lnt_plugin_api)
set_target_properties(lnt_plugin_api PROPERTIES EXPORT_NAME plugin)
target_include_directories(lnt_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(lnt_plugin_api INTERFACE torch nlohmann_json::nlohmann_json mujoco::mujoco)

# The Python package (python/), with Debian's pybind11 and /usr/bin/python3, whose numpy it uses
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module Development.Embed)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
endif()
option(LNT_PYTHON "Build the Python package lnt (pybind11)" ${pybind11_FOUND})
if(LNT_PYTHON)
  set(LNT_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python)
  add_subdirectory(python)
endif()

if(LNT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install rules: find_package(lnt) gives lnt::lnt, lnt::cli and lnt::plugin.
install(TARGETS lnt lnt_command_line lnt_plugin_api EXPORT lntTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS lnt_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/lnt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${LNT_PLOT_SCRIPT} bench/sac_reference.py DESTINATION ${CMAKE_INSTALL_DATADIR}/lnt)
install(DIRECTORY configs experiments DESTINATION ${CMAKE_INSTALL_DATADIR}/lnt)
install(EXPORT lntTargets NAMESPACE lnt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lnt)
configure_package_config_file(cmake/lntConfig.cmake.in
  ${CMAKE_BINARY_DIR}/lntConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lnt)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/lntConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/lntConfig.cmake ${CMAKE_BINARY_DIR}/lntConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lnt)
