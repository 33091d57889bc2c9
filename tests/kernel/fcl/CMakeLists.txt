# Differential tests of the kernel's predictive footprint gate against FCL 0.7 (DESIGN.md
# "How formally checked is earned", item 5). Ground truth is discrete fcl::collide at densely
# sampled poses, never FCL's continuous collision (DESIGN.md "The simulator").
#
#   ctest -L unit -R GateVsFcl                  the seeded run (2000 random cases, a few seconds)
#   MER_FCL_CASES=50000 build/.../kernel_fcl_test   a longer run, same seeds extended
#   MER_FCL_SEED=<seed> build/.../kernel_fcl_test   replay one failing case, with its details
mer_add_gtest(kernel_fcl_test LABELS unit property
  SOURCES differential_test.cpp
  LIBS mer_kernel_test_support fcl)
