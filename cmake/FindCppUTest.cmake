# Finds CppUTest (Debian's package ships headers, static libraries and a .pc
# file but no CMake package). Defines CppUTest::CppUTest and CppUTest::CppUTestExt.
find_path(CppUTest_INCLUDE_DIR CppUTest/TestHarness.h)
find_library(CppUTest_LIBRARY CppUTest)
find_library(CppUTest_EXT_LIBRARY CppUTestExt)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CppUTest
    REQUIRED_VARS CppUTest_LIBRARY CppUTest_EXT_LIBRARY CppUTest_INCLUDE_DIR)
if(CppUTest_FOUND AND NOT TARGET CppUTest::CppUTest)
    add_library(CppUTest::CppUTest STATIC IMPORTED)
    set_target_properties(CppUTest::CppUTest PROPERTIES
        IMPORTED_LOCATION "${CppUTest_LIBRARY}"
        INTERFACE_INCLUDE_DIRECTORIES "${CppUTest_INCLUDE_DIR}")
    add_library(CppUTest::CppUTestExt STATIC IMPORTED)
    set_target_properties(CppUTest::CppUTestExt PROPERTIES
        IMPORTED_LOCATION "${CppUTest_EXT_LIBRARY}"
        INTERFACE_LINK_LIBRARIES CppUTest::CppUTest)
endif()
