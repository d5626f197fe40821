// The source of the library that owns the tests' precompiled header
// (tests/CMakeLists.txt, AZT_TEST_PCH); it compiles to nothing.
