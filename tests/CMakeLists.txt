include(GoogleTest)

# Tests find scenes and the heapflow binary through these definitions.
set(HF_TEST_DEFS
  HEAPFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HEAPFLOW_BINARY="$<TARGET_FILE:heapflow>")

function(heapflow_test name)
  add_executable(${name} ${ARGN} support/TestSupport.cpp)
  target_link_libraries(${name} PRIVATE hf_app GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${HF_TEST_DEFS})
  add_dependencies(${name} heapflow)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

heapflow_test(unit_tests unit/RestitutionTest.cpp unit/NeighborListTest.cpp unit/SceneReaderTest.cpp
              unit/TimeStepTest.cpp)
heapflow_test(physics_tests physics/CollisionTest.cpp physics/SlideToRollTest.cpp
              physics/ConservationTest.cpp physics/HistoryTest.cpp physics/SettleBoxTest.cpp)
heapflow_test(app_tests app/BadSceneTest.cpp app/CommandLineTest.cpp)
