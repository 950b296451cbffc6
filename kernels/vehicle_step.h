/* pavedyn — one time step of a pitch-plane tractor-semitrailer (vehicle module, kernels;
 * C / OpenCL C / CUDA C).
 *
 * Equations of motion (docs/vehicle.md derives them for each suspension of thesis §2.2, §3.4, §3.5):
 *     M q'' = QG - sum_e F_leaf,e JL_e + sum_a F_tire,a JT_a - sum_d c_d (JD_d q') JD_d - friction
 * with constant kinematic rows (small pitch angles), gravity QG, the hysteretic leaf springs of
 * vehicle_leaf.h, the tires of vehicle_tire.h, viscous dampers (steer shock absorber, walking-beam
 * pivot equivalent damping of §3.4.1) and Coulomb friction joints (four-spring load-levelling rocker,
 * walking-beam pivot) with stick and slip.
 *
 * Integrator: fixed-step velocity Verlet ("kick-drift-kick"), one force evaluation per step:
 *     v += h/2 a;  friction(h/2);  q += h v;  X += h V
 *     a  = M^-1 Q(q, v + h/2 a_old)      (leaf states advanced here, once per step)
 *     v += h/2 a;  friction(h/2)
 * Velocity-dependent forces use the predicted velocity v_{n+1/2} + h/2 a_n (second order). Coulomb
 * friction is applied implicitly as a velocity projection in each half kick (Moreau's time-stepping):
 *     r = JF v,  P = clamp(r / w, -tau h/2, +tau h/2),  v -= MINV JF^T P,  w = JF MINV JF^T
 * so a joint sticks exactly (r -> 0) while the torque it needs stays below tau, and slips with
 * torque tau otherwise; no data-dependent branch.
 *
 * One source, two calling forms (docs/vehicle.md, "Kernel interface"):
 *  - block form: pd_veh_step_block(x, xs, par, ps, tire, road, rs, ls, dt, fout, fs) advances the
 *    PD_VEH_WB lanes starting at x (lane l: state k at x[k*xs + l], parameter k at par[k*ps + l],
 *    road sample i at road[l*ls + i*rs], force of axle a to fout[a*fs + l]); every statement is a
 *    loop over the lanes (PD_VEH_LANES). The lane-blocked CPU backend compiles it with -DPD_VEH_WB=8 and
 *    calls it on x + lane0 with xs = ps = fs = W; with one lane and ls = 0 it is the form of an
 *    OpenCL/CUDA work-item with its state in private memory (xs = fs = 1, par + gid at ps = the
 *    global size).
 *  - lane form: pd_veh_step(lane, W, x, par, tire, road, road_sample_stride, road_lane_stride, dt,
 *    fout) with every array of a block of W lanes indexed [k*W + lane] (PD_VIX); advances lanes
 *    lane .. lane + PD_VEH_WB - 1 (lane's road at road + lane*road_lane_stride).
 * tire points at the shared tire data of the vehicle type (all lanes).
 * Address spaces: PD_VEH_XSPACE qualifies x and fout (default: none, i.e. private in OpenCL C; define
 * it as __global before including to step global memory in place), PD_VEH_PSPACE qualifies par
 * (default PD_GLOBAL).
 */
#ifndef PD_VEHICLE_STEP_H
#define PD_VEHICLE_STEP_H

#include "pd_kernel_defs.h"
#include "vehicle_layout.h"
#include "vehicle_leaf.h"
#include "vehicle_tire.h"

#ifndef PD_VEH_XSPACE
#define PD_VEH_XSPACE
#endif
#ifndef PD_VEH_PSPACE
#define PD_VEH_PSPACE PD_GLOBAL
#endif

/* The parts of the force evaluation (below) that do not read the road: generalized coordinates q and
 * the gravity forces into qf, then the leaf springs (2.14)-(2.18) subtracted from qf; commit = 1
 * advances the leaf-spring states to the current deflections, 0 leaves them. */
PD_FN void pd_veh_leaf_forces_block(PD_VEH_XSPACE pd_real *x, pd_i32 xs, PD_VEH_PSPACE const pd_real *par, pd_i32 ps,
                                    pd_real commit, pd_real q[PD_VEH_NDOF_MAX][PD_VEH_WB],
                                    pd_real qf[PD_VEH_NDOF_MAX][PD_VEH_WB])
{
    for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) {
        PD_VEH_LANES
        {
            qf[k][l] = par[(PD_VP_QG + k) * ps + l];
            q[k][l] = x[(PD_VS_Q + k) * xs + l];
        }
    }

    /* leaf springs (2.14)-(2.18) */
    for (pd_i32 e = 0; e < PD_VEH_NLEAF; e++) {
        pd_i32 lp = PD_VP_LEAF + e * PD_VL_N, jl = PD_VP_JL + e * PD_VEH_NDOF_MAX;
        pd_real d[PD_VEH_WB], f[PD_VEH_WB], ex[PD_VEH_WB];
        PD_VEH_LANES d[l] = par[(lp + PD_VL_D0) * ps + l];
        for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES d[l] += par[(jl + k) * ps + l] * q[k][l];
        /* the exponentials in a loop of their own (pd_leaf_force = pd_leaf_force_e of pd_leaf_decay:
         * the same operations), which clang and gcc vectorize; inside the loop below they were not */
        PD_VEH_LANES ex[l] = pd_leaf_decay(d[l], x[(PD_VS_LD + e) * xs + l], par[(lp + PD_VL_INV_BETA) * ps + l]);
        PD_VEH_LANES
        {
            pd_real f_prev = x[(PD_VS_LF + e) * xs + l];
            pd_real d_prev = x[(PD_VS_LD + e) * xs + l];
            f[l] = pd_leaf_force_e(d[l], f_prev, d_prev, par[(lp + PD_VL_K1) * ps + l], par[(lp + PD_VL_K2) * ps + l],
                                   par[(lp + PD_VL_P) * ps + l], par[(lp + PD_VL_Q) * ps + l],
                                   par[(lp + PD_VL_FORM) * ps + l], ex[l]);
            x[(PD_VS_LF + e) * xs + l] = f_prev + commit * (f[l] - f_prev);
            x[(PD_VS_LD + e) * xs + l] = d_prev + commit * (d[l] - d_prev);
        }
        for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES qf[k][l] -= f[l] * par[(jl + k) * ps + l];
    }
}

/* Tire of axle a, the parts around the deflection measure: the lane values the measure needs (force
 * scale, footprint scale, centre deflection dc0 at q = 0, centre displacement z = JT_a q) ... */
PD_FN void pd_veh_axle_begin_block(PD_VEH_PSPACE const pd_real *par, pd_i32 ps, pd_i32 a,
                                   pd_real q[PD_VEH_NDOF_MAX][PD_VEH_WB], pd_real *fs_, pd_real *xsc, pd_real *dc0,
                                   pd_real *z)
{
    pd_i32 tp = PD_VP_TIRE + a * PD_VT_N, jt = PD_VP_JT + a * PD_VEH_NDOF_MAX;
    PD_VEH_LANES
    {
        z[l] = PD_R(0.0);
        fs_[l] = par[(tp + PD_VT_FSCALE) * ps + l];
        xsc[l] = par[(tp + PD_VT_XSCALE) * ps + l];
        dc0[l] = par[(tp + PD_VT_DC0) * ps + l];
    }
    for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES z[l] += par[(jt + k) * ps + l] * q[k][l];
}

/* ... and, from the measure delta, the force F = fscale F'(delta) (2.13) into fout[a*fs + l] and its
 * generalized force F JT_a added to qf. */
PD_FN void pd_veh_axle_end_block(PD_VEH_PSPACE const pd_real *par, pd_i32 ps, pd_i32 a, PD_GLOBAL const pd_real *ts,
                                 const pd_real *fs_, const pd_real *delta, pd_real qf[PD_VEH_NDOF_MAX][PD_VEH_WB],
                                 PD_VEH_XSPACE pd_real *fout, pd_i32 fs)
{
    pd_i32 jt = PD_VP_JT + a * PD_VEH_NDOF_MAX;
    pd_real f[PD_VEH_WB];
    PD_VEH_LANES f[l] = fs_[l] * pd_tire_table(ts, delta[l]);
    PD_VEH_LANES fout[a * fs + l] = f[l];
    for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES qf[k][l] += f[l] * par[(jt + k) * ps + l];
}

/* Viscous dampers (rates JD vp) subtracted from qf, then the accelerations acc = MINV qf. */
PD_FN void pd_veh_damp_acc_block(PD_VEH_PSPACE const pd_real *par, pd_i32 ps, pd_real vp[PD_VEH_NDOF_MAX][PD_VEH_WB],
                                 pd_real qf[PD_VEH_NDOF_MAX][PD_VEH_WB], pd_real acc[PD_VEH_NDOF_MAX][PD_VEH_WB])
{
    /* viscous dampers */
    for (pd_i32 dd = 0; dd < PD_VEH_NDAMP; dd++) {
        pd_i32 jd = PD_VP_JD + dd * PD_VEH_NDOF_MAX;
        pd_real r[PD_VEH_WB];
        PD_VEH_LANES r[l] = PD_R(0.0);
        for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES r[l] += par[(jd + k) * ps + l] * vp[k][l];
        PD_VEH_LANES r[l] *= par[(PD_VP_CD + dd) * ps + l];
        for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES qf[k][l] -= r[l] * par[(jd + k) * ps + l];
    }

    /* accelerations */
    for (pd_i32 rr = 0; rr < PD_VEH_NDOF; rr++) {
        PD_VEH_LANES acc[rr][l] = PD_R(0.0);
        for (pd_i32 c = 0; c < PD_VEH_NDOF; c++)
            PD_VEH_LANES acc[rr][l] += par[(PD_VP_MINV + rr * PD_VEH_NDOF_MAX + c) * ps + l] * qf[c][l];
    }
}

/* Smooth generalized forces of PD_VEH_WB lanes at the current q, X and the velocities vp; the
 * accelerations into acc. commit = 1 advances the leaf-spring states to the current deflections, 0
 * leaves them (evaluation only). Tire force of axle a of lane l into fout[a*fs + l]. */
PD_FN void pd_veh_forces_block(PD_VEH_XSPACE pd_real *x, pd_i32 xs, PD_VEH_PSPACE const pd_real *par, pd_i32 ps,
                               PD_GLOBAL const pd_real *tire, PD_GLOBAL const pd_real *road, pd_i32 rs, pd_i32 ls,
                               pd_real vp[PD_VEH_NDOF_MAX][PD_VEH_WB], pd_real commit,
                               pd_real acc[PD_VEH_NDOF_MAX][PD_VEH_WB], PD_VEH_XSPACE pd_real *fout, pd_i32 fs)
{
    pd_real qf[PD_VEH_NDOF_MAX][PD_VEH_WB];
    pd_real q[PD_VEH_NDOF_MAX][PD_VEH_WB];
    pd_veh_leaf_forces_block(x, xs, par, ps, commit, q, qf);

    /* tires (2.12)-(2.13) */
    pd_real x0[PD_VEH_WB], inv_dx[PD_VEH_WB], last[PD_VEH_WB], xpos[PD_VEH_WB];
    PD_VEH_LANES
    {
        x0[l] = par[PD_VP_ROAD_X0 * ps + l];
        inv_dx[l] = par[PD_VP_ROAD_INV_DX * ps + l];
        last[l] = par[PD_VP_ROAD_LAST * ps + l];
        xpos[l] = x[PD_VS_X * xs + l];
    }
    for (pd_i32 a = 0; a < PD_VEH_NAXLE; a++) {
        pd_i32 tp = PD_VP_TIRE + a * PD_VT_N;
        pd_real z[PD_VEH_WB], xa[PD_VEH_WB], fs_[PD_VEH_WB], xsc[PD_VEH_WB], dc0[PD_VEH_WB], delta[PD_VEH_WB];
        pd_veh_axle_begin_block(par, ps, a, q, fs_, xsc, dc0, z);
        PD_VEH_LANES xa[l] = xpos[l] - par[(tp + PD_VT_POS) * ps + l];
        pd_tire_measure_block(tire + a * PD_TIRE_SHARED_N, xsc, dc0, z, xa, road, rs, ls, x0, inv_dx, last, delta);
        pd_veh_axle_end_block(par, ps, a, tire + a * PD_TIRE_SHARED_N, fs_, delta, qf, fout, fs);
    }

    pd_veh_damp_acc_block(par, ps, vp, qf, acc);
}

/* Half kick of PD_VEH_WB lanes, lane l over its own h[l]: v += h a, then the Coulomb friction
 * projection over h. */
PD_FN void pd_veh_kick_lanes_block(PD_VEH_XSPACE pd_real *x, pd_i32 xs, PD_VEH_PSPACE const pd_real *par, pd_i32 ps,
                                   const pd_real *h)
{
    for (pd_i32 k = 0; k < PD_VEH_NDOF; k++)
        PD_VEH_LANES x[(PD_VS_V + k) * xs + l] += h[l] * x[(PD_VS_A + k) * xs + l];
    for (pd_i32 f = 0; f < PD_VEH_NFRIC; f++) {
        pd_i32 jf = PD_VP_JF + f * PD_VEH_NDOF_MAX, gf = PD_VP_GF + f * PD_VEH_NDOF_MAX;
        pd_i32 fr = PD_VP_FRIC + f * PD_VF_N;
        pd_real r[PD_VEH_WB];
        PD_VEH_LANES r[l] = PD_R(0.0);
        for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES r[l] += par[(jf + k) * ps + l] * x[(PD_VS_V + k) * xs + l];
        PD_VEH_LANES
        {
            pd_real lim = h[l] * par[(fr + PD_VF_TAU) * ps + l];
            r[l] = fmin(fmax(r[l] * par[(fr + PD_VF_INV_W) * ps + l], -lim), lim);
        }
        for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES x[(PD_VS_V + k) * xs + l] -= par[(gf + k) * ps + l] * r[l];
    }
}

/* Half kick of PD_VEH_WB lanes over the same h. */
PD_FN void pd_veh_kick_block(PD_VEH_XSPACE pd_real *x, pd_i32 xs, PD_VEH_PSPACE const pd_real *par, pd_i32 ps,
                             pd_real h)
{
    pd_real hl[PD_VEH_WB];
    PD_VEH_LANES hl[l] = h;
    pd_veh_kick_lanes_block(x, xs, par, ps, hl);
}

/* Initial accelerations of packed states (leaf states unchanged); call once before the first step. */
PD_FN void pd_veh_init_block(PD_VEH_XSPACE pd_real *x, pd_i32 xs, PD_VEH_PSPACE const pd_real *par, pd_i32 ps,
                             PD_GLOBAL const pd_real *tire, PD_GLOBAL const pd_real *road, pd_i32 rs, pd_i32 ls,
                             PD_VEH_XSPACE pd_real *fout, pd_i32 fs)
{
    pd_real vp[PD_VEH_NDOF_MAX][PD_VEH_WB];
    pd_real acc[PD_VEH_NDOF_MAX][PD_VEH_WB];
    for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES vp[k][l] = x[(PD_VS_V + k) * xs + l];
    pd_veh_forces_block(x, xs, par, ps, tire, road, rs, ls, vp, PD_R(0.0), acc, fout, fs);
    for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES x[(PD_VS_A + k) * xs + l] = acc[k][l];
}

/* Advance PD_VEH_WB lanes by one step dt (s). */
PD_FN void pd_veh_step_block(PD_VEH_XSPACE pd_real *x, pd_i32 xs, PD_VEH_PSPACE const pd_real *par, pd_i32 ps,
                             PD_GLOBAL const pd_real *tire, PD_GLOBAL const pd_real *road, pd_i32 rs, pd_i32 ls,
                             pd_real dt, PD_VEH_XSPACE pd_real *fout, pd_i32 fs)
{
    pd_real hh = PD_R(0.5) * dt;
    pd_real vp[PD_VEH_NDOF_MAX][PD_VEH_WB];
    pd_real acc[PD_VEH_NDOF_MAX][PD_VEH_WB];
    pd_veh_kick_block(x, xs, par, ps, hh);
    for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) {
        PD_VEH_LANES
        {
            x[(PD_VS_Q + k) * xs + l] += dt * x[(PD_VS_V + k) * xs + l];
            vp[k][l] = x[(PD_VS_V + k) * xs + l] + hh * x[(PD_VS_A + k) * xs + l];
        }
    }
    PD_VEH_LANES x[PD_VS_X * xs + l] += dt * par[PD_VP_SPEED * ps + l];
    pd_veh_forces_block(x, xs, par, ps, tire, road, rs, ls, vp, PD_R(1.0), acc, fout, fs);
    for (pd_i32 k = 0; k < PD_VEH_NDOF; k++) PD_VEH_LANES x[(PD_VS_A + k) * xs + l] = acc[k][l];
    pd_veh_kick_block(x, xs, par, ps, hh);
}

/* ---------------------------------------------------------------- lane form */

PD_FN void pd_veh_kick(pd_i32 lane, pd_i32 W, PD_VEH_XSPACE pd_real *x, PD_VEH_PSPACE const pd_real *par, pd_real h)
{
    pd_veh_kick_block(x + lane, W, par + lane, W, h);
}

PD_FN void pd_veh_init(pd_i32 lane, pd_i32 W, PD_VEH_XSPACE pd_real *x, PD_VEH_PSPACE const pd_real *par,
                       PD_GLOBAL const pd_real *tire, PD_GLOBAL const pd_real *road, pd_i32 road_sample_stride,
                       pd_i32 road_lane_stride, PD_VEH_XSPACE pd_real *fout)
{
    pd_veh_init_block(x + lane, W, par + lane, W, tire, road + lane * road_lane_stride, road_sample_stride,
                      road_lane_stride, fout + lane, W);
}

PD_FN void pd_veh_step(pd_i32 lane, pd_i32 W, PD_VEH_XSPACE pd_real *x, PD_VEH_PSPACE const pd_real *par,
                       PD_GLOBAL const pd_real *tire, PD_GLOBAL const pd_real *road, pd_i32 road_sample_stride,
                       pd_i32 road_lane_stride, pd_real dt, PD_VEH_XSPACE pd_real *fout)
{
    pd_veh_step_block(x + lane, W, par + lane, W, tire, road + lane * road_lane_stride, road_sample_stride,
                      road_lane_stride, dt, fout + lane, W);
}

#endif
