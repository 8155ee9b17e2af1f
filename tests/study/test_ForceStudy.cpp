// The force study (study/ForceStudy.h), run reduced: every run completes, every claim of the
// report is recomputed from the gather files by this file's own code (the contact columns read
// with the tests' CSV reader, the slide's window from the sidecar's command times, the
// stability predictions by simulating the sampled loop tick by tick and by Routh–Hurwitz), and
// the figures are drawn.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "model/ModelFile.h"
#include "session/Session.h"
#include "study/ForceStudy.h"
#include "support/Browser.h"
#include "support/Claims.h"
#include "support/StudyChecks.h"

// A namespace of its own: the study tests are compiled as one unity batch.
namespace osclab::force_study_tests {
namespace {

namespace fs = std::filesystem;
using testing::Csv;

const ForceStudyResult& study() {
    static const ForceStudyResult r = [] {
        ForceStudyOptions o;
        o.out_dir =
            (fs::path(::testing::TempDir()) / ("force_" + std::to_string(getpid()))).string();
        o.quick = true;
        std::ostringstream progress;
        ForceStudyResult res = runForceStudy(o, progress);
        EXPECT_NE(progress.str().find("[63/63]"), std::string::npos) << progress.str();
        return res;
    }();
    return r;
}

fs::path outDir() { return fs::path(study().report_md).parent_path(); }

// The time of the first logged command `word` (or its non-dynamic n-form) in a gather file's
// sidecar.
double commandTime(const fs::path& csv, const std::string& word) {
    const nlohmann::json sidecar = testing::sidecarOf(csv);
    for (const auto& c : sidecar["commands"]) {
        const std::string line = c["line"];
        if (line.rfind(word, 0) == 0 || line.rfind("n" + word, 0) == 0) return c["t"];
    }
    ADD_FAILURE() << "no " << word << " in " << csv;
    return 0;
}

struct Normal {
    double x, y, z;
};
Normal normalOf(const std::string& arm) {
    if (arm == "fr3") return {0, std::sin(15 * M_PI / 180), std::cos(15 * M_PI / 180)};
    return {0, 0, 1};
}

// A metric of a press-slide-lift run, recomputed from its file. The slide's window runs from
// the track to the release command; its sliding rows are those whose slip exceeds 1 cm/s, its
// holding rows those after the last sliding row.
double runMetric(const std::string& arm, const std::string& law, const std::string& what) {
    const fs::path csv = outDir() / "runs" / (arm + "_" + law + ".csv");
    const Csv g(csv);
    const Normal n = normalOf(arm);
    const double t0 = commandTime(csv, "track"), t1 = commandTime(csv, "release");
    const auto& t = g["t"];
    const auto dot = [&](const char* a, const char* b, const char* c, std::size_t i) {
        return n.x * g[a][i] + n.y * g[b][i] + n.z * g[c][i];
    };
    if (what == "slide_cm") {  // the contact point's travel over the slide
        std::size_t a = 0, b = 0;
        for (std::size_t i = 0; i < g.rows(); ++i) {
            if (t[i] < t0) a = i + 1;
            if (t[i] <= t1) b = i;
        }
        const double dx = g["cx"][b] - g["cx"][a], dy = g["cy"][b] - g["cy"][a],
                     dz = g["cz"][b] - g["cz"][a];
        return 100 * std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    std::size_t first = 0;
    while (first < g.rows() && g["phase"][first] != 2) ++first;
    const double tc = t[first];
    const double period = (t[g.rows() - 1] - t[0]) / static_cast<double>(g.rows() - 1);
    std::size_t last_sliding = 0;
    for (std::size_t i = first; i < g.rows(); ++i)
        if (t[i] >= t0 && t[i] <= t1 && g["slip"][i] > 0.01) last_sliding = i;
    // the window asked for: "sliding_..." or "holding_..."
    const bool holding = what.rfind("holding_", 0) == 0, sliding = what.rfind("sliding_", 0) == 0;
    const std::string metric = holding ? what.substr(8) : sliding ? what.substr(8) : what;
    double impact = 0, peak = 0, sum = 0, path = 0, posture = 0, posture_peak = 0, settled = tc;
    double ratio = 0, energy = 0, count = 0, slid = 0;
    for (std::size_t i = 0; i < g.rows(); ++i) energy = std::max(energy, std::abs(g["ebal"][i]));
    for (std::size_t i = first; i < g.rows(); ++i) {
        const double f = dot("fsx", "fsy", "fsz", i), e = std::abs(f - 10.0);
        if (t[i] <= tc + 0.3) impact = std::max(impact, f);
        if (t[i] < t0 && e >= 0.5) settled = t[i];
        if (t[i] < t0 || t[i] > t1) continue;
        const bool moving = g["slip"][i] > 0.01;
        if (moving && t[i] > t0 + (t1 - t0) / 3 && t[i] < t0 + 2 * (t1 - t0) / 3) {
            const double fn = dot("ftx", "fty", "ftz", i);
            const double fx = g["ftx"][i] - fn * n.x, fy = g["fty"][i] - fn * n.y,
                         fz = g["ftz"][i] - fn * n.z;
            ratio += std::sqrt(fx * fx + fy * fy + fz * fz) / fn;
            ++slid;
        }
        if (sliding ? !moving : holding ? (moving || i < last_sliding) : true) continue;
        const double dx = g["x"][i] - g["xd"][i], dy = g["y"][i] - g["yd"][i],
                     dz = g["z"][i] - g["zd"][i];
        const double along = n.x * dx + n.y * dy + n.z * dz;
        path += dx * dx + dy * dy + dz * dz - along * along;
        peak = std::max(peak, e);
        sum += e * e;
        posture += g["posture_err"][i] * g["posture_err"][i];
        posture_peak = std::max(posture_peak, g["posture_err"][i]);
        ++count;
    }
    if (metric == "s") return count * period;
    if (metric == "force_peak") return peak;
    if (metric == "force_rms") return std::sqrt(sum / count);
    if (metric == "path_rms_mm") return 1e3 * std::sqrt(path / count);
    if (metric == "posture_peak") return posture_peak;
    if (metric == "posture_rms") return std::sqrt(posture / count);
    if (metric == "impact_peak") return impact;
    if (metric == "settle") return settled - tc;
    if (metric == "friction") return ratio / slid;
    if (metric == "energy") return energy;
    ADD_FAILURE() << "no metric " << what;
    return 0;
}

// A metric of the corner run (two force axes), recomputed from its file: the rows of the slide
// (track to release) whose slip exceeds 1 cm/s; the table's force f_s·z against F_d, the face's
// −f_s·x against the sidecar's faxes force, the path error along the edge (y).
double cornerMetric(const std::string& run, const std::string& what) {
    const fs::path csv = outDir() / "runs" / ("fr3_" + run + ".csv");
    const Csv g(csv);
    const nlohmann::json contact = testing::sidecarOf(csv)["contact"];
    const double F_d = contact["fdes_N"];
    const double F_face =
        contact.contains("faxes") ? contact["faxes"]["forces_N"][0].get<double>() : 0.0;
    if (what == "face_N") return F_face;
    if (what == "fdes_N") return F_d;
    const double t0 = commandTime(csv, "track"), t1 = commandTime(csv, "release");
    const auto& t = g["t"];
    double n = 0, table = 0, face = 0, path = 0, friction = 0;
    double table_peak = 0, face_peak = 0, path_peak = 0, table_min = 1e300, face_min = 1e300,
           face_max = -1e300;
    std::size_t a = 0, b = 0;
    for (std::size_t i = 0; i < g.rows(); ++i) {
        if (t[i] < t0) a = i + 1;
        if (t[i] <= t1) b = i;
        if (t[i] < t0 || t[i] > t1 || !(g["slip"][i] > 0.01)) continue;
        const double et = g["fsz"][i] - F_d, ef = -g["fsx"][i] - F_face,
                     ep = g["y"][i] - g["yd"][i];
        table += et * et;
        face += ef * ef;
        path += ep * ep;
        table_peak = std::max(table_peak, std::abs(et));
        face_peak = std::max(face_peak, std::abs(ef));
        path_peak = std::max(path_peak, std::abs(ep));
        table_min = std::min(table_min, g["fsz"][i]);
        face_min = std::min(face_min, -g["fsx"][i]);
        face_max = std::max(face_max, -g["fsx"][i]);
        friction += std::abs(g["fty"][i]) / (g["ftz"][i] - g["ftx"][i]);
        ++n;
    }
    const double period = (t[g.rows() - 1] - t[0]) / static_cast<double>(g.rows() - 1);
    if (what == "slide_cm") {
        const double dx = g["cx"][b] - g["cx"][a], dy = g["cy"][b] - g["cy"][a],
                     dz = g["cz"][b] - g["cz"][a];
        return 100 * std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    if (what == "sliding_s") return n * period;
    if (what == "table_rms") return std::sqrt(table / n);
    if (what == "table_peak") return table_peak;
    if (what == "face_rms") return std::sqrt(face / n);
    if (what == "face_peak") return face_peak;
    if (what == "table_min") return table_min;
    if (what == "face_min") return face_min;
    if (what == "face_max") return face_max;
    if (what == "path_rms_mm") return 1e3 * std::sqrt(path / n);
    if (what == "path_peak_mm") return 1e3 * path_peak;
    if (what == "friction") return friction / n;
    ADD_FAILURE() << "no corner metric " << what;
    return 0;
}

// A metric of a flat-tool run (orientation compliance), recomputed from its file: the tilt is
// the angle between the tool's z axis (the third column of the rotation of the gather's
// quaternion, written out here) and −n; the moment is the sensed moment's part across n.
double discMetric(const std::string& run, const std::string& what) {
    const fs::path csv = outDir() / "runs" / ("fr3_" + run + ".csv");
    const Csv g(csv);
    const Normal n = normalOf("fr3");
    const double F_d = testing::sidecarOf(csv)["contact"]["fdes_N"];
    const double t0 = commandTime(csv, "track"), t1 = commandTime(csv, "release");
    const auto tilt = [&](std::size_t i) {
        const double w = g["qw"][i], x = g["qx"][i], y = g["qy"][i], z = g["qz"][i];
        const double norm2 = w * w + x * x + y * y + z * z;
        const double ax = 2 * (x * z + w * y) / norm2, ay = 2 * (y * z - w * x) / norm2,
                     az = 1 - 2 * (x * x + y * y) / norm2;
        return std::acos(std::max(-1.0, std::min(1.0, -(n.x * ax + n.y * ay + n.z * az)))) * 180 /
               M_PI;
    };
    const auto& t = g["t"];
    if (what == "tilt_start") return tilt(0);
    if (what == "slide_cm") {  // the tip's travel, track to release
        std::size_t a = 0, b = 0;
        while (t[a] < t0) ++a;
        while (b + 1 < g.rows() && t[b + 1] <= t1) ++b;
        const double dx = g["x"][b] - g["x"][a], dy = g["y"][b] - g["y"][a],
                     dz = g["z"][b] - g["z"][a];
        return 100 * std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    if (what == "tilt_contact") {
        std::size_t i = 0;
        while (t[i] < t0) ++i;
        return tilt(i);
    }
    double count = 0, tilt2 = 0, tilt_peak = 0, m2 = 0, m_peak = 0, f2 = 0;
    for (std::size_t i = 0; i < g.rows(); ++i) {
        if (t[i] < t0 || t[i] > t1 || !(g["slip"][i] > 0.01)) continue;
        const double a = tilt(i);
        const double mx = g["msx"][i], my = g["msy"][i], mz = g["msz"][i];
        const double along = n.x * mx + n.y * my + n.z * mz;
        const double m = std::sqrt(mx * mx + my * my + mz * mz - along * along);
        const double f = n.x * g["fsx"][i] + n.y * g["fsy"][i] + n.z * g["fsz"][i] - F_d;
        tilt2 += a * a;
        tilt_peak = std::max(tilt_peak, a);
        m2 += m * m;
        m_peak = std::max(m_peak, m);
        f2 += f * f;
        ++count;
    }
    const double period = (t[g.rows() - 1] - t[0]) / static_cast<double>(g.rows() - 1);
    if (what == "sliding_s") return count * period;
    if (what == "tilt_peak") return tilt_peak;
    if (what == "tilt_rms") return std::sqrt(tilt2 / count);
    if (what == "moment_rms") return std::sqrt(m2 / count);
    if (what == "moment_peak") return m_peak;
    if (what == "force_rms") return std::sqrt(f2 / count);
    ADD_FAILURE() << "no disc metric " << what;
    return 0;
}

// The sampled loop (ForceStability.h's model) simulated tick by tick, the motion between ticks
// integrated with RK4 at 1 µs, each tick's command applied `delay` ticks later: whether a
// deviation dies out.
bool simulatedStable(double m, double k, double c, double kfp, double kfi, double kvf, int delay) {
    double x = 1e-6, v = 0, I = 0;
    const double T = 1e-3, h = 1e-6;
    std::vector<double> in_flight(static_cast<std::size_t>(delay), 0.0);
    for (int tick = 0; tick < 3000; ++tick) {
        const double f = k * x + c * v;
        I -= T * f;
        double u = -kfp * f + kfi * I - kvf * v;
        if (delay > 0) {
            in_flight.push_back(u);
            u = in_flight.front();
            in_flight.erase(in_flight.begin());
        }
        for (int s = 0; s < 1000; ++s) {
            const auto acc = [&](double xx, double vv) { return (u - k * xx - c * vv) / m; };
            const double k1x = v, k1v = acc(x, v);
            const double k2x = v + h / 2 * k1v, k2v = acc(x + h / 2 * k1x, v + h / 2 * k1v);
            const double k3x = v + h / 2 * k2v, k3v = acc(x + h / 2 * k2x, v + h / 2 * k2v);
            const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
            x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
            v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        }
        if (std::abs(x) > 1e-2) return false;
    }
    return std::abs(x) < 1e-6;
}

// Routh–Hurwitz for m s³ + a s² + b s + c.
bool routhStable(double m, double k, double c, double kfp, double kfi, double kvf) {
    const double a = kvf + c * (1 + kfp), b = k * (1 + kfp) + kfi * c, d = kfi * k;
    return a > 0 && b > 0 && d > 0 && a * b > m * d;
}

// One cell of the maps as this file sees it: measured from its gather file, predicted by the
// checks above, its criteria from the table's k_e, m and k_fp.
struct Cell {
    std::string group;  // "1khz", "continuous", "delay1", "reach"
    bool stable = false, predicted = false, sampled = true;
    int delay = 0;
    double m = 0, gain = 0, frequency = 0;
};

std::vector<Cell> mapCells() {
    std::vector<Cell> cells;
    for (const auto& row : testing::tableRows(outDir() / "table_map.csv")) {
        Cell x;
        x.sampled = row.at("servo") == "1 kHz";
        x.delay = std::stoi(row.at("delay (ticks)"));
        const std::string config = row.at("configuration");
        x.group = config == "reach" ? "reach"
                  : !x.sampled      ? "continuous"
                  : x.delay > 0     ? "delay" + std::to_string(x.delay)
                                    : "1khz";
        std::ostringstream name;
        name << (config == "press" ? "" : config + "_") << "k1e"
             << std::lround(std::log10(std::stod(row.at("surface k (Pa)")))) << "_kfp"
             << row.at("k_fp (1/kg)") << (x.sampled ? "_1khz" : "_continuous")
             << (x.delay ? "_delay" + std::to_string(x.delay) : "") << ".csv";
        const Csv g(outDir() / "runs" / "map" / name.str());
        double lowest = 0;
        const auto swing = [&](double from, double to) {
            double lo = 1e300, hi = -1e300;
            for (std::size_t i = 0; i < g.rows(); ++i) {
                if (g["t"][i] < from || g["t"][i] > to) continue;
                lo = std::min(lo, g["fsz"][i]);
                hi = std::max(hi, g["fsz"][i]);
            }
            lowest = lo;
            return hi - lo;
        };
        const double before = swing(0.5, 1.0), last = swing(1.0, 1.5);
        x.stable =
            row.at("status") == "ok" && (last < 1e-3 || (last <= 0.95 * before && lowest > 0));
        // The loop's parameters: the table's mass and contact stiffness, checked against
        // Hertz's closed form at the cell's force; the contact's damping 1.5 c F with c = 0.5
        // s/m.
        const double F = std::stod(row.at("F_d (N)"));
        const double E_pa = std::stod(row.at("surface k (Pa)"));
        const double k23 = std::pow(E_pa, 2.0 / 3), t23 = std::pow(2e11, 2.0 / 3);
        const double E = std::pow(k23 * t23 / (k23 + t23), 1.5);
        const double depth = std::pow(3 * F / (4 * E * std::sqrt(0.01)), 2.0 / 3);
        const double k = 1.5 * F / depth;
        EXPECT_NEAR(std::stod(row.at("contact stiffness k_e (N/m)")), k, 1e-3 * k);
        x.m = std::stod(row.at("mass along d (kg)"));
        const double kfp = std::stod(row.at("k_fp (1/kg)")), m = x.m;
        // Khatib's law along d: m ẍ = m F*_f + (F_d − f_s), force gains m·k (ForceTask's
        // defaults k_fi 1.4 1/(kg s), k_vf 85 1/s)
        x.predicted = x.sampled ? simulatedStable(m, k, 0.75 * F, m * kfp, m * 1.4, m * 85, x.delay)
                                : routhStable(m, k, 0.75 * F, m * kfp, m * 1.4, m * 85);
        x.gain = std::sqrt(k * kfp) * 1e-3;
        x.frequency = std::sqrt(k * (1 + m * kfp) / m) * 1e-3;
        cells.push_back(x);
    }
    return cells;
}

// The map's claims: "GROUP.cells|unstable|agree|mass", "criterion.gain|frequency.max_stable|
// min_unstable" (over the 1 kHz cells without delay).
double mapCount(const std::string& what) {
    static const std::vector<Cell> cells = mapCells();
    const auto dot = what.find('.');
    const std::string group = what.substr(0, dot), stat = what.substr(dot + 1);
    if (group == "criterion") {
        const bool gain = stat.rfind("gain.", 0) == 0;
        const bool max_stable = stat.find("max_stable") != std::string::npos;
        double v = max_stable ? 0 : 1e300;
        for (const Cell& x : cells) {
            if (!x.sampled || x.delay != 0 || x.stable != max_stable) continue;
            const double c = gain ? x.gain : x.frequency;
            v = max_stable ? std::max(v, c) : std::min(v, c);
        }
        return v;
    }
    double n = 0, mass = 0, in_group = 0;
    for (const Cell& x : cells) {
        if (x.group != group) continue;
        mass += x.m;  // the mean over the group's cells
        ++in_group;
        if (stat == "cells") ++n;
        if (stat == "unstable") n += !x.stable;
        if (stat == "agree") n += x.stable == x.predicted;
    }
    return stat == "mass" ? mass / in_group : n;
}

double integratorMetric(const std::string& decade, const std::string& name,
                        const std::string& what) {
    double best = 1e300;
    for (const auto& row : testing::tableRows(outDir() / "table_integrators.csv")) {
        if ("1e" + std::to_string(std::lround(std::log10(std::stod(row.at("surface k (Pa)"))))) !=
            decade)
            continue;
        if (row.at("status") != "ok") continue;
        std::ostringstream file;
        file << row.at("integrator") << "_" << std::stod(row.at("accuracy")) << "_k" << decade
             << ".csv";
        const Csv g(outDir() / "runs" / "integrators" / file.str());
        double energy = 0;
        for (double e : g["ebal"]) energy = std::max(energy, std::abs(e));
        if (name == "best") {
            best = std::min(best, energy);
            continue;
        }
        if (row.at("integrator") != name || std::stod(row.at("accuracy")) != 1e-6) continue;
        // The evaluations are the integrator's own count, recorded in the table only.
        return what == "energy" ? energy : std::stod(row.at("evaluations"));
    }
    return best;
}

TEST(ForceStudy, EveryRunCompletesAndPresses) {
    for (const ForceMetrics& m : study().runs) {
        EXPECT_TRUE(m.ok) << m.arm << " " << m.law << ": " << m.error;
        EXPECT_GT(m.slide_length, 0.19) << m.arm << " " << m.law;   // the 20 cm slide, in contact
        EXPECT_NEAR(m.lift, 0.05, 0.003) << m.arm << " " << m.law;  // lifted off by flift
    }
    for (const ForceIntegratorRun& x : study().integrators)
        EXPECT_TRUE(x.ok) << x.integrator << " " << x.accuracy << ": " << x.error;
}

// A parameter the report states, read from the runs' sidecars or the scene's file, or the
// analysis's constants as this file applies them.
double parameter(const std::string& what) {
    const nlohmann::json j = testing::sidecarOf(outDir() / "runs" / "puma_unified.csv");
    if (what == "fdes") return j["contact"]["fdes_N"];
    if (what == "approach_cm_s") return 100 * j["contact"]["fapproach"][0].get<double>();
    if (what == "op_kp" || what == "op_kv") return j[what];
    if (what == "impedance_D")
        return testing::sidecarOf(outDir() / "runs" /
                                  "puma_impedance.csv")["contact"]["impedance"][1];
    if (what == "matched_K" || what == "matched_D")
        return testing::sidecarOf(
            outDir() / "runs" /
            "puma_impedance-matched.csv")["contact"]["impedance"][what == "matched_K" ? 0 : 1];
    if (what == "mu_dynamic") {  // both surfaces' of the corner's scene
        const nlohmann::json c =
            testing::sidecarOf(outDir() / "runs" / "fr3_corner.csv")["contact"];
        const std::string text = testing::readText(c["scene"].get<std::string>());
        std::smatch m;
        std::string rest = text;
        std::vector<double> mu;
        while (std::regex_search(rest, m, std::regex("mu_dynamic: ([0-9.]+)"))) {
            mu.push_back(std::stod(m[1]));
            rest = m.suffix();
        }
        EXPECT_EQ(mu.size(), 2u);
        EXPECT_TRUE(!mu.empty() && mu.front() == mu.back());
        return mu.empty() ? 0 : mu.front();
    }
    if (what == "disc_ring_cm") {  // the flat tool's ring, read off its scene's text
        const nlohmann::json c =
            testing::sidecarOf(outDir() / "runs" / "fr3_disc_free.csv")["contact"];
        const std::string text = testing::readText(c["scene"].get<std::string>());
        std::smatch m;
        EXPECT_TRUE(std::regex_search(text, m, std::regex("ring: ([0-9.]+)")));
        return 100 * std::stod(m[1]);
    }
    if (what == "kmp" || what == "kmi" || what == "kmv") {  // the free disc run's moment gains
        const nlohmann::json c =
            testing::sidecarOf(outDir() / "runs" / "fr3_disc_free.csv")["contact"];
        return c["fgains_moment"][what == "kmp" ? 0 : what == "kmi" ? 1 : 2];
    }
    if (what == "sliding_cm_s") return 1.0;  // runMetric's threshold
    if (what == "settled_mN") return 1.0;    // mapCells' classifier
    if (what == "decay_pct") return 95.0;
    if (what == "map_s") {  // a map run's length
        const Csv g(outDir() / "runs" / "map" / "k1e6_kfp0.01_1khz.csv");
        return g["t"][g.rows() - 1];
    }
    // The table's stiffness, read off the scene's text.
    const std::string text = testing::readText(j["contact"]["scene"].get<std::string>());
    std::smatch m;
    EXPECT_TRUE(std::regex_search(text, m, std::regex("type: table[^}]*stiffness: ([0-9.e+]+)")));
    return std::stod(m[1]);
}

TEST(ForceStudy, EveryClaimOfTheReportIsRecomputedFromTheRuns) {
    using M = std::smatch;
    testing::checkClaims(
        outDir(),
        {{"param\\.(\\w+)", [](const M& m) { return parameter(m[1]); }},
         {"(puma|fr3)\\.([a-z-]+)\\.(\\w+)", [](const M& m) { return runMetric(m[1], m[2], m[3]); },
          1e-3},
         {"(disc_free|disc_held)\\.(\\w+)",
          [](const M& m) { return discMetric(std::string("disc_") + m[1].str().substr(5), m[2]); },
          1e-3},
         {"(corner|corner_fdir)\\.(\\w+)", [](const M& m) { return cornerMetric(m[1], m[2]); },
          1e-3},
         {"map\\.([\\w.]+)", [](const M& m) { return mapCount(m[1]); }, 1e-3},
         {"int\\.(1e\\d+)\\.([\\w-]+)\\.(\\w+)",
          [](const M& m) { return integratorMetric(m[1], m[2], m[3]); }, 1e-3}},
        {"PUMA 560", "1 cm", "1 kHz", "5 %", "15 deg", "1e7 Pa", "1e10 Pa", "1e-6", "E/(1 - nu^2)",
         "FR3", "20 %", "0.5 s", "1987", "1 kg", "20 N", "(1 + m k_fp)",
         "faxes surface 1 0 1 0 0 0 F 0 0", "faxes surface 0 0 1 1 1 0", "15 deg"});
}

TEST(ForceStudy, PlotsAreValidAndTheReportIsComplete) {
    testing::expectValidPlots(study().plots);
    EXPECT_GE(study().plots.size(), 14u);
    const std::string md = testing::readText(study().report_md);
    for (const char* section : {"Six laws", "unstable", "Integrators on stiff contact", "FR3",
                                "corner along two axes", "orientation compliance"})
        EXPECT_NE(md.find(section), std::string::npos) << section;
}

// The report's two views draw in a headless browser, each with its scene's surface and, in
// contact (the view pinned at t = 3 s, mid-slide), its runs' contact forces as arrows.
TEST(ForceStudy, ReportViewsDrawTheSurfaceAndTheForce) {
    testing::expectReportViewsDrawn(study().report_md, study().report_html,
                                    "in 3-D: three of the laws on the table", 2);
    if (!testing::browserUnavailable().empty()) GTEST_SKIP() << testing::browserUnavailable();
    const std::string dom = testing::loadPage(study().report_html, "#t=3", 20000);
    EXPECT_EQ(testing::attribute(dom, "id=\"view-force-puma\"", "data-surfaces"), "1");
    EXPECT_EQ(testing::attribute(dom, "id=\"view-force-puma\"", "data-arrows"), "3");
    EXPECT_EQ(testing::attribute(dom, "id=\"view-force-fr3\"", "data-arrows"), "1");
}

}  // namespace
}  // namespace osclab::force_study_tests

namespace osclab::force_study_tests {
namespace {

// CPODES prints its failures to stderr and goes on (issue 43: 54 raw "[CPODES ERROR] mxstep"
// lines on the stiffest table while the runs were tagged ok). The study reads them back from
// what it captured: a real run of cpodes-bdf pressing into a 1e10 Pa table, captured, gives its
// failures counted and named, nothing of them left to show, and stderr the process's again.
TEST(ForceStudy, CpodesFailuresAreReadFromWhatItPrintsAndNeverShownRaw) {
    const fs::path dir = fs::path(::testing::TempDir()) / ("cpodes_" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "table.yaml")
        << "name: table\ntool: {radius: 0.01, stiffness: 2e11}\nsurfaces:\n  - {name: table, "
           "type: table, height: 0.1, stiffness: 1e10, dissipation: 0.5, mu_static: 0.4, "
           "mu_dynamic: 0.3, mu_viscous: 0.0}\n";
    struct stat before {};
    ASSERT_EQ(fstat(2, &before), 0);
    std::string printed;
    {
        study::CapturedStderr capture(true);
        Session s(loadModelFile(dataDirectory() + "/models/puma560.yaml"));
        s.setTorqueLimits(false);
        s.setElbow(2);
        s.setX(Pose::with({0.6, 0.1, 0.112}, Orientation::quaternion(0, 1, 0, 0)));
        s.setScene((dir / "table.yaml").string());
        s.setIntegrator("cpodes-bdf", 1e-6);
        s.setForceControl(true);
        s.setForceBound(1e4);
        s.hold();
        s.run(0.4);
        std::fprintf(stderr, "a line of its own\n");
        printed = capture.text();
    }
    struct stat after {};
    ASSERT_EQ(fstat(2, &after), 0);
    EXPECT_EQ(before.st_ino, after.st_ino);  // stderr restored
    EXPECT_EQ(before.st_dev, after.st_dev);
    std::string rest;
    const CpodesFailures f = cpodesFailures(printed, rest);
    EXPECT_GE(f.count, 1) << printed;
    EXPECT_NE(f.first.find("mxstep"), std::string::npos) << f.first;
    EXPECT_EQ(rest.find("CPODES"), std::string::npos) << rest;
    EXPECT_NE(rest.find("a line of its own"), std::string::npos) << rest;
}

}  // namespace
}  // namespace osclab::force_study_tests

namespace osclab::force_study_tests {
namespace {

// The slide's windows on a run made up here (issue 43: "while sliding" was mostly holding
// still): the track at 1 s, the release at 2.5 s; the tool slides (slip 5 cm/s) from 1.1 to
// 1.8 s but sticks from 1.4 to 1.45 s, then stops and holds. Sliding is the rows above 1 cm/s
// (0.65 s, the force 0.2 N off, the tip 2 mm off its path), holding the rows after the last of
// them (0.7 s, one row 0.5 N off); the stick amid the slide is in neither.
TEST(ForceStudy, TheSlidingWindowIsTheRowsThatSlideAndTheHoldIsItsOwn) {
    const fs::path dir = fs::path(::testing::TempDir()) / ("windows_" + std::to_string(getpid()));
    fs::create_directories(dir);
    const std::string path = (dir / "made.csv").string();
    {
        GatherWriter w(path, 6, 1000, true, "{}", true);
        for (int i = 0; i <= 3000; ++i) {
            GatherRow r;
            r.t = i * 1e-3;
            r.q = r.dq = r.tau = Eigen::VectorXd::Zero(6);
            r.has_contact = true;
            r.phase = r.t >= 0.5 ? 2 : 1;
            const bool slides =
                r.t >= 1.1 - 1e-9 && r.t < 1.8 - 1e-9 && !(r.t >= 1.4 - 1e-9 && r.t < 1.45 - 1e-9);
            r.slip = slides ? 0.05 : 0.0;
            double f = r.phase == 2 ? 10.0 : 0.0;
            if (slides) f += 0.2;
            if (std::abs(r.t - 2.0) < 1e-9) f -= 0.5;
            r.wrench_sensed[2] = r.wrench_true[2] = f;
            r.p = Eigen::Vector3d(0.6, 0.1 - (slides ? 0.002 : 0.0), 0.11);
            r.p_d = Eigen::Vector3d(0.6, 0.1, 0.109);  // 1 mm along the normal: not path
            w.write(r);
        }
        w.close();
    }
    const ForceMetrics m =
        analyzeForceRun(GatherFile(path), 10.0, 1.0, 2.5, Eigen::Vector3d::UnitZ());
    EXPECT_NEAR(m.sliding.duration, 0.65, 1.5e-3);
    EXPECT_NEAR(m.sliding.force_rms, 0.2, 1e-9);
    EXPECT_NEAR(m.sliding.force_peak, 0.2, 1e-9);
    EXPECT_NEAR(m.sliding.path_rms, 0.002, 1e-9);
    EXPECT_NEAR(m.holding.duration, 0.70, 1.5e-3);  // 1.8 to 2.5 s: the stick not in it
    EXPECT_NEAR(m.holding.force_peak, 0.5, 1e-9);
    EXPECT_NEAR(m.holding.force_rms, 0.5 / std::sqrt(701.0), 1e-3 * 0.5 / std::sqrt(701.0));
    EXPECT_NEAR(m.holding.path_peak, 0.0, 1e-12);
    EXPECT_NEAR(m.t_contact, 0.5, 1e-9);
}

}  // namespace
}  // namespace osclab::force_study_tests
