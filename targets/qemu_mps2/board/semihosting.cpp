#include "qemu_mps2/semihosting.hpp"

namespace qemu_mps2::semihost {

namespace {
std::size_t length(const char* s) {
    std::size_t n = 0;
    while (s[n] != '\0') ++n;
    return n;
}
}  // namespace

std::int32_t call(std::uint32_t op, const void* args) {
    register std::uint32_t r0 __asm("r0") = op;
    register const void* r1 __asm("r1") = args;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return static_cast<std::int32_t>(r0);
}

void write0(const char* text) { (void)call(kSysWrite0, text); }

void exit(std::uint32_t code) {
    const std::uint32_t block[2] = {kAdpStoppedApplicationExit, code};
    (void)call(kSysExitExtended, block);
    for (;;) {
    }
}

bool File::open(const char* name, std::uint32_t mode) {
    const std::uint32_t args[3] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(name)), mode,
                                   static_cast<std::uint32_t>(length(name))};
    handle_ = call(kSysOpen, args);
    open_ = handle_ >= 0;
    failed_ = !open_;
    pos_ = fill_ = 0;
    return open_;
}

std::size_t File::read(std::uint8_t* dst, std::size_t n) {
    std::size_t done = 0;
    while (done < n && open_ && !failed_) {
        if (pos_ == fill_) {
            const std::uint32_t args[3] = {static_cast<std::uint32_t>(handle_),
                                           static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(buf_)),
                                           static_cast<std::uint32_t>(kBufferBytes)};
            const std::int32_t not_read = call(kSysRead, args);  // bytes NOT read
            if (not_read < 0 || static_cast<std::size_t>(not_read) > kBufferBytes) {
                failed_ = true;
                break;
            }
            fill_ = kBufferBytes - static_cast<std::size_t>(not_read);
            pos_ = 0;
            if (fill_ == 0) break;  // end of file
        }
        while (done < n && pos_ < fill_) dst[done++] = buf_[pos_++];
    }
    return done;
}

bool File::flush() {
    if (!open_ || failed_) return false;
    if (pos_ == 0) return true;
    const std::uint32_t args[3] = {static_cast<std::uint32_t>(handle_),
                                   static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(buf_)),
                                   static_cast<std::uint32_t>(pos_)};
    if (call(kSysWrite, args) != 0) failed_ = true;  // bytes NOT written
    pos_ = 0;
    return !failed_;
}

bool File::write(const std::uint8_t* src, std::size_t n) {
    if (!open_ || failed_) return false;
    for (std::size_t k = 0; k < n; ++k) {
        if (pos_ == kBufferBytes && !flush()) return false;
        buf_[pos_++] = src[k];
    }
    return true;
}

bool File::close() {
    if (!open_) return false;
    const bool flushed = fill_ != 0 || flush();  // a file that was read has nothing to flush
    const std::uint32_t args[1] = {static_cast<std::uint32_t>(handle_)};
    const bool closed = call(kSysClose, args) == 0;
    open_ = false;
    return flushed && closed && !failed_;
}

}  // namespace qemu_mps2::semihost
