#include "peers/MujocoArm.h"

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "model/Kinematics.h"

namespace osclab::peers {

namespace {

std::string vec(const Eigen::Vector3d& v) {
    std::ostringstream s;
    s.precision(17);
    s << v.x() << " " << v.y() << " " << v.z();
    return s.str();
}

std::string quat(const Eigen::Matrix3d& R) {
    const Eigen::Quaterniond q(R);
    std::ostringstream s;
    s.precision(17);
    s << q.w() << " " << q.x() << " " << q.y() << " " << q.z();
    return s.str();
}

// Principal moments and axes (a proper rotation) of a symmetric tensor.
void principal(const Eigen::Matrix3d& I, Eigen::Vector3d& moments, Eigen::Quaterniond& axes) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    Eigen::Matrix3d R = es.eigenvectors();
    if (R.determinant() < 0) R.col(2) *= -1;
    moments = es.eigenvalues();
    axes = Eigen::Quaterniond(R);
}

}  // namespace

MujocoArm::MujocoArm(const RobotModel& model) : n_(model.dof()) {
    // ---- the MJCF -----------------------------------------------------------------------------
    std::ostringstream x;
    x.precision(17);
    x << "<mujoco model='osclab peer'>\n<compiler angle='radian' inertiafromgeom='false'/>\n"
      << "<option timestep='0.001' gravity='" << vec(model.gravity) << "'>\n"
      << "<flag contact='disable' constraint='disable'/></option>\n<worldbody>\n";
    for (int i = 0; i < n_; ++i) {
        const Joint& j = model.joints[static_cast<std::size_t>(i)];
        // The body is link frame i at q = 0 (X_PJ · X_ML); the joint sits on its axis line,
        // which the body sees through X_ML⁻¹.
        const JointFrame f = jointFrame(model, i);
        const Eigen::Isometry3d X0 = f.X_PJ * f.X_ML;
        const Eigen::Matrix3d R = X0.linear();
        const Eigen::Vector3d p = X0.translation();
        const Eigen::Vector3d axis = f.X_ML.linear().transpose() * f.axis;
        const Eigen::Vector3d at = -(f.X_ML.linear().transpose() * f.X_ML.translation());
        const char* type = f.type == JointType::Prismatic ? "slide" : "hinge";
        x << "<body name='link" << i + 1 << "' pos='" << vec(p) << "' quat='" << quat(R) << "'>\n"
          << "<joint name='j" << i + 1 << "' type='" << type << "' pos='" << vec(at) << "' axis='"
          << vec(axis) << "' armature='" << j.motor_inertia << "'/>\n"
          << "<inertial pos='0 0 0' mass='1' diaginertia='1 1 1'/>\n";  // placeholder
    }
    const Tool& tool = model.tool;
    const Eigen::Matrix3d Rt = tool.T_last_tool.block<3, 3>(0, 0);
    x << "<body name='tool' pos='" << vec(tool.T_last_tool.block<3, 1>(0, 3)) << "' quat='"
      << quat(Rt) << "'>\n"
      << (tool.has_body ? "<inertial pos='0 0 0' mass='1' diaginertia='1 1 1'/>\n" : "")
      << "<site name='op' pos='" << vec(tool.p_tool_op) << "'/>\n</body>\n";
    for (int i = 0; i < n_; ++i) x << "</body>\n";
    x << "</worldbody>\n</mujoco>\n";
    xml_ = x.str();

    const std::string path = (std::filesystem::temp_directory_path() /
                              ("osclab_peer_" + std::to_string(getpid()) + ".xml"))
                                 .string();
    std::ofstream(path) << xml_;
    char error[1000] = "";
    m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    std::filesystem::remove(path);
    if (!m_) throw std::runtime_error(std::string("MuJoCo refused the generated MJCF: ") + error);

    // ---- the model's own mass properties over the placeholders -------------------------------
    auto setBody = [&](const char* name, const osclab::MassProperties& mp) {
        const int b = mj_name2id(m_, mjOBJ_BODY, name);
        Eigen::Vector3d moments;
        Eigen::Quaterniond axes;
        principal(mp.inertia_com, moments, axes);
        m_->body_mass[b] = mp.mass;
        for (int k = 0; k < 3; ++k) {
            m_->body_ipos[3 * b + k] = mp.com[k];
            m_->body_inertia[3 * b + k] = moments[k];
        }
        // The compiler marked the placeholder's inertial frame as the body frame (an
        // optimization mj_kinematics trusts); the real one is not.
        m_->body_sameframe[b] = 0;
        m_->body_iquat[4 * b + 0] = axes.w();
        m_->body_iquat[4 * b + 1] = axes.x();
        m_->body_iquat[4 * b + 2] = axes.y();
        m_->body_iquat[4 * b + 3] = axes.z();
    };
    for (int i = 0; i < n_; ++i)
        setBody(("link" + std::to_string(i + 1)).c_str(),
                model.joints[static_cast<std::size_t>(i)].link);
    if (tool.has_body) setBody("tool", tool.body);
    for (int b = 0; b < m_->nbody; ++b) {
        if (m_->body_simple[b] && m_->body_jntnum[b] > 0)
            throw std::logic_error("MujocoArm: unexpected simple body " + std::to_string(b));
    }
    d_ = mj_makeData(m_);
    mj_setConst(m_, d_);

    site_ = mj_name2id(m_, mjOBJ_SITE, "op");
    tool_body_ = m_->site_bodyid[site_];
    allocate();
}

MujocoArm::MujocoArm(const std::string& urdf_path, const RobotModel& model, bool exact_inertia)
    : n_(model.dof()) {
    char error[1000] = "";
    std::string path = urdf_path;
    if (exact_inertia) {
        // Every moving body's inertia is set again below, so MuJoCo's compiler may balance
        // those that break the triangle inequality (the kit PUMA's links 1 and 3), which it
        // refuses to compile otherwise: a copy of the file with that compiler option.
        std::ifstream in(urdf_path);
        std::stringstream text;
        text << in.rdbuf();
        std::string xml = text.str();
        const std::size_t robot = xml.find("<robot");
        const std::size_t open_end = robot == std::string::npos ? robot : xml.find('>', robot);
        if (open_end == std::string::npos)
            throw std::runtime_error(urdf_path + ": no <robot> element");
        xml.insert(open_end + 1, "<mujoco><compiler balanceinertia='true'/></mujoco>");
        path = (std::filesystem::temp_directory_path() /
                ("osclab_peer_" + std::to_string(getpid()) + ".urdf"))
                   .string();
        std::ofstream(path) << xml;
    }
    m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    if (path != urdf_path) std::filesystem::remove(path);
    if (!m_) throw std::runtime_error("MuJoCo refused " + urdf_path + ": " + error);
    if (m_->nv != n_)
        throw std::runtime_error("MuJoCo's import of " + urdf_path + " has " +
                                 std::to_string(m_->nv) + " dofs, the model " + std::to_string(n_));
    for (int i = 0; i < n_; ++i) {
        const int jnt = mj_name2id(m_, mjOBJ_JOINT, model.joints[i].name.c_str());
        if (jnt < 0 || m_->jnt_dofadr[jnt] != i)
            throw std::runtime_error("MuJoCo's joint order differs at " + model.joints[i].name);
        m_->dof_armature[i] = model.joints[i].motor_inertia;
        if (i + 1 == n_) tool_body_ = m_->jnt_bodyid[jnt];
        if (exact_inertia) {
            const int b = m_->jnt_bodyid[jnt];
            const osclab::MassProperties& mp = model.joints[i].link;
            if (std::abs(m_->body_mass[b] - mp.mass) > 1e-12 * (1 + mp.mass))
                throw std::runtime_error("MuJoCo's body of " + model.joints[i].name +
                                         " has another mass: the bodies do not correspond");
            Eigen::Vector3d moments;
            Eigen::Quaterniond axes;
            principal(mp.inertia_com, moments, axes);
            for (int k = 0; k < 3; ++k) m_->body_inertia[3 * b + k] = moments[k];
            m_->body_iquat[4 * b + 0] = axes.w();
            m_->body_iquat[4 * b + 1] = axes.x();
            m_->body_iquat[4 * b + 2] = axes.y();
            m_->body_iquat[4 * b + 3] = axes.z();
            m_->body_sameframe[b] = 0;
        }
    }
    for (int k = 0; k < 3; ++k) m_->opt.gravity[k] = model.gravity[k];
    const Eigen::Isometry3d X(model.tool.T_last_tool);
    p_local_ = X * model.tool.p_tool_op;
    R_local_ = X.linear();
    d_ = mj_makeData(m_);
    mj_setConst(m_, d_);
    allocate();
}

void MujocoArm::allocate() {
    for (int j = 0; j < m_->nv; ++j) {
        for (int b = tool_body_; b > 0; b = m_->body_parentid[b]) {
            if (m_->dof_bodyid[j] == b) {
                site_dofs_.push_back(j);
                break;
            }
        }
    }
    jacp_.resize(3, n_);
    jacr_.resize(3, n_);
    rows_.resize(6, n_);
    solved_.resize(6, n_);
    Mfull_.resize(n_, n_);
    bias_.resize(n_);
    zero_ = Eigen::VectorXd::Zero(n_);
}

MujocoArm::~MujocoArm() {
    if (d_) mj_deleteData(d_);
    if (m_) mj_deleteModel(m_);
}

void MujocoArm::positionStage(const Eigen::VectorXd& q) {
    for (int i = 0; i < n_; ++i) d_->qpos[i] = q[i];
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
}

void MujocoArm::readPoseAndJacobian(OpSpaceSet& out) {
    if (site_ >= 0) {
        mj_jacSite(m_, d_, jacp_.data(), jacr_.data(), site_);
        for (int r = 0; r < 3; ++r) {
            out.p_WT[r] = d_->site_xpos[3 * site_ + r];
            for (int c = 0; c < 3; ++c) out.R_WT(r, c) = d_->site_xmat[9 * site_ + 3 * r + c];
        }
    } else {
        const Eigen::Map<const Eigen::Vector3d> p_body(d_->xpos + 3 * tool_body_);
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_body(d_->xmat +
                                                                                    9 * tool_body_);
        out.p_WT = p_body + R_body * p_local_;
        out.R_WT = R_body * R_local_;
        mj_jac(m_, d_, jacp_.data(), jacr_.data(), out.p_WT.data(), tool_body_);
    }
    out.J.topRows<3>() = jacp_;
    out.J.bottomRows<3>() = jacr_;
}

void MujocoArm::poseAndJacobian(const Eigen::VectorXd& q, OpSpaceSet& out) {
    positionStage(q);
    readPoseAndJacobian(out);
}

void MujocoArm::massMatrix(const Eigen::VectorXd& q, OpSpaceSet& out) {
    positionStage(q);
    mj_crb(m_, d_);
    mj_fullM(m_, Mfull_.data(), d_->qM);
    out.M = Mfull_;
}

// After the position stage with M factored and the velocity in qvel: G, b, J̇q̇, Λ, μ, p.
void MujocoArm::readRest(OpSpaceSet& out) {
    mj_fullM(m_, Mfull_.data(), d_->qM);
    out.M = Mfull_;
    // G: the bias at zero velocity; then b + G at the velocity.
    Eigen::Map<Eigen::VectorXd> qvel(d_->qvel, n_);
    bias_ = qvel;
    qvel.setZero();
    mj_comVel(m_, d_);
    mj_rne(m_, d_, 0, out.G.data());
    qvel = bias_;
    mj_comVel(m_, d_);
    mj_rne(m_, d_, 0, bias_.data());
    out.b = bias_ - out.G;
    // J̇q̇: the site body's com-based acceleration at q̈ = 0, Σ cdof_dot·q̇, taken to the site.
    const int body = tool_body_;
    Eigen::Matrix<double, 6, 1> acc = Eigen::Matrix<double, 6, 1>::Zero();
    for (const int j : site_dofs_)
        acc += Eigen::Map<const Eigen::Matrix<double, 6, 1>>(d_->cdof_dot + 6 * j) * d_->qvel[j];
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> cvel(d_->cvel + 6 * body);
    const Eigen::Map<const Eigen::Vector3d> com(d_->subtree_com + 3 * m_->body_rootid[body]);
    const Eigen::Vector3d r = out.p_WT - com;
    const Eigen::Vector3d w = cvel.head<3>(), v = cvel.tail<3>() + w.cross(r);
    out.Jdot_qdot.head<3>() = acc.tail<3>() + acc.head<3>().cross(r) + w.cross(v);
    out.Jdot_qdot.tail<3>() = acc.head<3>();
    // Λ, μ, p with MuJoCo's factorization: M⁻¹Jᵀ by mj_solveM (rows of J as right-hand sides).
    rows_ = out.J;
    mj_solveM(m_, d_, solved_.data(), rows_.data(), 6);
    out.Lambda = (out.J * solved_.transpose()).inverse();
    out.mu = out.Lambda * (solved_ * out.b) - out.Lambda * out.Jdot_qdot;
    out.p = out.Lambda * (solved_ * out.G);
}

void MujocoArm::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, OpSpaceSet& out) {
    positionStage(q);
    mj_crb(m_, d_);
    mj_factorM(m_, d_);
    readPoseAndJacobian(out);
    for (int i = 0; i < n_; ++i) d_->qvel[i] = dq[i];
    readRest(out);
}

void MujocoArm::computeAtCurrentState(OpSpaceSet& out) {
    mj_kinematics(m_, d_);
    mj_comPos(m_, d_);
    mj_crb(m_, d_);
    mj_factorM(m_, d_);
    readPoseAndJacobian(out);
    readRest(out);
}

}  // namespace osclab::peers
