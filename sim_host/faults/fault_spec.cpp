#include "faults/fault_spec.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace fleet::sim {

namespace {

bool parse_number(const std::string& key, const std::string& value, double lo, double hi, double& out,
                  std::string& error) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end == nullptr || *end != '\0' || errno != 0 || !std::isfinite(v) || v < lo || v > hi) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "--faults: %s=%s is not a number in [%g, %g]", key.c_str(), value.c_str(), lo,
                      hi);
        error = buf;
        return false;
    }
    out = v;
    return true;
}

}  // namespace

bool parse_fault_spec(const std::string& text, hal::loopback::FaultRates& out, std::string& error) {
    hal::loopback::FaultRates r;
    double delay_max_ms = 0.0;
    std::size_t pos = 0;
    while (pos <= text.size() && !text.empty()) {
        const std::size_t comma = text.find(',', pos);
        const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
        pos = comma == std::string::npos ? text.size() + 1 : comma + 1;
        const std::size_t eq = item.find('=');
        if (eq == std::string::npos) {
            error = "--faults: '" + item + "' is not key=value";
            return false;
        }
        const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
        double v = 0.0;
        bool ok = true;
        if (key == "loss") ok = parse_number(key, value, 0.0, 1.0, r.loss, error);
        else if (key == "corrupt") ok = parse_number(key, value, 0.0, 1.0, r.corrupt, error);
        else if (key == "duplicate") ok = parse_number(key, value, 0.0, 1.0, r.duplicate, error);
        else if (key == "delay") ok = parse_number(key, value, 0.0, 1.0, r.delay, error);
        else if (key == "reorder") ok = parse_number(key, value, 0.0, 1.0, r.reorder, error);
        else if (key == "delay_max_ms") ok = parse_number(key, value, 0.0, 1000.0, delay_max_ms, error);
        else if (key == "seed") {
            ok = parse_number(key, value, 0.0, 4294967295.0, v, error) && v == std::floor(v);
            if (!ok && error.empty()) error = "--faults: seed=" + value + " is not a whole number";
            r.seed = static_cast<std::uint64_t>(v);
        } else {
            error = "--faults: unknown key '" + key + "' (loss, corrupt, duplicate, delay, delay_max_ms, reorder, seed)";
            return false;
        }
        if (!ok) return false;
    }
    r.delay_max_ns = static_cast<hal::TimeNs>(delay_max_ms * 1e6);
    if (r.delay > 0.0 && r.delay_max_ns == 0) {
        error = "--faults: delay needs delay_max_ms > 0";
        return false;
    }
    out = r;
    return true;
}

std::string format_fault_spec(const hal::loopback::FaultRates& r) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "loss=%g,corrupt=%g,duplicate=%g,delay=%g,delay_max_ms=%g,reorder=%g,seed=%llu",
                  r.loss, r.corrupt, r.duplicate, r.delay, static_cast<double>(r.delay_max_ns) / 1e6, r.reorder,
                  static_cast<unsigned long long>(r.seed));
    return buf;
}

std::uint64_t fault_seed_for(std::uint64_t mission_seed, const std::string& role, long index) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the role, then the index and seed
    for (const char c : role) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    h = (h ^ static_cast<std::uint64_t>(index + 1)) * 1099511628211ull;
    return h ^ (mission_seed * 0x9E3779B97F4A7C15ull);
}

}  // namespace fleet::sim
