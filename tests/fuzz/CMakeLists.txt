# libFuzzer targets (clang; configure with -DWOLF_BUILD_FUZZERS=ON and
# -DWOLF_SANITIZE=address,undefined,fuzzer-no-link so the libraries are
# instrumented too). scripts/fuzz.sh builds and runs them on corpus/.
function(wolf_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE wolf_runner)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

wolf_fuzzer(fuzz_input)
wolf_fuzzer(fuzz_summarize)
