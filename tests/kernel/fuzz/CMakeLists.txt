# Fuzzing the kernel (ctest label `fuzz`): a libFuzzer harness over byte-encoded event sequences,
# with the reference model of tests/kernel/property as the oracle (kernel_fuzz.cpp says what it
# checks; README.md in tests/analysis says how to run it longer).
#
# libFuzzer needs clang, while the main build may be g++. So the main build only registers the
# smoke test, and run_fuzz.sh configures a nested clang-14 build (build/<preset>/fuzz, MER_FUZZ=ON,
# everything compiled with -fsanitize=fuzzer-no-link,address,undefined), builds only kernel_fuzz
# there and runs it for 60 s from the seed corpus in corpus/.
mer_add_fuzz(kernel_fuzz SOURCES kernel_fuzz.cpp
             LIBS mer_kernel_reference_model mer_kernel_test_support
             CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus MAX_LEN 4096 SECONDS 60)
