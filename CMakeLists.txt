cmake_minimum_required(VERSION 3.13)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT CMAKE_BUILD_TYPE)
  # deal.II's Debug build is ~30x slower in assembly: default to Release.
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()
deal_ii_initialize_cached_variables()

project(softgrain LANGUAGES CXX)

foreach(feature DEAL_II_WITH_TRILINOS DEAL_II_TRILINOS_WITH_SACADO DEAL_II_WITH_P4EST)
  if(NOT ${feature})
    message(FATAL_ERROR "softgrain needs deal.II configured with ${feature}")
  endif()
endforeach()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The contact solvers and the fc2d command need neither deal.II nor MPI: their own
# library, which the `softgrain` front end links alone (source/main.cc), compiled with
# deal.II's flags for the build type so that their code is that of the rest
set(SOFTGRAIN_FC2D_SOURCES
  ${CMAKE_SOURCE_DIR}/source/app/fc2d_command.cc
  ${CMAKE_SOURCE_DIR}/source/base/blas_threads.cc
  ${CMAKE_SOURCE_DIR}/source/base/command_options.cc
  ${CMAKE_SOURCE_DIR}/source/base/shortened_text.cc
  ${CMAKE_SOURCE_DIR}/source/contact/friction_contact_problem.cc
  ${CMAKE_SOURCE_DIR}/source/contact/frictional_active_set_solver.cc
  ${CMAKE_SOURCE_DIR}/source/contact/local_coulomb_solver.cc
  ${CMAKE_SOURCE_DIR}/source/contact/nlgs_solver.cc)
add_library(softgrain_fc2d STATIC ${SOFTGRAIN_FC2D_SOURCES})
target_include_directories(softgrain_fc2d PUBLIC ${CMAKE_SOURCE_DIR}/include)
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(SOFTGRAIN_DEAL_II_FLAGS "${DEAL_II_CXX_FLAGS} ${DEAL_II_CXX_FLAGS_DEBUG}")
  set(SOFTGRAIN_DEAL_II_DEFINITIONS ${DEAL_II_USER_DEFINITIONS} ${DEAL_II_USER_DEFINITIONS_DEBUG})
else()
  set(SOFTGRAIN_DEAL_II_FLAGS "${DEAL_II_CXX_FLAGS} ${DEAL_II_CXX_FLAGS_RELEASE}")
  set(SOFTGRAIN_DEAL_II_DEFINITIONS ${DEAL_II_USER_DEFINITIONS} ${DEAL_II_USER_DEFINITIONS_RELEASE})
endif()
separate_arguments(SOFTGRAIN_DEAL_II_FLAGS)
target_compile_options(softgrain_fc2d PRIVATE ${SOFTGRAIN_DEAL_II_FLAGS})
target_compile_definitions(softgrain_fc2d PRIVATE ${SOFTGRAIN_DEAL_II_DEFINITIONS})
target_link_libraries(softgrain_fc2d PUBLIC Eigen3::Eigen ${CMAKE_DL_LIBS})

file(GLOB_RECURSE SOFTGRAIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/*/*.cc)
list(REMOVE_ITEM SOFTGRAIN_SOURCES ${SOFTGRAIN_FC2D_SOURCES})
add_library(softgrain_core STATIC ${SOFTGRAIN_SOURCES})
target_include_directories(softgrain_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(softgrain_core softgrain_fc2d Eigen3::Eigen)
# CHOLMOD (SuiteSparse, which deal.II's UMFPACK already brings) for the contact active
# set's supernodal factorisation; its include directory only for the file that uses it,
# so that the other translation units keep their flags
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
if(NOT CHOLMOD_INCLUDE_DIR OR NOT CHOLMOD_LIBRARY)
  message(FATAL_ERROR "softgrain needs CHOLMOD (Debian: libsuitesparse-dev)")
endif()
# UMFPACK (the same SuiteSparse) for the frictional active set's non-symmetric systems
find_library(UMFPACK_LIBRARY umfpack)
if(NOT UMFPACK_LIBRARY)
  message(FATAL_ERROR "softgrain needs UMFPACK (Debian: libsuitesparse-dev)")
endif()
set_source_files_properties(${CMAKE_SOURCE_DIR}/source/contact/active_set_factorisation.cc
  ${CMAKE_SOURCE_DIR}/source/contact/frictional_active_set_solver.cc
  PROPERTIES INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(softgrain_fc2d PUBLIC ${UMFPACK_LIBRARY})
# zlib's CRC-32 for the checkpoints and the contact problem files (base/checksum.cc)
find_package(ZLIB REQUIRED)
target_link_libraries(softgrain_core ${CHOLMOD_LIBRARY} ZLIB::ZLIB)
deal_ii_setup_target(softgrain_core)
# deal.II's, Trilinos' and Eigen's headers are most of every translation unit's compile
# time: parsed once into a precompiled header, which the tests and benches reuse
option(SOFTGRAIN_PRECOMPILED_HEADERS "Precompile the deal.II and Eigen headers" ON)
if(SOFTGRAIN_PRECOMPILED_HEADERS)
  target_precompile_headers(softgrain_core PRIVATE
    <deal.II/base/parameter_handler.h> <deal.II/base/point.h> <deal.II/base/tensor.h>
    <deal.II/dofs/dof_handler.h> <deal.II/fe/fe_system.h> <deal.II/fe/fe_values.h>
    <deal.II/fe/mapping_q.h> <deal.II/grid/tria.h> <deal.II/lac/affine_constraints.h>
    <deal.II/lac/sparse_matrix.h> <deal.II/lac/trilinos_sparse_matrix.h>
    <deal.II/lac/vector.h> <Eigen/Dense> <Eigen/Sparse>)
endif()

# softgrain-full runs every command; `softgrain` is the front end users call, which
# solves fc2d problems without loading deal.II and hands the rest to softgrain-full
# beside it (execv), so a trivial run does not pay deal.II's 0.3 s of loading
add_executable(softgrain-full source/main_full.cc)
target_link_libraries(softgrain-full softgrain_core)
deal_ii_setup_target(softgrain-full)
add_executable(softgrain source/main.cc)
target_link_libraries(softgrain softgrain_fc2d)
target_compile_options(softgrain PRIVATE ${SOFTGRAIN_DEAL_II_FLAGS})
target_compile_definitions(softgrain PRIVATE ${SOFTGRAIN_DEAL_II_DEFINITIONS})
add_dependencies(softgrain softgrain-full)

# Siconos' fc2d test problems: the contact solver's tests against a peer and
# bench_contact read them from here, and skip (saying so) where the folder is absent
set(SOFTGRAIN_FC2D_DIR "${CMAKE_SOURCE_DIR}/../shared/fc2d" CACHE PATH
    "Folder of Siconos fc2d problems (.dat) for the contact solver tests and bench")

option(SOFTGRAIN_BUILD_TESTS "Build the test suite" ON)
option(SOFTGRAIN_BUILD_BENCHMARKS "Build the benchmarks" ON)

if(SOFTGRAIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOFTGRAIN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
