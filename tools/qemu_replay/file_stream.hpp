#pragma once
// stdio-backed byte streams for the host tools (the target's are semihosting files).
#include <cstdio>

#include "replay/byte_stream.hpp"

namespace fleet::replay {

class FileSource final : public ByteSource {
public:
    explicit FileSource(const char* path) : f_(std::fopen(path, "rb")) {}
    ~FileSource() {
        if (f_ != nullptr) std::fclose(f_);
    }
    FileSource(const FileSource&) = delete;
    FileSource& operator=(const FileSource&) = delete;
    bool is_open() const { return f_ != nullptr; }
    std::size_t read(std::uint8_t* dst, std::size_t n) override { return f_ != nullptr ? std::fread(dst, 1, n, f_) : 0; }

private:
    std::FILE* f_;
};

class FileSink final : public ByteSink {
public:
    explicit FileSink(const char* path) : f_(std::fopen(path, "wb")) {}
    ~FileSink() { close(); }
    FileSink(const FileSink&) = delete;
    FileSink& operator=(const FileSink&) = delete;
    bool is_open() const { return f_ != nullptr; }
    bool write(const std::uint8_t* src, std::size_t n) override {
        return f_ != nullptr && std::fwrite(src, 1, n, f_) == n;
    }
    /// Flushes and closes; false when anything was lost.
    bool close() {
        if (f_ == nullptr) return false;
        const bool ok = std::fclose(f_) == 0;
        f_ = nullptr;
        return ok;
    }

private:
    std::FILE* f_;
};

}  // namespace fleet::replay
