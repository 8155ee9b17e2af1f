#pragma once
// The force loop along the pressed direction d as a linear system, for predicting where a force
// law goes unstable (the force study's stability map, docs/control.md). Pure math.
//
// Along d a force law (MotionForce.h) leaves the arm with the effective mass m = 1/(dᵀ Λ⁻¹ d)
// between the commanded force u and the contact force f = k_e x + c_e ẋ, x the penetration:
// m ẍ = u − f. Linearized about the press (deviations from the equilibrium), the force law is
// u = −k_fp f + k_fi I − k_vf ẋ with İ = −f: the direct law's gains as they are, Khatib's
// (acceleration gains through Λ) times m. With a servo of period T the command
// is computed at each tick from that tick's state (the sensor sampled there, the integral
// advanced first) and held:
//   I_k = I_{k−1} − T f_k,   u_k = −k_fp f_k + k_fi I_k − k_vf v_k,
//   [x; v]_{k+1} = Φ [x; v]_k + Γ u_k,   Φ = e^{AT}, Γ = ∫₀ᵀ e^{As} ds B,
// A = [0 1; −k_e/m −c_e/m], B = [0; 1/m]; the loop is stable when the spectral radius of this
// map is below 1. Without a servo (continuous) its poles solve
//   m s³ + (k_vf + c_e(1 + k_fp)) s² + (k_e(1 + k_fp) + k_fi c_e) s + k_fi k_e = 0,
// stable when every root has a negative real part (true for any positive gains whenever
// (k_vf + c_e(1 + k_fp))(k_e(1 + k_fp) + k_fi c_e) > m k_fi k_e, Routh–Hurwitz).

namespace osclab {

struct ForceLoop {
    double m = 1;                      ///< effective mass along d, kg
    double k_e = 0;                    ///< contact stiffness df/dx at the press, N/m
    double c_e = 0;                    ///< contact damping df/dẋ there, N·s/m
    double kfp = 0, kfi = 0, kvf = 0;  ///< the force law's gains (−, 1/s, N·s/m)
};

/// The spectral radius of the sampled loop at period T (s) > 0: < 1 stable. `delay`: whole
/// periods between the sample and the command it makes (the servo's computation delay; the
/// state then carries the commands in flight, u_{k−N} applied at tick k).
double sampledSpectralRadius(const ForceLoop& loop, double T, int delay = 0);
/// The largest real part of the continuous loop's poles (1/s): < 0 stable.
double continuousAbscissa(const ForceLoop& loop);

}  // namespace osclab
