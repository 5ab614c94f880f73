# The test suite: unit tests of every rule, learning tests with tiny budgets,
# config fixtures and CLI exit codes.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(lnt_tests
  core/space_test.cpp
  trainer/abort_rule_test.cpp
  trainer/reset_attempts_test.cpp
  trainer/trainer_test.cpp
  trainer/simulation_failure_test.cpp
  envs/gridworld_test.cpp
  envs/registry_test.cpp
  envs/pendulum_test.cpp
  envs/rewards_test.cpp
  envs/mujoco_test.cpp
  envs/bipedal_walker_test.cpp
  agents/ensemble_mlp_test.cpp
  agents/replay_buffer_test.cpp
  agents/ddqn_test.cpp
  agents/actor_critic_test.cpp
  config/config_loader_test.cpp
  experiment/experiment_test.cpp
)
target_link_libraries(lnt_tests PRIVATE lnt GTest::gtest_main)
target_compile_definitions(lnt_tests PRIVATE
  LNT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LNT_BINARY="$<TARGET_FILE:lnt_cli>")
add_dependencies(lnt_tests lnt_cli)
gtest_discover_tests(lnt_tests DISCOVERY_TIMEOUT 60)

# The installed package works for a user's own environment outside the tree.
add_test(NAME InstalledPackage.CustomEnvironmentBuildsAndTrains
  COMMAND ${PROJECT_SOURCE_DIR}/examples/custom_env/check.sh ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/example_check)
