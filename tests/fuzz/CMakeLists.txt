# libFuzzer targets (OOZE_FUZZ=ON, clang): scripts/fuzz.sh builds and runs them.
foreach(target scene_fuzzer state_fuzzer dataset_fuzzer)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE ooze_scene ooze_sim)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
