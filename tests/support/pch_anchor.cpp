// The one translation unit of footing_test_pch: it exists so that CMake builds the shared
// precompiled Catch2 header (tests/CMakeLists.txt) that every test executable reuses.
