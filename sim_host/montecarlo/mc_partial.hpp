#pragma once
// A Monte Carlo spread over shards: which seeds shard K of N runs, its partial result (the
// per-run rows at full precision under the configuration they came from) and the merge of
// partials back into the sets one run would have had. Format: sim_host/montecarlo/README.md.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "montecarlo/mc_tables.hpp"

namespace fleet::sim::montecarlo {

constexpr int kPartialVersion = 2;  // 2: the loss accounting columns (gaps_revealed, ...)
constexpr const char* kPartialFile = "partial.csv";  ///< what a run writes into its --out DIR

/// Shard K of N (1 <= K <= N): a contiguous block of each set's seeds 1..count.
struct Shard {
    int k = 1;
    int n = 1;
};
/// "K/N" -> shard; false if it is not two integers with 1 <= K <= N <= 1000000.
bool parse_shard(const std::string& text, Shard& shard);
/// Seeds [first, last] of `count` that the shard runs (first > last: none).
void shard_seeds(int count, const Shard& shard, int& first, int& last);

/// A whole Monte Carlo: what was asked (the partials' fingerprint) and the runs, per set in
/// seed order. What write_outputs turns into the tables.
struct McSets {
    bool do1 = false, do2 = false;  ///< Table 1 (default scenario), Table 2 (dense, two modes)
    int runs = 0, table2_runs = 0;  ///< seeds per set: table1 1..runs, baseline and monitored 1..table2_runs
    hal::loopback::LoopbackFaults faults;
    bool cpu_timed = true;          ///< Table 2 on the thread CPU clock (off: --reproducible)
    std::string default_name, dense_name;
    std::string default_hash, dense_hash;  ///< FNV-1a 64 of the scenario files' bytes, hex
    Scales default_scales{}, dense_scales{};
    std::vector<Run> table1, baseline, monitored;
};

/// FNV-1a 64 of a file's bytes as 16 hex digits; false if it cannot be read.
bool file_fingerprint(const std::string& path, std::string& hex);

/// faults.md (when faults are injected: over the Table 1 runs), table1.*, table2.*, runs.csv.
bool write_outputs(const McSets& sets, const std::string& dir);

/// Writes DIR/partial.csv (through a temporary file and a rename: never half a file).
bool write_partial(const McSets& sets, const Shard& shard, const std::string& dir, std::string& error);

/// One partial as read back: its configuration lines, declared shard and runs.
struct Partial {
    std::string path;
    std::vector<std::pair<std::string, std::string>> config;  ///< "key: value" header lines, in order
    Shard shard;
    std::vector<std::pair<std::string, Run>> rows;  ///< (set, run), set = table1 | baseline | monitored
};
/// Reads a partial (a file, or a directory holding partial.csv); false with the file, line
/// and reason on a wrong version, a missing or extra column, a bad number or a truncated file.
bool read_partial(const std::string& path, Partial& partial, std::string& error);

/// Checks that the partials are of one configuration and cover every seed of every set
/// exactly once (every problem is listed in `error`, one a line: a differing option, a shard
/// given twice or missing, seeds run twice or by none), then fills `sets` in seed order.
bool merge_partials(const std::vector<Partial>& partials, McSets& sets, std::string& error);

}  // namespace fleet::sim::montecarlo
