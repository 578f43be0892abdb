#pragma once
// Mission output files: CSV traces for the figures and the candump -L bus log.
// Formats are those tools/plots reads (tools/plots/README.md).
#include <cstdio>
#include <string>

#include "hal/can_frame.hpp"
#include "hal/time.hpp"

namespace fleet::sim {

/// Opens OUT_DIR/<name> for writing; false (with errno text in `error`) on failure.
std::FILE* open_output(const std::string& dir, const char* name, std::string& error);

class TraceWriter {
public:
    /// Creates uav_trace.csv, ugv_trace.csv, robustness.csv, report.csv and target_corrections.csv in dir.
    bool open(const std::string& dir, std::string& error);
    ~TraceWriter();

    void uav(double t_s, int uav, double x, double y, double cx, double cy, double mass_log10);
    void ugv(double t_s, int ugv, double x, double y, bool has_target, double tx, double ty, double slack, int qp_status,
             int flags);
    void robustness(double t_s, const char* formula, int agent, double lower, double upper, const char* verdict);
    void report(const char* formula, double robustness, const char* verdict, int agent, double decided_at_s);
    /// A target the monitor corrected (MON_Target), beside the handoff's original.
    void correction(double t_s, int ugv, double original_x, double original_y, double corrected_x, double corrected_y,
                    const char* reason);
    void flush();

private:
    std::FILE* uav_ = nullptr;
    std::FILE* ugv_ = nullptr;
    std::FILE* robustness_ = nullptr;
    std::FILE* report_ = nullptr;
    std::FILE* corrections_ = nullptr;
};

/// candump -L writer for in-process runs (over vcan, candump itself records).
class BusLog {
public:
    bool open(const std::string& dir, std::string& error);
    ~BusLog();
    void record(hal::TimeNs t, const hal::CanFrame& f);

private:
    std::FILE* file_ = nullptr;
};

}  // namespace fleet::sim
