// The shell's contact and force commands (docs/control.md): each parses its line and calls one
// Session method (session/Session.h).
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <ostream>
#include <sstream>

#include "io/Files.h"
#include "io/Text.h"
#include "session/ValueRanges.h"
#include "shell/CommandTable.h"

namespace osclab {

std::vector<Shell::Command> Shell::forceCommands() {
    return {
        {"scene", "scene FILE|none",
         "the surfaces the tool can touch (data/scenes/*.yaml), or none (free space)",
         &Shell::cmdScene},
        {"fcontrol", "fcontrol on|off",
         "the operational modes take the force task: force along fdir, motion in the other "
         "directions (off, default)",
         &Shell::cmdFcontrol},
        {"flaw", "flaw unified|direct|direct-projected|impedance|impedance-shaped",
         "the force task's law: Khatib's unified motion/force control, the force loop through "
         "Lambda (default); osclab's options: the force command added directly (direct), that "
         "with the motion part's d-component projected out (direct-projected), Hogan's "
         "impedance, natural or with the target inertia; live during a task",
         &Shell::cmdFlaw},
        {"fdir", "fdir X Y Z", "the direction the tool presses along, base frame (0 0 -1)",
         &Shell::cmdFdir},
        {"fdes", "fdes N | fdes ramp N T",
         "the desired force along fdir (10 N), or a ramp from its value now to N in T s; live "
         "during a task (from the next servo tick)",
         &Shell::cmdFdes},
        {"fprofile", "fprofile FILE | fprofile T1 F1 T2 F2 ...",
         "the desired force in time: (t, F) points, t in s from now (non-decreasing, from 0), F "
         "in N, linear between them, the last held; FILE: one 't F' pair a line, '#' comments",
         &Shell::cmdFprofile},
        {"fgains", "fgains KFP KFI KVF | fgains moment KMP KMI KMV",
         "the force loop's gains, of the flaw now: unified (Khatib's, through Lambda) 1/kg, "
         "1/(kg s), 1/s, 0.07 1.4 85; direct: -, 1/s, N s/m, 0.5 10 600; moment: faxes's moment "
         "axes, 1/(kg m^2), 1/(kg m^2 s), 1/s, 100 0 20; live during a task",
         &Shell::cmdFgains},
        {"faxes", "faxes base|tool|surface FX FY FZ MX MY MZ [F1 F2 F3] | faxes off",
         "several force (F*) and moment (M*) axes of a frame under Khatib's law, each 0 or 1 "
         "(zero moment: the tool free to turn); fdir must be one of the force axes; F1..F3 the "
         "force (N) on the other force axes, default 0; off: fdir alone (default)",
         &Shell::cmdFaxes},
        {"fapproach", "fapproach SPEED DETECT",
         "approach along fdir at SPEED (m/s) until the sensed force passes DETECT (N); 0.05 2",
         &Shell::cmdFapproach},
        {"flift", "flift H", "how far release lifts the tool off (m, 0.05)", &Shell::cmdFlift},
        {"fmax", "fmax N", "saturation of the force command (N, 60)", &Shell::cmdFmax},
        {"fbound", "fbound N", "safety bound: a sensed force above it stops the run (N, 200)",
         &Shell::cmdFbound},
        {"impedance", "impedance K D [M]",
         "the impedance law's stiffness (N/m), damping (N s/m) and target mass (kg); 2000 120 4",
         &Shell::cmdImpedance},
        {"fsensor",
         "fsensor ideal | [noise NOISE_F NOISE_M] [bias BIAS BIAS BIAS] [lowpass "
         "LOWPASS] [seed N]",
         "the wrist sensor: ideal (default) or noise (N, N m), a force bias (N, sensor frame), "
         "a low-pass (Hz), sampled and held at the servo rate",
         &Shell::cmdFsensor},
        {"release", "release", "the force task lifts the tool off by flift and holds there",
         &Shell::cmdRelease},
        {"fread", "fread",
         "the contact now: phase, sensed and true force, desired force, depth, point, slip",
         &Shell::cmdFread, true},
    };
}

void Shell::cmdScene(const Args& a) {
    const std::string file = fileArgument(a, "none");
    session_->setScene(file);
    recordFileLine(a, file);
}

void Shell::cmdFcontrol(const Args& a) { session_->setForceControl(onOff(a)); }

void Shell::cmdFlaw(const Args& a) {
    expectArgs(a, 1, 1);
    ForceLaw law;
    try {
        law = parseForceLaw(a[0]);
    } catch (const std::invalid_argument& e) {
        throw ShellError(e.what());
    }
    session_->setForceLaw(law);
}

void Shell::cmdFdir(const Args& a) {
    expectArgs(a, 3, 3);
    session_->setForceDirection({number(a, 0), number(a, 1), number(a, 2)});
}

void Shell::cmdFdes(const Args& a) {
    if (a.size() >= 1 && a[0] == "ramp") {
        expectArgs(a, 3, 3);
        return session_->setForceRamp(ranged(a, 1, "N"), ranged(a, 2, "T"));
    }
    session_->setDesiredForce(rangedValue(a, "N"));
}

void Shell::cmdFprofile(const Args& a) {
    if (a.size() == 0) throw ShellError("fprofile: expected FILE, or T1 F1 T2 F2 ...");
    std::vector<std::pair<double, double>> points;
    if (a.size() == 1) {  // a file of 't F' lines
        const std::string file = fileArgument(a, "");
        std::string text;
        try {
            text = io::readInput(file, "force profile");
        } catch (const std::exception& e) {
            throw ShellError(std::string("fprofile: ") + e.what());
        }
        std::istringstream lines(text);
        int n = 0;
        for (std::string line; std::getline(lines, line);) {
            ++n;
            std::istringstream words(line.substr(0, line.find('#')));
            std::vector<double> v;
            for (std::string w; words >> w;) {
                char* end = nullptr;
                const double x = std::strtod(w.c_str(), &end);
                if (end != w.c_str() + w.size() || !std::isfinite(x)) {
                    throw ShellError("fprofile: " + file + ":" + std::to_string(n) + ": '" +
                                     io::printable(w) + "' is not a finite number");
                }
                v.push_back(x);
            }
            if (v.empty()) continue;
            if (v.size() != 2) {
                throw ShellError("fprofile: " + file + ":" + std::to_string(n) +
                                 ": expected 't F' (two numbers), got " + std::to_string(v.size()));
            }
            points.emplace_back(v[0], v[1]);
        }
    } else {
        if (a.size() % 2 != 0)
            throw ShellError("fprofile: expected pairs T F, got " + std::to_string(a.size()) +
                             " numbers");
        for (std::size_t i = 0; i < a.size(); i += 2)
            points.emplace_back(number(a, i), number(a, i + 1));
    }
    session_->setForceProfile(points);
    if (a.size() == 1) {  // recorded as its points: a rerun reads no file of the run's
        const auto text = [](double v) {  // the shortest text that reads back as v
            char b[32];
            return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
        };
        record_line_ = "fprofile";
        for (const auto& [t, F] : points) record_line_ += " " + text(t) + " " + text(F);
    }
}

void Shell::cmdFaxes(const Args& a) {
    ForceAxes axes;
    if (a.size() == 1 && a[0] == "off") return session_->setForceAxes(axes);
    if (a.size() != 7 && a.size() != 10) throw ShellError(a.name() + ": usage: " + a.command.usage);
    if (a[0] == "base") {
        axes.frame = ForceFrame::Base;
    } else if (a[0] == "tool") {
        axes.frame = ForceFrame::Tool;
    } else if (a[0] == "surface") {
        axes.frame = ForceFrame::Surface;
    } else {
        throw ShellError("faxes: expected base, tool, surface or off, got '" + a[0] + "'");
    }
    for (std::size_t i = 1; i < 7; ++i) {
        if (a[i] != "0" && a[i] != "1")
            throw ShellError("faxes: each axis is 0 or 1, got '" + a[i] + "'");
        (i < 4 ? axes.force[i - 1] : axes.moment[i - 4]) = a[i] == "1";
    }
    if (a.size() == 10)
        axes.force_other = Eigen::Vector3d(number(a, 7), number(a, 8), number(a, 9));
    axes.on = true;
    session_->setForceAxes(axes);
}

void Shell::cmdFgains(const Args& a) {
    if (a.size() > 0 && a[0] == "moment") {
        expectArgs(a, 4, 4);
        return session_->setMomentGains(number(a, 1), number(a, 2), number(a, 3));
    }
    expectArgs(a, 3, 3);  // ranged by the session: the units are the law's
    session_->setForceGains(number(a, 0), number(a, 1), number(a, 2));
}

void Shell::cmdFapproach(const Args& a) {
    expectArgs(a, 2, 2);
    session_->setApproach(ranged(a, 0, "SPEED"), ranged(a, 1, "DETECT"));
}

void Shell::cmdFlift(const Args& a) { session_->setLift(rangedValue(a, "H")); }
void Shell::cmdFmax(const Args& a) { session_->setForceLimit(rangedValue(a, "N")); }
void Shell::cmdFbound(const Args& a) { session_->setForceBound(rangedValue(a, "N")); }

void Shell::cmdImpedance(const Args& a) {
    expectArgs(a, 2, 3);
    std::optional<double> mass;
    if (a.size() == 3) mass = ranged(a, 2, "M");
    session_->setImpedance(ranged(a, 0, "K"), ranged(a, 1, "D"), mass);
}

void Shell::cmdFsensor(const Args& a) {
    if (a.size() == 1 && a[0] == "ideal") return session_->setSensor(SensorModel{});
    SensorModel m;
    std::size_t i = 0;
    const auto need = [&](std::size_t k) {
        if (i + k >= a.size())
            throw ShellError("fsensor: " + a[i] + " expects " + std::to_string(k) + " values");
    };
    if (a.size() == 0) throw ShellError(std::string("fsensor: usage: ") + a.command.usage);
    while (i < a.size()) {
        const std::string& word = a[i];
        if (word == "noise") {
            need(2);
            m.noise_force = ranged(a, i + 1, "NOISE_F");
            m.noise_moment = ranged(a, i + 2, "NOISE_M");
            i += 3;
        } else if (word == "bias") {
            need(3);
            for (int k = 0; k < 3; ++k) m.bias[k] = ranged(a, i + 1 + k, "BIAS");
            i += 4;
        } else if (word == "lowpass") {
            need(1);
            m.cutoff = ranged(a, i + 1, "LOWPASS");
            i += 2;
        } else if (word == "seed") {
            need(1);
            const double s = number(a, i + 1);
            if (s < 0 || s > 4294967295.0 || s != std::floor(s))
                throw ShellError("fsensor: seed expects a whole number 0..4294967295, got " +
                                 a[i + 1]);
            m.seed = static_cast<unsigned>(s);
            i += 2;
        } else {
            throw ShellError("fsensor: expected ideal, noise, bias, lowpass or seed, got '" + word +
                             "'");
        }
    }
    session_->setSensor(m);
}

void Shell::cmdRelease(const Args& a) {
    expectArgs(a, 0, 0);
    session_->release();
}

void Shell::cmdFread(const Args& a) {
    expectArgs(a, 0, 0);
    const Eigen::Matrix<double, 6, 1> w = session_->sensedWrench();
    const Eigen::Vector3d fd = session_->desiredForce();
    out_ << "phase " << session_->contactPhase() << "\n"
         << "sensed  f " << w[0] << " " << w[1] << " " << w[2] << " N   m " << w[3] << " " << w[4]
         << " " << w[5] << " N m (at the tip, base frame)\n"
         << "desired f " << fd.x() << " " << fd.y() << " " << fd.z() << " N\n";
    if (session_->scene().empty()) {
        out_ << "no scene (free space)\n";
        return;
    }
    const ContactReading c = session_->contact();
    out_ << "true    f " << c.wrench_T[0] << " " << c.wrench_T[1] << " " << c.wrench_T[2]
         << " N   (" << c.contacts << " contacts)\n"
         << "depth " << c.depth << " m at " << c.point.x() << " " << c.point.y() << " "
         << c.point.z() << ", slip " << c.slip << " m/s, power " << c.power << " W\n";
}

}  // namespace osclab
