# buckle_library(NAME <folder> DEPS <targets...>)
# One static library per engine/ folder, built from every .cc in that folder.
function(buckle_library)
  cmake_parse_arguments(BL "" "NAME" "DEPS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  if(NOT _sources)  # a folder that has only headers so far
    add_library(buckle_${BL_NAME} INTERFACE)
    target_include_directories(buckle_${BL_NAME} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(buckle_${BL_NAME} INTERFACE ${BL_DEPS})
    return()
  endif()
  add_library(buckle_${BL_NAME} STATIC ${_sources})
  target_include_directories(buckle_${BL_NAME} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(buckle_${BL_NAME} PUBLIC ${BL_DEPS} PRIVATE buckle_warnings)
  # The Python module (python/) links these libraries into a shared object, so their code is
  # position independent; -fno-semantic-interposition keeps GCC inlining within a library as
  # without -fPIC (the numbers do not change: no fast-math, no FMA contraction).
  if(BUCKLE_BUILD_PYTHON)
    set_target_properties(buckle_${BL_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(buckle_${BL_NAME} PRIVATE -fno-semantic-interposition)
  endif()
endfunction()

# buckle_test_folder(NAME <folder> DEPS <targets...>)
# One GoogleTest executable per tests/ folder, from every tests/<folder>/*_test.cc (called from
# tests/CMakeLists.txt, so CMAKE_CURRENT_SOURCE_DIR is tests/).
function(buckle_test_folder)
  cmake_parse_arguments(BT "" "NAME" "DEPS" ${ARGN})
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${BT_NAME}/*_test.cc)
  if(NOT _sources)
    return()
  endif()
  add_executable(${BT_NAME}_tests ${_sources})
  target_link_libraries(${BT_NAME}_tests PRIVATE ${BT_DEPS} buckle_test_support GTest::gtest_main buckle_warnings)
  include(GoogleTest)
  # gtest_discover_tests writes each PROPERTIES value as one argument, so a list value such as
  # "A=x;B=y" would be split and lose B: set one variable per property instead.
  gtest_discover_tests(${BT_NAME}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "BUCKLE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
               ENVIRONMENT_MODIFICATION "BUCKLE_BINARY=set:$<TARGET_FILE:buckle>")
endfunction()
