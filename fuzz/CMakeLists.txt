# libFuzzer targets for every parser of user input (docs/reliability.md).
# Configured only with -DCVARL_FUZZ=ON and clang; scripts/fuzz.sh builds and
# runs them. Each target is fuzz/<name>_fuzz.cc -> bin/fuzz_<name>.

# Compile toml++ into the targets instead of calling Debian's prebuilt
# libtomlplusplus.so, so that the TOML parser itself runs under ASan and
# UBSan and gives libFuzzer coverage to steer by.
# Its assertions are off as in the release library (toml_release_asserts.h
# says why).
set_target_properties(tomlplusplus::tomlplusplus PROPERTIES
  INTERFACE_COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/toml_release_asserts.h"
  INTERFACE_COMPILE_DEFINITIONS "TOML_HEADER_ONLY=1")

function(cvarl_fuzz_target name)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

cvarl_fuzz_target(csv cvarl_core)
cvarl_fuzz_target(model cvarl_sysid)
cvarl_fuzz_target(config cvarl_experiment)
cvarl_fuzz_target(qtable cvarl_learn)
cvarl_fuzz_target(agent cvarl_learn)
cvarl_fuzz_target(results cvarl_report)
