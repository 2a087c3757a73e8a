# Continuum tests (docs/continuum.md lists what each one checks and why its tolerance).
shaker_gtest(test_continuum_unit SOURCES test_closures.cpp test_kernel.cpp test_initial.cpp test_grain_state.cpp
             LIBS shaker_continuum)
add_mpi_test(NAME continuum.closures NP 1 COMMAND test_continuum_unit LABELS unit)

shaker_gtest(test_continuum_verification SOURCES test_convergence.cpp test_dynamics.cpp LIBS shaker_continuum)
add_mpi_test(NAME continuum.convergence NP 1 COMMAND test_continuum_verification --gtest_filter=Convergence.*
             LABELS verification)
add_mpi_test(NAME continuum.dynamics NP 1 COMMAND test_continuum_verification
             --gtest_filter=Conservation.*:HomogeneousCooling.*:SoundWaves.* LABELS verification)

shaker_gtest(test_continuum_mpi SOURCES test_ranks.cpp test_run.cpp LIBS shaker_continuum shaker_md)
add_mpi_test(NAME continuum.ranks NP 2 COMMAND test_continuum_mpi --gtest_filter=Ranks.* LABELS regression)
add_mpi_test(NAME continuum.restart NP 2 COMMAND test_continuum_mpi --gtest_filter=Run.* LABELS regression)

# The executable: an unknown option is an error naming it (and nothing is written).
add_mpi_test(NAME continuum.main.unknown_option NP 1 COMMAND shaker-continuum -lx 12 -ly 12 -cont_dz 1
             -cont_height 20 -transient_cycles 1 -average_cycles 0 -output main_unknown -cont_typo 1 LABELS unit)
set_tests_properties(continuum.main.unknown_option PROPERTIES PASS_REGULAR_EXPRESSION "unknown option: -cont_typo")
# An option that does not apply to the chosen flux is an error naming it too.
add_mpi_test(NAME continuum.main.hydrostatic_needs_muscl NP 1 COMMAND shaker-continuum -lx 12 -ly 12 -cont_dz 1
             -cont_height 20 -transient_cycles 1 -average_cycles 0 -output main_hydrostatic -cont_flux central
             -cont_hydrostatic_reconstruction true LABELS unit)
set_tests_properties(continuum.main.hydrostatic_needs_muscl PROPERTIES PASS_REGULAR_EXPRESSION
                     "option -cont_hydrostatic_reconstruction needs -cont_flux muscl_z or muscl")

add_mpi_test(NAME continuum.main.initial_mode_needs_columns NP 1 COMMAND shaker-continuum -lx 12 -ly 12 -cont_dz 1
             -cont_height 20 -transient_cycles 1 -average_cycles 0 -output main_initial_mode -cont_initial_mode 3
             LABELS unit)
set_tests_properties(continuum.main.initial_mode_needs_columns PROPERTIES PASS_REGULAR_EXPRESSION
                     "option -cont_initial_mode = 3: a lateral mode needs -cont_lateral resolved and 2 m below the 6 columns along x")

# An output directory that cannot be created is one clean error on every rank (it was rank 0's raw
# filesystem exception and an MPI_Abort), here below a regular file.
add_mpi_test(NAME continuum.main.output_dir_not_creatable.np2 NP 2 COMMAND shaker-continuum -lx 12 -ly 12 -cont_dz 1
             -cont_height 20 -transient_cycles 1 -average_cycles 0
             -output ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/out LABELS unit mpi)
set_tests_properties(continuum.main.output_dir_not_creatable.np2 PROPERTIES PASS_REGULAR_EXPRESSION
                     "error: cannot create the output directory .*CMakeLists.txt/out: Not a directory")
set_tests_properties(continuum.main.output_dir_not_creatable.np2 PROPERTIES FAIL_REGULAR_EXPRESSION "MPI_ABORT")

# tools/compare_profiles.py (MD vs continuum profiles) on synthetic input with known answers.
add_test(NAME continuum.compare_profiles COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_compare_profiles.py)
set_tests_properties(continuum.compare_profiles PROPERTIES LABELS unit)
# tools/continuum_onset.py's classification on synthetic scans (growing, decaying, decayed to round-off).
add_test(NAME continuum.onset_tool COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_continuum_onset.py)
set_tests_properties(continuum.onset_tool PROPERTIES LABELS unit)
# tools/onset_compare.py (MD and continuum onset curves from the kept CSVs) on synthetic CSVs.
add_test(NAME continuum.onset_compare_tool COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_onset_compare.py)
set_tests_properties(continuum.onset_compare_tool PROPERTIES LABELS unit)
# tools/onset_map.py (Gamma_c against f* from MD scans and continuum neutral curves) on synthetic CSVs.
add_test(NAME continuum.onset_map_tool COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_onset_map.py)
set_tests_properties(continuum.onset_map_tool PROPERTIES LABELS unit)
# tools/continuum_mode_rates.py (growth rates of a seeded mode) on synthetic runs with known rates.
add_test(NAME continuum.mode_rates_tool COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_continuum_mode_rates.py)
set_tests_properties(continuum.mode_rates_tool PROPERTIES LABELS unit)
# tools/continuum_free_wave.py (a free surface wave's frequency and damping, its Faraday tongue) on synthetic data.
add_test(NAME continuum.free_wave_tool COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_continuum_free_wave.py)
set_tests_properties(continuum.free_wave_tool PROPERTIES LABELS unit)
# tools/continuum_hysteresis.py (what continued patterns hold) on synthetic runs with known rates and verdicts.
add_test(NAME continuum.hysteresis_tool COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_continuum_hysteresis.py)
set_tests_properties(continuum.hysteresis_tool PROPERTIES LABELS unit)

# Stripes grown to saturation (the sensitivity setting nu_t = 0.60): the step must not collapse at their
# flanks (regression: it did with the central lateral flux alone).
add_test(NAME continuum.saturated_stripes
         COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/saturated_stripes.py $<TARGET_FILE:shaker-continuum>
                 saturated_stripes)
set_tests_properties(continuum.saturated_stripes PROPERTIES LABELS regression TIMEOUT 600 ENVIRONMENT "${SHAKER_MPI_ENV}")

# The onset that the MD's restitution law brings at f* = 0.25: a seeded 32 sigma mode decays at Gamma =
# 2.05 and grows at 2.15 (docs/continuum.md "Neutral curves with the MD's law"; ~40 s).
add_test(NAME continuum.law_onset
         COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/law_onset.py $<TARGET_FILE:shaker-continuum> law_onset)
set_tests_properties(continuum.law_onset PROPERTIES LABELS regression TIMEOUT 900 ENVIRONMENT "${SHAKER_MPI_ENV}")
# The surface gravity wave of a layer resting on the plate with a contact pressure (its frequency against the
# inviscid dispersion, its viscous damping) and the Faraday tongue it predicts for the driven layer
# (docs/continuum.md "The mechanism"; ~1 min).
add_test(NAME continuum.free_wave
         COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/free_wave.py $<TARGET_FILE:shaker-continuum> free_wave)
set_tests_properties(continuum.free_wave PROPERTIES LABELS regression TIMEOUT 900 ENVIRONMENT "${SHAKER_MPI_ENV}")

# Hard cases (validation label, -DSHAKER_VALIDATION=ON): 500 cycles of the uniform column at
# Gamma = 1.7, 2.2, 3.0 x f* = 0.25, 0.4174, 0.6, and a 3-D 12 x 12 layer at Gamma = 3.0.
if(SHAKER_VALIDATION)
  foreach(g 1.7 2.2 3.0)
    foreach(f 0.25 0.4174 0.6)
      add_test(NAME continuum.hard.column.gamma${g}.fstar${f}
               COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hard_case.py $<TARGET_FILE:shaker-continuum>
                       hard-column-${g}-${f} ${g} ${f} 500)
      set_tests_properties(continuum.hard.column.gamma${g}.fstar${f} PROPERTIES LABELS validation TIMEOUT 7200
                           ENVIRONMENT "${SHAKER_MPI_ENV}")
    endforeach()
  endforeach()
  # The same nine columns with the contact pressure (-cont_contact_pressure 1e-6, the value that matches MD's
  # uniform layer; docs/continuum.md "Contact pressure").
  foreach(g 1.7 2.2 3.0)
    foreach(f 0.25 0.4174 0.6)
      add_test(NAME continuum.hard.contact.column.gamma${g}.fstar${f}
               COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hard_case.py $<TARGET_FILE:shaker-continuum>
                       hard-contact-column-${g}-${f} ${g} ${f} 500 -cont_contact_pressure 1e-6)
      set_tests_properties(continuum.hard.contact.column.gamma${g}.fstar${f} PROPERTIES LABELS validation
                           TIMEOUT 7200 ENVIRONMENT "${SHAKER_MPI_ENV}")
    endforeach()
  endforeach()
  add_test(NAME continuum.hard.3d.gamma3.0
           COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/hard_case.py $<TARGET_FILE:shaker-continuum>
                   hard-3d-3.0 3.0 0.4174 500 -lx 12 -ly 12 -cont_lateral resolved -cont_height 40)
  set_tests_properties(continuum.hard.3d.gamma3.0 PROPERTIES LABELS validation TIMEOUT 36000
                       ENVIRONMENT "${SHAKER_MPI_ENV}")
endif()
shaker_gtest(test_continuum_hydrostatic SOURCES test_hydrostatic.cpp LIBS shaker_continuum)
add_mpi_test(NAME continuum.hydrostatic NP 1 COMMAND test_continuum_hydrostatic LABELS verification)
