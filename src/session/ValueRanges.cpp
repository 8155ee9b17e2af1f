#include "session/ValueRanges.h"

#include <cstdio>
#include <stdexcept>

namespace osclab {

bool ValueRange::contains(double v) const {
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
}

std::string ValueRange::text() const {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%g, %g%s %s", lo_open ? "(" : "[", lo, hi,
                  hi_open ? ")" : "]", unit);
    return buf;
}

const std::vector<ValueRange>& valueRanges() {
    static const std::vector<ValueRange> t = {
        {"kp", "VALUE", 0, 1e6, true, false, "1/s^2",
         "1e6 is a natural frequency of 1000 rad/s, past any servo's Nyquist rate"},
        {"kv", "VALUE", 0, 1e4, true, false, "1/s", "1e4 is ten times a 1 kHz servo's rate"},
        {"vmax", "M/S", 1e-4, 10, false, false, "m/s",
         "below 0.1 mm/s a motion takes hours; no arm's tip moves 10 m/s"},
        {"amax", "M/S^2", 1e-3, 100, false, false, "m/s^2", "10 g"},
        {"wmax", "DEG/S", 0.01, 3600, false, false, "deg/s", "ten turns a second"},
        {"dqmax", "DEG/S", 0.01, 3600, false, false, "deg/s", "ten turns a second"},
        {"ddqmax", "DEG/S^2", 0.01, 1e5, false, false, "deg/s^2", "about 1700 rad/s^2"},
        {"sbound", "VALUE", 0, 1, false, false, "",
         "the singularity measures are at most 1 (0 turns the fallback off)"},
        {"policy", "SIGMA0", 0, 1, true, false, "", "a singular value of J, at most 1 here"},
        {"policy", "EPS2MAX", 0, 1, true, false, "", "the largest damping, at most 1"},
        {"limitavoid", "MARGIN", 0.1, 90, false, false, "deg",
         "the band next to each limit where the push acts; past 90 deg it is most of the range"},
        {"payload", "MASS", 0, 100, false, false, "kg", "more than any arm here carries"},
        {"payload", "C", -2, 2, false, false, "m", "a load's centre within 2 m of the tool frame"},
        {"perturb", "FACTOR", 0.01, 100, false, false, "",
         "from a hundredth to a hundred times the model's value"},
        {"servo", "HZ", 1, 1e5, false, false, "Hz",
         "below 1 Hz nothing is controlled; 1e5 Hz is 100 times a real servo"},
        {"servo", "N", 0, 1000, false, false, "ticks",
         "the computation delay, up to a second at 1 kHz"},
        {"startgather", "RATE", 0.01, 1e5, false, false, "Hz", "one row per 100 s to 1e5 rows/s"},
        {"simspeed", "RATE", 1e-3, 1e3, false, false, "x real time",
         "from a thousandth of real time (a slow motion) to a thousand times it"},
        {"plotrate", "HZ", 0.1, 60, false, false, "Hz",
         "a redraw every 10 s to a screen's 60 frames a second"},
        {"wait", "T", 0, 1e6, false, false, "s",
         "11.6 days of simulated time; waits over a minute show progress"},
        {"settle", "TOL", 1e-9, 1, false, false, "m", "from a nanometre to a metre"},
        {"settle", "TIMEOUT", 0, 1e6, true, false, "s", "as wait"},
        {"fdes", "N", 0, 500, false, false, "N", "more than any arm here presses with"},
        {"fdes", "T", 0, 1e6, true, false, "s", "a ramp of 11.6 days of simulated time"},
        {"fgains", "KFP", 0, 10, false, false, "1/kg",
         "Khatib's, through Lambda: 10 m/s^2 per N, a hundred times the error on a 10 kg arm"},
        {"fgains", "KFI", 0, 100, false, false, "1/(kg s)",
         "the integral's rate through Lambda, past 1 kHz's on a 10 kg arm"},
        {"fgains", "KVF", 0, 1000, false, false, "1/s",
         "1000 1/s of damping through Lambda: 10 kN per m/s on a 10 kg arm"},
        {"fgains", "KFP (direct)", 0, 100, false, false, "", "a hundred times the force error"},
        {"fgains", "KFI (direct)", 0, 1000, false, false, "1/s",
         "the integral's rate, past 1 kHz's"},
        {"fgains", "KVF (direct)", 0, 1e4, false, false, "N s/m", "10 kN per m/s of damping"},
        {"fgains", "KMP (moment)", 0, 1000, false, false, "1/(kg m^2)",
         "Khatib's, through Lambda's moment block: 1000 rad/s^2 per N m"},
        {"fgains", "KMI (moment)", 0, 1e4, false, false, "1/(kg m^2 s)",
         "the moment integral's rate through Lambda"},
        {"fgains", "KMV (moment)", 0, 1000, false, false, "1/s",
         "1000 1/s of angular damping through Lambda"},
        {"faxes", "F", -500, 500, false, false, "N", "as fdes, either way along its axis"},
        {"fapproach", "SPEED", 1e-4, 1, false, false, "m/s",
         "0.1 mm/s to 1 m/s: an approach faster than that is an impact"},
        {"fapproach", "DETECT", 0.01, 500, false, false, "N",
         "from the noise of a good sensor to the largest force pressed"},
        {"flift", "H", 0, 1, false, false, "m", "at most a metre above the contact"},
        {"fmax", "N", 0, 1e4, true, false, "N", "10 kN"},
        {"fbound", "N", 0, 1e5, true, false, "N", "100 kN"},
        {"divergence", "SPEED", 0.1, 1e5, false, false, "rad/s",
         "a tenth of a radian a second to beyond any motor (limits: 10 x each velocity limit)"},
        {"impedance", "K", 0, 1e6, true, false, "N/m", "a millimetre per kN"},
        {"impedance", "D", 0, 1e5, false, false, "N s/m", "100 kN per m/s"},
        {"impedance", "M", 0.01, 1000, false, false, "kg", "10 g to a tonne of target inertia"},
        {"fsensor", "NOISE_F", 0, 100, false, false, "N", "the noise of the worst sensor"},
        {"fsensor", "NOISE_M", 0, 10, false, false, "N m", "as NOISE_F at 10 cm"},
        {"fsensor", "BIAS", -100, 100, false, false, "N", "as NOISE_F"},
        {"fsensor", "LOWPASS", 0, 1e5, true, false, "Hz", "up to 100 times a real servo"},
        {"integrator", "ACCURACY", 1e-16, 1, false, true, "",
         "below 1e-16 no double can deliver it; euler, semi-euler2, verlet and rk2 take at "
         "least 1e-10 (their steps would otherwise be nanoseconds)"},
    };
    return t;
}

const ValueRange& valueRange(const std::string& command, const std::string& value) {
    for (const ValueRange& r : valueRanges()) {
        if (command == r.command && value == r.value) return r;
    }
    throw std::logic_error("no value range for " + command + " " + value);
}

std::string outOfRange(const std::string& command, const std::string& value,
                       const std::string& shown) {
    // The value's name where the command takes several (settle: TOL, TIMEOUT).
    int ranges = 0;
    for (const ValueRange& x : valueRanges()) ranges += command == x.command;
    const std::string what = ranges > 1 ? value + " " : std::string();
    return command + ": " + what + shown + " is outside the allowed range " +
           valueRange(command, value).text();
}

}  // namespace osclab
