# proofs/ — programs that check the specs (DESIGN.md "How formally checked is earned").
# Each subfolder registers its checks as ctest tests with the label `proof`.
add_subdirectory(z3)
add_subdirectory(spin)
