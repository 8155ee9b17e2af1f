// The kit's controllers in a child process (lab4/RemoteKit.h): the wire, the parent's
// forwarding controllers and the child's server.
#include "lab4/RemoteKit.h"

#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "io/Text.h"
#include "model/ModelFile.h"
#include "session/Session.h"

namespace osclab::lab4 {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace wire {  // named (not anonymous): KitServer::Impl holds a Wire

// ---- the wire: little-endian doubles, 32-bit sizes, length-prefixed text ----

class Wire {
  public:
    Wire(int in, int out) : in_(in), out_(out) {}
    void put(const void* p, std::size_t n) { buffer_.append(static_cast<const char*>(p), n); }
    void u8(std::uint8_t v) { put(&v, 1); }
    void u32(std::uint32_t v) { put(&v, 4); }
    void f64(double v) { put(&v, 8); }
    void text(const std::string& s) {
        u32(static_cast<std::uint32_t>(s.size()));
        put(s.data(), s.size());
    }
    template <class M>
    void matrix(const M& m) {
        u32(static_cast<std::uint32_t>(m.rows()));
        u32(static_cast<std::uint32_t>(m.cols()));
        for (Eigen::Index j = 0; j < m.cols(); ++j)
            for (Eigen::Index i = 0; i < m.rows(); ++i) f64(m(i, j));
    }
    void flush() {
        std::size_t done = 0;
        while (done < buffer_.size()) {
            const ssize_t w = ::write(out_, buffer_.data() + done, buffer_.size() - done);
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) throw std::runtime_error("the other side has gone");
            done += static_cast<std::size_t>(w);
        }
        buffer_.clear();
    }
    void discard() { buffer_.clear(); }  // what was put since the last flush
    // Reads n bytes, through a buffer refilled with what the pipe holds (one read for a whole
    // message, not one per number).
    void get(void* p, std::size_t n) {
        char* c = static_cast<char*>(p);
        while (n > 0) {
            if (head_ == in_buffer_.size()) {
                // The reply comes within microseconds of the request: wait for it spinning for a
                // little (a blocked read's wake-up costs a VM's scheduler tens of microseconds,
                // twice a tick), then block.
                const auto until =
                    std::chrono::steady_clock::now() + std::chrono::microseconds(200);
                pollfd f{in_, POLLIN, 0};
                while (::poll(&f, 1, 0) == 0 && std::chrono::steady_clock::now() < until)
                    ::sched_yield();  // the other side, when it waits for this core, runs
                in_buffer_.resize(1 << 16);
                ssize_t got = 0;
                do {
                    got = ::read(in_, in_buffer_.data(), in_buffer_.size());
                } while (got < 0 && errno == EINTR);
                if (got <= 0) throw std::runtime_error("the other side has gone");
                in_buffer_.resize(static_cast<std::size_t>(got));
                head_ = 0;
            }
            const std::size_t take = std::min(n, in_buffer_.size() - head_);
            std::memcpy(c, in_buffer_.data() + head_, take);
            head_ += take;
            c += take;
            n -= take;
        }
    }
    std::uint8_t getU8() {
        std::uint8_t v;
        get(&v, 1);
        return v;
    }
    std::uint32_t getU32() {
        std::uint32_t v;
        get(&v, 4);
        return v;
    }
    double getF64() {
        double v;
        get(&v, 8);
        return v;
    }
    std::string getText() {
        const std::uint32_t n = getU32();
        if (n > (1u << 20)) throw std::runtime_error("a text of " + std::to_string(n) + " bytes");
        std::string s(n, '\0');
        get(s.data(), n);
        return s;
    }
    MatrixXd getMatrix() {
        const std::uint32_t r = getU32(), c = getU32();
        if (static_cast<std::uint64_t>(r) * c > (1u << 20)) throw std::runtime_error("too large");
        MatrixXd m(r, c);
        for (std::uint32_t j = 0; j < c; ++j)
            for (std::uint32_t i = 0; i < r; ++i) m(i, j) = getF64();
        return m;
    }

  private:
    int in_, out_;
    std::string buffer_;
    std::vector<char> in_buffer_;
    std::size_t head_ = 0;
};

}  // namespace wire

namespace {

using wire::Wire;

enum : std::uint8_t { kStart = 'S', kTick = 'T', kDesired = 'D', kList = 'L' };
enum : std::uint8_t { kOk = 0, kRaised = 1 };

// ---- the input, as the child has it ----

struct InputData {
    double t = 0;
    VectorXd q, dq, G, b;
    ControllerParameters parameters;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Vector6d twist = Vector6d::Zero(), jdot_qdot = Vector6d::Zero(), mu = Vector6d::Zero(),
             p = Vector6d::Zero(), wrench = Vector6d::Zero();
    Eigen::Matrix<double, 6, Eigen::Dynamic> J;
    MatrixXd M, Jbar;
    Matrix6d Lambda = Matrix6d::Zero();
    SingularityFlags flags;
};

void putParameters(Wire& w, const ControllerParameters& p) {
    for (double v : {p.operational.kp, p.operational.kv, p.joint.kp, p.joint.kv, p.limits.vmax,
                     p.limits.amax, p.limits.wmax, p.dqmax, p.ddqmax, p.sbound})
        w.f64(v);
    for (int v : {static_cast<int>(p.limits.rule), static_cast<int>(p.limits.tie),
                  static_cast<int>(p.limits.alias), static_cast<int>(p.representation)})
        w.u32(static_cast<std::uint32_t>(v));
}

ControllerParameters getParameters(Wire& w) {
    ControllerParameters p;
    double* fields[] = {&p.operational.kp, &p.operational.kv, &p.joint.kp,    &p.joint.kv,
                        &p.limits.vmax,    &p.limits.amax,    &p.limits.wmax, &p.dqmax,
                        &p.ddqmax,         &p.sbound};
    for (double* f : fields) *f = w.getF64();
    p.limits.rule = static_cast<DurationRule>(w.getU32());
    p.limits.tie = static_cast<TieRule>(w.getU32());
    p.limits.alias = static_cast<AliasRule>(w.getU32());
    const std::uint32_t rep = w.getU32();
    if (rep > static_cast<std::uint32_t>(Representation::AxisAngle))
        throw std::runtime_error("a representation out of range");
    p.representation = static_cast<Representation>(rep);
    return p;
}

void putInput(Wire& w, const ControllerInput& in) {
    w.f64(in.t());
    w.matrix(in.q());
    w.matrix(in.dq());
    putParameters(w, in.parameters());
    w.matrix(in.position());
    w.matrix(in.rotation());
    w.matrix(in.twist());
    w.matrix(in.J());
    w.matrix(in.JdotQdot());
    w.matrix(in.M());
    w.matrix(in.b());
    w.matrix(in.G());
    w.matrix(in.Lambda());
    w.matrix(in.mu());
    w.matrix(in.p());
    w.matrix(in.Jbar());
    const SingularityFlags& f = in.singular();
    for (bool b : {f.any, f.wrist, f.elbow, f.head, f.named}) w.u8(b ? 1 : 0);
    w.matrix(in.sensedWrench());
}

template <class V>
V sized(const MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const char* what) {
    if (m.rows() != rows || m.cols() != cols)
        throw std::runtime_error(std::string("the input's ") + what + " has the wrong size");
    return m;
}

InputData getInput(Wire& w) {
    InputData d;
    d.t = w.getF64();
    const MatrixXd q = w.getMatrix();
    const Eigen::Index n = q.rows();
    if (q.cols() != 1 || n < 1 || n > 64) throw std::runtime_error("the input's q is not n x 1");
    d.q = q;
    d.dq = sized<VectorXd>(w.getMatrix(), n, 1, "dq");
    d.parameters = getParameters(w);
    d.position = sized<Eigen::Vector3d>(w.getMatrix(), 3, 1, "position");
    d.rotation = sized<Eigen::Matrix3d>(w.getMatrix(), 3, 3, "rotation");
    d.twist = sized<Vector6d>(w.getMatrix(), 6, 1, "twist");
    d.J = sized<MatrixXd>(w.getMatrix(), 6, n, "J");
    d.jdot_qdot = sized<Vector6d>(w.getMatrix(), 6, 1, "JdotQdot");
    d.M = sized<MatrixXd>(w.getMatrix(), n, n, "M");
    d.b = sized<VectorXd>(w.getMatrix(), n, 1, "b");
    d.G = sized<VectorXd>(w.getMatrix(), n, 1, "G");
    d.Lambda = sized<Matrix6d>(w.getMatrix(), 6, 6, "Lambda");
    d.mu = sized<Vector6d>(w.getMatrix(), 6, 1, "mu");
    d.p = sized<Vector6d>(w.getMatrix(), 6, 1, "p");
    d.Jbar = sized<MatrixXd>(w.getMatrix(), n, 6, "Jbar");
    bool* flags[] = {&d.flags.any, &d.flags.wrist, &d.flags.elbow, &d.flags.head, &d.flags.named};
    for (bool* f : flags) *f = w.getU8() != 0;
    d.wrench = sized<Vector6d>(w.getMatrix(), 6, 1, "wrench");
    return d;
}

class WireInput : public ControllerInput {
  public:
    explicit WireInput(InputData d) : d_(std::move(d)) {}
    double t() const override { return d_.t; }
    int dof() const override { return static_cast<int>(d_.q.size()); }
    const VectorXd& q() const override { return d_.q; }
    const VectorXd& dq() const override { return d_.dq; }
    const ControllerParameters& parameters() const override { return d_.parameters; }
    const Eigen::Vector3d& position() const override { return d_.position; }
    const Eigen::Matrix3d& rotation() const override { return d_.rotation; }
    OperationalVector pose(const OrientationParams* reference) const override {
        const OrientationParams theta =
            toParameters(d_.parameters.representation, d_.rotation, reference);
        OperationalVector x(3 + theta.size());
        x.head<3>() = d_.position;
        x.tail(theta.size()) = theta;
        return x;
    }
    const Vector6d& twist() const override { return d_.twist; }
    const Eigen::Matrix<double, 6, Eigen::Dynamic>& J() const override { return d_.J; }
    const Vector6d& JdotQdot() const override { return d_.jdot_qdot; }
    const MatrixXd& M() const override { return d_.M; }
    const VectorXd& b() const override { return d_.b; }
    const VectorXd& G() const override { return d_.G; }
    const Matrix6d& Lambda() const override { return d_.Lambda; }
    const Vector6d& mu() const override { return d_.mu; }
    const Vector6d& p() const override { return d_.p; }
    const MatrixXd& Jbar() const override { return d_.Jbar; }
    const MatrixXd& N() const override {
        if (N_.size() == 0) N_ = MatrixXd::Identity(dof(), dof()) - d_.Jbar * d_.J;
        return N_;
    }
    double sigmaMin() const override {
        return Eigen::JacobiSVD<MatrixXd>(d_.J).singularValues().minCoeff();
    }
    const SingularityFlags& singular() const override { return d_.flags; }
    bool opDynamics(const Vector6d& F, VectorXd& tau) const override {  // the lab's policy
        if (d_.flags.any) {
            tau = d_.J.transpose() * F + d_.G;
            return true;
        }
        tau = d_.J.transpose() * (d_.Lambda * F + d_.mu + d_.p);
        return false;
    }
    const Vector6d& sensedWrench() const override { return d_.wrench; }
    const ControllerMemory& memory() const override { return memory_; }

  private:
    InputData d_;
    mutable MatrixXd N_;
    ControllerMemory memory_;
};

std::string signalOf(int status) {
    if (WIFSIGNALED(status)) {
        SandboxResult r;
        r.signal = WTERMSIG(status);
        return r.ending();
    }
    SandboxResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r.ending();
}

// The kit's declarations on the wire (or why it did not load).
void listKit(Wire& w, const Session& session, const std::string& load_error) {
    if (!load_error.empty()) {
        w.u8(kRaised);
        w.text(load_error);
        w.flush();
        return;
    }
    w.u8(kOk);
    const std::vector<std::string> names = session.controllerNames();
    w.u32(static_cast<std::uint32_t>(names.size()));
    for (const std::string& name : names) {
        const ControllerDeclaration& d = session.controllerDeclaration(name);
        w.text(d.name);
        w.text(d.help);
        w.u32(static_cast<std::uint32_t>(d.arguments));
        w.u32(static_cast<std::uint32_t>(d.numbers.size()));
        for (const NumberArgument& a : d.numbers) {
            w.text(a.name);
            w.text(a.unit);
            w.f64(a.low);
            w.f64(a.high);
            w.f64(a.to_si);
        }
    }
    w.flush();
}

}  // namespace

// ---- the parent ----

struct KitServer::Impl {
    pid_t pid = -1;
    int to = -1, from = -1;
    std::unique_ptr<wire::Wire> wire;
    std::string log;
    std::string ended;  // how the child ended, once it has
    std::uint32_t next_id = 1;

    // The child has gone: one line saying how, with its last words.
    [[noreturn]] void gone() {
        if (ended.empty()) {
            int status = 0;
            for (int k = 0; k < 200 && ::waitpid(pid, &status, WNOHANG) == 0; ++k) ::usleep(10000);
            if (::waitpid(pid, &status, WNOHANG) == 0) {
                ::kill(-pid, SIGKILL);
                ::waitpid(pid, &status, 0);
            }
            ended = "the student's code " + signalOf(status);
        }
        throw std::runtime_error(ended);
    }
    // A reply: its status, then the caller reads the rest; a raised error is thrown.
    void reply() {
        try {
            const std::uint8_t s = wire->getU8();
            if (s == kRaised) throw std::invalid_argument(io::printable(wire->getText()));
        } catch (const std::invalid_argument& e) {
            throw std::runtime_error(e.what());
        } catch (const std::runtime_error&) {
            gone();
        }
    }
    void send() {
        try {
            wire->flush();
        } catch (const std::runtime_error&) {
            gone();
        }
    }
    template <class F>
    auto read(F f) -> decltype(f()) {
        try {
            return f();
        } catch (const std::runtime_error&) {
            gone();
        }
    }
};

namespace {

// A desired motion off the wire (after its "has" byte).
bool readDesired(Wire& w, DesiredMotion& d) {
    if (w.getU8() == 0) return false;
    d.operational = w.getU8() != 0;
    const MatrixXd x = w.getMatrix(), twist = w.getMatrix();
    if (x.cols() != 1 || x.rows() < 3 || x.rows() > 12 || twist.size() != 6)
        throw std::runtime_error("a desired motion of the wrong size");
    d.x = x;
    d.twist = twist;
    d.end_time = w.getF64();
    return true;
}

// The controller's desired motion at t on the wire: "has", then the motion.
void putDesired(Wire& w, const UserController* c, double t) {
    DesiredMotion d;
    const bool has =
        c != nullptr && c->desired(t, d) && d.operational && d.x.size() >= 3 && d.x.size() <= 12;
    w.u8(has ? 1 : 0);
    if (!has) return;
    w.u8(1);
    w.matrix(VectorXd(d.x));
    w.matrix(d.twist);
    w.f64(d.end_time);
}

class RemoteController : public UserController {
  public:
    RemoteController(std::shared_ptr<KitServer::Impl> server, std::uint32_t id, int n)
        : s_(std::move(server)), id_(id), n_(n) {}
    // One round trip a tick: the torques, and the desired motion at the tick's time with them
    // (what the recording asks for next).
    void torques(const ControllerInput& in, ControllerOutput& out) const override {
        s_->wire->u8(kTick);
        s_->wire->u32(id_);
        putInput(*s_->wire, in);
        s_->send();
        s_->reply();
        const VectorXd tau = s_->read([&] { return VectorXd(s_->wire->getMatrix()); });
        out.fallback = s_->read([&] { return s_->wire->getU8() != 0; });
        cache_t_ = in.t();
        cache_has_ = s_->read([&] { return readDesired(*s_->wire, cache_); });
        out.tau = tau;
    }
    bool desired(double t, DesiredMotion& d) const override {
        if (t == cache_t_) {
            if (cache_has_) d = cache_;
            return cache_has_;
        }
        s_->wire->u8(kDesired);
        s_->wire->u32(id_);
        s_->wire->f64(t);
        s_->send();
        s_->reply();
        return s_->read([&] { return readDesired(*s_->wire, d); });
    }

  private:
    std::shared_ptr<KitServer::Impl> s_;
    std::uint32_t id_;
    int n_;
    mutable double cache_t_ = NAN;
    mutable bool cache_has_ = false;
    mutable DesiredMotion cache_;
};

}  // namespace

KitServer::KitServer(const std::vector<std::string>& program, const std::string& kit,
                     const std::string& dir, const std::vector<std::string>& readable,
                     const SandboxLimits& limits)
    : m_(std::make_shared<Impl>()) {
    std::vector<std::string> argv = program;
    argv.insert(argv.end(), {"check", "lab4", "--serve", "--controllers", kit});
    m_->log = dir + "/kit.log";
    const Connected c = spawnConnected(argv, dir, readable, m_->log, limits);
    m_->pid = c.pid;
    m_->to = c.to_child;
    m_->from = c.from_child;
    m_->wire = std::make_unique<wire::Wire>(m_->from, m_->to);
}

KitServer::~KitServer() {
    ::close(m_->to);
    ::close(m_->from);
    int status = 0;
    for (int k = 0; k < 100 && ::waitpid(m_->pid, &status, WNOHANG) == 0; ++k) ::usleep(10000);
    if (::waitpid(m_->pid, &status, WNOHANG) == 0) {
        ::kill(-m_->pid, SIGKILL);
        ::waitpid(m_->pid, &status, 0);
    }
}

std::vector<ControllerDeclaration> KitServer::declarations() {
    m_->wire->u8(kList);
    m_->send();
    m_->reply();
    std::vector<ControllerDeclaration> out;
    const std::uint32_t count = m_->read([&] { return m_->wire->getU32(); });
    for (std::uint32_t k = 0; k < count && k < 64; ++k) {
        ControllerDeclaration d;
        m_->read([&] {
            d.name = m_->wire->getText();
            d.help = m_->wire->getText();
            const std::uint32_t a = m_->wire->getU32();
            if (a > static_cast<std::uint32_t>(ControllerArguments::Numbers))
                throw std::runtime_error("an argument kind out of range");
            d.arguments = static_cast<ControllerArguments>(a);
            const std::uint32_t numbers = m_->wire->getU32();
            for (std::uint32_t i = 0; i < numbers && i < 64; ++i) {
                NumberArgument na;
                na.name = m_->wire->getText();
                na.unit = m_->wire->getText();
                na.low = m_->wire->getF64();
                na.high = m_->wire->getF64();
                na.to_si = m_->wire->getF64();
                d.numbers.push_back(na);
            }
            return 0;
        });
        d.origin = "the student's kit, in a child process";
        const std::shared_ptr<Impl> s = m_;
        const std::string name = d.name;
        d.make = [s, name](const ControllerStart& start) -> std::unique_ptr<UserController> {
            const std::uint32_t id = s->next_id++;
            s->wire->u8(kStart);
            s->wire->u32(id);
            s->wire->text(name);
            s->wire->matrix(VectorXd(start.goal));
            s->wire->matrix(start.q_goal.size() ? start.q_goal : VectorXd());
            s->wire->matrix(Eigen::Map<const VectorXd>(
                start.numbers.data(), static_cast<Eigen::Index>(start.numbers.size())));
            s->wire->matrix(VectorXd(start.x_start));
            putParameters(*s->wire, start.parameters);
            putInput(*s->wire, start.now);
            s->send();
            try {
                s->reply();
            } catch (const std::runtime_error& e) {  // a start refused: the command's one line
                throw std::invalid_argument(e.what());
            }
            return std::make_unique<RemoteController>(s, id, start.now.dof());
        };
        out.push_back(std::move(d));
    }
    return out;
}

// ---- the child ----

int serveKit(const std::string& kit) {
    Wire w(3, 4);
    Session session(loadModelFile(defaultModelPath()));
    std::string load_error;
    try {
        session.loadControllers(kit, true);
    } catch (const std::exception& e) {
        load_error = io::printable(e.what());
    }
    std::map<std::uint32_t, std::unique_ptr<UserController>> controllers;
    const auto raised = [&](const std::string& what) {
        w.u8(kRaised);
        w.text(what);
        w.flush();
    };
    try {
        while (true) {
            std::uint8_t kind = 0;
            try {
                kind = w.getU8();
            } catch (const std::runtime_error&) {
                return 0;  // the parent is done
            }
            if (kind == kList) {
                listKit(w, session, load_error);
            } else if (kind == kStart) {
                const std::uint32_t id = w.getU32();
                const std::string name = w.getText();
                const VectorXd goal = w.getMatrix(), q_goal = w.getMatrix();
                const VectorXd numbers = w.getMatrix(), x_start = w.getMatrix();
                const ControllerParameters parameters = getParameters(w);
                const WireInput now(getInput(w));
                try {
                    const ControllerStart start{
                        now,
                        parameters,
                        OperationalVector(goal),
                        q_goal,
                        std::vector<double>(numbers.data(), numbers.data() + numbers.size()),
                        OperationalVector(x_start)};
                    controllers[id] = session.controllerDeclaration(name).make(start);
                    controllers.erase(controllers.begin(), controllers.lower_bound(id));
                    w.u8(kOk);
                    w.flush();
                } catch (const std::exception& e) {
                    raised(io::printable(e.what()));
                }
            } else if (kind == kTick || kind == kDesired) {
                const std::uint32_t id = w.getU32();
                const auto it = controllers.find(id);
                if (kind == kTick) {
                    const WireInput in(getInput(w));
                    if (it == controllers.end()) {
                        raised("no controller " + std::to_string(id) + " started");
                        continue;
                    }
                    try {
                        ControllerOutput out;
                        out.tau = VectorXd::Zero(in.dof());
                        it->second->torques(in, out);
                        w.u8(kOk);
                        w.matrix(out.tau);
                        w.u8(out.fallback ? 1 : 0);
                        putDesired(w, it->second.get(), in.t());
                        w.flush();
                    } catch (const std::exception& e) {
                        w.discard();
                        raised(io::printable(e.what()));
                    }
                } else {
                    const double t = w.getF64();
                    try {
                        w.u8(kOk);
                        putDesired(w, it == controllers.end() ? nullptr : it->second.get(), t);
                        w.flush();
                    } catch (const std::exception& e) {
                        w.discard();
                        raised(io::printable(e.what()));
                    }
                }
            } else {
                raised("an unknown request");
                return 2;
            }
        }
    } catch (const std::exception&) {  // the parent has gone mid-message
        return 0;
    }
}

}  // namespace osclab::lab4
