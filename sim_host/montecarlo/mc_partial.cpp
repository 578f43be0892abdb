// Shards, partial results and their merge (format: sim_host/montecarlo/README.md).
#include "montecarlo/mc_partial.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "io/read_file.hpp"

namespace fleet::sim::montecarlo {

namespace {

const char* const kSetNames[3] = {"table1", "baseline", "monitored"};

std::uint64_t fnv1a64(const std::string& bytes) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}
std::string hex64(std::uint64_t v) {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(v));
    return b;
}
/// Round-trip exact: the merge must aggregate the very doubles the shard had.
std::string num(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
std::string num(std::uint64_t v) { return std::to_string(v); }

bool parse_double(const std::string& s, double& v) {
    if (s.empty()) return false;
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size();
}
bool parse_u64(const std::string& s, std::uint64_t& v) {
    if (s.empty() || s[0] < '0' || s[0] > '9') return false;
    errno = 0;
    char* end = nullptr;
    const unsigned long long x = std::strtoull(s.c_str(), &end, 10);
    v = x;
    return errno == 0 && end == s.c_str() + s.size();
}
bool parse_int(const std::string& s, int& v, int lo, int hi) {
    std::uint64_t x = 0;
    if (!parse_u64(s, x) || x < static_cast<std::uint64_t>(lo) || x > static_cast<std::uint64_t>(hi)) return false;
    v = static_cast<int>(x);
    return true;
}
bool parse_flag(const std::string& s, bool& v) {
    if (s != "0" && s != "1") return false;
    v = s == "1";
    return true;
}

std::string scenario_line(bool used, const std::string& name, const std::string& hash, const Scales& sc) {
    if (!used) return "-";
    return "fnv1a64=" + hash + " scales=" + num(sc.of[0].value_m) + "," + num(sc.of[1].value_m) + "," +
           num(sc.of[2].value_m) + "," + num(sc.of[3].value_m) + " name=" + name;
}
bool parse_scenario_line(const std::string& v, std::string& name, std::string& hash, Scales& sc) {
    const std::size_t h = v.find("fnv1a64="), s = v.find(" scales="), n = v.find(" name=");
    if (h != 0 || s == std::string::npos || n == std::string::npos || n < s) return false;
    hash = v.substr(8, s - 8);
    name = v.substr(n + 6);
    std::array<double, kFormulas> values{};
    std::stringstream in(v.substr(s + 8, n - s - 8));
    std::string part;
    for (double& x : values) {
        if (!std::getline(in, part, ',') || !parse_double(part, x)) return false;
    }
    sc = scales_with(values);
    return hash.size() == 16 && !name.empty();
}

std::vector<std::pair<std::string, std::string>> config_of(const McSets& s) {
    return {{"tables", s.do1 && s.do2 ? "both" : s.do1 ? "table1" : "table2"},
            {"runs", std::to_string(s.runs)},
            {"table2_runs", std::to_string(s.table2_runs)},
            {"loss", num(s.faults.loss)},
            {"corrupt", num(s.faults.corrupt)},
            {"duplicate", num(s.faults.duplicate)},
            {"cpu_timing", s.cpu_timed ? "on" : "off"},
            {"default", scenario_line(s.do1, s.default_name, s.default_hash, s.default_scales)},
            {"dense", scenario_line(s.do2, s.dense_name, s.dense_hash, s.dense_scales)}};
}
std::string fingerprint_of(const std::vector<std::pair<std::string, std::string>>& config) {
    std::string text;
    for (const auto& kv : config) text += kv.first + ": " + kv.second + "\n";
    return hex64(fnv1a64(text));
}

// ---- Rows: the columns of format version kPartialVersion, written and read in this order ----
const char* const kColumns =
    "set,scenario,mode,seed,phi1_rho,phi1_sat,phi1_unknown,phi2_rho,phi2_sat,phi2_unknown,phi3_rho,phi3_sat,"
    "phi3_unknown,phi4_rho,phi4_sat,phi4_unknown,ticks,wall_s,slack_steps,slack_active_steps,slack_mean,"
    "slack_active_mean,slack_active_fraction,slack_max,cpu_timed,plan_ticks,plan_tick_cpu_mean_ms,"
    "plan_tick_cpu_max_ms,ugv_plan_step_cpu_mean_ms,monitor_plan_tick_cpu_mean_ms,cpu_clock_read_ms,"
    "true_min_clearance_m,missing_frames,nodes_lost_total,faults_lost,faults_corrupted,faults_duplicated,"
    "rejected_bad_crc,rejected_sequence,gaps_revealed,gaps_unrevealable,counted_lost";

std::string row_of(const char* set, const Run& r) {
    const MissionResult& m = r.result;
    std::string row = std::string(set) + "," + r.scenario + "," + r.mode + "," + std::to_string(r.seed);
    for (const char* f : kPaperFormulas) {
        const FormulaOutcome* o = nullptr;
        for (const FormulaOutcome& x : m.formulas) {
            if (x.name == f) o = &x;
        }
        // A formula the monitor did not report reads back as robustness NaN, neither
        // satisfied nor unknown: what the tables make of a missing one.
        row += "," + num(o ? o->robustness : NAN) + "," + (o && o->satisfied ? "1" : "0") + "," +
               (o && o->unknown ? "1" : "0");
    }
    for (const std::string& v :
         {std::to_string(m.ticks), num(m.wall_s), num(m.slack_steps), num(m.slack_active_steps), num(m.slack_mean),
          num(m.slack_active_mean), num(m.slack_active_fraction), num(m.slack_max), std::string(m.cpu_timed ? "1" : "0"),
          std::to_string(m.plan_ticks), num(m.plan_tick_cpu_mean_ms), num(m.plan_tick_cpu_max_ms),
          num(m.ugv_plan_step_cpu_mean_ms), num(m.monitor_plan_tick_cpu_mean_ms), num(m.cpu_clock_read_ms),
          num(m.true_min_clearance_m), num(m.sim.missing_frames), num(std::uint64_t{m.sim.nodes_lost_total}),
          num(m.bus.faults_lost), num(m.bus.faults_corrupted), num(m.bus.faults_duplicated), num(m.rejected_bad_crc),
          num(m.rejected_sequence), num(m.gaps_revealed), num(m.gaps_unrevealable), num(m.counted_lost)})
        row += "," + v;
    return row;
}

/// The inverse of row_of; the name of the first field that does not parse in `bad`.
bool run_of(const std::vector<std::string>& f, std::string& set, Run& r, std::string& bad) {
    std::size_t i = 0;
    auto next = [&]() -> const std::string& { return f[i++]; };
    auto fail = [&](const char* what) {
        bad = what;
        return false;
    };
    MissionResult& m = r.result;
    set = next();
    if (std::find(std::begin(kSetNames), std::end(kSetNames), set) == std::end(kSetNames)) return fail("set");
    r.scenario = next();
    r.mode = next();
    if (r.mode != "baseline" && r.mode != "monitored") return fail("mode");
    int seed = 0;
    if (!parse_int(next(), seed, 1, 1000000000)) return fail("seed");
    r.seed = static_cast<std::uint32_t>(seed);
    for (const char* name : kPaperFormulas) {
        FormulaOutcome o;
        o.name = name;
        if (!parse_double(next(), o.robustness)) return fail("robustness");
        if (!parse_flag(next(), o.satisfied) || !parse_flag(next(), o.unknown)) return fail("sat/unknown flag");
        m.formulas.push_back(o);
    }
    std::uint64_t nodes_lost = 0;
    bool ok = parse_int(next(), m.ticks, 0, 2000000000) && parse_double(next(), m.wall_s) &&
              parse_u64(next(), m.slack_steps) && parse_u64(next(), m.slack_active_steps) &&
              parse_double(next(), m.slack_mean) && parse_double(next(), m.slack_active_mean) &&
              parse_double(next(), m.slack_active_fraction) && parse_double(next(), m.slack_max) &&
              parse_flag(next(), m.cpu_timed) && parse_int(next(), m.plan_ticks, 0, 2000000000) &&
              parse_double(next(), m.plan_tick_cpu_mean_ms) && parse_double(next(), m.plan_tick_cpu_max_ms) &&
              parse_double(next(), m.ugv_plan_step_cpu_mean_ms) &&
              parse_double(next(), m.monitor_plan_tick_cpu_mean_ms) && parse_double(next(), m.cpu_clock_read_ms) &&
              parse_double(next(), m.true_min_clearance_m) && parse_u64(next(), m.sim.missing_frames) &&
              parse_u64(next(), nodes_lost) && nodes_lost <= 0xffffffffu && parse_u64(next(), m.bus.faults_lost) &&
              parse_u64(next(), m.bus.faults_corrupted) && parse_u64(next(), m.bus.faults_duplicated) &&
              parse_u64(next(), m.rejected_bad_crc) && parse_u64(next(), m.rejected_sequence) &&
              parse_u64(next(), m.gaps_revealed) && parse_u64(next(), m.gaps_unrevealable) &&
              parse_u64(next(), m.counted_lost);
    if (!ok) return fail(f[i - 1].c_str());
    m.sim.nodes_lost_total = static_cast<std::uint32_t>(nodes_lost);
    r.ok = true;
    return true;
}

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> out;
    std::string part;
    std::stringstream in(line);
    while (std::getline(in, part, sep)) out.push_back(part);
    if (!line.empty() && line.back() == sep) out.emplace_back();
    return out;
}

/// "3-5, 8, 10-12"
std::string ranges(const std::vector<int>& seeds) {
    std::string out;
    for (std::size_t i = 0; i < seeds.size();) {
        std::size_t j = i;
        while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
        if (!out.empty()) out += ", ";
        out += std::to_string(seeds[i]);
        if (j > i) out += "-" + std::to_string(seeds[j]);
        i = j + 1;
    }
    return out;
}

}  // namespace

bool parse_shard(const std::string& text, Shard& shard) {
    const std::size_t slash = text.find('/');
    if (slash == std::string::npos) return false;
    Shard s;
    if (!parse_int(text.substr(0, slash), s.k, 1, 1000000) || !parse_int(text.substr(slash + 1), s.n, 1, 1000000) ||
        s.k > s.n)
        return false;
    shard = s;
    return true;
}

void shard_seeds(int count, const Shard& shard, int& first, int& last) {
    const long long c = count;
    first = static_cast<int>(c * (shard.k - 1) / shard.n) + 1;
    last = static_cast<int>(c * shard.k / shard.n);
}

bool file_fingerprint(const std::string& path, std::string& hex) {
    std::string bytes;
    if (!read_file(path, bytes)) return false;
    hex = hex64(fnv1a64(bytes));
    return true;
}

bool write_outputs(const McSets& s, const std::string& dir) {
    bool ok = true;
    std::vector<std::pair<const std::vector<Run>*, Scales>> sets;
    if (s.do1) {
        if (s.faults.loss > 0 || s.faults.corrupt > 0 || s.faults.duplicate > 0)
            ok = report_faults(s.table1, s.faults, dir) && ok;
        ok = table1(s.table1, s.default_name, s.default_scales, dir) && ok;
        sets.emplace_back(&s.table1, s.default_scales);
    }
    if (s.do2) {
        ok = table2(s.baseline, s.monitored, s.dense_name, s.dense_scales, dir) && ok;
        sets.emplace_back(&s.baseline, s.dense_scales);
        sets.emplace_back(&s.monitored, s.dense_scales);
    }
    return write_runs(sets, dir) && ok;
}

bool write_partial(const McSets& s, const Shard& shard, const std::string& dir, std::string& error) {
    for (const std::string* name : {&s.default_name, &s.dense_name}) {
        if (name->find_first_of(",\n\r") != std::string::npos) {
            error = "scenario name \"" + *name + "\" has a comma or line break: not storable in a partial";
            return false;
        }
    }
    const auto config = config_of(s);
    const std::string path = dir + "/" + kPartialFile, tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (f == nullptr) {
        error = "cannot write " + tmp;
        return false;
    }
    std::fprintf(f, "# fleet_monte_carlo partial %d\n", kPartialVersion);
    for (const auto& kv : config) std::fprintf(f, "# %s: %s\n", kv.first.c_str(), kv.second.c_str());
    std::fprintf(f, "# fingerprint: %s\n# shard: %d/%d\n%s\n", fingerprint_of(config).c_str(), shard.k, shard.n,
                 kColumns);
    std::size_t rows = 0;
    const std::vector<Run>* sets[3] = {&s.table1, &s.baseline, &s.monitored};
    for (int k = 0; k < 3; ++k) {
        for (const Run& r : *sets[k]) {
            std::fprintf(f, "%s\n", row_of(kSetNames[k], r).c_str());
            ++rows;
        }
    }
    std::fprintf(f, "# end: %zu rows\n", rows);
    const bool written = !std::ferror(f);
    if (std::fclose(f) != 0 || !written || std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        error = "cannot write " + path;
        return false;
    }
    return true;
}

bool read_partial(const std::string& path_in, Partial& p, std::string& error) {
    std::error_code ec;
    const std::string path =
        std::filesystem::is_directory(path_in, ec) ? path_in + "/" + kPartialFile : path_in;
    p = Partial{};
    p.path = path;
    std::ifstream in(path);
    if (!in) {
        error = path + ": cannot read (no partial result there)";
        return false;
    }
    std::string line;
    int n = 0;
    auto fail = [&](const std::string& why) {
        error = path + ":" + std::to_string(n) + ": " + why;
        return false;
    };
    const std::string magic = "# fleet_monte_carlo partial ";
    if (!std::getline(in, line) || line.rfind(magic, 0) != 0) return ++n, fail("not a fleet_monte_carlo partial result");
    ++n;
    if (line != magic + std::to_string(kPartialVersion))
        return fail("partial format version " + line.substr(magic.size()) + ", this program reads " +
                    std::to_string(kPartialVersion));
    std::string fingerprint, shard;
    bool columns = false, end = false;
    std::size_t declared_rows = 0;
    while (std::getline(in, line)) {
        ++n;
        if (end) return fail("text after the end line");
        if (!columns) {
            if (line.rfind("# ", 0) == 0) {
                const std::size_t colon = line.find(": ");
                if (colon == std::string::npos) return fail("header line without \"key: value\"");
                const std::string key = line.substr(2, colon - 2), value = line.substr(colon + 2);
                if (key == "fingerprint") fingerprint = value;
                else if (key == "shard") shard = value;
                else p.config.emplace_back(key, value);
                continue;
            }
            if (line != kColumns) return fail("the columns are not those of format version " + std::to_string(kPartialVersion));
            columns = true;
            continue;
        }
        if (line.rfind("# end: ", 0) == 0) {
            std::uint64_t rows = 0;
            const std::string count = line.substr(7, line.find(' ', 7) - 7);
            if (!parse_u64(count, rows) || line != "# end: " + count + " rows") return fail("malformed end line");
            declared_rows = rows;
            end = true;
            continue;
        }
        const std::vector<std::string> fields = split(line, ',');
        if (fields.size() != split(kColumns, ',').size())
            return fail(std::to_string(fields.size()) + " fields, the format has " +
                        std::to_string(split(kColumns, ',').size()));
        std::pair<std::string, Run> row;
        std::string bad;
        if (!run_of(fields, row.first, row.second, bad)) return fail("bad value \"" + bad + "\"");
        p.rows.push_back(std::move(row));
    }
    // Whole-file checks: the reason names the file only.
    auto fail_file = [&](const std::string& why) {
        error = path + ": " + why;
        return false;
    };
    if (!columns) return fail_file("no column line (truncated?)");
    if (!end) return fail_file("no end line: truncated (a shard stopped while writing?)");
    if (declared_rows != p.rows.size())
        return fail_file("end line says " + std::to_string(declared_rows) + " rows, the file has " +
                         std::to_string(p.rows.size()));
    if (fingerprint != fingerprint_of(p.config)) return fail_file("fingerprint does not match the header (edited?)");
    if (!parse_shard(shard, p.shard)) return fail_file("no valid \"# shard: K/N\" line");
    return true;
}

bool merge_partials(const std::vector<Partial>& partials, McSets& s, std::string& error) {
    std::string problems;
    auto problem = [&](const std::string& what) { problems += what + "\n"; };
    if (partials.empty()) {
        error = "no partial results given\n";
        return false;
    }
    // One configuration: every header line as the first partial's.
    const Partial& ref = partials.front();
    for (const Partial& p : partials) {
        std::map<std::string, std::string> theirs(p.config.begin(), p.config.end());
        std::map<std::string, std::string> ours(ref.config.begin(), ref.config.end());
        for (const auto& kv : ours) {
            auto it = theirs.find(kv.first);
            const std::string v = it == theirs.end() ? "(none)" : it->second;
            if (v != kv.second)
                problem("different configuration: " + p.path + " has " + kv.first + " = " + v + ", " + ref.path +
                        " has " + kv.second);
        }
        for (const auto& kv : theirs) {
            if (ours.count(kv.first) == 0)
                problem("different configuration: " + p.path + " has " + kv.first + ", " + ref.path + " has not");
        }
    }
    if (!problems.empty()) {
        error = problems;
        return false;
    }
    std::map<std::string, std::string> c(ref.config.begin(), ref.config.end());
    McSets out;
    const std::string tables = c["tables"];
    out.do1 = tables == "both" || tables == "table1";
    out.do2 = tables == "both" || tables == "table2";
    bool ok = (out.do1 || out.do2) && parse_int(c["runs"], out.runs, 1, 1000000000) &&
              parse_int(c["table2_runs"], out.table2_runs, 1, 1000000000) && parse_double(c["loss"], out.faults.loss) &&
              parse_double(c["corrupt"], out.faults.corrupt) && parse_double(c["duplicate"], out.faults.duplicate) &&
              (c["cpu_timing"] == "on" || c["cpu_timing"] == "off");
    out.cpu_timed = c["cpu_timing"] == "on";
    if (ok && out.do1) ok = parse_scenario_line(c["default"], out.default_name, out.default_hash, out.default_scales);
    if (ok && out.do2) ok = parse_scenario_line(c["dense"], out.dense_name, out.dense_hash, out.dense_scales);
    if (!ok) {
        error = ref.path + ": configuration header incomplete or malformed\n";
        return false;
    }
    // The shards: one N, every K once.
    const int n = ref.shard.n;
    std::vector<std::vector<std::string>> by_k(static_cast<std::size_t>(n) + 1);
    for (const Partial& p : partials) {
        if (p.shard.n != n) {
            problem("different shard counts: " + p.path + " is shard " + std::to_string(p.shard.k) + "/" +
                    std::to_string(p.shard.n) + ", " + ref.path + " of " + std::to_string(n));
            continue;
        }
        by_k[static_cast<std::size_t>(p.shard.k)].push_back(p.path);
    }
    std::vector<int> missing_k;
    for (int k = 1; k <= n; ++k) {
        const auto& paths = by_k[static_cast<std::size_t>(k)];
        if (paths.empty()) missing_k.push_back(k);
        if (paths.size() > 1) {
            std::string list;
            for (const std::string& p : paths) list += (list.empty() ? "" : ", ") + p;
            problem("overlap: shard " + std::to_string(k) + "/" + std::to_string(n) + " given " +
                    std::to_string(paths.size()) + " times (" + list + ")");
        }
    }
    if (!missing_k.empty()) problem("gap: shards " + ranges(missing_k) + " of " + std::to_string(n) + " missing");
    // The seeds: each of every set exactly once, and each in its shard's block.
    std::vector<Run>* sets[3] = {&out.table1, &out.baseline, &out.monitored};
    const bool used[3] = {out.do1, out.do2, out.do2};
    const int count[3] = {out.runs, out.table2_runs, out.table2_runs};
    const std::string* scenario[3] = {&out.default_name, &out.dense_name, &out.dense_name};
    for (int k = 0; k < 3; ++k) sets[k]->resize(used[k] ? static_cast<std::size_t>(count[k]) : 0);
    std::vector<std::vector<std::string>> seen[3];
    for (int k = 0; k < 3; ++k) seen[k].resize(static_cast<std::size_t>(count[k]) + 1);
    for (const Partial& p : partials) {
        for (const auto& row : p.rows) {
            const int k = static_cast<int>(std::find(std::begin(kSetNames), std::end(kSetNames), row.first) -
                                           std::begin(kSetNames));
            const Run& r = row.second;
            const std::string where = p.path + ": " + row.first + " seed " + std::to_string(r.seed);
            if (!used[k] || static_cast<int>(r.seed) > count[k]) {
                problem(where + ": not a seed of this configuration");
                continue;
            }
            if (r.scenario != *scenario[k]) problem(where + ": scenario " + r.scenario + ", not " + *scenario[k]);
            if ((k == 1 && r.mode != "baseline") || (k == 2 && r.mode != "monitored"))
                problem(where + ": mode " + r.mode);
            int first = 0, last = 0;
            shard_seeds(count[k], p.shard, first, last);
            if (static_cast<int>(r.seed) < first || static_cast<int>(r.seed) > last)
                problem(where + ": not in shard " + std::to_string(p.shard.k) + "/" + std::to_string(p.shard.n) +
                        "'s seeds " + std::to_string(first) + "-" + std::to_string(last));
            seen[k][r.seed].push_back(p.path);
            (*sets[k])[r.seed - 1] = r;
        }
    }
    for (int k = 0; k < 3; ++k) {
        if (!used[k]) continue;
        std::vector<int> none, twice;
        for (int seed = 1; seed <= count[k]; ++seed) {
            const std::size_t times = seen[k][static_cast<std::size_t>(seed)].size();
            if (times == 0) none.push_back(seed);
            if (times > 1) twice.push_back(seed);
        }
        if (!none.empty()) problem(std::string("gap: ") + kSetNames[k] + " seeds " + ranges(none) + " in no partial");
        if (!twice.empty())
            problem(std::string("overlap: ") + kSetNames[k] + " seeds " + ranges(twice) + " in more than one partial");
    }
    if (!problems.empty()) {
        error = problems;
        return false;
    }
    s = std::move(out);
    return true;
}

}  // namespace fleet::sim::montecarlo
