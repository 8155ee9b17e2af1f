// The Session's own command log (session/Session.h, setCallLog): each command method called
// from C++ (or Python) adds the shell line that does the same, so that a gather file's sidecar
// says what was run and `osclab rerun` runs it again, byte for byte. The numbers are written so
// that the shell reads back the very doubles the call was given: the shortest text that reads
// back as the value, and for angles (which the shell takes in degrees) the degrees whose text,
// times π/180, is the radian value given, or else the radians with the suffix rad.
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "session/Recorder.h"
#include "session/SessionImpl.h"
#include "trajectory/PoseInput.h"

namespace osclab {

std::string detail::exact(double v) {
    if (v == 0.0) return "0";
    char buf[32];
    const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string detail::degrees(double rad) {
    if (rad == 0.0) return "0";
    // The shortest of the texts of rad / kDeg and its neighbours a few ulps away that the shell
    // turns back into `rad`; else (a value that deg × π/180 gives for no double deg: about one in
    // eleven, tests/session) the radians themselves, with the shell's suffix rad.
    const double d = rad / kDeg;
    std::string best;
    double up = d, down = d;
    for (int step = 0; step <= 4; ++step) {
        for (const double c : {up, down}) {
            const std::string text = exact(c);
            if (std::strtod(text.c_str(), nullptr) * kDeg == rad &&
                (best.empty() || text.size() < best.size()))
                best = text;
        }
        up = std::nextafter(up, HUGE_VAL);
        down = std::nextafter(down, -HUGE_VAL);
    }
    if (!best.empty()) return best;
    return exact(rad) + "rad";
}

std::string detail::degreeList(const Eigen::VectorXd& q) {
    std::string s;
    for (Eigen::Index i = 0; i < q.size(); ++i) s += (i ? " " : "") + degrees(q[i]);
    return s;
}

// x y z and the orientation as the shell reads it under the session's representation: its
// values as given (angles in degrees). An orientation in another representation is written as
// its rotation in the session's, with a comment that says so (the shell's reading of a
// converted quaternion may differ from the call's in its last bit).
std::string Session::Impl::poseText(const Pose& pose) const {
    std::string s = detail::exact(pose.position.x()) + " " + detail::exact(pose.position.y()) +
                    " " + detail::exact(pose.position.z());
    if (!pose.orientation) return s;
    Orientation o = *pose.orientation;
    if (o.session_representation) o.representation = typed_rep;
    const int k = parameterCount(o.representation);
    if (o.representation == typed_rep && static_cast<int>(o.values.size()) == k) {
        for (int i = 0; i < k; ++i) {
            const bool angle = hasAngles(o.representation) &&
                               (o.representation != Representation::AxisAngle || i == 3);
            const double v = o.values[static_cast<std::size_t>(i)];
            s += " " +
                 (angle && o.unit == AngleUnit::Radian ? detail::degrees(v) : detail::exact(v));
        }
        return s;
    }
    std::vector<double> v(pose.position.data(), pose.position.data() + 3);
    v.insert(v.end(), o.values.begin(), o.values.end());
    const TypedPose p = parseTypedPose(o.representation, v, o.unit == AngleUnit::Degree);
    const OrientationParams th = toParameters(typed_rep, p.R);
    for (int i = 0; i < th.size(); ++i) {
        const bool angle =
            hasAngles(typed_rep) && (typed_rep != Representation::AxisAngle || i == 3);
        s += " " + (angle ? detail::degrees(th[i]) : detail::exact(th[i]));
    }
    return s + "  # converted from " + representationName(o.representation);
}

void Session::Impl::record(double t0, const Lines& lines, const std::string& error) {
    for (const std::string& line : lines)
        append({t0, sim->time(), line, error, isInterruption(error), plan});
}

void Session::Impl::append(LoggedCommand command) {
    log.push_back(std::move(command));
    for (const Recorder* r : recorders) r->writeSidecar();  // each file's sidecar up to date
}

void Session::setCallLog(bool on) {
    const CallGuard guard(*this, "setCallLog");
    m_->log_calls = on;
}
bool Session::callLog() const {
    const CallGuard guard(*this, "callLog");
    return m_->log_calls;
}

}  // namespace osclab
