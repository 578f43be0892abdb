#include "monitor/snapshot.hpp"

namespace fleet::monitor {
namespace {

bool finite(float v) { return v == v && v - v == 0.0f; }  // NaN fails the first, +-inf the second

}  // namespace

void Snapshot::clear() { pop_ = Population{}; }

bool Snapshot::reset(const Population& pop) {
    if (!pop.valid()) return false;
    pop_ = pop;
    for (auto& type : loc_)
        for (auto& l : type) l = Location{};
    return true;
}

SampleStatus Snapshot::check(const Location& l) {
    if (!finite(l.x_m) || !finite(l.y_m) || !finite(l.a0) || !finite(l.a1)) {
        ++rejected_not_finite_;
        return SampleStatus::NotFinite;
    }
    return SampleStatus::Ok;
}

SampleStatus Snapshot::add(LocType t, const Location& l) {
    const std::uint8_t k = static_cast<std::uint8_t>(t);
    if (k >= kTypeCount || pop_.count[k] >= kMaxPerType) {
        ++rejected_full_;
        return SampleStatus::Full;
    }
    const SampleStatus s = check(l);
    if (s != SampleStatus::Ok) return s;
    loc_[k][pop_.count[k]++] = l;
    return SampleStatus::Ok;
}

SampleStatus Snapshot::set(LocRef ref, const Location& l) {
    const std::uint8_t k = static_cast<std::uint8_t>(ref.type);
    if (k >= kTypeCount || ref.index >= pop_.count[k]) {
        ++rejected_bad_index_;
        return SampleStatus::BadIndex;
    }
    const SampleStatus s = check(l);
    if (s != SampleStatus::Ok) return s;
    loc_[k][ref.index] = l;
    return SampleStatus::Ok;
}

}  // namespace fleet::monitor
