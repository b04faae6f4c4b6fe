# The fuzz harnesses' names (tests/fuzz/CMakeLists.txt builds fuzz_<name> for each; the
# main tree's ctest runs each for a bounded time in the sanitizer tree): one list for both.
set(MOTIONCUE_FUZZ_NAMES platform_config hydraulic_config cueing_config vehicle_config servo_config scenario
    engine_config csv daemon_config lcm_log daemon_decode)
