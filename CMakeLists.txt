cmake_minimum_required(VERSION 3.18)
project(polyellipsoid CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Hidden visibility: our Eigen instantiations must never interpose on YADE's.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(Python3 3.11 EXACT REQUIRED COMPONENTS Interpreter Development)
find_package(Boost 1.74 REQUIRED COMPONENTS python311)
find_package(GTest REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# YADE builds Eigen with EIGEN_DONT_ALIGN; objects it hands us through Boost.Python need not be
# 16-byte aligned, so we assume no static alignment either (unaligned loads are as fast here).
add_compile_definitions(EIGEN_MAX_STATIC_ALIGN_BYTES=0)

file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS
     pkg/shape/*.cpp pkg/bound/*.cpp pkg/geom/*.cpp pkg/law/*.cpp pkg/engine/*.cpp)
add_library(pe_core STATIC ${CORE_SOURCES})
target_include_directories(pe_core PUBLIC pkg)
target_link_libraries(pe_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX Boost::headers)

# Code that verifies the product (random contact scenarios, the long-double brute-force reference,
# the paper's Newton-Raphson baseline): for the tests and bench_contact, never in pe_core or the
# Python module. It depends on pe_core, never the other way round.
file(GLOB_RECURSE VERIFICATION_SOURCES CONFIGURE_DEPENDS verification/*.cpp)
add_library(pe_verification STATIC ${VERIFICATION_SOURCES})
target_include_directories(pe_verification PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pe_verification PUBLIC pe_core)

# The Python module goes straight into the package folder, so py/ is all a .pth file must name.
file(GLOB_RECURSE PY_SOURCES CONFIGURE_DEPENDS pkg/python/*.cpp)
add_library(_polyellipsoid MODULE ${PY_SOURCES})
target_link_libraries(_polyellipsoid PRIVATE pe_core Boost::python311 Python3::Module)
set_target_properties(_polyellipsoid PROPERTIES PREFIX "" SUFFIX ".so"
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_SOURCE_DIR}/py/polyellipsoid)

enable_testing()
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS tests/cpp/*.cpp)
add_executable(pe_tests ${TEST_SOURCES})
target_include_directories(pe_tests PRIVATE tests/cpp)
target_link_libraries(pe_tests PRIVATE pe_core pe_verification GTest::gtest GTest::gtest_main)
# CGAL (header-only) is the tests' exact reference (the angular particle's convexity, the polytopes'
# minimum translation distance); pe_core never depends on it.
find_package(CGAL REQUIRED)
target_link_libraries(pe_tests PRIVATE CGAL::CGAL)
include(GoogleTest)
# A hung test (a lost worker wake-up, say) fails after 5 minutes instead of stalling CI.
gtest_discover_tests(pe_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS scripts/bench/*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE pe_core)
endforeach()
target_link_libraries(bench_contact PRIVATE pe_verification)
target_link_libraries(bench_polytope_mtd PRIVATE pe_verification CGAL::CGAL)
target_link_libraries(bench_angular_pairs PRIVATE pe_verification CGAL::CGAL)
target_link_libraries(bench_smooth_angular PRIVATE pe_verification)
