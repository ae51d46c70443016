#include "experiments/checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <string_view>

#include "core/errors.h"
#include "core/random.h"
#include "core/text_io.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using core::InvalidInput;
constexpr const char* kStateMagic = "viomc-setting-state 2";
/// Version 1 (before the checksum) is still read.
constexpr const char* kStateMagicV1 = "viomc-setting-state 1";

/// The checksum of a checkpoint's text before its last line: FNV-1a 64, 16 hex digits.
std::string Checksum(std::string_view body) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(core::Fnv1a64(body)));
  return hex;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

/// Splits "KEY VALUE" and checks the key.
std::string Field(const std::string& line, const std::string& key, const std::string& where) {
  if (line.rfind(key + " ", 0) != 0 && line != key) {
    throw InvalidInput(where + ": expected '" + key + "', found '" + line.substr(0, 40) + "'");
  }
  return line.size() > key.size() ? line.substr(key.size() + 1) : std::string();
}

/// A trial number, in [0, 1000000) like --trials.
int TrialNumber(std::string_view text, const std::string& where) {
  const long long t = core::ParseInteger(text, where, "trial");
  if (t < 0 || t >= 1000000) {
    throw InvalidInput(where + ": trial " + std::to_string(t) + " is not in [0, 999999]");
  }
  return static_cast<int>(t);
}

/// A checkpoint's row: estimator, trial, the metric fields, wall time.
std::string RowStateLine(const TrialRow& r) {
  std::string s = r.estimator + ",";
  core::AppendNumber(&s, static_cast<long long>(r.trial));
  AppendMetricFields(r.metrics, &s);
  s += ',';
  core::AppendNumber(&s, r.metrics.wall_time_s);
  return s;
}

TrialRow ParseRowStateLine(const std::string& line, const std::string& where) {
  const auto f = core::SplitFields(line, ',');
  const size_t fields = MetricFieldCount() + 3;
  if (f.size() != fields) {
    throw InvalidInput(where + ": a row needs " + std::to_string(fields) + " fields");
  }
  TrialRow r;
  r.estimator = std::string(f[0]);
  r.trial = TrialNumber(f[1], where);
  ParseMetricFields(f, 2, where, &r.metrics);
  r.metrics.wall_time_s = ParseMetricNumber(f.back(), where);
  return r;
}

/// Every trial done has exactly one row per estimator, and every row belongs to a trial done.
void CheckRowsMatchTrials(const SettingResults& r, const std::string& where) {
  std::set<std::pair<std::string, int>> seen;
  for (const TrialRow& row : r.rows) {
    EstimatorPosition(r.estimators, row.estimator, where);
    if (!r.trials_done.count(row.trial)) {
      throw InvalidInput(where + ": a row of trial " + std::to_string(row.trial) +
                         ", which is not in the trials line");
    }
    if (!seen.emplace(row.estimator, row.trial).second) {
      throw InvalidInput(where + ": two rows of " + row.estimator + " trial " +
                         std::to_string(row.trial));
    }
  }
  if (seen.size() != r.trials_done.size() * r.estimators.size()) {
    throw InvalidInput(where + ": " + std::to_string(r.trials_done.size()) + " trials of " +
                       std::to_string(r.estimators.size()) + " estimators need " +
                       std::to_string(r.trials_done.size() * r.estimators.size()) +
                       " rows, found " + std::to_string(seen.size()));
  }
}

}  // namespace

int EstimatorPosition(const std::vector<std::string>& estimators, const std::string& name,
                      const std::string& where) {
  const auto it = std::find(estimators.begin(), estimators.end(), name);
  if (it == estimators.end()) throw InvalidInput(where + ": unknown estimator '" + name + "'");
  return static_cast<int>(it - estimators.begin());
}

void SettingResults::Merge(const SettingResults& other, const std::string& where) {
  if (other.estimators != estimators) throw InvalidInput(where + ": different estimators");
  for (int t : other.trials_done) {
    if (trials_done.count(t)) {
      throw InvalidInput(where + ": trial " + std::to_string(t) + " of setting " +
                         std::to_string(setting_index) + " is already in another shard");
    }
  }
  trials_done.insert(other.trials_done.begin(), other.trials_done.end());
  rows.insert(rows.end(), other.rows.begin(), other.rows.end());
  sums.resize(estimators.size());
  for (size_t e = 0; e < other.sums.size(); ++e) sums[e].Add(other.sums[e]);
}

std::string SerializeSettingResults(const SettingResults& results) {
  std::string out = std::string(kStateMagic) + "\nsetting " + std::to_string(results.setting_index);
  out += "\nestimators ";
  for (size_t i = 0; i < results.estimators.size(); ++i) {
    out += (i ? "," : "") + results.estimators[i];
  }
  out += "\ntrials";
  for (int t : results.trials_done) out += " " + std::to_string(t);
  out += "\nrows " + std::to_string(results.rows.size()) + "\n";
  std::vector<TrialRow> rows = results.rows;
  std::sort(rows.begin(), rows.end(), [&](const TrialRow& a, const TrialRow& b) {
    const int ea = EstimatorPosition(results.estimators, a.estimator, "state");
    const int eb = EstimatorPosition(results.estimators, b.estimator, "state");
    return std::tie(ea, a.trial) < std::tie(eb, b.trial);
  });
  for (const TrialRow& r : rows) out += RowStateLine(r) + "\n";
  for (size_t e = 0; e < results.estimators.size(); ++e) {
    const ExactSums empty;
    const ExactSums& s = e < results.sums.size() ? results.sums[e] : empty;
    out += "sums " + results.estimators[e] + " " + std::to_string(s.frames.size()) + "\n";
    for (const FrameSums& f : s.frames) out += FrameSumsText(f) + "\n";
  }
  return out + "end " + Checksum(out) + "\n";
}

SettingResults ParseSettingResults(const std::string& text, const std::string& where) {
  const std::vector<std::string> lines = Lines(text);
  size_t i = 0;
  auto next = [&]() -> const std::string& {
    if (i >= lines.size()) throw InvalidInput(where + ": truncated");
    return lines[i++];
  };
  const std::string& magic = next();
  const bool v1 = magic == kStateMagicV1;
  if (magic != kStateMagic && !v1) {
    throw InvalidInput(where + ": not a viomc setting checkpoint");
  }
  std::string end_line = "end";
  if (!v1) {
    // The last line is "end CHECKSUM" over everything before it: an edit or a cut that still
    // parses is caught here.
    const size_t last = text.size() > 1 ? text.rfind('\n', text.size() - 2) : std::string::npos;
    const std::string_view body = std::string_view(text).substr(0, last + 1);
    end_line = "end " + Checksum(body);
    if (last == std::string::npos || text.back() != '\n' ||
        text.compare(last + 1, std::string::npos, end_line + "\n") != 0) {
      throw InvalidInput(where +
                         ": checksum mismatch: the file was changed or cut after viomc wrote it "
                         "(remove it to run that setting's trials again)");
    }
  }
  SettingResults r;
  const long long setting = core::ParseInteger(Field(next(), "setting", where), where, "setting");
  if (setting < 0 || setting > 1000000) throw InvalidInput(where + ": setting out of range");
  r.setting_index = static_cast<int>(setting);
  // The split fields view these strings, so they must outlive the loops.
  const std::string estimators_line = Field(next(), "estimators", where);
  for (auto name : core::SplitFields(estimators_line, ',')) {
    core::CheckSafeName(name, where, "estimator");
    r.estimators.emplace_back(name);
  }
  const std::string trials_line = Field(next(), "trials", where);
  for (auto t : core::SplitFields(trials_line, 0)) {
    r.trials_done.insert(TrialNumber(t, where));
  }
  const long long rows = core::ParseInteger(Field(next(), "rows", where), where, "rows");
  for (long long k = 0; k < rows; ++k) r.rows.push_back(ParseRowStateLine(next(), where));
  for (const std::string& name : r.estimators) {
    const std::string sums_line = Field(next(), "sums", where);
    const auto f = core::SplitFields(sums_line, ' ');
    if (f.size() != 2 || f[0] != name) throw InvalidInput(where + ": expected sums of " + name);
    const long long frames = core::ParseInteger(f[1], where, "frames");
    ExactSums s;
    for (long long k = 0; k < frames; ++k) s.frames.push_back(ParseFrameSums(next(), where));
    r.sums.push_back(std::move(s));
  }
  if (next() != end_line) throw InvalidInput(where + ": missing end");
  if (i != lines.size()) throw InvalidInput(where + ": text after end");
  CheckRowsMatchTrials(r, where);
  return r;
}

std::string SettingStatePath(const std::string& dir, int setting_index) {
  return dir + "/state/setting-" + std::to_string(setting_index) + ".txt";
}

SettingResults LoadSettingResults(const std::string& dir, int setting_index,
                                  const std::vector<std::string>& estimators) {
  const std::string path = SettingStatePath(dir, setting_index);
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    SettingResults empty;
    empty.setting_index = setting_index;
    empty.estimators = estimators;
    empty.sums.resize(estimators.size());
    return empty;
  }
  SettingResults r = ParseSettingResults(core::ReadFile(path), path);
  if (r.setting_index != setting_index || r.estimators != estimators) {
    throw InvalidInput(path + ": belongs to another setting or estimator list");
  }
  return r;
}

}  // namespace viomc::experiments
