#pragma once
// The Lab 4 starter kit's names (docs/teaching.md): a student's controllers written as the
// course's kit has them -- free functions reading and writing globals -- run on osclab's plant
// through the Controller interface (control/UserController.h). The student's file defines
//
//     void OpDynamics(const PrVector& force);       // writes g_tau
//     void initNholdControl();  void nholdControl();  // and ngoto, ntrack, hold, goto, track
//
// and ends with OSCLAB_LAB4_KIT(), which makes it a controller plugin: `osclab shell
// --controllers build/liblab4.so --replace` runs its laws under the lab's command names, and
// `osclab check lab4 DIR` grades them. Before each call the kit fills the globals from the
// servo's input; the init functions run when their command starts (g_goal holds its pose), the
// others at every servo tick, and g_tau is read back. The globals are thread_local: each run
// (a sweep case on a thread) has its own. What a student keeps between ticks (a spline's
// coefficients) lives in their own static variables, as in the course's kit: one run at a time
// per process.

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/ControllerPlugin.h"
#include "control/UserController.h"
#include "trajectory/Orientation.h"

/// The kit's vector and matrix types, on Eigen.
using PrVector = Eigen::VectorXd;
using PrMatrix = Eigen::MatrixXd;

// ---- the globals: set by the kit before each call, valid during it --------------------------
inline thread_local double g_time = 0;        ///< s, now
inline thread_local PrVector g_q, g_dq;       ///< rad, rad/s
inline thread_local PrVector g_x;             ///< the tip pose [p; θ] (m; the representation's θ)
inline thread_local PrVector g_dx;            ///< [v; ω] (m/s, rad/s)
inline thread_local PrVector g_goal;          ///< the command's goal x_f [p; θ] (goto, track, ...)
inline thread_local PrMatrix g_E;             ///< E(θ) of g_x, (3 + k)×6: ẋ = E [v; ω]
inline thread_local PrMatrix g_Einverse;      ///< E⁺(θ), 6×(3 + k): [v; ω] = E⁺ ẋ
inline thread_local PrMatrix g_J;             ///< 6×n
inline thread_local PrMatrix g_Lambda;        ///< Λ, 6×6
inline thread_local PrMatrix g_M;             ///< the joint-space mass matrix A (n×n)
inline thread_local PrVector g_mu, g_p;       ///< μ, p (6)
inline thread_local PrVector g_G;             ///< gravity torques (n)
inline thread_local double g_kp = 0;          ///< kp (1/s²): `kp V op`
inline thread_local double g_kv = 0;          ///< kv (1/s)
inline thread_local double g_dxmax = 0;       ///< vmax (m/s)
inline thread_local double g_wmax = 0;        ///< ωmax (rad/s)
inline thread_local double g_ddxmax = 0;      ///< amax (m/s²)
inline thread_local int g_singularities = 0;  ///< nonzero in a singular configuration
/// The orientation's representation, and whether it is the quaternion (λ0..λ3).
inline thread_local osclab::Representation g_orientation = osclab::Representation::Quaternion;
inline thread_local bool g_quaternion = true;
// ---- what the student's code writes ----------------------------------------------------------
inline thread_local PrVector g_tau;        ///< the joint torques (N m, n), zero at each call
inline thread_local PrVector g_xd, g_dxd;  ///< the desired pose and twist (the gather's xd..wdz)

// ---- the functions the handout names: the student's file defines them ------------------------
void OpDynamics(const PrVector& force);
void initNholdControl();
void nholdControl();
void initNgotoControl();
void ngotoControl();
void initNtrackControl();
void ntrackControl();
void initHoldControl();
void holdControl();
void initGotoControl();
void gotoControl();
void initTrackControl();
void trackControl();

namespace osclab::lab4 {

/// E⁺(θ) of a pose x = [p; θ] in the session's representation (6×(3 + k)), for a spline's
/// duration (the handout's |E⁺(θ_f − θ_0)|) at another θ than g_x's.
inline PrMatrix Einverse(const PrVector& x) { return operationalEplus(g_orientation, x); }
/// E(θ) of x ((3 + k)×6).
inline PrMatrix E(const PrVector& x) { return operationalE(g_orientation, x); }

/// Fills the globals from the servo's input. θ of g_x is aliased to the desired pose the
/// student's code last set (g_xd, as the built-in laws alias the tip's θ to the desired one:
/// a quaternion's sign, an angle's 2π), principal values when there is none.
inline void loadGlobals(const ControllerInput& in) {
    const ControllerParameters& par = in.parameters();
    g_time = in.t();
    g_q = in.q();
    g_dq = in.dq();
    g_orientation = par.representation;
    g_quaternion = par.representation == Representation::Quaternion;
    const int k = parameterCount(par.representation);
    if (g_xd.size() == 3 + k && g_xd.allFinite()) {
        const OrientationParams reference = g_xd.tail(k);
        g_x = in.pose(&reference);
    } else {
        g_x = in.pose();
    }
    g_dx = in.twist();
    g_E = operationalE(par.representation, g_x);
    g_Einverse = operationalEplus(par.representation, g_x);
    g_J = in.J();
    g_Lambda = in.Lambda();
    g_M = in.M();
    g_mu = in.mu();
    g_p = in.p();
    g_G = in.G();
    g_kp = par.operational.kp;
    g_kv = par.operational.kv;
    g_dxmax = par.limits.vmax;
    g_wmax = par.limits.wmax;
    g_ddxmax = par.limits.amax;
    g_singularities = in.singular().any ? 1 : 0;
    g_tau = PrVector::Zero(in.dof());
}

/// The kit's controllers, one per command.
struct KitLaw {
    const char* name;
    ControllerArguments arguments;
    void (*init)();
    void (*servo)();
    const char* help;
};

inline const std::vector<KitLaw>& kitLaws() {
    static const std::vector<KitLaw> laws = {
        {"nhold", ControllerArguments::None, initNholdControl, nholdControl,
         "Lab 4's nhold, the student's: PD hold, Gamma = J^T F + G"},
        {"ngoto", ControllerArguments::Pose, initNgotoControl, ngotoControl,
         "Lab 4's ngoto, the student's: velocity saturation, non-dynamic"},
        {"ntrack", ControllerArguments::Pose, initNtrackControl, ntrackControl,
         "Lab 4's ntrack, the student's: cubic spline, non-dynamic"},
        {"hold", ControllerArguments::None, initHoldControl, holdControl,
         "Lab 4's hold, the student's: PD hold through OpDynamics"},
        {"goto", ControllerArguments::Pose, initGotoControl, gotoControl,
         "Lab 4's goto, the student's: velocity saturation through OpDynamics"},
        {"track", ControllerArguments::Pose, initTrackControl, trackControl,
         "Lab 4's track, the student's: cubic spline through OpDynamics"},
    };
    return laws;
}

/// Reads g_tau back: n finite torques, or one line naming the function.
inline void readTorques(const char* function, int n, ControllerOutput& out) {
    if (g_tau.size() != n) {
        throw std::runtime_error(std::string(function) + " left g_tau with " +
                                 std::to_string(g_tau.size()) + " values, the arm has " +
                                 std::to_string(n) + " joints");
    }
    out.tau = g_tau;
}

/// One of the student's laws as a controller: init at its start, the servo function at each tick.
class KitController : public UserController {
  public:
    KitController(const KitLaw& law, const ControllerStart& start) : law_(law) {
        g_goal = law.arguments == ControllerArguments::Pose ? PrVector(start.goal) : PrVector();
        goal_ = g_goal;
        g_xd = PrVector();  // the tip's principal values at the start
        loadGlobals(start.now);
        g_xd = g_x;
        g_dxd = PrVector::Zero(6);
        law_.init();
    }
    void torques(const ControllerInput& in, ControllerOutput& out) const override {
        g_goal = goal_;
        loadGlobals(in);
        law_.servo();
        readTorques(law_.name, in.dof(), out);
    }
    bool desired(double, DesiredMotion& d) const override {
        if (g_xd.size() < 3 || g_xd.size() > 12) return false;
        d.operational = true;
        d.x = g_xd;
        if (g_dxd.size() == 6) d.twist = g_dxd;
        return true;
    }

  private:
    KitLaw law_;
    PrVector goal_;
};

/// OpDynamics(F) alone, with F constant (`opdynamics F1..F6`, m/s² and rad/s²): what the checker
/// calls at its seeded states.
class OpDynamicsProbe : public UserController {
  public:
    explicit OpDynamicsProbe(const std::vector<double>& force)
        : force_(Eigen::Map<const PrVector>(force.data(), 6)) {}
    void torques(const ControllerInput& in, ControllerOutput& out) const override {
        g_goal = PrVector();
        g_xd = PrVector();
        loadGlobals(in);
        OpDynamics(force_);
        readTorques("OpDynamics", in.dof(), out);
    }

  private:
    PrVector force_;
};

/// The kit's declarations: the six laws under the lab's names (loaded with --replace) and
/// `opdynamics`.
inline void declareKit(std::vector<ControllerDeclaration>& out) {
    for (const KitLaw& law : kitLaws()) {
        ControllerDeclaration d;
        d.name = law.name;
        d.help = law.help;
        d.arguments = law.arguments;
        d.make = [law](const ControllerStart& s) -> std::unique_ptr<UserController> {
            return std::make_unique<KitController>(law, s);
        };
        out.push_back(std::move(d));
    }
    ControllerDeclaration d;
    d.name = "opdynamics";
    d.help = "Lab 4's OpDynamics(F), the student's, with F constant (m/s^2, rad/s^2)";
    d.arguments = ControllerArguments::Numbers;
    for (const char* name : {"Fx", "Fy", "Fz", "Mx", "My", "Mz"})
        d.numbers.push_back(NumberArgument{name, "", -1e6, 1e6, 1.0});
    d.make = [](const ControllerStart& s) -> std::unique_ptr<UserController> {
        return std::make_unique<OpDynamicsProbe>(s.numbers);
    };
    out.push_back(std::move(d));
}

}  // namespace osclab::lab4

/// Makes the student's file a controller plugin of the kit's laws (control/ControllerPlugin.h).
#define OSCLAB_LAB4_KIT() \
    OSCLAB_CONTROLLER_PLUGIN(out) { osclab::lab4::declareKit(out); }
