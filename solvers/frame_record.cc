#include "solvers/frame_record.h"

#include <algorithm>
#include <cstdio>

#include "core/time.h"

namespace evtrack {

namespace {
std::string NoCommas(std::string s) {
  std::replace(s.begin(), s.end(), ',', ';');
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}
std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}
}  // namespace

void WriteFrameCsvHeader(std::ostream& out) {
  out << "t,representation,lambda_mode,lambda,lambda_canonical,lambda_esvo,iterations,cost_initial,"
         "cost_final,points_map,points_sampled,points_valid,points_inlier,ts_build_ms,em_build_ms,"
         "degeneracy_ms,solve_ms,termination,lost,lost_reason\n";
}

void WriteFrameCsvRow(const FrameRecord& r, std::ostream& out) {
  out << FormatSec9(r.t_ns) << ',' << NoCommas(r.representation) << ',' << NoCommas(r.lambda_mode) << ','
      << Num(r.lambda) << ',' << Num(r.lambda_canonical) << ',' << Num(r.lambda_esvo) << ',' << r.iterations
      << ',' << Num(r.cost_initial) << ',' << Num(r.cost_final) << ',' << r.points_map << ','
      << r.points_sampled << ',' << r.points_valid << ',' << r.points_inlier << ',' << Num(r.ts_build_ms)
      << ',' << Num(r.em_build_ms) << ',' << Num(r.degeneracy_ms) << ',' << Num(r.solve_ms) << ','
      << NoCommas(r.termination) << ',' << (r.lost ? 1 : 0) << ',' << NoCommas(r.lost_reason) << '\n';
}

}  // namespace evtrack
