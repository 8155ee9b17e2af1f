// Lab 4: operational space control. Write your controllers here, in the kit's names
// (<osclab/lab4/Kit.h> lists them: g_x, g_dx, g_J, g_Lambda, g_M, g_mu, g_p, g_G, g_E, g_Einverse,
// g_kp, g_kv, g_dxmax, g_wmax, g_ddxmax, g_singularities, g_goal, g_time; you set g_tau, and
// g_xd, g_dxd for the plots). Each init function runs when its command starts, the other one
// at every servo tick (1 kHz). README.md says how to build, run and check them.
//
// Every body below is a stub: it compiles and runs (the arm holds itself up against gravity),
// and fails its checks (`osclab check lab4 .`).
#include <osclab/lab4/Kit.h>

// ---- Operational Space Dynamic, 1 ----
// "Create a function void OpDynamics(const PrVector& force) to calculate the joint torques from
// the force F, using the following relation: Gamma = J^T (Lambda F + mu + p). If the manipulator
// is in the vicinity of a singularity, then it should revert to non-dynamic control:
// Gamma = J^T F + G. The global variable g_singularities is nonzero in a singular
// configuration."
void OpDynamics(const PrVector& force) {
    (void)force;
    g_tau = g_G;  // TODO
}

// ---- Operational Space Non-Dynamic, 2 ----
// "Implement the user command nhold." (Gamma = J^T F + G, F = -kp E+(x - x_d) - kv (v - E+ dx_d)
// with the pose at the start as x_d.)
void initNholdControl() {}
void nholdControl() {
    g_tau = g_G;  // TODO
}

// ---- Operational Space Non-Dynamic, 3 ----
// "Implement the user command ngoto x y z .... Use the velocity saturation method presented in
// class. This will allow you to move the end-effector in a straight line. This controller
// should satisfy the constraint v < v_max (g_dxmax) for linear motion, and w < w_max (g_wmax)
// for angular motion." (g_goal is the goal pose.)
void initNgotoControl() {}
void ngotoControl() {
    g_tau = g_G;  // TODO
}

// ---- Operational Space Non-Dynamic, 4 ----
// "Implement the user command ntrack x y z .... Use a cubic spline trajectory and non-dynamic
// control. This controller should satisfy the constraint v < v_max for linear velocity,
// a < a_max for linear acceleration, and w < w_max for angular velocity."
// (t_f >= 3/(2 v_max) |x_f - x_0|, t_f >= 3/(2 w_max) |E+ (theta_f - theta_0)|; for a_max, a
// cubic with zero end velocities peaks at 6 |x_f - x_0| / t_f^2. Quaternions: slerp, with
// q_f . q_i >= 0, "Cubic Splines in Operational Space".)
void initNtrackControl() {}
void ntrackControl() {
    g_tau = g_G;  // TODO
}

// ---- Operational Space Dynamic, 2 ----
// "Implement the user command hold, using dynamic control."
void initHoldControl() {}
void holdControl() {
    g_tau = g_G;  // TODO
}

// ---- Operational Space Dynamic, 3 ----
// "Implement the user command goto x y z ..., using dynamic control. This controller should
// satisfy the constraint v < v_max for linear motion, and w < w_max for angular motion. Use the
// velocity saturation method presented in class."
void initGotoControl() {}
void gotoControl() {
    g_tau = g_G;  // TODO
}

// ---- Operational Space Dynamic, 4 ----
// "Implement the user command track x y z .... Use a cubic spline trajectory and dynamic
// control. This controller should satisfy the constraint v < v_max for linear velocity,
// a < a_max for linear acceleration, and w < w_max for angular velocity."
void initTrackControl() {}
void trackControl() {
    g_tau = g_G;  // TODO
}

// Makes this file an osclab controller plugin of the seven functions above.
OSCLAB_LAB4_KIT()
