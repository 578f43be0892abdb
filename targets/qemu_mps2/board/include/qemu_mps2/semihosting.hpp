#pragma once
// Arm semihosting (Arm "Semihosting for AArch32 and AArch64", v2.0): BKPT 0xAB with the
// operation in r0 and a parameter block in r1. QEMU answers with
// `-semihosting-config enable=on,target=native`, relative file names from its working
// directory. Buffered files so one replay costs a few hundred traps, not one per byte.
#include <cstddef>
#include <cstdint>

#include "replay/byte_stream.hpp"

namespace qemu_mps2::semihost {

constexpr std::uint32_t kSysOpen = 0x01;
constexpr std::uint32_t kSysClose = 0x02;
constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysWrite = 0x05;
constexpr std::uint32_t kSysRead = 0x06;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;

constexpr std::uint32_t kModeReadBinary = 1;   ///< fopen "rb"
constexpr std::uint32_t kModeWriteBinary = 5;  ///< fopen "wb"

std::int32_t call(std::uint32_t op, const void* args);
/// NUL-terminated text to QEMU's stdout.
void write0(const char* text);
/// Ends QEMU with `code` as its exit status (SYS_EXIT_EXTENDED).
[[noreturn]] void exit(std::uint32_t code);

/// One host file. read() and write() are buffered; close() flushes.
class File final : public fleet::replay::ByteSource, public fleet::replay::ByteSink {
public:
    static constexpr std::size_t kBufferBytes = 4096;

    /// `buffer` (kBufferBytes) must outlive the file; kept apart so that it lives in .bss
    /// (a File itself has a vtable pointer, so it is initialised data).
    explicit constexpr File(std::uint8_t* buffer) : buf_(buffer) {}

    bool open(const char* name, std::uint32_t mode);
    bool is_open() const { return open_; }
    std::size_t read(std::uint8_t* dst, std::size_t n) override;
    bool write(const std::uint8_t* src, std::size_t n) override;
    bool flush();
    bool close();

private:
    std::uint8_t* buf_;
    std::int32_t handle_ = 0;
    bool open_ = false;
    bool failed_ = false;
    std::size_t pos_ = 0;   ///< read: next byte; write: bytes held
    std::size_t fill_ = 0;  ///< read: bytes in the buffer
};

}  // namespace qemu_mps2::semihost
