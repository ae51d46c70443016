// `viomc report` end to end: bad input, the figures of a tiny sweep as valid PNG and SVG, the page
// rendered in headless Chromium with every figure loaded, and sweeps that lack an estimator or a
// setting still reporting what is missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/experiments/run_viomc.h"
#include "tests/testing/files.h"

namespace viomc {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::RunResult;
using testing::RunViomc;
using testing::TempPath;

/// Runs a shell command; its exit status and stdout.
RunResult Shell(const std::string& command) {
  const std::string out = TempPath("shell_out.txt");
  const int status = std::system((command + " > " + out + " 2>&1").c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out);
  return r;
}

size_t Lines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

/// A tiny sweep (all estimators unless given) and its report, made once per test program run.
struct TinyReport {
  std::string sweep, report;
};

TinyReport MakeTinyReport(const std::string& name, const std::string& estimators) {
  TinyReport r{TempPath(name + "-sweep"), TempPath(name + "-report")};
  const RunResult sweep = RunViomc(
      "sweep --preset tiny --trials 3 --duration 4 --jobs 2 "
      "--progress quiet" +
      (estimators.empty() ? "" : " --estimators " + estimators) + " --out " + r.sweep);
  EXPECT_EQ(sweep.exit_code, 0) << sweep.err;
  return r;
}

uint32_t BigEndian32(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

TEST(ReportCommand, FolderThatIsNotASweepIsOneLineAndExitTwo) {
  const std::string not_sweep = TempPath("not-a-sweep"), out = TempPath("not-a-sweep-report");
  fs::create_directories(not_sweep);
  std::ofstream(not_sweep + "/trials.csv") << "setting\n";
  for (const std::string& in : {not_sweep, TempPath("does-not-exist")}) {
    const RunResult r = RunViomc("report --in " + in + " --out " + out);
    EXPECT_EQ(r.exit_code, 2) << in;
    EXPECT_EQ(Lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("--in"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "no output folder for bad input";
  }
  const RunResult no_in = RunViomc("report --out " + out);
  EXPECT_EQ(no_in.exit_code, 2);
  EXPECT_EQ(Lines(no_in.err), 1u) << no_in.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReportCommand, RefusesAnOutputFolderThatHoldsSomething) {
  const TinyReport tiny = MakeTinyReport("refuse", "ekf");
  fs::create_directories(tiny.report);
  std::ofstream(tiny.report + "/keep.txt") << "mine\n";
  const RunResult r = RunViomc("report --in " + tiny.sweep + " --out " + tiny.report);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(Lines(r.err), 1u) << r.err;
  EXPECT_EQ(ReadText(tiny.report + "/keep.txt"), "mine\n");
}

TEST(ReportCommand, TinySweepFiguresAreValidPngAndSvgAndThePageLoadsThemInChromium) {
  const TinyReport tiny = MakeTinyReport("full", "");
  const RunResult r = RunViomc("report --in " + tiny.sweep + " --out " + tiny.report);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("index.html"), std::string::npos) << r.out;

  // Every figure of the tiny preset (noise, drift, attribution) exists in both formats.
  std::vector<std::string> expected = {"trajectory", "attribution-means"};
  for (const char* experiment : {"noise", "drift", "attribution"}) {
    for (const char* metric : {"ate", "rpe", "cov", "scale", "nees"}) {
      expected.push_back(std::string(experiment) + "-" + metric);
    }
  }
  const fs::path figures = fs::path(tiny.report) / "figures";
  std::vector<std::string> svgs;
  for (const std::string& name : expected) {
    const fs::path png = figures / (name + ".png"), svg = figures / (name + ".svg");
    ASSERT_TRUE(fs::exists(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    const std::string bytes = ReadText(png);
    ASSERT_GT(bytes.size(), 33u) << png;
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
    EXPECT_EQ(bytes.substr(12, 4), "IHDR") << png;
    // At 200 dpi even the smallest figure (6.5 x 3.6 in) is well over 600 x 400 pixels.
    EXPECT_GT(BigEndian32(bytes, 16), 600u) << png;
    EXPECT_GT(BigEndian32(bytes, 20), 400u) << png;
    svgs.push_back(svg.string());
  }
  // SVG: parses as XML with an <svg> root (Python's standard library parser).
  std::string check =
      "/usr/bin/python3 -c 'import sys, xml.etree.ElementTree as E\n"
      "bad = [p for p in sys.argv[1:] if E.parse(p).getroot().tag != \"{http://www.w3.org/2000/"
      "svg}svg\"]\n"
      "print(bad); sys.exit(1 if bad else 0)'";
  for (const std::string& s : svgs) check += " " + s;
  const RunResult xml = Shell(check);
  EXPECT_EQ(xml.exit_code, 0) << xml.out;

  const std::string page = ReadText(fs::path(tiny.report) / "index.html");
  const std::string markdown = ReadText(fs::path(tiny.report) / "report.md");
  for (const std::string* text : {&page, &markdown}) {
    EXPECT_NE(text->find("Findings"), std::string::npos);
    EXPECT_NE(text->find("Benchmark"), std::string::npos);
    EXPECT_NE(text->find("not tested in this sweep"), std::string::npos)
        << "the tiny preset has no noise-inflated setting";
  }

  // Headless Chromium: every <img> decoded (naturalWidth > 0) after load, findings present.
  if (Shell("command -v chromium").exit_code != 0) {
    if (getuid() != 0) GTEST_SKIP() << "chromium is missing and this is not root to install it";
    const RunResult install = Shell(
        "DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y "
        "--no-install-recommends chromium || (apt-get -o DPkg::Lock::Timeout=600 update && "
        "DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 install -y "
        "--no-install-recommends chromium)");
    ASSERT_EQ(install.exit_code, 0) << install.out;
  }
  const std::string profile = TempPath("chromium-profile");
  fs::create_directories(profile);
  const std::string dom_file = TempPath("dom.html");
  const int status = std::system(
      ("timeout 300 chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
       "--no-first-run --disable-component-update --disable-sync --virtual-time-budget=10000 "
       "--user-data-dir=" +
       profile + " --dump-dom file://" + fs::absolute(tiny.report).string() + "/index.html > " +
       dom_file + " 2> /dev/null")
          .c_str());
  ASSERT_EQ(status, 0);
  const std::string dom = ReadText(dom_file);
  const size_t images = [&] {
    size_t n = 0;
    for (size_t at = dom.find("<img"); at != std::string::npos; at = dom.find("<img", at + 1)) ++n;
    return n;
  }();
  EXPECT_GE(images, expected.size());
  const std::string loaded = "data-loaded=\"" + std::to_string(images) + "\" data-total=\"" +
                             std::to_string(images) + "\"";
  EXPECT_NE(dom.find(loaded), std::string::npos)
      << "not every figure loaded: "
      << dom.substr(
             dom.find("figures-loaded") == std::string::npos ? 0 : dom.find("figures-loaded"), 200);
  EXPECT_NE(dom.find("id=\"findings\""), std::string::npos);
  EXPECT_NE(dom.find("P(ATE &gt; 2 x mean ATE) exceeds 1 in 100"), std::string::npos);
}

TEST(ReportCommand, OneEstimatorAndAMissingSettingStillRenderAndSayWhatIsMissing) {
  const TinyReport tiny = MakeTinyReport("partial", "ekf");
  // Make the sweep incomplete as a killed one is: the drift setting has no checkpoint.
  ASSERT_TRUE(fs::remove(fs::path(tiny.sweep) / "state" / "setting-101.txt"));
  const RunResult r = RunViomc("report --in " + tiny.sweep + " --out " + tiny.report);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page = ReadText(fs::path(tiny.report) / "index.html");
  const std::string markdown = ReadText(fs::path(tiny.report) / "report.md");
  for (const std::string* text : {&page, &markdown}) {
    EXPECT_NE(text->find("What is missing"), std::string::npos);
    EXPECT_NE(text->find("tiny-drift-b0.05-a0.5: no trials"), std::string::npos);
    EXPECT_NE(text->find("Estimators not in this sweep"), std::string::npos);
    EXPECT_NE(text->find("not tested in this sweep"), std::string::npos);
  }
  EXPECT_TRUE(fs::exists(fs::path(tiny.report) / "figures" / "noise-ate.png"));
  EXPECT_FALSE(fs::exists(fs::path(tiny.report) / "figures" / "drift-ate.png"))
      << "no drift trials, no drift figure";
}

TEST(ReportCommand, AnInterruptedSweepRendersWithTheTrialsItHas) {
  const std::string sweep = TempPath("stopped-sweep"), report = TempPath("stopped-report");
  // Ctrl-C after the first checkpoint: the sweep stops with exit 130 and a resumable folder.
  const RunResult r = Shell(std::string(VIOMC_BINARY) +
                            " sweep --preset tiny --estimators ekf --trials 40 --duration 4 "
                            "--jobs 1 --checkpoint-interval 0.2 --progress quiet --out " +
                            sweep + " & pid=$!; sleep 4; kill -INT $pid; wait $pid; echo rc=$?");
  ASSERT_NE(r.out.find("rc=130"), std::string::npos) << r.out;
  const RunResult rep = RunViomc("report --in " + sweep + " --out " + report);
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const std::string markdown = ReadText(fs::path(report) / "report.md");
  EXPECT_NE(markdown.find("the sweep is incomplete"), std::string::npos) << markdown;
  EXPECT_TRUE(fs::exists(fs::path(report) / "index.html"));
}

// A variant is reported as an estimator of its own, and its per-trial differences from the
// baseline (the same trials) are the mean and interval report_data.json carries. A baseline the
// sweep did not run is one line, exit 2 and no folder.
TEST(ReportCommand, PairedDifferencesAgainstTheBaselineAreThoseOfTheTrials) {
  const std::string sweep = TempPath("paired-sweep"), report = TempPath("paired-report");
  const RunResult ran = RunViomc(
      "sweep --preset tiny --trials 3 --duration 3 --jobs 2 --progress quiet --estimators "
      "ekf,ekf-few --variant ekf-few=ekf:ekf.max-features=8 --out " +
      sweep);
  ASSERT_EQ(ran.exit_code, 0) << ran.err;
  const RunResult bad = RunViomc("report --in " + sweep + " --baseline swf --out " + report);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(Lines(bad.err), 1u) << bad.err;
  EXPECT_NE(bad.err.find("--baseline: 'swf' is not an estimator of this sweep (it ran ekf or "
                         "ekf-few)"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(report));

  const RunResult r = RunViomc("report --in " + sweep + " --baseline ekf --out " + report);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json data = nlohmann::json::parse(ReadText(report + "/report_data.json"));
  EXPECT_EQ(data["baseline"], "ekf");
  int compared = 0;
  for (const auto& s : data["settings"]) {
    const auto& base = s["estimators"]["ekf"]["trials"];
    const auto& few = s["estimators"]["ekf-few"]["trials"];
    ASSERT_EQ(base.size(), few.size());
    EXPECT_FALSE(s["paired"].contains("ekf"));  // the baseline is not compared with itself
    for (const char* metric : {"ate_se3_rmse", "nees_pose_mean"}) {
      double sum = 0.0;
      int n = 0;
      for (size_t t = 0; t < base.size(); ++t) {
        if (base[t]["diverged"] || few[t]["diverged"]) continue;
        ASSERT_EQ(base[t]["trial"], few[t]["trial"]);
        sum += few[t][metric].get<double>() - base[t][metric].get<double>();
        ++n;
      }
      const auto& d = s["paired"]["ekf-few"][metric];
      ASSERT_EQ(d["count"], n) << s["name"] << " " << metric;
      if (n == 0) continue;
      const double mean = d["mean"].get<double>();
      EXPECT_NEAR(mean, sum / n, 1e-12 * std::max(1.0, std::abs(mean))) << metric;
      if (n >= 2) {
        EXPECT_LE(d["lower"].get<double>(), mean);
        EXPECT_GE(d["upper"].get<double>(), mean);
      }
      ++compared;
    }
  }
  EXPECT_GE(compared, 4);
  const std::string md = ReadText(report + "/report.md");
  EXPECT_NE(md.find("## Paired differences against ekf"), std::string::npos);
  EXPECT_NE(md.find("| variant ekf-few | ekf with max-features=8 |"), std::string::npos);
}

/// The rows of a CSV file, split at commas (header included).
std::vector<std::vector<std::string>> CsvRows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadText(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::istringstream fin(line);
    for (std::string f; std::getline(fin, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

/// Per frame tr(S(t)) / N(t) of the 3x3 block at `offset` (0 rotation, 3 position) from a
/// stats/SETTING.ESTIMATOR.csv file, whose S entries are integers in units of 2^-72.
std::vector<double> SecondMomentTraces(const std::string& path, int offset) {
  const auto rows = CsvRows(path);
  std::vector<size_t> columns;
  for (int i = offset; i < offset + 3; ++i) {
    const std::string name = "S_" + std::to_string(i) + "_" + std::to_string(i);
    columns.push_back(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
  }
  const size_t count = std::find(rows[0].begin(), rows[0].end(), "count") - rows[0].begin();
  std::vector<double> out;
  for (size_t r = 1; r < rows.size(); ++r) {
    long double trace = 0;
    for (size_t c : columns) trace += std::stold(rows[r].at(c));
    out.push_back(static_cast<double>(trace / std::ldexp(1.0L, 72)) / std::stod(rows[r].at(count)));
  }
  return out;
}

// What the efficiency is made of: `sweep --bound` writes each white-noise setting's bound per
// frame (bound/SETTING.csv), and the report carries that bound and, per estimator, the per-frame
// sample second moments tr(S / N) of the rotation and position errors, read here independently
// from stats/; the batch is held to the smoothing bound, the EKF to the filtering one, and the
// settings with drift or misattribution have none. The pose efficiency in the table is that of
// the files. A malformed bound file is one line naming file:line and exit 2; a folder whose
// bound.csv has no bound/ (written before) or that has no bound.csv still reports, saying why.
TEST(ReportCommand, TheEfficiencyIsThatOfTheSweepsBoundAndStatsFiles) {
  const std::string sweep = TempPath("bound-sweep"), report = TempPath("bound-report");
  const RunResult ran = RunViomc(
      "sweep --preset tiny --trials 2 --duration 2 --jobs 2 --progress quiet --estimators "
      "ekf,batch --bound --out " +
      sweep);
  ASSERT_EQ(ran.exit_code, 0) << ran.err;
  const std::string bound_file = sweep + "/bound/tiny-noise-p1.csv";
  ASSERT_TRUE(fs::exists(bound_file));
  const auto summary = CsvRows(sweep + "/bound.csv");
  ASSERT_EQ(summary.size(), 2u) << "one white-noise setting in tiny";
  EXPECT_EQ(summary[1][0], "tiny-noise-p1");

  const RunResult r = RunViomc("report --in " + sweep + " --out " + report);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json data = nlohmann::json::parse(ReadText(report + "/report_data.json"));
  EXPECT_EQ(data["bound_note"], "");
  // The bound file's traces by kind, frame = t / 40 ms.
  std::map<std::string, std::vector<std::pair<int64_t, std::array<double, 2>>>> file;
  for (const auto& row : CsvRows(bound_file)) {
    if (row[0] == "t_s") continue;
    file[row[1]].push_back(
        {std::llround(std::stod(row[0]) / 0.04), {std::stod(row[8]), std::stod(row[9])}});
  }
  ASSERT_EQ(file["smoothing"].size(), 51u);  // frames 0 .. 50 of 2 s
  ASSERT_GE(file["filtering"].size(), 4u);   // every 0.5 s
  int bounded = 0;
  for (const auto& s : data["settings"]) {
    const std::string name = s["name"];
    if (name != "tiny-noise-p1") {
      EXPECT_TRUE(s["bound"].is_null()) << name;
      EXPECT_FALSE(s["estimators"]["ekf"].contains("second_moment_trace_pos")) << name;
      continue;
    }
    ++bounded;
    for (const auto& [kind, rows] : file) {
      const auto& b = s["bound"][kind];
      ASSERT_EQ(b["frame"].size(), rows.size()) << kind;
      for (size_t i = 0; i < rows.size(); ++i) {
        EXPECT_EQ(b["frame"][i].get<int64_t>(), rows[i].first);
        EXPECT_EQ(b["trace_rot"][i].get<double>(), rows[i].second[0]);
        EXPECT_EQ(b["trace_pos"][i].get<double>(), rows[i].second[1]);
      }
    }
    for (const char* est : {"ekf", "batch"}) {
      const auto& e = s["estimators"][est];
      EXPECT_EQ(e["bound_kind"], std::string(est) == "batch" ? "smoothing" : "filtering");
      const std::string stats = sweep + "/stats/tiny-noise-p1." + est + ".csv";
      for (const auto& [key, offset] : {std::pair<const char*, int>{"second_moment_trace_rot", 0},
                                        {"second_moment_trace_pos", 3}}) {
        const std::vector<double> expected = SecondMomentTraces(stats, offset);
        ASSERT_EQ(e[key].size(), expected.size()) << est << " " << key;
        for (size_t f = 0; f < expected.size(); ++f) {
          EXPECT_NEAR(e[key][f].get<double>(), expected[f], 1e-12 * expected[f]) << est << f;
        }
      }
    }
    // The EKF's pose efficiency over the filtering frames, from the files alone.
    const auto trace_rot = SecondMomentTraces(sweep + "/stats/tiny-noise-p1.ekf.csv", 0);
    const auto trace_pos = SecondMomentTraces(sweep + "/stats/tiny-noise-p1.ekf.csv", 3);
    double sample = 0.0, limit = 0.0;
    for (const auto& [frame, traces] : file["filtering"]) {
      sample += trace_rot.at(frame) + trace_pos.at(frame);
      limit += traces[0] + traces[1];
    }
    char row[200];
    std::snprintf(row, sizeof(row), "| tiny-noise-p1 | 1 | 1 | ekf | filtering | %zu |",
                  file["filtering"].size());
    const std::string md = ReadText(report + "/report.md");
    const size_t at = md.find(row);
    ASSERT_NE(at, std::string::npos) << md;
    const std::string line = md.substr(at, md.find('\n', at) - at);
    char efficiency[32];
    std::snprintf(efficiency, sizeof(efficiency), "| %.3g |", sample / limit);
    EXPECT_NE(line.find(efficiency), std::string::npos) << line << " lacks " << efficiency;
    EXPECT_NE(md.find("**Finding.** Nearest the Cramer-Rao bound: "), std::string::npos);
    EXPECT_NE(md.find("Drift (no white noise): no Cramer-Rao bound"), std::string::npos);
  }
  EXPECT_EQ(bounded, 1);

  // A malformed line: one line naming the file and line, exit 2, no folder.
  const std::string good = ReadText(bound_file);
  { std::ofstream(bound_file) << good << "0.5,smoothing,1,2\n"; }
  const std::string bad_report = TempPath("bound-bad-report");
  const RunResult bad = RunViomc("report --in " + sweep + " --out " + bad_report);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(Lines(bad.err), 1u) << bad.err;
  EXPECT_NE(bad.err.find(bound_file + ":" + std::to_string(Lines(good) + 1) + ": expected"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(bad_report));

  // Older folders: bound.csv without bound/, then no bound.csv at all.
  fs::remove_all(sweep + "/bound");
  const std::string old_report = TempPath("bound-old-report");
  ASSERT_EQ(RunViomc("report --dpi 72 --in " + sweep + " --out " + old_report).exit_code, 0);
  EXPECT_NE(ReadText(old_report + "/report.md").find("bound.csv has no per-frame bounds"),
            std::string::npos);
  fs::remove(sweep + "/bound.csv");
  const std::string none_report = TempPath("bound-none-report");
  ASSERT_EQ(RunViomc("report --dpi 72 --in " + sweep + " --out " + none_report).exit_code, 0);
  EXPECT_NE(ReadText(none_report + "/report.md").find("this sweep ran without --bound"),
            std::string::npos);
}

}  // namespace
}  // namespace viomc
