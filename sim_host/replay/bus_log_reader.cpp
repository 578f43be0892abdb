#include "replay/bus_log_reader.hpp"

#include <cerrno>
#include <cinttypes>
#include <cstring>

#include "candump/candump_format.hpp"
#include "fleet_can/catalogue.hpp"

namespace fleet::sim {

const char* log_error_name(LogError e) {
    switch (e) {
        case LogError::Malformed: return "malformed or truncated line";
        case LogError::UnknownId: return "identifier not in the DBC";
        case LogError::BadFrame: return "frame refused by its codec";
        case LogError::TimeBackwards: return "time going backwards";
    }
    return "error";
}

BusLogReader::~BusLogReader() {
    if (file_ != nullptr) std::fclose(file_);
}

bool BusLogReader::open(const std::string& path, std::string& error) {
    path_ = path;
    file_ = std::fopen(path.c_str(), "r");
    if (file_ == nullptr) error = path + ": " + std::strerror(errno);
    return file_ != nullptr;
}

std::uint64_t BusLogReader::error_count() const {
    std::uint64_t n = 0;
    for (std::uint64_t e : errors_) n += e;
    return n;
}

std::string BusLogReader::error_summary() const {
    std::string s;
    for (std::uint8_t k = 0; k < kLogErrorKinds; ++k) {
        if (errors_[k] == 0) continue;
        if (!s.empty()) s += ", ";
        s += std::to_string(errors_[k]) + " x " + log_error_name(static_cast<LogError>(k));
    }
    return s;
}

void BusLogReader::report(LogError e, const char* what) {
    ++errors_[static_cast<std::uint8_t>(e)];
    if (diagnostics_ == nullptr) return;
    if (printed_ < kMaxPrinted) {
        std::fprintf(diagnostics_, "%s:%" PRIu64 ": %s: %s\n", path_.c_str(), line_, log_error_name(e), what);
    } else if (printed_ == kMaxPrinted) {
        std::fprintf(diagnostics_, "%s: further errors are counted, not printed\n", path_.c_str());
    }
    ++printed_;
}

bool BusLogReader::next(LogFrame& out, bool stop_on_error) {
    if (file_ == nullptr) return false;
    // A candump -L line is at most ~60 characters; longer ones are read whole and refused.
    char buf[256];
    while (std::fgets(buf, sizeof buf, file_) != nullptr) {
        ++line_;
        std::size_t len = std::strlen(buf);
        const bool complete = len > 0 && buf[len - 1] == '\n';
        if (!complete && len + 1 == sizeof buf) {  // overlong: skip the rest of it
            int c;
            while ((c = std::fgetc(file_)) != EOF && c != '\n') {
            }
        }
        while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r')) buf[--len] = '\0';
        if (len == 0) continue;  // blank lines carry nothing
        char shown[72];
        std::snprintf(shown, sizeof shown, "'%.64s%s'", buf, len > 64 ? "..." : "");
        LogFrame f;
        f.line = line_;
        if (len + 1 == sizeof buf || !parse_candump_line(buf, f.t_ns, f.frame)) {
            report(LogError::Malformed, shown);
            if (stop_on_error) return false;
            continue;
        }
        std::uint8_t instance = 0;
        const can::FamilyInfo* family = f.frame.extended ? nullptr : can::find_family(f.frame.id, &instance);
        if (family == nullptr) {
            char what[96];
            std::snprintf(what, sizeof what, "0x%03" PRIX32 " in %s", f.frame.id, shown);
            report(LogError::UnknownId, what);
            if (stop_on_error) return false;
            continue;
        }
        double values[can::kMaxSignalsPerFamily];
        std::uint8_t alive = 0;
        const core::CodecStatus st = family->decode_values(f.frame, values, alive, instance);
        if (st != core::CodecStatus::Ok) {
            char what[128];
            std::snprintf(what, sizeof what, "%s_%u (0x%03" PRIX32 "): %s", family->name, instance, f.frame.id,
                          core::codec_status_name(st));
            report(LogError::BadFrame, what);
            if (stop_on_error) return false;
            continue;
        }
        if (have_time_ && f.t_ns < last_t_ns_) {
            char what[96];
            std::snprintf(what, sizeof what, "%" PRIu64 ".%06" PRIu64 " s after %" PRIu64 ".%06" PRIu64 " s (frame kept)",
                          f.t_ns / hal::kNsPerS, (f.t_ns % hal::kNsPerS) / hal::kNsPerUs, last_t_ns_ / hal::kNsPerS,
                          (last_t_ns_ % hal::kNsPerS) / hal::kNsPerUs);
            report(LogError::TimeBackwards, what);
            if (stop_on_error) return false;
        } else {
            last_t_ns_ = f.t_ns;
            have_time_ = true;
        }
        ++frames_;
        out = f;
        return true;
    }
    return false;
}

}  // namespace fleet::sim
