/* pavedyn benchmark — the simd backend's batch vehicle kernel with every lane loop counted
 * (bench/floor, issue 11's floor; not part of the library).
 *
 * The same kernel source as the shipped entry pd_cpu_veh_block_K (kernels/pd_batch_cpu_body.h:
 * pd_bv_run_block of kernels/pd_batch_vehicle.h with PD_VEH_WB lanes and the bounds of variant K),
 * compiled once per variant (bench/CMakeLists.txt: -DPD_BV_VARIANT=K) with one change made from the
 * outside: PD_VEH_SIMD, the hook kernels/vehicle_layout.h puts before every lane loop
 * (PD_VEH_LANES), is defined as a call that counts the loop's entry, keyed by the header and line
 * of the loop. Nothing in kernels/ is edited and the arithmetic is the same operations in the same
 * order (-ffp-contract=off as the shipped kernel), so the results are the same bits: bench_floor
 * checks that against the shipped entry for every block it runs. A lane loop whose entry is counted
 * n times ran n * PD_VEH_WB lane iterations; bench_floor.c multiplies them by the operations of the
 * loop's body (its site table).
 */
#include "floor_count.h"

#ifndef PD_BV_VARIANT
#error "compile with -DPD_BV_VARIANT=K (bench/CMakeLists.txt)"
#endif

/* the lanes of the shipped block entry on this machine (kernels/pd_batch_cpu_body.h) */
#if defined(PD_CPU_LANES) && PD_CPU_LANES > 0
#define PD_VEH_WB PD_CPU_LANES
#elif defined(__AVX512F__) || defined(__AVX__)
#define PD_VEH_WB 8
#else
#define PD_VEH_WB 2
#endif
/* `if (count, 1) for (lanes) body`: the loop as before, its entry counted */
#define PD_VEH_SIMD if (floor_hit(__FILE__, __LINE__), 1)

#include "pd_batch_variants.h"
#include "pd_kernel_defs.h"
#include "vehicle_kernel.h"
#include "pd_batch_vehicle.h"
#include "pd_batch_launch.h"

int PD_BV_NAME(floor_count_width_)(void) { return PD_VEH_WB; }

void PD_BV_NAME(floor_count_block_)(const pd_bv_launch *a)
{
    pd_bv_lanes b;
    b.x = a->x;
    b.aux = a->aux;
    b.fout = a->fout;
    b.rs = a->rs;
    b.xs = PD_VEH_WB;
    b.par = a->par;
    b.ps = PD_VEH_WB;
    b.P = a->P;
    b.pstride = a->pstride;
    pd_bv_run_block(&b, a->tire, a->road, a->g, (pd_i32)a->nsteps);
}
