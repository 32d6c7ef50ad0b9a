find_package(GTest REQUIRED)
include(GoogleTest)

# evo_test(name source...): one GoogleTest executable registered with CTest.
function(evo_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock)
  evo_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

foreach(dir support algorithms sim transport coordinator worker e2e fault multihost deploy docs python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
