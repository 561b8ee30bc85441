find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp goes into one executable; ctest lists each test case on its own.
file(GLOB DFPBF_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(dfpbf_tests ${DFPBF_TEST_SOURCES})
target_link_libraries(dfpbf_tests PRIVATE dfpbf_scene_loader dfpbf_engine dfpbf_reference dfpbf_io GTest::gtest GTest::gtest_main)
target_compile_definitions(dfpbf_tests PRIVATE
  DFPBF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DFPBF_BINARY="$<TARGET_FILE:dfpbf>")
if(DFPBF_HAVE_RENDER)
  target_link_libraries(dfpbf_tests PRIVATE dfpbf_render)
endif()
add_dependencies(dfpbf_tests dfpbf)
gtest_discover_tests(dfpbf_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The code rules (tools/check-code-rules.py: include boundaries of cuda/ and the reference, file
# and function lengths), and the checker's own test on a tree with one offence of each kind.
add_test(NAME CodeRules COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check-code-rules.py ${PROJECT_SOURCE_DIR})
add_test(NAME CodeRulesSelfTest COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check-code-rules.py --self-test)

# tools/plot-bodies.py (bodies.csv to a PNG): a synthetic two-body log plots (a valid PNG, the
# heave amplitudes printed back), bad logs exit 2 naming the column or line and leave no PNG, no
# matplotlib exits 3. Skipped (77) where no Python here has matplotlib (python3-matplotlib).
add_test(NAME PlotBodiesScript
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_bodies_test.py ${PROJECT_SOURCE_DIR}/tools/plot-bodies.py)
set_tests_properties(PlotBodiesScript PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# tools/plot-scaling.py, issue 19's iterations and ms a step against particles: synthetic bench
# CSVs plotted with their points in order and their growth printed back, bad CSVs exit 2 naming
# the file and leave no PNG, no matplotlib exits 3. Skipped (77) without matplotlib.
add_test(NAME PlotScalingScript
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_scaling_test.py ${PROJECT_SOURCE_DIR}/tools/plot-scaling.py)
set_tests_properties(PlotScalingScript PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# tools/reproduce.py, the paper's tables and figures in one command (issue 18): its smallest case
# (a few steps of every part, coarse particles) into a temporary folder, then
# tools/check-reproduction.py: the CSVs and plots are there, every table number is finite and
# plausible (iterations between 1 and the cap, densities within 10 % of rest), and the checker
# refuses a spoiled copy. 35 s on 2 idle cores, 2.5 min beside another test run. Skipped (77)
# without numpy and matplotlib.
add_test(NAME ReproductionQuickSmallest
         COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/check-reproduction.py --run-smallest --bin $<TARGET_FILE:dfpbf>)
set_tests_properties(ReproductionQuickSmallest PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
