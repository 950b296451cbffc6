/* pavedyn — body of the C batch vehicle kernel (batch module, kernels; included by the entry stubs
 * that cmake/kernels.cmake writes for every variant K of kernels/pd_batch_variants.h: with
 * PD_BV_SCALAR for the scalar backend, without for the simd backend; the vehicle kernel's lane count
 * PD_VEH_WB is fixed per translation unit).
 *
 * pd_cpu_veh_block_K: one block of W lanes (the simd backend), W = one vector register of doubles
 * (8 on AVX-512), two on AVX (8): pd_bv_run_block (kernels/pd_batch_vehicle.h), the space-stepped block form of
 * kernels/vehicle_space.h compiled with PD_VEH_WB = W (every statement an `omp simd` loop over the
 * lanes), roads interleaved road[i*W + l]. Lanes that reached their own step count keep integrating
 * but record nothing (pd_bv_record_axle, pd_bv_after_step), so a lane's results do not depend on the
 * other lanes of its block.
 * pd_cpu_veh_lane_K: one lane (the scalar backend, the reference oracle): the same pd_bv_run_block
 * with PD_VEH_WB = 1.
 * Both take the launch record of kernels/pd_batch_launch.h (a->W = W, resp. 1).
 */
#ifndef PD_BV_VARIANT
#error "define PD_BV_VARIANT before including pd_batch_cpu_body.h"
#endif
#include "pd_batch_variants.h"

/* Lanes per block: PD_CPU_LANES when given (kernels.cmake: PAVEDYN_SIMD_LANES), else one vector
 * register of doubles, except on AVX (no AVX-512): two 256-bit registers, 8 lanes, so that every lane
 * statement is two independent vector operations (the footprint-spring sum, a chain of dependent
 * adds across the springs, becomes two chains): measured 8 % less CPU time per realization than 4
 * lanes on the 2-core Zen 1 (bench/RESULTS.md "Kernel flags and exp"); a lane's results do not
 * depend on its block, so the bits are the same. */
#if defined(PD_CPU_LANES) && PD_CPU_LANES > 0
#define PD_CPU_W PD_CPU_LANES
#elif defined(__AVX512F__)
#define PD_CPU_W 8
#elif defined(__AVX__)
#define PD_CPU_W 8
#else
#define PD_CPU_W 2
#endif
#if !defined(PD_BV_SCALAR)
#define PD_VEH_WB PD_CPU_W
#define PD_VEH_SIMD _Pragma("omp simd")
#endif

#include "pd_kernel_defs.h"
#include "vehicle_kernel.h"
#include "pd_batch_vehicle.h"
#include "pd_batch_cpu.h"
#include "pd_batch_launch.h"

/* The lanes of the launch record a as the block functions see them, at the lane stride W of this
 * entry (a compile-time constant, so the block code's addressing folds; the caller sets a->W = W). */
static void pd_cpu_lanes(const pd_bv_launch *a, pd_i32 W, pd_bv_lanes *b)
{
    b->x = a->x;
    b->aux = a->aux;
    b->fout = a->fout;
    b->rs = a->rs;
    b->xs = W;
    b->par = a->par;
    b->ps = W;
    b->P = a->P;
    b->pstride = a->pstride;
}

#if !defined(PD_BV_SCALAR)
int PD_BV_NAME(pd_cpu_veh_width_)(void) { return PD_CPU_W; }

void PD_BV_NAME(pd_cpu_veh_block_)(const pd_bv_launch *a)
{
    pd_bv_lanes b;
    pd_cpu_lanes(a, PD_CPU_W, &b);
    pd_bv_run_block(&b, a->tire, a->road, a->g, (pd_i32)a->nsteps);
}

#else
void PD_BV_NAME(pd_cpu_veh_lane_)(const pd_bv_launch *a)
{
    pd_bv_lanes b;
    pd_cpu_lanes(a, 1, &b);
    pd_bv_run_block(&b, a->tire, a->road, a->g, (pd_i32)a->nsteps);
}
#endif
