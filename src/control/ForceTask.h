#pragma once
// The force task's parameters (control/ForceLaws.h has the laws they enter): plain values with
// no Simbody, so that the Session's API (session/Session.h) can take them.

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace osclab {

enum class ForceLaw {
    Unified,           ///< Khatib's unified motion/force control (1987): the force loop through Λ
    Direct,            ///< the force command added to F directly, not through Λ (osclab's option)
    DirectProjected,   ///< Direct with the d-component of Λ Ω F*_m projected out (an option)
    ImpedanceNatural,  ///< Hogan's impedance, the arm's own inertia Λ along the task
    ImpedanceShaped,   ///< Hogan's impedance with the target inertia M_d (needs the sensor)
};
/// "unified", "direct", "direct-projected", "impedance", "impedance-shaped".
std::string forceLawName(ForceLaw law);
/// Every law, in the order above.
const std::vector<ForceLaw>& allForceLaws();
/// The law of `name`; throws std::invalid_argument naming the choices.
ForceLaw parseForceLaw(const std::string& name);
/// Whether `law` has a force loop (unified, direct, direct-projected), whose gains fgains sets.
bool hasForceLoop(ForceLaw law);

/// The frame whose axes a force task with several axes selects: the base's, the tool's (R_WT,
/// turning with it), or the surface's (z along d, x the base's x made normal to d).
enum class ForceFrame { Base, Tool, Surface };
/// "base", "tool", "surface".
std::string forceFrameName(ForceFrame frame);

/// Several axes and moments (osclab's generalisation of the one pressing direction, under
/// Khatib's law): the frame's axes under force control and those under moment control, the
/// desired force on the force axes other than d's (N, frame coordinates; d's axis, the one most
/// nearly along d, takes F_d) and zero moment on the moment axes (the tool free to turn:
/// orientation compliance). Off: Ω̃ = d dᵀ.
struct ForceAxes {
    bool on = false;
    ForceFrame frame = ForceFrame::Surface;
    std::array<bool, 3> force{false, false, true};
    std::array<bool, 3> moment{false, false, false};
    Eigen::Vector3d force_other = Eigen::Vector3d::Zero();
};

/// A force loop's gains. Their units are the law's:
///   unified (Khatib's, through Λ):  k_fp 1/kg, k_fi 1/(kg·s), k_vf 1/s (acceleration gains);
///   direct (a force command):       k_fp −,    k_fi 1/s,      k_vf N·s/m.
struct ForceGains {
    double kfp = 0;
    double kfi = 0;
    double kvf = 0;
};

/// The force task's parameters (the shell's f* commands; ranges in session/ValueRanges.cpp).
struct ForceTask {
    ForceLaw law = ForceLaw::Unified;
    Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  ///< d, unit, base frame
    double force = 10.0;                                    ///< F_d, N (without a profile)
    /// F_d in time (fdes ramp, fprofile): (t, F_d) pairs, session time, increasing t, linear
    /// between them and held before the first and after the last; empty: `force`.
    std::vector<std::pair<double, double>> profile;
    /// Khatib's gains (the unified law's). Times the PUMA's mass along d at the study's press
    /// (7.07 kg) they are about the direct law's defaults (0.49, 9.9, 601): the same loop along d.
    ForceGains unified{0.07, 1.4, 85.0};
    ForceGains direct{0.5, 10.0, 600.0};  ///< the direct laws' gains
    ForceAxes axes;                       ///< several axes and moments (off: d alone)
    /// Khatib's moment gains through Λ (1/(kg·m²), 1/(kg·m²·s), 1/s), for the moment axes.
    /// Defaults 100 0 20: on a flat tool (data/scenes/disc.yaml) the face turns flat in about
    /// 0.5 s, overdamped.
    ForceGains moment{100.0, 0.0, 20.0};
    double approach_speed = 0.05;  ///< v_a, m/s
    double detect = 2.0;           ///< contact threshold on f_s, N
    double lift = 0.05;            ///< how far the release lifts off, m
    double fmax = 60.0;            ///< saturation of the force command along d, N
    double stiffness = 2000.0;     ///< impedance K, N/m
    double damping = 120.0;        ///< impedance D, N·s/m
    double mass = 4.0;             ///< impedance M_d (shaped), kg

    /// The gains of the law's force loop: `unified` or `direct` (the impedance laws: `unified`).
    const ForceGains& gains() const {
        return law == ForceLaw::Unified || !hasForceLoop(law) ? unified : direct;
    }
    ForceGains& gains() {
        return law == ForceLaw::Unified || !hasForceLoop(law) ? unified : direct;
    }
    /// F_d at session time t, N.
    double forceAt(double t) const;
};

}  // namespace osclab
