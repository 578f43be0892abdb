#pragma once
// Progress of a long Monte Carlo on stderr: runs done of all, rate and ETA, every
// `period_s` seconds from a thread of its own (the workers only count).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

namespace fleet::sim::montecarlo {

class Progress {
public:
    /// period_s <= 0: silent.
    Progress(int total_runs, double period_s, std::string label)
        : total_(total_runs), period_s_(period_s), label_(std::move(label)), start_(Clock::now()) {
        if (period_s_ > 0) reporter_ = std::thread([this] { report_loop(); });
    }
    ~Progress() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        if (reporter_.joinable()) reporter_.join();
    }
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void run_done() { ++done_; }

private:
    using Clock = std::chrono::steady_clock;
    void report_loop() {
        std::unique_lock<std::mutex> lock(mutex_);
        while (!wake_.wait_for(lock, std::chrono::duration<double>(period_s_), [this] { return stop_; })) {
            const int done = done_;
            const double elapsed_s = std::chrono::duration<double>(Clock::now() - start_).count();
            const double rate = elapsed_s > 0 ? done / elapsed_s : 0;
            if (rate > 0)
                std::fprintf(stderr, "fleet_monte_carlo%s: %d/%d runs, %.2f runs/s, ETA %.0f s\n", label_.c_str(), done,
                             total_, rate, (total_ - done) / rate);
            else
                std::fprintf(stderr, "fleet_monte_carlo%s: %d/%d runs, ETA unknown\n", label_.c_str(), done, total_);
        }
    }

    const int total_;
    const double period_s_;
    const std::string label_;
    const Clock::time_point start_;
    std::atomic<int> done_{0};
    std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false;
    std::thread reporter_;
};

}  // namespace fleet::sim::montecarlo
