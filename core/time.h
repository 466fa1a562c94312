#pragma once
// Time inside the library is int64_t nanoseconds (`t_ns`). Text files hold
// seconds with exactly 9 decimals so that epoch-scale stamps keep every
// nanosecond; float-second sources are rounded to the nearest ns once.
#include <cstdint>
#include <string>

namespace evtrack {

constexpr int64_t kNsPerSec = 1000000000LL;
constexpr int64_t kNsPerMs = 1000000LL;
constexpr int64_t kNsPerUs = 1000LL;

inline double NsToSec(int64_t t_ns) { return static_cast<double>(t_ns) * 1e-9; }
// Rounds to the nearest nanosecond (ties away from zero).
int64_t SecToNs(double seconds);

// "1403636579.758555000" (exactly 9 decimals, sign if negative).
std::string FormatSec9(int64_t t_ns);
// Parses a decimal number of seconds exactly (no float rounding for up to 9
// decimals; more decimals are rounded to the nearest ns; exponents accepted
// but go through double). Returns false on anything that is not a number.
bool ParseSecToNs(const std::string& text, int64_t* t_ns);

}  // namespace evtrack
