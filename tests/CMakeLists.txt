# The test suite, in four executables with ctest labels:
#   unit     - every rule with scripted agents and exact expectations, the
#              environments, the agents, configs and run-folder files;
#   learning - tiny-budget learning runs end to end;
#   cli      - the lnt binary's commands, exit codes and messages, and the
#              installed package building a user's own environment;
#   slurm    - the Slurm backend on a one-node cluster of this
#              machine, which a ctest fixture starts and stops;
# and python, the Python package's pytest suite (tests/python).
# `ctest -L unit` is the quick loop; the README's test command runs them all.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE LNT_UNIT_TESTS CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/core/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/agents/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/trainer/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/envs/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/config/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/run/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/deploy/*_test.cpp)
list(FILTER LNT_UNIT_TESTS EXCLUDE REGEX "run/run_test\\.cpp$")
file(GLOB LNT_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/lnt/*_test.cpp)
list(FILTER LNT_CLI_TESTS EXCLUDE REGEX "apps/lnt/slurm_test\\.cpp$")
set(LNT_SLURM_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/lnt/slurm_test.cpp)
set(LNT_LEARNING_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/run/run_test.cpp)

# One ctest test per unit test file (its suites, in one process: loading
# LibTorch costs about 0.7 s a process, more than most unit tests take), and
# one per test for the longer learning and cli tests.
function(lnt_add_test_file target label file)
  file(STRINGS ${file} lines REGEX "^TEST(_P|_F)?\\([A-Za-z0-9_]+,")
  set(filter "")
  foreach(line ${lines})
    string(REGEX REPLACE "^TEST(_P|_F)?\\(([A-Za-z0-9_]+),.*" "\\2" suite "${line}")
    list(APPEND filter "${suite}.*" "*/${suite}.*")
  endforeach()
  list(REMOVE_DUPLICATES filter)
  list(JOIN filter ":" filter)
  file(RELATIVE_PATH name ${CMAKE_CURRENT_SOURCE_DIR} ${file})
  add_test(NAME ${name} COMMAND ${target} --gtest_filter=${filter})
  set_tests_properties(${name} PROPERTIES LABELS ${label})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})  # a new suite is seen
endfunction()

# The Slurm tests' cluster: its own folder and ports, so that it stays clear
# of another build's, and of a cluster the machine already runs.
set(LNT_SLURM_DIR ${CMAKE_BINARY_DIR}/slurm-cluster)
string(MD5 build_hash ${CMAKE_BINARY_DIR})
string(SUBSTRING ${build_hash} 0 4 build_hash)
math(EXPR LNT_SLURM_PORT "17000 + 2 * (0x${build_hash} % 1000)")
add_test(NAME SlurmCluster.Start COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm_cluster.sh start ${LNT_SLURM_DIR})
add_test(NAME SlurmCluster.Stop COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm_cluster.sh stop ${LNT_SLURM_DIR})
set_tests_properties(SlurmCluster.Start PROPERTIES FIXTURES_SETUP slurm LABELS slurm
                     ENVIRONMENT LNT_SLURM_PORT=${LNT_SLURM_PORT})
set_tests_properties(SlurmCluster.Stop PROPERTIES FIXTURES_CLEANUP slurm LABELS slurm)

# A plugin that marks its loading, for the tests of what loads a folder's recorded plugins.
add_library(lnt_test_marker_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/plugins/marker_plugin.cpp)
target_include_directories(lnt_test_marker_plugin PRIVATE ${PROJECT_SOURCE_DIR}/include)
# A plugin that registers an environment (the 4x4 gridworld, as "plugin-gridworld"): the tests of a
# plugin's run folder loaded by a program linked with lnt and by Python.
add_library(lnt_test_grid_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/plugins/grid_plugin.cpp)
target_link_libraries(lnt_test_grid_plugin PRIVATE lnt::plugin)

foreach(label unit learning cli slurm)
  string(TOUPPER ${label} upper)
  set(target lnt_${label}_tests)
  add_executable(${target} ${LNT_${upper}_TESTS})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE lnt GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    LNT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LNT_BINARY="$<TARGET_FILE:lnt_cli>")
  if(NOT label STREQUAL unit)
    add_dependencies(${target} lnt_cli lnt_test_marker_plugin lnt_test_grid_plugin)  # they run the binary
    target_compile_definitions(${target} PRIVATE LNT_MARKER_PLUGIN="$<TARGET_FILE:lnt_test_marker_plugin>"
                                                 LNT_GRID_PLUGIN="$<TARGET_FILE:lnt_test_grid_plugin>")
  endif()
  if(label STREQUAL unit)
    foreach(file ${LNT_UNIT_TESTS})
      lnt_add_test_file(${target} ${label} ${file})
    endforeach()
  elseif(label STREQUAL slurm)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slurm FIXTURES_REQUIRED slurm
                         ENVIRONMENT SLURM_CONF=${LNT_SLURM_DIR}/slurm.conf TIMEOUT 900)
  else()
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
  endif()
endforeach()
target_precompile_headers(lnt_unit_tests PRIVATE <torch/torch.h> <gtest/gtest.h>)

# The installed package works for a user's own environment outside the tree.
add_test(NAME InstalledPackage.CustomEnvironmentBuildsAndTrains
  COMMAND ${PROJECT_SOURCE_DIR}/examples/custom_env/check.sh ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/example_check)
set_tests_properties(InstalledPackage.CustomEnvironmentBuildsAndTrains PROPERTIES LABELS cli)

# The library's folders include each other one way only (docs/architecture.md, "Layers").
add_test(NAME Layers.FoldersIncludeEachOtherOneWayOnly
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers/one_way_includes.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Layers.FoldersIncludeEachOtherOneWayOnly PROPERTIES LABELS unit)

# Every C++ source follows the root .clang-format (docs/architecture.md, "Formatting").
add_test(NAME Format.EverySourceFollowsClangFormat
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Format.EverySourceFollowsClangFormat PROPERTIES LABELS unit)

# lnt export: the models pass onnx.checker and ONNX Runtime gives lnt's own answers.
add_test(NAME Export.OnnxModelsRunInOnnxRuntimeAsLntAnswers
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_export.sh ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/export_check)
set_tests_properties(Export.OnnxModelsRunInOnnxRuntimeAsLntAnswers PROPERTIES LABELS cli)

# The Python package: its pytest suite (tests/python), on the package as built here.
if(LNT_PYTHON)
  add_test(NAME Python.PytestSuite
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.PytestSuite PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${LNT_PYTHON_PACKAGE_DIR};PYTHONDONTWRITEBYTECODE=1;LNT_SOURCE_DIR=${PROJECT_SOURCE_DIR};LNT_BINARY=$<TARGET_FILE:lnt_cli>;LNT_GRID_PLUGIN=$<TARGET_FILE:lnt_test_grid_plugin>")
  add_dependencies(lnt_python lnt_test_grid_plugin)  # the suite loads it
  add_test(NAME Python.PipInstallsThePackageIntoAVenv
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            ${PROJECT_BINARY_DIR}/pip_check)
  set_tests_properties(Python.PipInstallsThePackageIntoAVenv PROPERTIES LABELS python)
endif()
