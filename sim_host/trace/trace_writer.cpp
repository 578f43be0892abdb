#include "trace/trace_writer.hpp"

#include <cmath>

#include <cerrno>
#include <cstring>

#include "candump/candump_format.hpp"

namespace fleet::sim {

std::FILE* open_output(const std::string& dir, const char* name, std::string& error) {
    const std::string path = dir + "/" + name;
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) error = path + ": " + std::strerror(errno);
    return f;
}

bool TraceWriter::open(const std::string& dir, std::string& error) {
    uav_ = open_output(dir, "uav_trace.csv", error);
    ugv_ = open_output(dir, "ugv_trace.csv", error);
    robustness_ = open_output(dir, "robustness.csv", error);
    report_ = open_output(dir, "report.csv", error);
    corrections_ = open_output(dir, "target_corrections.csv", error);
    if (!uav_ || !ugv_ || !robustness_ || !report_ || !corrections_) return false;
    std::fprintf(uav_, "t_s,uav,x_m,y_m,centroid_x_m,centroid_y_m,mass_log10\n");
    std::fprintf(ugv_, "t_s,ugv,x_m,y_m,target_x_m,target_y_m,slack,qp_status,flags\n");
    std::fprintf(robustness_, "t_s,formula,agent,lower,upper,verdict\n");
    std::fprintf(report_, "formula,robustness,verdict,agent,decided_at_s\n");
    std::fprintf(corrections_, "t_s,ugv,original_x_m,original_y_m,corrected_x_m,corrected_y_m,reason\n");
    return true;
}

TraceWriter::~TraceWriter() {
    for (std::FILE* f : {uav_, ugv_, robustness_, report_, corrections_}) {
        if (f != nullptr) std::fclose(f);
    }
}

// %.9g keeps every float bit of the values the nodes sent; the traces are compared
// byte for byte across transports (determinism test).
void TraceWriter::uav(double t_s, int uav, double x, double y, double cx, double cy, double mass_log10) {
    std::fprintf(uav_, "%.1f,%d,%.9g,%.9g,%.9g,%.9g,%.4g\n", t_s, uav, x, y, cx, cy, mass_log10);
}

void TraceWriter::ugv(double t_s, int ugv, double x, double y, bool has_target, double tx, double ty, double slack,
                      int qp_status, int flags) {
    if (has_target) {
        std::fprintf(ugv_, "%.1f,%d,%.9g,%.9g,%.9g,%.9g,%.4g,%d,%d\n", t_s, ugv, x, y, tx, ty, slack, qp_status, flags);
    } else {
        std::fprintf(ugv_, "%.1f,%d,%.9g,%.9g,,,%.4g,%d,%d\n", t_s, ugv, x, y, slack, qp_status, flags);
    }
}

void TraceWriter::robustness(double t_s, const char* formula, int agent, double lower, double upper,
                             const char* verdict) {
    std::fprintf(robustness_, "%.1f,%s,%d,%.6g,%.6g,%s\n", t_s, formula, agent, lower, upper, verdict);
}

void TraceWriter::correction(double t_s, int ugv, double original_x, double original_y, double corrected_x,
                             double corrected_y, const char* reason) {
    std::fprintf(corrections_, "%.1f,%d,%.3f,%.3f,%.3f,%.3f,%s\n", t_s, ugv, original_x, original_y, corrected_x,
                 corrected_y, reason);
}

void TraceWriter::report(const char* formula, double robustness, const char* verdict, int agent,
                         double decided_at_s) {
    if (std::isfinite(decided_at_s)) {
        std::fprintf(report_, "%s,%.6g,%s,%d,%.2f\n", formula, robustness, verdict, agent, decided_at_s);
    } else {  // undecided: an empty field (tools/plots/README.md)
        std::fprintf(report_, "%s,%.6g,%s,%d,\n", formula, robustness, verdict, agent);
    }
}

void TraceWriter::flush() {
    for (std::FILE* f : {uav_, ugv_, robustness_, report_, corrections_}) {
        if (f != nullptr) std::fflush(f);
    }
}

bool BusLog::open(const std::string& dir, std::string& error) {
    file_ = open_output(dir, "bus.log", error);
    return file_ != nullptr;
}

BusLog::~BusLog() {
    if (file_ != nullptr) std::fclose(file_);
}

void BusLog::record(hal::TimeNs t, const hal::CanFrame& f) {
    char line[kCandumpLineMax];
    if (format_candump_line(line, sizeof line, t, "vcan0", f) != 0) std::fprintf(file_, "%s\n", line);
}

}  // namespace fleet::sim
