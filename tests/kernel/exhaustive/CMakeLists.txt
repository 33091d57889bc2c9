# tests/kernel/exhaustive — BFS over the kernel's abstract state space with the real step,
# every invariant checked on every transition (DESIGN.md "How formally checked is earned", 1).
#
# mer_kernel_explorer is also the front end of the SPIN model extraction (proofs/spin links it:
# the Promela model is the transition relation this library explores).
add_library(mer_kernel_explorer STATIC alphabet.cpp invariants.cpp explorer.cpp)
target_include_directories(mer_kernel_explorer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mer_kernel_explorer PUBLIC mer_kernel_test_support)
mer_strict_flags(mer_kernel_explorer)

mer_add_gtest(kernel_exhaustive_test LABELS exhaustive
  SOURCES exhaustive_test.cpp
  LIBS mer_kernel_explorer)

# The checker must catch hand-built bad transitions, or the exhaustive test could never fail.
mer_add_gtest(kernel_exhaustive_checker_test LABELS exhaustive
  SOURCES checker_test.cpp
  LIBS mer_kernel_explorer)
