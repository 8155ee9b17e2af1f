#include "study/Motion.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "session/Recorder.h"
#include "simulation/Stepper.h"

namespace osclab::study {

Eigen::VectorXd degrees(const std::string& text) {
    std::istringstream in(text);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x * kDeg);
    return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

std::string runMotion(Session& s, const Motion& m, const std::filesystem::path& gather) {
    s.setOrientation(Representation::Quaternion);
    s.setQ(m.start);
    const Law law = m.controller[0] == 'n' ? Law::NonDynamic : Law::Dynamic;
    const std::string name = law == Law::NonDynamic ? m.controller.substr(1) : m.controller;
    if (s.hasController(m.controller) && !s.replacesBuiltIn(m.controller)) {
        Session::ControllerCall call;  // a controller of one's own, taking the goal pose
        call.pose = m.goal;
        s.startController(m.controller, call);
    } else if (name == "goto") {
        s.gotoPose(m.goal, law);
    } else if (name == "track") {
        s.track(m.goal, law);
    } else {
        throw std::invalid_argument("runMotion: no controller '" + m.controller + "'");
    }
    Recorder file(s, gather.string(), m.rate, true);
    s.attach(file);
    try {
        s.run(m.duration);
    } catch (const SimulationError& e) {
        return std::string("wait: ") + e.what();  // the file ends, whole, with the recorder
    }
    s.detach(file);
    return "";
}

}  // namespace osclab::study
