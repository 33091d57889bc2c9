# Fuzzing the stereo pipeline (ctest label `fuzz`, mer_add_fuzz in tests/CMakeLists.txt):
# stereo_fuzz.cpp says what it checks; the smoke run fuzzes for 25 s.
mer_add_fuzz(stereo_fuzz SOURCES stereo_fuzz.cpp LIBS mer_autonomy mer_platform
             CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus MAX_LEN 9000 SECONDS 25)
