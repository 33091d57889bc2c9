# Differential tests of the kernel's predictive footprint gate against FCL 0.7 (DESIGN.md
# "How formally checked is earned", item 5). Ground truth is discrete fcl::collide at densely
# sampled poses, never FCL's continuous collision (DESIGN.md "The simulator").
#
#   ctest -R 'GateVsFcl|FclOracle|DistanceLowerBound'     the seeded run: 5000 random cases, ~10 s
#   MER_FCL_CASES=50000 <build>/tests/kernel/fcl/kernel_fcl_test   longer: the same seeds, extended
#   MER_FCL_SEED=<seed> <build>/tests/kernel/fcl/kernel_fcl_test   replay one printed failing case
mer_add_gtest(kernel_fcl_test LABELS unit property
  SOURCES differential_test.cpp
  LIBS mer_kernel_test_support fcl)
