add_executable(bench_single_body bench_single_body.cc)
target_link_libraries(bench_single_body softgrain_core)
deal_ii_setup_target(bench_single_body)

add_executable(bench_contact bench_contact.cc)
target_link_libraries(bench_contact softgrain_core)
target_compile_definitions(bench_contact PRIVATE SOFTGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           SOFTGRAIN_FC2D_DIR="${SOFTGRAIN_FC2D_DIR}")
target_include_directories(bench_contact PRIVATE ${CHOLMOD_INCLUDE_DIR})
deal_ii_setup_target(bench_contact)

add_executable(bench_assembly bench_assembly.cc)
target_link_libraries(bench_assembly softgrain_core)
deal_ii_setup_target(bench_assembly)

add_executable(bench_compression bench_compression.cc)
target_link_libraries(bench_compression softgrain_core)
target_compile_definitions(bench_compression PRIVATE SOFTGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
deal_ii_setup_target(bench_compression)

# the NLGS against Siconos' NSGS in C, where libsiconos-numerics-dev is installed
find_path(SICONOS_INCLUDE_DIR siconos/numerics/fc2d_Solvers.h)
find_library(SICONOS_NUMERICS_LIBRARY siconos_numerics)
if(SICONOS_INCLUDE_DIR AND SICONOS_NUMERICS_LIBRARY)
  add_executable(bench_fc2d_nsgs bench_fc2d_nsgs.cc)
  target_link_libraries(bench_fc2d_nsgs softgrain_core ${SICONOS_NUMERICS_LIBRARY})
  target_include_directories(bench_fc2d_nsgs PRIVATE ${SICONOS_INCLUDE_DIR}/siconos)
  deal_ii_setup_target(bench_fc2d_nsgs)
endif()

if(SOFTGRAIN_PRECOMPILED_HEADERS)
  foreach(bench bench_single_body bench_contact bench_assembly bench_compression)
    target_precompile_headers(${bench} REUSE_FROM softgrain_core)
  endforeach()
endif()
