cmake_minimum_required(VERSION 3.22)
project(dcmwalk VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Pinocchio's CMake config brings OpenMP (-fopenmp); Eigen would then run GEMMs on OpenMP threads inside our
# control loop. Keep Eigen single-threaded everywhere (OpenMP is still linked through pinocchio's target).
add_compile_definitions(EIGEN_DONT_PARALLELIZE)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DCMWALK_BUILD_TESTS "Build the C++ unit tests" ON)
option(DCMWALK_BUILD_BENCH "Build the benchmarks" ON)
option(DCMWALK_BUILD_PYTHON "Build the Python extension module" OFF)
# The C++ development files (headers, static layer libraries, CMake package dcmwalk::dcmwalk). With the option OFF
# (the default of the Python build) they are still installable as the component "dev"
# (cmake --install BUILD --component dev --prefix P) but stay out of a plain install, i.e. out of the wheel.
if(DCMWALK_BUILD_PYTHON)
  option(DCMWALK_INSTALL_DEV "Install headers, libraries and the CMake package by default" OFF)
else()
  option(DCMWALK_INSTALL_DEV "Install headers, libraries and the CMake package by default" ON)
endif()
include(GNUInstallDirs)

# Dependencies come from the project's virtual environment (cmeel wheels) and Debian.
# scripts/setup passes DCMWALK_VENV; cmeel.prefix holds Pinocchio, ProxQP, qpOASES and Eigen.
if(NOT DCMWALK_VENV)
  set(DCMWALK_VENV "${CMAKE_CURRENT_SOURCE_DIR}/.venv")
endif()
file(GLOB DCMWALK_SITE "${DCMWALK_VENV}/lib/python3*/site-packages")
list(GET DCMWALK_SITE 0 DCMWALK_SITE)
list(APPEND CMAKE_PREFIX_PATH "${DCMWALK_SITE}/cmeel.prefix")

set(Boost_NO_WARN_NEW_VERSIONS ON)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(pinocchio REQUIRED)
find_package(proxsuite REQUIRED)

# qpOASES (cmeel): plain library + headers.
find_library(QPOASES_LIB qpOASES PATHS "${DCMWALK_SITE}/cmeel.prefix/lib" NO_DEFAULT_PATH)
if(QPOASES_LIB)
  add_library(dcmwalk_qpoases INTERFACE)
  target_include_directories(dcmwalk_qpoases INTERFACE "${DCMWALK_SITE}/cmeel.prefix/include")
  target_link_libraries(dcmwalk_qpoases INTERFACE "${QPOASES_LIB}")
  target_compile_definitions(dcmwalk_qpoases INTERFACE DCMWALK_HAVE_QPOASES=1)
  set(DCMWALK_HAVE_QPOASES ON)
endif()

# MuJoCo from the PyPI wheel: versioned .so without a symlink, linked by absolute path with an RPATH.
file(GLOB MUJOCO_LIB "${DCMWALK_SITE}/mujoco/libmujoco.so.*")
if(MUJOCO_LIB)
  list(GET MUJOCO_LIB 0 MUJOCO_LIB)
  add_library(mujoco::mujoco SHARED IMPORTED)
  set_target_properties(mujoco::mujoco PROPERTIES IMPORTED_LOCATION "${MUJOCO_LIB}"
    INTERFACE_INCLUDE_DIRECTORIES "${DCMWALK_SITE}/mujoco/include")
  get_filename_component(MUJOCO_LIBDIR "${MUJOCO_LIB}" DIRECTORY)
else()
  find_package(mujoco REQUIRED)  # Debian fallback: libmujoco-dev (needs libqhull-dev)
endif()
set(CMAKE_BUILD_RPATH "${MUJOCO_LIBDIR};${DCMWALK_SITE}/cmeel.prefix/lib")
# Installed into site-packages (the wheel): dcmwalk/_core*.so and dcmwalk/bin/dcmwalk-bench-*. Relative entries
# first (they find mujoco/ and cmeel.prefix/lib of whatever site-packages they are installed in), then the
# absolute ones of the environment we built against.
set(CMAKE_INSTALL_RPATH "\$ORIGIN/../mujoco;\$ORIGIN/../cmeel.prefix/lib;${MUJOCO_LIBDIR};${DCMWALK_SITE}/cmeel.prefix/lib")
set(DCMWALK_BIN_INSTALL_RPATH "\$ORIGIN/../../mujoco;\$ORIGIN/../../cmeel.prefix/lib;${MUJOCO_LIBDIR};${DCMWALK_SITE}/cmeel.prefix/lib")


if(DCMWALK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(DCMWALK_BUILD_BENCH)
  find_package(benchmark QUIET)
endif()

# dcmwalk_layer(NAME DEPS ...): one static library per folder of src/dcmwalk, linking only earlier layers.
# Its tests (src/dcmwalk/NAME/tests/*.cpp) form one GoogleTest executable test_NAME.
function(dcmwalk_layer name)
  cmake_parse_arguments(L "" "" "DEPS;TEST_DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/dcmwalk/${name}/*.cpp")
  if(srcs)
    add_library(dcmwalk_${name} STATIC ${srcs})
    set(scope PUBLIC)
    target_compile_options(dcmwalk_${name} PRIVATE -Wall -Wextra)
  else()  # a layer with headers only (so far)
    add_library(dcmwalk_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(dcmwalk_${name} ${scope} "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  set_target_properties(dcmwalk_${name} PROPERTIES EXPORT_NAME ${name})
  set_property(GLOBAL APPEND PROPERTY DCMWALK_LAYERS dcmwalk_${name})
  target_link_libraries(dcmwalk_${name} ${scope} ${L_DEPS})
  target_compile_definitions(dcmwalk_${name} ${scope} DCMWALK_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    DCMWALK_SHARE_DIR="${DCMWALK_VENV}/share" DCMWALK_VERSION="${PROJECT_VERSION}")
  file(GLOB tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/dcmwalk/${name}/tests/*.cpp")
  if(DCMWALK_BUILD_TESTS AND tests)
    add_executable(test_${name} ${tests})
    target_link_libraries(test_${name} PRIVATE dcmwalk_${name} dcmwalk_testing ${L_TEST_DEPS} GTest::gtest_main)
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
  endif()
endfunction()

if(DCMWALK_BUILD_TESTS)
  add_library(dcmwalk_testing INTERFACE)
  target_include_directories(dcmwalk_testing INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/src")
endif()

dcmwalk_layer(common DEPS Eigen3::Eigen yaml-cpp)
# qpOASES: the build links dcmwalk_qpoases; an installed package re-creates it as dcmwalk::qpoases (its paths lie in
# the virtual environment, which CMake does not export from inside the source tree).
if(DCMWALK_HAVE_QPOASES)
  set(DCMWALK_QPOASES_DEP "$<BUILD_INTERFACE:dcmwalk_qpoases>" "$<INSTALL_INTERFACE:dcmwalk::qpoases>")
endif()
dcmwalk_layer(qp DEPS dcmwalk_common proxsuite::proxsuite ${DCMWALK_QPOASES_DEP})
dcmwalk_layer(model DEPS dcmwalk_common pinocchio::pinocchio)
dcmwalk_layer(planner DEPS dcmwalk_model)
dcmwalk_layer(simplified DEPS dcmwalk_planner dcmwalk_qp)
dcmwalk_layer(wholebody DEPS dcmwalk_simplified dcmwalk_qp)
dcmwalk_layer(estimation DEPS dcmwalk_wholebody)
dcmwalk_layer(controller DEPS dcmwalk_estimation)
dcmwalk_layer(sim DEPS dcmwalk_controller mujoco::mujoco)
dcmwalk_layer(app DEPS dcmwalk_sim)

# Benchmarks: bench/*.cpp, one executable each, built as dcmwalk-bench-<name>.
if(DCMWALK_BUILD_BENCH)
  file(GLOB benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
  foreach(b ${benches})
    get_filename_component(n "${b}" NAME_WE)
    add_executable(bench_${n} "${b}")
    target_link_libraries(bench_${n} PRIVATE dcmwalk_app)
    set_target_properties(bench_${n} PROPERTIES OUTPUT_NAME "dcmwalk-bench-${n}"
      INSTALL_RPATH "${DCMWALK_BIN_INSTALL_RPATH}")
    if(DCMWALK_BUILD_PYTHON)
      install(TARGETS bench_${n} RUNTIME DESTINATION dcmwalk/bin)
    endif()
  endforeach()
endif()

# The Python extension module (nanobind) and the command-line runner.
if(DCMWALK_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
    OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
  nanobind_add_module(_core NB_STATIC python/bindings.cpp python/component_bindings.cpp python/qp_bindings.cpp)
  target_link_libraries(_core PRIVATE dcmwalk_app)
  set_target_properties(_core PROPERTIES INSTALL_RPATH "${CMAKE_INSTALL_RPATH}")
  install(TARGETS _core LIBRARY DESTINATION dcmwalk)
endif()

# C++ development install: headers, the static layer libraries and the CMake package (find_package(dcmwalk),
# target dcmwalk::dcmwalk linking every layer; cmake/dcmwalkConfig.cmake.in finds the same dependencies as above).
add_library(dcmwalk INTERFACE)
get_property(DCMWALK_LAYER_TARGETS GLOBAL PROPERTY DCMWALK_LAYERS)
target_link_libraries(dcmwalk INTERFACE ${DCMWALK_LAYER_TARGETS})
set(DCMWALK_DEV_EXPORT_TARGETS dcmwalk ${DCMWALK_LAYER_TARGETS})
if(DCMWALK_INSTALL_DEV)
  set(DCMWALK_DEV_INSTALL COMPONENT dev)
else()
  set(DCMWALK_DEV_INSTALL COMPONENT dev EXCLUDE_FROM_ALL)
endif()
set(DCMWALK_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/dcmwalk")
set(DCMWALK_DATA_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/dcmwalk/data")
install(TARGETS ${DCMWALK_DEV_EXPORT_TARGETS} EXPORT dcmwalkTargets ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  ${DCMWALK_DEV_INSTALL})
install(DIRECTORY src/dcmwalk DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}" ${DCMWALK_DEV_INSTALL}
  FILES_MATCHING PATTERN "*.hpp" PATTERN "tests" EXCLUDE)
# Robot configs and architecture/planner presets; the installed package's dcmwalk_DATA_DIR points here (the
# libraries themselves look in DCMWALK_DATA_DIR from the environment, else in this source tree).
install(DIRECTORY python/dcmwalk/data/ DESTINATION "${DCMWALK_DATA_INSTALL_DIR}" ${DCMWALK_DEV_INSTALL})
install(EXPORT dcmwalkTargets NAMESPACE dcmwalk:: DESTINATION "${DCMWALK_CMAKE_INSTALL_DIR}"
  ${DCMWALK_DEV_INSTALL})
include(CMakePackageConfigHelpers)
if(DCMWALK_HAVE_QPOASES)
  set(DCMWALK_HAVE_QPOASES_BOOL TRUE)
else()
  set(DCMWALK_HAVE_QPOASES_BOOL FALSE)
endif()
configure_package_config_file(cmake/dcmwalkConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/dcmwalkConfig.cmake"
  INSTALL_DESTINATION "${DCMWALK_CMAKE_INSTALL_DIR}" PATH_VARS DCMWALK_DATA_INSTALL_DIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/dcmwalkConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/dcmwalkConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/dcmwalkConfigVersion.cmake"
  DESTINATION "${DCMWALK_CMAKE_INSTALL_DIR}" ${DCMWALK_DEV_INSTALL})
