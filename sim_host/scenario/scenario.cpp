#include "scenario/scenario.hpp"

#include "io/read_file.hpp"
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>
#include <vector>

namespace fleet::sim {

namespace {

using nlohmann::json;

/// Reads optional fields with type and range checks; the first error wins.
class Reader {
public:
    Reader(const std::string& source, std::string& error) : source_(source), error_(error) {}

    bool ok() const { return error_.empty(); }

    void fail(const std::string& path, const std::string& what) {
        if (error_.empty()) error_ = source_ + ": " + path + ": " + what;
    }

    template <class T>
    void number(const json& obj, const std::string& parent, const char* key, T& out, double lo, double hi,
                bool required = false) {
        const std::string path = parent.empty() ? key : parent + "." + key;
        if (!obj.contains(key)) {
            if (required) fail(path, "missing");
            return;
        }
        const json& v = obj.at(key);
        if (!v.is_number()) {
            fail(path, "must be a number");
            return;
        }
        const double d = v.get<double>();
        if (std::is_integral<T>::value && d != std::floor(d)) {
            std::ostringstream s;
            s << "must be an integer (got " << d << ")";
            fail(path, s.str());
            return;
        }
        if (!std::isfinite(d) || d < lo || d > hi) {
            std::ostringstream s;
            s << "must be in [" << lo << ", " << hi << "] (got " << d << ")";
            fail(path, s.str());
            return;
        }
        out = static_cast<T>(d);
    }

    /// Like number() for a range open at 0: (0, hi].
    void positive(const json& obj, const std::string& parent, const char* key, double& out, double hi) {
        const std::string path = parent.empty() ? key : parent + "." + key;
        double d = out;
        number(obj, parent, key, d, 0, hi);
        if (!ok()) return;
        if (!(d > 0)) {
            std::ostringstream s;
            s << "must be in (0, " << hi << "] (got " << d << ")";
            fail(path, s.str());
            return;
        }
        out = d;
    }

    void boolean(const json& obj, const std::string& parent, const char* key, bool& out) {
        if (!obj.contains(key)) return;
        if (!obj.at(key).is_boolean()) {
            fail(parent + "." + key, "must be true or false");
            return;
        }
        out = obj.at(key).get<bool>();
    }

    void string(const json& obj, const std::string& parent, const char* key, std::string& out, bool required = false) {
        const std::string path = parent.empty() ? key : parent + "." + key;
        if (!obj.contains(key)) {
            if (required) fail(path, "missing");
            return;
        }
        if (!obj.at(key).is_string()) {
            fail(path, "must be a string");
            return;
        }
        out = obj.at(key).get<std::string>();
    }

    /// Rejects keys the format does not know (typos must not pass silently).
    void only(const json& obj, const std::string& path, std::initializer_list<const char*> keys) {
        if (!obj.is_object()) {
            fail(path, "must be an object");
            return;
        }
        for (auto it = obj.begin(); it != obj.end(); ++it) {
            bool known = false;
            for (const char* k : keys) known = known || it.key() == k;
            if (!known) fail(path.empty() ? it.key() : path + "." + it.key(), "unknown key");
        }
    }

private:
    std::string source_;
    std::string& error_;
};

void read_start(Reader& r, const json& obj, const char* key, StartSpec& out) {
    if (!obj.contains(key)) return;
    const json& s = obj.at(key);
    if (!s.is_object()) return r.fail(key, "must be an object");
    r.only(s, key, {"kind", "spacing_m"});
    std::string kind = "uniform";
    r.string(s, key, "kind", kind);
    if (kind == "uniform") out.kind = StartKind::Uniform;
    else if (kind == "base") out.kind = StartKind::Base;
    else if (kind == "formation") out.kind = StartKind::Formation;
    else r.fail(std::string(key) + ".kind", "must be uniform, base or formation (got " + kind + ")");
    r.number(s, key, "spacing_m", out.spacing_m, 0.1, 50.0);
}

/// SAX pass that only tracks the JSON path, to say where the parser stopped.
class PathLocator {
public:
    bool null() { return value(); }
    bool boolean(bool) { return value(); }
    bool number_integer(json::number_integer_t) { return value(); }
    bool number_unsigned(json::number_unsigned_t) { return value(); }
    bool number_float(json::number_float_t, const std::string&) { return value(); }
    bool string(std::string&) { return value(); }
    bool binary(json::binary_t&) { return value(); }
    bool start_object(std::size_t) { return open(false); }
    bool key(std::string& k) {
        stack_.back().label = k;
        return true;
    }
    bool end_object() { return close(); }
    bool start_array(std::size_t) { return open(true); }
    bool end_array() { return close(); }
    bool parse_error(std::size_t, const std::string& token, const json::exception& e) {
        // The offending token has not started a value yet: name the array slot it was to fill.
        path_ = path(!stack_.empty() && stack_.back().array);
        token_ = token;
        id_ = e.id;
        return false;
    }

    const std::string& where() const { return path_; }
    const std::string& token() const { return token_; }
    int id() const { return id_; }

private:
    struct Frame {
        bool array = false;
        std::size_t count = 0;
        std::string label;  ///< key in an object, "[i]" in an array
    };

    bool value() {
        if (!stack_.empty() && stack_.back().array) stack_.back().label = "[" + std::to_string(stack_.back().count++) + "]";
        return true;
    }
    bool open(bool array) {
        value();
        stack_.push_back(Frame{array, 0, ""});
        return true;
    }
    bool close() {
        stack_.pop_back();
        return true;
    }
    std::string path(bool next_slot) const {
        std::string p;
        for (std::size_t i = 0; i < stack_.size(); ++i) {
            const Frame& f = stack_[i];
            const bool last = i + 1 == stack_.size();
            const std::string label = last && next_slot ? "[" + std::to_string(f.count) + "]" : f.label;
            if (label.empty()) continue;
            if (!f.array && !p.empty()) p += '.';
            p += label;
        }
        return p.empty() ? "(root)" : p;
    }

    std::vector<Frame> stack_;
    std::string path_, token_;
    int id_ = 0;
};

/// The message for text that nlohmann refused: syntax errors keep its wording, a number
/// beyond a double's range (id 406) names its path.
std::string parse_failure(const std::string& text, const std::string& source, const json::exception& e) {
    PathLocator loc;
    json::sax_parse(text, &loc);
    if (loc.id() == 406) return source + ": " + loc.where() + ": number does not fit a double (" + loc.token() + ")";
    return source + ": " + e.what() + " (near " + loc.where() + ")";
}

/// monitor.advice; its warning_level_m is monitor.warning_level_m under a second name, so
/// both given must agree.
void read_advice(Reader& r, const json& c, bool level_given, Scenario& s) {
    const char* p = "monitor.advice";
    r.only(c, p, {"formula", "warning_level_m", "horizon_s", "clear_level_m", "trend_ticks", "margin_max_m",
                  "margin_rate_mps", "barrier_floor_m", "gamma_scale"});
    AdviceSpec& a = s.advice;
    r.string(c, p, "formula", a.formula);
    if (r.ok() && a.formula.empty()) r.fail("monitor.advice.formula", "must name a formula of the spec");
    r.number(c, p, "warning_level_m", a.warning_level_m, 0, 100);
    if (r.ok() && level_given && c.contains("warning_level_m") && a.warning_level_m != s.warning_level_m) {
        std::ostringstream m;
        m << "differs from monitor.warning_level_m (" << a.warning_level_m << " vs " << s.warning_level_m << ")";
        r.fail("monitor.advice.warning_level_m", m.str());
    }
    s.warning_level_m = a.warning_level_m;
    r.number(c, p, "horizon_s", a.horizon_s, 0, 100);
    r.number(c, p, "clear_level_m", a.clear_level_m, 0, 100);
    r.number(c, p, "trend_ticks", a.trend_ticks, 2, 16);
    r.number(c, p, "margin_max_m", a.margin_max_m, 0, 2.5);
    r.positive(c, p, "margin_rate_mps", a.margin_rate_mps, 10);
    r.number(c, p, "barrier_floor_m", a.barrier_floor_m, 0, 1);
    r.positive(c, p, "gamma_scale", a.gamma_scale, 1);
}

}  // namespace

bool parse_scenario(const std::string& text, const std::string& source, Scenario& out, std::string& error) {
    error.clear();
    json root;
    try {  // host-only code: nlohmann reports syntax errors and number overflow by exception
        root = json::parse(text);
    } catch (const json::exception& e) {
        error = parse_failure(text, source, e);
        return false;
    }
    Reader r(source, error);
    if (!root.is_object()) {
        r.fail("(root)", "must be a JSON object");
        return false;
    }
    Scenario s;
    // "$schema": an editor's pointer to scenario.schema.json, nothing the mission reads.
    r.only(root, "", {"$schema", "name", "description", "seed", "uavs", "ugvs", "tick_period_ms", "t_c_s", "t_f_s", "epsilon_m",
                      "base", "uav_start", "ugv_start", "signals", "obstacles", "coverage", "planner", "monitor",
                      "noise", "node_timeout_ms"});
    r.string(root, "", "name", s.name, true);
    r.string(root, "", "description", s.description);
    r.number(root, "", "seed", s.seed, 0, 4294967295.0);
    r.number(root, "", "uavs", s.uavs, 1, 20);
    r.number(root, "", "ugvs", s.ugvs, 0, 20);
    r.number(root, "", "tick_period_ms", s.tick_period_ms, 10, 1000);
    r.number(root, "", "t_c_s", s.t_c_s, 0.1, 10000);
    r.number(root, "", "t_f_s", s.t_f_s, 0.1, 10000);
    r.number(root, "", "epsilon_m", s.epsilon_m, 1e-3, 10);
    r.number(root, "", "node_timeout_ms", s.node_timeout_ms, 10, 600000);
    if (r.ok() && s.t_f_s <= s.t_c_s) r.fail("t_f_s", "must be after t_c_s");
    if (root.contains("base")) {
        const json& b = root.at("base");
        if (!b.is_array() || b.size() != 2 || !b[0].is_number() || !b[1].is_number()) {
            r.fail("base", "must be [x, y]");
        } else {
            s.base_x_m = b[0].get<double>();
            s.base_y_m = b[1].get<double>();
            if (s.base_x_m < 0 || s.base_x_m > 100 || s.base_y_m < 0 || s.base_y_m > 100) r.fail("base", "must lie in Q");
        }
    }
    read_start(r, root, "uav_start", s.uav_start);
    read_start(r, root, "ugv_start", s.ugv_start);
    if (root.contains("signals")) {
        const json& a = root.at("signals");
        if (!a.is_array()) r.fail("signals", "must be an array");
        for (std::size_t i = 0; r.ok() && a.is_array() && i < a.size(); ++i) {
            const std::string p = "signals[" + std::to_string(i) + "]";
            if (!a[i].is_object()) {
                r.fail(p, "must be an object");
                break;
            }
            r.only(a[i], p, {"x", "y", "variance"});
            SignalSpec sig;
            double variance = 0;
            r.number(a[i], p, "x", sig.x_m, 0, 100, true);
            r.number(a[i], p, "y", sig.y_m, 0, 100, true);
            r.number(a[i], p, "variance", variance, 1e-4, 1600, true);  // sigma up to 40 m (the CAN field)
            sig.sigma_m = std::sqrt(variance);
            s.signals.push_back(sig);
        }
        if (r.ok() && s.signals.size() > 16) r.fail("signals", "at most 16");
    }
    if (root.contains("obstacles")) {
        const json& a = root.at("obstacles");
        if (!a.is_array()) r.fail("obstacles", "must be an array");
        for (std::size_t i = 0; r.ok() && a.is_array() && i < a.size(); ++i) {
            const std::string p = "obstacles[" + std::to_string(i) + "]";
            if (!a[i].is_object()) {
                r.fail(p, "must be an object");
                break;
            }
            r.only(a[i], p, {"x", "y", "r", "vx", "vy"});
            ObstacleSpec o;
            r.number(a[i], p, "x", o.x_m, 0, 100, true);
            r.number(a[i], p, "y", o.y_m, 0, 100, true);
            r.number(a[i], p, "r", o.radius_m, 0.01, 40, true);
            r.number(a[i], p, "vx", o.vel_x_mps, -5, 5);
            r.number(a[i], p, "vy", o.vel_y_mps, -5, 5);
            s.obstacles.push_back(o);
        }
        if (r.ok() && s.obstacles.size() > 16) r.fail("obstacles", "at most 16");
        // At t = 0 no obstacle may cover the base (the UGVs start there) or touch another.
        for (std::size_t i = 0; r.ok() && i < s.obstacles.size(); ++i) {
            const ObstacleSpec& oi = s.obstacles[i];
            const std::string p = "obstacles[" + std::to_string(i) + "]";
            if (std::hypot(oi.x_m - s.base_x_m, oi.y_m - s.base_y_m) <= oi.radius_m) r.fail(p, "covers the base");
            for (std::size_t j = 0; r.ok() && j < i; ++j) {
                const ObstacleSpec& oj = s.obstacles[j];
                if (std::hypot(oi.x_m - oj.x_m, oi.y_m - oj.y_m) <= oi.radius_m + oj.radius_m) {
                    r.fail(p, "overlaps obstacles[" + std::to_string(j) + "]");
                }
            }
        }
    }
    if (root.contains("coverage")) {
        const json& c = root.at("coverage");
        r.only(c, "coverage", {"beta", "lambda", "sensing_radius_m", "comm_radius_m", "kappa_a", "max_speed_mps",
                               "max_accel_mps2", "neighbours"});
        auto& p = s.coverage;
        r.number(c, "coverage", "beta", p.beta, 1e-6, 1e6);
        r.number(c, "coverage", "lambda", p.lambda_per_m2, 1e-6, 10);
        r.number(c, "coverage", "sensing_radius_m", p.sensing_radius_m, 0.5, 500);
        r.number(c, "coverage", "comm_radius_m", p.comm_radius_m, 0.1, 500);
        r.number(c, "coverage", "kappa_a", p.kappa_a, 1e-4, 100);
        r.number(c, "coverage", "max_speed_mps", p.max_speed_mps, 0.01, 20);
        r.number(c, "coverage", "max_accel_mps2", p.max_accel_mps2, 0.01, 100);
        std::string mode = "bus";
        r.string(c, "coverage", "neighbours", mode);
        if (mode == "bus") p.mode = coverage::NeighbourMode::Bus;
        else if (mode == "range") p.mode = coverage::NeighbourMode::Range;
        else r.fail("coverage.neighbours", "must be bus or range (got " + mode + ")");
    }
    if (root.contains("planner")) {
        const json& c = root.at("planner");
        r.only(c, "planner", {"kappa_f", "slack_penalty", "eta", "gamma", "margin_m", "max_speed_mps",
                              "max_accel_mps2", "inter_ugv", "min_separation_m", "inter_ugv_gamma"});
        auto& p = s.planner;
        r.number(c, "planner", "kappa_f", p.kappa_f, 1e-4, 100);
        r.number(c, "planner", "slack_penalty", p.slack_penalty, 1e-3, 1e6);
        r.number(c, "planner", "eta", p.eta, 1e-3, 100);
        r.number(c, "planner", "gamma", p.gamma, 1e-3, 100);
        r.number(c, "planner", "margin_m", p.margin_m, 0, 10);
        r.number(c, "planner", "max_speed_mps", p.max_speed_mps, 0.01, 20);
        r.number(c, "planner", "max_accel_mps2", p.max_accel_mps2, 0.01, 100);
        r.boolean(c, "planner", "inter_ugv", p.inter_ugv);
        r.number(c, "planner", "min_separation_m", p.min_separation_m, 0.01, 20);
        r.number(c, "planner", "inter_ugv_gamma", p.inter_ugv_gamma, 1e-3, 100);
    }
    if (root.contains("monitor")) {
        const json& c = root.at("monitor");
        r.only(c, "monitor", {"mode", "warning_level_m", "advice", "target_in_obstacle", "target_clearance_m"});
        std::string mode = "monitored";
        r.string(c, "monitor", "mode", mode);
        if (mode == "monitored") s.monitor_mode = MonitorMode::Monitored;
        else if (mode == "baseline") s.monitor_mode = MonitorMode::Baseline;
        else r.fail("monitor.mode", "must be monitored or baseline (got " + mode + ")");
        r.number(c, "monitor", "warning_level_m", s.warning_level_m, 0, 100);
        s.advice.warning_level_m = s.warning_level_m;
        if (r.ok() && c.contains("advice")) read_advice(r, c.at("advice"), c.contains("warning_level_m"), s);
        std::string policy = "stop";
        r.string(c, "monitor", "target_in_obstacle", policy);
        if (policy == "stop") s.target_in_obstacle = TargetPolicy::Stop;
        else if (policy == "project") s.target_in_obstacle = TargetPolicy::Project;
        else if (policy == "reach") s.target_in_obstacle = TargetPolicy::Reach;
        else r.fail("monitor.target_in_obstacle", "must be stop, project or reach (got " + policy + ")");
        r.number(c, "monitor", "target_clearance_m", s.target_clearance_m, 0, 5);
    }
    if (root.contains("noise")) {
        const json& c = root.at("noise");
        r.only(c, "noise", {"position_sd_m", "disturbance_sd_mps", "obstacle_position_sd_m"});
        r.number(c, "noise", "position_sd_m", s.noise.position_sd_m, 0, 1);
        r.number(c, "noise", "disturbance_sd_mps", s.noise.disturbance_sd_mps, 0, 2);
        r.number(c, "noise", "obstacle_position_sd_m", s.noise.obstacle_position_sd_m, 0, 1);
    }
    // Also when only monitor.warning_level_m moved: the hysteresis band must stay open.
    if (r.ok() && !(s.advice.clear_level_m > s.advice.warning_level_m)) {
        std::ostringstream m;
        m << "must be > warning_level_m (" << s.advice.clear_level_m << " <= " << s.advice.warning_level_m << ")";
        r.fail("monitor.advice.clear_level_m", m.str());
    }
    const float period_s = static_cast<float>(s.tick_period_ms) / 1000.0f;
    s.coverage.period_s = period_s;
    s.planner.period_s = period_s;
    s.planner.epsilon_m = static_cast<float>(s.epsilon_m);
    if (r.ok() && !coverage::params_valid(s.coverage)) r.fail("coverage", "parameters out of their domain");
    if (r.ok() && !planner::params_valid(s.planner)) r.fail("planner", "parameters out of their domain");
    if (!r.ok()) return false;
    out = s;
    return true;
}

bool load_scenario(const std::string& path, Scenario& out, std::string& error) {
    std::string text;
    if (!read_file(path, text)) {
        error = path + ": cannot open";
        return false;
    }
    return parse_scenario(text, path, out, error);
}

}  // namespace fleet::sim
