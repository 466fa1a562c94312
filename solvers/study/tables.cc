#include "solvers/study/tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

namespace evtrack {

namespace {

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

double Round1(double v) { return std::round(v * 10.0) / 10.0; }

double MeanOf(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// Sample standard deviation (n - 1); 0 for fewer than 2 values.
double StdOf(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = MeanOf(v);
  double s2 = 0;
  for (double x : v) s2 += (x - m) * (x - m);
  return std::sqrt(s2 / static_cast<double>(v.size() - 1));
}

std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string CellText(const AteCell& c, bool bold) {
  std::string s;
  const std::optional<double> m = c.Mean();
  if (m) {
    s = Fmt("%.1f", *m);
    if (bold) s = "**" + s + "**";
  } else if (c.finished == 0) {
    s = "-";
  } else {
    s = "failed";
  }
  if (c.failed > 0) s += " (" + std::to_string(c.failed) + " failed)";
  if (c.finished < c.trials)
    s += " [" + std::to_string(c.finished) + "/" + std::to_string(c.trials) + " runs]";
  return s;
}

std::string MdRow(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const std::string& c : cells) s += " " + c + " |";
  return s + "\n";
}

std::string MdRule(size_t n) {
  std::string s = "| --- |";
  for (size_t i = 1; i < n; ++i) s += " ---: |";
  return s + "\n";
}

}  // namespace

std::optional<double> AteCell::Mean() const {
  if (ate_cm.empty()) return std::nullopt;
  return MeanOf(ate_cm);
}

std::optional<double> AteCell::MeanAll() const {
  if (ate_all_cm.empty()) return std::nullopt;
  return MeanOf(ate_all_cm);
}

// How the runs got their map and recovered from a loss, in words.
static std::string DescribeRunKind(const std::vector<StudyRun>& results) {
  std::map<std::string, int> kinds;
  for (const StudyRun& r : results) {
    std::string k;
    if (r.map_source == "gt")
      k = "ground-truth map (`--map gt`)";
    else
      k = "closed loop (`--map " + r.map_source + "`)";
    k += r.reinit == "gt"
             ? ", restart from the ground-truth pose after a loss (tracking only)"
             : ", the last pose held after a loss (`--reinit map`, no ground truth after the first pose)";
    ++kinds[k];
  }
  std::string s;
  for (const auto& kv : kinds) s += (s.empty() ? "" : "; ") + kv.first;
  return s.empty() ? "no finished runs" : s;
}

double AteCell::Std() const { return StdOf(ate_cm); }

double AteCell::Median() const {
  if (ate_cm.empty()) return 0;
  std::vector<double> v = ate_cm;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<bool> TwoLowestMask(const std::vector<std::optional<double>>& values) {
  std::vector<double> shown;
  for (const auto& v : values)
    if (v) shown.push_back(Round1(*v));
  std::vector<bool> mask(values.size(), false);
  if (shown.empty()) return mask;
  std::sort(shown.begin(), shown.end());
  const double second = shown.size() >= 2 ? shown[1] : shown[0];
  for (size_t i = 0; i < values.size(); ++i) mask[i] = values[i] && Round1(*values[i]) <= second;
  return mask;
}

SweepTables BuildTables(const SweepConfig& config, const std::vector<StudyRun>& results) {
  SweepTables t;
  // Rows and columns in the sweep's order (a collected subset keeps it).
  for (const SweepSequence& s : config.sequences) t.rows.push_back(s.name);
  for (const SweepVariant& v : config.variants) {
    if (config.LambdaAppliesTo(v.name)) {
      for (double l : config.lambda_th) t.columns.push_back(v.name + "@lambda=" + FormatNumberLabel(l));
    } else {
      t.columns.push_back(v.name);
    }
  }
  std::map<std::string, size_t> ri, ci;
  for (size_t i = 0; i < t.rows.size(); ++i) ri[t.rows[i]] = i;
  for (size_t i = 0; i < t.columns.size(); ++i) ci[t.columns[i]] = i;
  t.cells.assign(t.rows.size(), std::vector<AteCell>(t.columns.size()));
  for (auto& row : t.cells)
    for (AteCell& c : row) c.trials = config.trials;

  // Per column pooled frame statistics for the time table.
  std::vector<FrameStats> pooled(t.columns.size());
  std::vector<Accumulator> rtf(t.columns.size());
  std::vector<std::vector<double>> lost_sum(t.rows.size(), std::vector<double>(t.columns.size(), 0.0));
  std::vector<std::vector<double>> rpe_sum = lost_sum, rot_sum = lost_sum;
  for (const StudyRun& r : results) {
    if (!ri.count(r.sequence) || !ci.count(r.column)) continue;
    const size_t i = ri[r.sequence], j = ci[r.column];
    AteCell& c = t.cells[i][j];
    ++c.finished;
    lost_sum[i][j] += static_cast<double>(r.stats.lost_frames);
    if (r.ate_all_evaluated) c.ate_all_cm.push_back(100.0 * r.ate_all_rmse_m);
    if (r.failed || !r.evaluated) {
      ++c.failed;
    } else {
      c.ate_cm.push_back(100.0 * r.errors.ate_rmse_m);
      if (r.errors.has_time_offset) {
        c.lag_ms.push_back(1000.0 * r.errors.time_offset.time_offset_s);
        c.ate_at_offset_cm.push_back(100.0 * r.errors.time_offset.ate_rmse_m_at_offset);
        if (r.errors.time_offset.at_bound) ++c.lag_at_bound;
      }
      rpe_sum[i][j] += 100.0 * r.errors.rpe_trans_rmse_m;
      rot_sum[i][j] += r.errors.rot_rmse_deg;
    }
    FrameStats& p = pooled[j];
    p.frames += r.stats.frames;
    p.lost_frames += r.stats.lost_frames;
    p.em_frames += r.stats.em_frames;
    p.solve_ms.Merge(r.stats.solve_ms);
    p.frame_ms.Merge(r.stats.frame_ms);
    p.ts_build_ms.Merge(r.stats.ts_build_ms);
    p.em_build_ms.Merge(r.stats.em_build_ms);
    p.degeneracy_ms.Merge(r.stats.degeneracy_ms);
    p.iterations.Merge(r.stats.iterations);
    if (r.realtime_factor > 0) rtf[j].Add(r.realtime_factor);
  }
  for (size_t i = 0; i < t.rows.size(); ++i)
    for (size_t j = 0; j < t.columns.size(); ++j) {
      AteCell& c = t.cells[i][j];
      if (c.finished) c.lost_frames_mean = lost_sum[i][j] / c.finished;
      if (!c.ate_cm.empty()) {
        c.rpe_trans_cm_mean = rpe_sum[i][j] / static_cast<double>(c.ate_cm.size());
        c.rot_deg_mean = rot_sum[i][j] / static_cast<double>(c.ate_cm.size());
      }
    }

  t.run_kind = DescribeRunKind(results);
  // table_ate.md
  {
    std::ostringstream md;
    md << "# Mean ATE [cm], sweep '" << config.name << "'\n\n"
       << "Translation RMSE after " << AlignmentMethodName(config.eval.align) << " alignment ("
       << AssociationRuleName(config.eval.assoc) << " association, max-dt "
       << FormatNumberLabel(config.eval.max_dt_s) << " s), mean over " << config.trials
       << " trial(s). The two lowest per row in bold.\n"
       << "\"(k failed)\": trials that lost more than "
       << FormatNumberLabel(100 * config.failed_lost_fraction)
       << "% of their frames (or gave no evaluable trajectory): counted, not averaged.\n"
       << "Runs: " << t.run_kind << ".\n\n"
       << "## ATE over the tracked frames (trajectory.txt)\n\n";
    std::vector<std::string> head = {"Sequence"};
    head.insert(head.end(), t.columns.begin(), t.columns.end());
    md << MdRow(head) << MdRule(head.size());
    for (size_t i = 0; i < t.rows.size(); ++i) {
      std::vector<std::optional<double>> means;
      for (const AteCell& c : t.cells[i]) means.push_back(c.Mean());
      const std::vector<bool> bold = TwoLowestMask(means);
      std::vector<std::string> row = {t.rows[i]};
      for (size_t j = 0; j < t.columns.size(); ++j) row.push_back(CellText(t.cells[i][j], bold[j]));
      md << MdRow(row);
    }
    // The same cells over every recorded frame (the held pose when lost) and the lost frames.
    md << "\n## ATE over all recorded frames (frames.csv, the held pose when lost) [cm]\n\n"
       << "Mean over every finished trial, failed ones included: a trial that drifts after a loss shows "
          "here.\n\n"
       << MdRow(head) << MdRule(head.size());
    for (size_t i = 0; i < t.rows.size(); ++i) {
      std::vector<std::string> row = {t.rows[i]};
      for (const AteCell& c : t.cells[i]) {
        const std::optional<double> m = c.MeanAll();
        row.push_back(m ? Fmt("%.1f", *m) : "-");
      }
      md << MdRow(row);
    }
    if (config.eval.fit_time_offset) {
      md << "\n## Lag [ms] (fitted time offset of the tracked frames)\n\n"
         << "The shift of the estimate's stamps that minimises its aligned ATE (ground truth interpolated; "
            "`evtrack eval --fit-time-offset`, search +-"
         << FormatNumberLabel(1000 * config.eval.time_offset.range_s) << " ms at "
         << FormatNumberLabel(1000 * config.eval.time_offset.resolution_s)
         << " ms). Positive: the poses lag the camera. Mean +- sample std over the non-failed trials; "
            "\"(k at bound)\": fits at an end of the range.\n\n"
         << MdRow(head) << MdRule(head.size());
      for (size_t i = 0; i < t.rows.size(); ++i) {
        std::vector<std::string> row = {t.rows[i]};
        for (const AteCell& c : t.cells[i]) {
          std::string cell = "-";
          if (!c.lag_ms.empty()) {
            cell = Fmt("%.1f", MeanOf(c.lag_ms));
            if (c.lag_ms.size() > 1) cell += " +- " + Fmt("%.1f", StdOf(c.lag_ms));
            if (c.lag_at_bound) cell += " (" + std::to_string(c.lag_at_bound) + " at bound)";
          }
          row.push_back(cell);
        }
        md << MdRow(row);
      }
      md << "\n## ATE at the fitted lag [cm]\n\n"
         << "Over the poses with ground truth at every offset of the range; the two lowest per row in "
            "bold.\n\n"
         << MdRow(head) << MdRule(head.size());
      for (size_t i = 0; i < t.rows.size(); ++i) {
        std::vector<std::optional<double>> means;
        for (const AteCell& c : t.cells[i])
          means.push_back(c.ate_at_offset_cm.empty() ? std::nullopt
                                                     : std::optional<double>(MeanOf(c.ate_at_offset_cm)));
        const std::vector<bool> bold = TwoLowestMask(means);
        std::vector<std::string> row = {t.rows[i]};
        for (size_t j = 0; j < means.size(); ++j) {
          std::string cell = means[j] ? Fmt("%.2f", *means[j]) : "-";
          if (bold[j]) cell = "**" + cell + "**";
          row.push_back(cell);
        }
        md << MdRow(row);
      }
    }
    md << "\n## Lost frames (mean per trial)\n\n" << MdRow(head) << MdRule(head.size());
    for (size_t i = 0; i < t.rows.size(); ++i) {
      std::vector<std::string> row = {t.rows[i]};
      for (const AteCell& c : t.cells[i]) row.push_back(c.finished ? Fmt("%.1f", c.lost_frames_mean) : "-");
      md << MdRow(row);
    }
    t.ate_md = md.str();
  }
  // table_ate.csv
  {
    std::ostringstream csv;
    csv << "sequence,column,trials,finished,failed_trials,ate_mean_cm,ate_std_cm,ate_median_cm,lost_frames_"
           "mean,rpe_trans_mean_cm,rot_rmse_mean_deg,ate_all_mean_cm,lag_mean_ms,lag_std_ms,lag_trials,"
           "lag_at_bound,ate_at_lag_mean_cm\n";
    for (size_t i = 0; i < t.rows.size(); ++i)
      for (size_t j = 0; j < t.columns.size(); ++j) {
        const AteCell& c = t.cells[i][j];
        const std::optional<double> m = c.Mean();
        csv << CsvCell(t.rows[i]) << ',' << CsvCell(t.columns[j]) << ',' << c.trials << ',' << c.finished
            << ',' << c.failed << ',' << (m ? Fmt("%.4f", *m) : "") << ',' << (m ? Fmt("%.4f", c.Std()) : "")
            << ',' << (m ? Fmt("%.4f", c.Median()) : "") << ',' << Fmt("%.2f", c.lost_frames_mean) << ','
            << (m ? Fmt("%.4f", c.rpe_trans_cm_mean) : "") << ',' << (m ? Fmt("%.4f", c.rot_deg_mean) : "")
            << ',' << (c.MeanAll() ? Fmt("%.4f", *c.MeanAll()) : "") << ','
            << (c.lag_ms.empty() ? "" : Fmt("%.4f", MeanOf(c.lag_ms))) << ','
            << (c.lag_ms.empty() ? "" : Fmt("%.4f", StdOf(c.lag_ms))) << ',' << c.lag_ms.size() << ','
            << c.lag_at_bound << ','
            << (c.ate_at_offset_cm.empty() ? "" : Fmt("%.4f", MeanOf(c.ate_at_offset_cm))) << '\n';
      }
    t.ate_csv = csv.str();
  }
  // table_lambda.md
  if (!config.lambda_th.empty()) {
    std::ostringstream md;
    md << "# Mean ATE [cm] for different lambda_th, sweep '" << config.name << "'\n\n"
       << "Mean over " << config.trials
       << " trial(s); the two lowest per row in bold; the last row counts the bold\n"
       << "cells of each column (\"count of the best score\").\n";
    for (const SweepVariant& v : config.variants) {
      if (!config.LambdaAppliesTo(v.name)) continue;
      md << "\n## " << v.name << "\n\n";
      std::vector<std::string> head = {"Sequence (lambda_th)"};
      std::vector<size_t> cols;
      for (double l : config.lambda_th) {
        head.push_back(FormatNumberLabel(l));
        cols.push_back(ci[v.name + "@lambda=" + FormatNumberLabel(l)]);
      }
      md << MdRow(head) << MdRule(head.size());
      std::vector<int> count(cols.size(), 0);
      for (size_t i = 0; i < t.rows.size(); ++i) {
        std::vector<std::optional<double>> means;
        for (size_t j : cols) means.push_back(t.cells[i][j].Mean());
        const std::vector<bool> bold = TwoLowestMask(means);
        std::vector<std::string> row = {t.rows[i]};
        for (size_t k = 0; k < cols.size(); ++k) {
          row.push_back(CellText(t.cells[i][cols[k]], bold[k]));
          count[k] += bold[k] ? 1 : 0;
        }
        md << MdRow(row);
      }
      const int best = count.empty() ? 0 : *std::max_element(count.begin(), count.end());
      std::vector<std::string> row = {"Count of best score"};
      for (int n : count)
        row.push_back(n == best && best > 0 ? "**" + std::to_string(n) + "**" : std::to_string(n));
      md << MdRow(row);
    }
    t.lambda_md = md.str();
  }
  // table_time.md
  {
    std::ostringstream md;
    md << "# Per-frame computation time [ms], sweep '" << config.name << "'\n\n"
       << "Mean +- sample std over every frame of every finished run. tracker = point sampling + problem\n"
       << "construction + Ceres solve; TS / EM creation and the degeneracy check over the frames where they "
          "ran;\n"
       << "frame = all of these.\n\n";
    std::vector<std::string> head = {"Time [ms]"};
    head.insert(head.end(), t.columns.begin(), t.columns.end());
    md << MdRow(head) << MdRule(head.size());
    auto pm = [](const Accumulator& a) {
      return a.n ? Fmt("%.2f", a.Mean()) + " +- " + Fmt("%.2f", a.Std()) : std::string("-");
    };
    struct Line {
      const char* label;
      std::function<std::string(size_t)> cell;
    };
    const std::vector<Line> lines = {
        {"tracker", [&](size_t j) { return pm(pooled[j].solve_ms); }},
        {"TS creation", [&](size_t j) { return pm(pooled[j].ts_build_ms); }},
        {"EM creation", [&](size_t j) { return pm(pooled[j].em_build_ms); }},
        {"degeneracy check", [&](size_t j) { return pm(pooled[j].degeneracy_ms); }},
        {"whole frame", [&](size_t j) { return pm(pooled[j].frame_ms); }},
        {"iterations / frame",
         [&](size_t j) { return pooled[j].iterations.n ? Fmt("%.2f", pooled[j].iterations.Mean()) : "-"; }},
        {"frames on EM [%]",
         [&](size_t j) {
           return pooled[j].frames ? Fmt("%.1f", 100.0 * static_cast<double>(pooled[j].em_frames) /
                                                     static_cast<double>(pooled[j].frames))
                                   : "-";
         }},
        {"frames", [&](size_t j) { return std::to_string(pooled[j].frames); }},
        {"realtime factor", [&](size_t j) { return rtf[j].n ? Fmt("%.2f", rtf[j].Mean()) : "-"; }},
    };
    for (const Line& l : lines) {
      std::vector<std::string> row = {l.label};
      for (size_t j = 0; j < t.columns.size(); ++j) row.push_back(l.cell(j));
      md << MdRow(row);
    }
    t.time_md = md.str();
  }
  return t;
}

Status WriteTables(const SweepTables& t, const std::string& out_dir) {
  EVTRACK_RETURN_IF_ERROR(WriteFileAtomic(out_dir + "/table_ate.md", t.ate_md));
  EVTRACK_RETURN_IF_ERROR(WriteFileAtomic(out_dir + "/table_ate.csv", t.ate_csv));
  EVTRACK_RETURN_IF_ERROR(WriteFileAtomic(out_dir + "/table_time.md", t.time_md));
  if (!t.lambda_md.empty())
    EVTRACK_RETURN_IF_ERROR(WriteFileAtomic(out_dir + "/table_lambda.md", t.lambda_md));
  return Status::Ok();
}

}  // namespace evtrack
