# tests/batch — batch backends, study files, outputs (RNG known answers: tests/kernels/).
pd_test_timeout(_fleet_timeout 300)

pd_add_test(NAME batch_backend SOURCES test_backend.c LABELS unit backend opencl PRIVATE TIMEOUT 120)
target_include_directories(batch_backend PRIVATE "${CMAKE_SOURCE_DIR}/host/batch")
# the device self-check of auto (issue 11): passes on PoCL and simd, fails with a deliberate fault, auto skips
pd_add_test(NAME batch_selfcheck SOURCES test_selfcheck.c LABELS unit backend opencl PRIVATE TIMEOUT 300)
target_include_directories(batch_selfcheck PRIVATE "${CMAKE_SOURCE_DIR}/host/private")
pd_add_test(NAME batch_dgemm SOURCES test_dgemm.c LABELS unit PRIVATE TIMEOUT 60)
pd_add_test(NAME batch_flops SOURCES test_flops.c LABELS unit TIMEOUT 60)
pd_add_test(NAME batch_space_step SOURCES test_space_step.c LABELS validation TIMEOUT 900)
pd_add_test(NAME batch_study SOURCES test_study.c LABELS unit TIMEOUT 60)
pd_add_test(NAME batch_results SOURCES test_results.c LABELS unit TIMEOUT 60)
target_link_libraries(batch_results PRIVATE HDF5::HDF5)
pd_add_script_test(NAME batch_cli SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli_batch.sh" LABELS cli TIMEOUT 300)
# output safety of `pavedyn run`: injected names, quoting, re-runnable .gp, --out-dir, real signals,
# stale temporaries, the per-stem lock (issue 14); a full disk on a tiny tmpfs (root + mount, else 77)
pd_add_script_test(NAME batch_cli_outputs SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli_outputs.sh" LABELS cli TIMEOUT 900)
pd_add_script_test(NAME batch_cli_fulldisk SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli_fulldisk.sh" LABELS cli TIMEOUT 900)

# batch vehicle kernel: agreement with the scalar oracle, reproducibility, poison, divergence (per backend)
add_executable(test_fleet test_fleet.c)
target_compile_options(test_fleet PRIVATE ${PD_WARN_FLAGS})
target_compile_definitions(test_fleet PRIVATE _POSIX_C_SOURCE=200809L PD_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
target_include_directories(test_fleet PRIVATE "${CMAKE_SOURCE_DIR}/host/batch" "${CMAKE_SOURCE_DIR}/host/private"
                           "${CMAKE_SOURCE_DIR}/kernels")
target_link_libraries(test_fleet PRIVATE pd_testutil HDF5::HDF5 m)
foreach(_be scalar simd opencl cuda)
  add_test(NAME batch_fleet_${_be} COMMAND test_fleet ${_be})
  set(_labels unit backend)
  if(_be STREQUAL "opencl" OR _be STREQUAL "cuda")
    list(APPEND _labels ${_be})
  endif()
  set_tests_properties(batch_fleet_${_be} PROPERTIES LABELS "${_labels}" TIMEOUT ${_fleet_timeout} SKIP_RETURN_CODE 77
    ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;OMP_NUM_THREADS=2")
  pd_test_cost(batch_fleet_${_be})
endforeach()

# the damage stage of a fleet run (issue 9): batch/thread independence, wiring, sums, standard axle
pd_add_test(NAME batch_damage_run SOURCES test_damage_run.c LABELS unit PRIVATE TIMEOUT 300)
target_link_libraries(batch_damage_run PRIVATE HDF5::HDF5)
pd_add_script_test(NAME batch_damage_cli SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli_damage.sh" LABELS cli TIMEOUT 600)
pd_add_script_test(NAME batch_damage_default SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli_damage_default.sh" LABELS cli
                   TIMEOUT 600)

# traffic (issue 11): per-type distributions [dist.<param>.TYPE], load spectra [spectrum.TYPE]
pd_add_test(NAME batch_traffic SOURCES test_traffic.c LABELS unit TIMEOUT 300)
pd_add_script_test(NAME batch_traffic_cli SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli_traffic.sh" LABELS cli TIMEOUT 600)
pd_add_script_test(NAME batch_pavements_cli SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli_pavements.sh" LABELS cli TIMEOUT 900)

# OpenBLAS pinned to one thread by the CLI: results independent of OPENBLAS_NUM_THREADS (docs/cli.md "Threads")
pd_add_script_test(NAME batch_blas_threads SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/cli_blas_threads.sh" LABELS cli
                   TIMEOUT 600)
