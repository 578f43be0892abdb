#pragma once
// Byte streams the replay files are read from and written to: semihosting files on the
// emulated target, stdio files on the host, memory in tests. No allocation, no OS headers.
#include <cstddef>
#include <cstdint>

namespace fleet::replay {

class ByteSource {
public:
    /// Copies up to n bytes into dst; returns how many (0 at end of data or on error).
    virtual std::size_t read(std::uint8_t* dst, std::size_t n) = 0;

protected:
    ~ByteSource() = default;
};

class ByteSink {
public:
    /// Appends n bytes; false when they could not all be written (the stream is then failed).
    virtual bool write(const std::uint8_t* src, std::size_t n) = 0;

protected:
    ~ByteSink() = default;
};

/// Reads a caller-owned buffer.
class MemorySource final : public ByteSource {
public:
    MemorySource(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    std::size_t read(std::uint8_t* dst, std::size_t n) override {
        std::size_t k = 0;
        while (k < n && pos_ < size_) dst[k++] = data_[pos_++];
        return k;
    }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t pos_ = 0;
};

/// Writes into a caller-owned buffer; fails (and stays failed) once it is full.
class MemorySink final : public ByteSink {
public:
    MemorySink(std::uint8_t* data, std::size_t capacity) : data_(data), capacity_(capacity) {}
    bool write(const std::uint8_t* src, std::size_t n) override {
        if (failed_ || n > capacity_ - size_) {
            failed_ = true;
            return false;
        }
        for (std::size_t k = 0; k < n; ++k) data_[size_++] = src[k];
        return true;
    }
    std::size_t size() const { return size_; }
    bool failed() const { return failed_; }

private:
    std::uint8_t* data_;
    std::size_t capacity_;
    std::size_t size_ = 0;
    bool failed_ = false;
};

}  // namespace fleet::replay
