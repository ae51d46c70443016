// `viomc report` end to end: bad input, the figures of a tiny sweep as valid PNG and SVG, the page
// rendered in headless Chromium with every figure loaded, and sweeps that lack an estimator or a
// setting still reporting what is missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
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

}  // namespace
}  // namespace viomc
