# pavedyn benchmarks (not tests): one executable per module.
add_executable(bench_slab slab/bench_slab.c)
target_compile_options(bench_slab PRIVATE ${PD_WARN_FLAGS})
target_compile_definitions(bench_slab PRIVATE _POSIX_C_SOURCE=200809L PD_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
target_link_libraries(bench_slab PRIVATE pavedyn m)

# batch backends: `cmake --build build --target bench_batch` runs bench/batch/bench_batch.sh
# (`pavedyn bench` + the default fleet study; results into <build>/bench_batch/, see bench/RESULTS.md)
add_custom_target(bench_batch
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/batch/bench_batch.sh" "$<TARGET_FILE:pavedyn_cli>"
          "${CMAKE_BINARY_DIR}/bench_batch"
  DEPENDS pavedyn_cli USES_TERMINAL VERBATIM)

# damage stage vs vehicle integration (issue 9): `build/bench/bench_damage [N] [options]`
add_executable(bench_damage damage/bench_damage.c)
target_compile_options(bench_damage PRIVATE ${PD_WARN_FLAGS})
target_compile_definitions(bench_damage PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(bench_damage PRIVATE pavedyn m)

# the FE side of a pavement-life season (issue 10): `build/bench/bench_life_fe [reps] [wander offsets]`
add_executable(bench_life_fe damage/bench_life_fe.c)
target_compile_options(bench_life_fe PRIVATE ${PD_WARN_FLAGS})
target_compile_definitions(bench_life_fe PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(bench_life_fe PRIVATE pavedyn m)

# issue 11's floor (bench/floor): `build/bench/bench_floor count [N] | rates [S] | host [N]`: the
# executed work of the simd vehicle kernel (a counted copy of the same kernel source, checked bit
# for bit against the shipped entry), the machine's non-FMA vector rates beside DGEMM, the host side.
# The counted copy: one object per kernel variant (kernels/pd_batch_variants.h), strict IEEE as the kernel.
set(_pd_floor_objs "")
foreach(_k 0 1 2)
  add_library(bench_floor_k${_k} OBJECT floor/floor_count_kernel.c)
  target_compile_definitions(bench_floor_k${_k} PRIVATE PD_BV_VARIANT=${_k} PD_CPU_LANES=${PAVEDYN_SIMD_LANES})
  target_include_directories(bench_floor_k${_k} PRIVATE "${PD_KERNEL_DIR}")
  target_compile_options(bench_floor_k${_k} PRIVATE ${PD_WARN_FLAGS} -ffp-contract=off
                         $<$<BOOL:${PAVEDYN_SIMD_ARCH}>:-march=${PAVEDYN_SIMD_ARCH}>)
  list(APPEND _pd_floor_objs $<TARGET_OBJECTS:bench_floor_k${_k}>)
endforeach()
add_executable(bench_floor floor/bench_floor.c floor/floor_rates.c ${_pd_floor_objs})
target_include_directories(bench_floor PRIVATE "${PD_KERNEL_DIR}" "${CMAKE_SOURCE_DIR}/host/private"
                           "${CMAKE_SOURCE_DIR}/host/batch")
target_compile_definitions(bench_floor PRIVATE _POSIX_C_SOURCE=200809L _ISOC11_SOURCE
                           PD_FLOOR_KERNEL_DIR="${PD_KERNEL_DIR}")
target_compile_options(bench_floor PRIVATE ${PD_WARN_FLAGS} -ffp-contract=off
                       $<$<BOOL:${PAVEDYN_SIMD_ARCH}>:-march=${PAVEDYN_SIMD_ARCH}>)
target_link_libraries(bench_floor PRIVATE pavedyn OpenMP::OpenMP_C m)
