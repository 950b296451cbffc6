/* pavedyn — OpenCL C entry of the batch vehicle kernel, common body (batch module, kernels).
 *
 * Included by the entry stubs pd_batch_vehK.cl (one lane per work-item, the GPU form) and, with
 * PD_BV_CL_BLOCK, pd_batch_vblkK.cl (one lane block per work-item, the CPU form) that
 * cmake/kernels.cmake writes for every variant K of kernels/pd_batch_variants.h (after
 * PD_BV_VARIANT); CMake preprocesses each entry at build time so the embedded text is
 * self-contained. A launch of lanes laid out with stride W: x[k*W + lane], par[k*W + lane],
 * ..., record P + lane*pstride.
 *  - lane form (pd_cl_vehicle, n lanes): work-item `lane`, its road road + lane*rls (contiguous), its
 *    state in private memory during the run (pd_bv_run_private); parameters read in place (coalesced).
 *  - block form (pd_cl_vehicle_block, n blocks of PD_VEH_WB lanes, W = n PD_VEH_WB): work-item b runs
 *    lanes b*PD_VEH_WB .. + PD_VEH_WB - 1 with pd_bv_run_block, the C backends' block functions, on
 *    private copies of their state; their roads interleaved at road + b*rls*PD_VEH_WB, sample i of
 *    lane l at [i*PD_VEH_WB + l]. The device compiler vectorizes the lane loops.
 * Strict mode: FP_CONTRACT OFF (OpenCL C contracts a*b+c by default), no relaxed-math options.
 */
#include "pd_batch_variants.h"
#if defined(PD_BV_CL_BLOCK)
#define PD_VEH_WB 32 /* PD_OPENCL_BLOCK_LANES of include/pavedyn/batch.h (must agree) */
#endif
#include "pd_kernel_defs.h"
#pragma OPENCL FP_CONTRACT OFF
#include "vehicle_kernel.h"
#include "pd_batch_vehicle.h"

#if !defined(PD_BV_CL_BLOCK)
__kernel void pd_cl_vehicle(const int n, const int W, __global const pd_real *x, __global const pd_real *par,
                            __global const pd_real *tire, __global const pd_real *road, const int rls,
                            __global const pd_real *aux, __global pd_real *rs, __global pd_real *P, const int pstride,
                            __global const pd_real *g)
{
    int lane = (int)get_global_id(0);
    if (lane < n)
        pd_bv_run_private(lane, W, x, par, tire, road + (size_t)lane * (size_t)rls, 1, aux, rs,
                          P + (size_t)lane * (size_t)pstride, g);
}
#else
__kernel void pd_cl_vehicle_block(const int n, const int W, __global const pd_real *xg, __global const pd_real *par,
                                  __global const pd_real *tire, __global const pd_real *road, const int rls,
                                  __global const pd_real *auxg, __global pd_real *rsg, __global pd_real *P,
                                  const int pstride, __global const pd_real *g)
{
    int b = (int)get_global_id(0);
    if (b >= n) return;
    const int B = PD_VEH_WB, l0 = b * PD_VEH_WB;
    pd_real x[PD_VEH_NSTATE * PD_VEH_WB];
    pd_real aux[PD_BA_N * PD_VEH_WB];
    pd_real rs[PD_BR_N * PD_VEH_WB];
    pd_real fo[PD_VEH_NAXLE_MAX * PD_VEH_WB];
    for (int k = 0; k < PD_VEH_NSTATE; k++)
        for (int l = 0; l < B; l++) x[k * B + l] = xg[k * W + l0 + l];
    for (int k = 0; k < PD_BA_N; k++)
        for (int l = 0; l < B; l++) aux[k * B + l] = auxg[k * W + l0 + l];
    for (int k = 0; k < PD_VEH_NAXLE_MAX * B; k++) fo[k] = PD_R(0.0);
    pd_real smax = PD_R(0.0);
    for (int l = 0; l < B; l++) smax = fmax(smax, aux[PD_BA_NSTEPS * B + l]);
    const pd_bv_lanes lb = { x, aux, fo, rs, B, par + l0, W, P + (size_t)l0 * (size_t)pstride, pstride };
    pd_bv_run_block(&lb, tire, road + (size_t)b * (size_t)rls * (size_t)B, g, (pd_i32)smax);
    for (int k = 0; k < PD_BR_N; k++)
        for (int l = 0; l < B; l++) rsg[k * W + l0 + l] = rs[k * B + l];
}
#endif
