#include "core/time.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace evtrack {

int64_t SecToNs(double seconds) { return static_cast<int64_t>(std::llround(seconds * 1e9)); }

std::string FormatSec9(int64_t t_ns) {
  const bool neg = t_ns < 0;
  // Avoid overflow on INT64_MIN by working in unsigned.
  uint64_t a = neg ? (~static_cast<uint64_t>(t_ns) + 1) : static_cast<uint64_t>(t_ns);
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%s%llu.%09llu", neg ? "-" : "",
                static_cast<unsigned long long>(a / kNsPerSec),
                static_cast<unsigned long long>(a % kNsPerSec));
  return buf;
}

bool ParseSecToNs(const std::string& text, int64_t* t_ns) {
  size_t i = 0, n = text.size();
  while (i < n && (text[i] == ' ' || text[i] == '\t')) ++i;
  while (n > i && (text[n - 1] == ' ' || text[n - 1] == '\t' || text[n - 1] == '\r')) --n;
  if (i >= n) return false;
  const std::string s = text.substr(i, n - i);
  if (s.find_first_of("eE") != std::string::npos) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || !std::isfinite(v) || std::fabs(v) > 9e9) return false;  // int64 ns
    *t_ns = SecToNs(v);
    return true;
  }
  size_t k = 0;
  bool neg = false;
  if (s[k] == '+' || s[k] == '-') neg = (s[k++] == '-');
  uint64_t whole = 0, frac = 0;
  int whole_digits = 0, frac_digits = 0;
  while (k < s.size() && s[k] >= '0' && s[k] <= '9') {
    if (whole > 9000000000ULL) return false;  // > 9e9 s does not fit
    whole = whole * 10 + (s[k++] - '0');
    ++whole_digits;
  }
  bool round_up = false;
  if (k < s.size() && s[k] == '.') {
    ++k;
    while (k < s.size() && s[k] >= '0' && s[k] <= '9') {
      if (frac_digits < 9) {
        frac = frac * 10 + (s[k] - '0');
      } else if (frac_digits == 9) {
        round_up = s[k] >= '5';
      }
      ++frac_digits;
      ++k;
    }
  }
  if (k != s.size() || (whole_digits == 0 && frac_digits == 0)) return false;
  for (int d = frac_digits; d < 9; ++d) frac *= 10;
  int64_t v = static_cast<int64_t>(whole * kNsPerSec + frac + (round_up ? 1 : 0));
  *t_ns = neg ? -v : v;
  return true;
}

}  // namespace evtrack
