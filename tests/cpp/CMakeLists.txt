cmake_minimum_required(VERSION 3.18)
project(polylub_cpp_tests LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(GTest REQUIRED)
find_package(OpenMP COMPONENTS CXX)
enable_testing()
include(GoogleTest)

# Every tests/cpp/test_*.cpp is one GoogleTest executable over the core
# (include/) and the engine headers (src/).
file(GLOB POLYLUB_CPP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${POLYLUB_CPP_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../include
                                             ${CMAKE_CURRENT_SOURCE_DIR}/../../src)
  target_compile_options(${name} PRIVATE -O2 -Wall -Wextra -Wpedantic -Werror)
  target_compile_definitions(${name} PRIVATE POLYLUB_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/../data")
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  gtest_discover_tests(${name})
endforeach()
