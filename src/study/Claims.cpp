#include "study/Claims.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "study/Report.h"

namespace osclab::report {

std::string Claims::say(const std::string& id, double value, const char* format) {
    const std::string text = fmt(value, format);
    claims_.push_back({id, value, format, text});
    return text;
}

std::string Claims::percent(const std::string& id, double fraction) {
    const std::string text = pct(fraction);
    claims_.push_back({id, 100 * fraction, "%.1f%%", text});
    return text;
}

std::string Claims::count(const std::string& id, long n) {
    const std::string text = std::to_string(n);
    claims_.push_back({id, static_cast<double>(n), "%.0f", text});
    return text;
}

std::string Claims::json() const {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const Claim& c : claims_) {
        nlohmann::ordered_json x;
        x["id"] = c.id;
        if (std::isfinite(c.value)) {
            x["value"] = c.value;
        } else {
            x["value"] = nullptr;  // not reached
        }
        x["format"] = c.format;
        x["text"] = c.text;
        j.push_back(x);
    }
    return j.dump(1);
}

}  // namespace osclab::report
