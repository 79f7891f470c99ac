find_package(GTest REQUIRED)
include(GoogleTest)

# A gtest main that initialises MPI (Trilinos needs it).
add_library(softgrain_test_main STATIC test_main.cc)
target_link_libraries(softgrain_test_main softgrain_core GTest::gtest)
deal_ii_setup_target(softgrain_test_main)

function(softgrain_add_test_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} softgrain_test_main)
  target_compile_definitions(${name} PRIVATE
    SOFTGRAIN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SOFTGRAIN_FC2D_DIR="${SOFTGRAIN_FC2D_DIR}"
    SOFTGRAIN_BINARY_DIR="${CMAKE_BINARY_DIR}")
  deal_ii_setup_target(${name})
  if(SOFTGRAIN_PRECOMPILED_HEADERS)
    target_precompile_headers(${name} REUSE_FROM softgrain_core)
  endif()
endfunction()

softgrain_add_test_executable(unit_tests unit/test_material.cc unit/test_io.cc
                              unit/test_contact_solver.cc unit/test_frictional_active_set.cc
                              unit/test_assembly_pieces.cc
                              unit/test_integrator_pieces.cc unit/test_input_fuzz.cc)
gtest_discover_tests(unit_tests PROPERTIES LABELS "unit" DISCOVERY_TIMEOUT 60)

softgrain_add_test_executable(verification_tests regression/test_verification.cc
                              regression/test_single_particle.cc
                              regression/test_isotropic_compression.cc
                              regression/test_rotation_stiffness.cc
                              regression/test_kept_factorisation.cc
                              regression/test_contact_patch.cc)
gtest_discover_tests(verification_tests PROPERTIES LABELS "regression" DISCOVERY_TIMEOUT 60)

# command-line behaviour: exit codes, messages, untouched output
add_test(NAME cli.bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bad_input.sh $<TARGET_FILE:softgrain>)
add_test(NAME cli.print_parameters_and_include
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_parameters.sh $<TARGET_FILE:softgrain>
                 ${CMAKE_SOURCE_DIR})
add_test(NAME cli.signals
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_signals.sh $<TARGET_FILE:softgrain>
                 ${CMAKE_SOURCE_DIR})
add_test(NAME cli.resume
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_resume.sh $<TARGET_FILE:softgrain>
                 ${CMAKE_SOURCE_DIR})
add_test(NAME cli.contact_problems
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_contact_problems.sh $<TARGET_FILE:softgrain>
                 ${CMAKE_SOURCE_DIR})
add_test(NAME cli.front_end
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_front_end.sh $<TARGET_FILE:softgrain>)
# doc/parameters.md is what --print-parameters says (scripts/make_parameter_reference.py)
add_test(NAME docs.parameter_reference_current
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/make_parameter_reference.py
                 --check $<TARGET_FILE:softgrain>)
set_tests_properties(cli.bad_input cli.print_parameters_and_include cli.signals cli.resume
                     cli.contact_problems cli.front_end docs.parameter_reference_current
                     PROPERTIES LABELS "cli")
set_tests_properties(cli.signals cli.resume PROPERTIES TIMEOUT 600)

# the NLGS on Siconos' fc2d problems against Siconos' enumeration / Lemke solves
# (skipped when SOFTGRAIN_FC2D_DIR or python3-siconos is absent)
add_test(NAME fc2d.against_siconos
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fc2d_against_siconos.py
                 $<TARGET_FILE:softgrain> ${SOFTGRAIN_FC2D_DIR})
set_tests_properties(fc2d.against_siconos PROPERTIES LABELS "fc2d" SKIP_RETURN_CODE 77
                     TIMEOUT 900)

# Long studies (tens of minutes), not in the default run: configure with
# -DSOFTGRAIN_STUDY_TESTS=ON and run `ctest --test-dir build -L study`.
option(SOFTGRAIN_STUDY_TESTS "add the long studies (label study) to the tests" OFF)
if(SOFTGRAIN_STUDY_TESTS)
  # the single particle under pressure control, refinement 3 against 4 (issue 22, 5)
  add_test(NAME study.single_particle_mesh_convergence
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/single_particle_mesh_study.sh
                   ${CMAKE_BINARY_DIR}/study_single_particle 3 3 1 5e-3
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(study.single_particle_mesh_convergence PROPERTIES LABELS "study"
                       TIMEOUT 7200 ENVIRONMENT "SOFTGRAIN=$<TARGET_FILE:softgrain>")
endif()
