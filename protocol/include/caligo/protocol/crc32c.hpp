// CRC-32C (Castagnoli): reflected polynomial 0x82F63B78, initial value and final XOR 0xFFFFFFFF
// (iSCSI, RFC 3720, appendix B.4). The SSE4.2 instruction where the CPU has it, else
// slicing-by-8 tables; both give the same value for every input.
#pragma once

#include <cstdint>
#include <span>

namespace caligo::protocol {

// The CRC of `bytes`, continuing from `crc` (the value a previous call returned; 0 to start).
std::uint32_t crc32c(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);
// The table form alone (for tests and for CPUs without SSE4.2).
std::uint32_t crc32c_portable(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);

}  // namespace caligo::protocol
