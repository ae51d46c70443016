/// The reliability promises of `viomc` under bad input and faults (issue 19), end to end, one
/// test per class of failure: no crash (merge of out-of-range shards, a full disk), no silent
/// corruption (concurrent resumes, edited checkpoints), no name from a file used unchecked as a
/// path, no bad input accepted, nothing left behind, no non-finite number in a result file, no
/// message that echoes a whole over-long input. README "Reliability" lists them with these tests.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/experiments/run_viomc.h"
#include "tests/testing/files.h"

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
using testing::ReadText;
using testing::RunResult;
using testing::RunViomc;
using testing::Spawn;
using testing::TempPath;
using testing::Words;

/// A sweep of 3 settings x 2 trials of 2 s (about a second).
const std::string kSmall =
    "sweep --preset tiny --estimators ekf --trials 2 --duration 2 --progress quiet";

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// `text` with its first `from` replaced by `to` (which must be there).
std::string ReplaceFirst(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// Edits a file in place by ReplaceFirst.
void Edit(const std::string& path, const std::string& from, const std::string& to) {
  WriteText(path, ReplaceFirst(ReadText(path), from, to));
}

/// Bad input: exit status 2 and one line holding `expect`.
void ExpectRefused(const RunResult& r, const std::string& expect, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << what << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << "\n" << r.err;
  EXPECT_NE(r.err.find(expect), std::string::npos) << what << "\n" << r.err;
}

/// The folder `name` holding the finished sweep `viomc SWEEP --out ...`.
std::string FinishedSweepOf(const std::string& sweep, const std::string& name) {
  const std::string dir = TempPath(name);
  const RunResult r = RunViomc(sweep + " --out " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir;
}

/// A finished sweep folder of kSmall with `extra` options.
std::string FinishedSweep(const std::string& name, const std::string& extra = "") {
  return FinishedSweepOf(kSmall + extra, name);
}

std::string Copy(const std::string& from, const std::string& name) {
  const std::string to = TempPath(name);
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

// ---- 1. Crashes -------------------------------------------------------------------------------

TEST(Hardening, MergeOfOutOfRangeShardManifestsIsRefused) {
  const std::string s0 = FinishedSweep("oor_s0", " --num-shards 2 --shard 0");
  const std::string s1 = FinishedSweep("oor_s1", " --num-shards 2 --shard 1");
  const std::string out = TempPath("oor_merged");
  // (shard, num_shards) pairs a hand-edited or damaged manifest may hold; before: SIGSEGV or a
  // std::vector length error.
  const std::vector<std::pair<std::string, std::string>> cases = {{"9", "4"},
                                                                  {"-1", "2"},
                                                                  {"0", "0"},
                                                                  {"2", "2"},
                                                                  {"0", "-3"},
                                                                  {"0", "2000000000"},
                                                                  {"0", "99999999999999999999"},
                                                                  {"0.5", "2"}};
  for (const auto& [shard, num] : cases) {
    const std::string bad = Copy(s0, "oor_bad");
    Edit(bad + "/manifest.json", "\"shard\": 0", "\"shard\": " + shard);
    Edit(bad + "/manifest.json", "\"num_shards\": 2", "\"num_shards\": " + num);
    const RunResult r = RunViomc("merge --out " + out + " " + bad + " " + s1);
    ExpectRefused(r, bad + "/manifest.json: ", "shard " + shard + " of " + num);
    EXPECT_FALSE(fs::exists(out));
  }
  ASSERT_EQ(RunViomc("merge --out " + out + " " + s0 + " " + s1).exit_code, 0);
}

TEST(Hardening, FullDiskDuringACheckpointIsOneLineNotAnAbort) {
  if (geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const std::string disk = TempPath("full_disk");
  fs::create_directories(disk);
  // 64 KiB: the manifest fits, the first setting's checkpoint (~60 KB of exact sums) does not.
  if (mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=64k") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs at " << disk << " (" << std::strerror(errno) << ")";
  }
  const RunResult r = RunViomc(kSmall + " --out " + disk + "/sweep");
  const RunResult run = RunViomc("run --duration 20 --out " + disk + "/run");
  umount(disk.c_str());
  // Before: "terminate called without an active exception" and SIGABRT.
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("viomc sweep: error: cannot write"), std::string::npos) << r.err;
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

// ---- 2. Silent corruption ---------------------------------------------------------------------

/// The hidden entries beside `path` (staging folders).
std::vector<std::string> HiddenSiblings(const std::string& path) {
  std::vector<std::string> hidden;
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path())) {
    if (e.path().filename().string().rfind("." + fs::path(path).filename().string(), 0) == 0) {
      hidden.push_back(e.path().filename().string());
    }
  }
  return hidden;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// What one of two viomc processes started together gave.
struct Racer {
  int status;
  std::string err;
};

/// Starts `viomc ARGS` twice at once (both children forked first, then let go together) and
/// waits for both.
std::vector<Racer> RunTwoAtOnce(const std::string& args) {
  const std::string err_a = TempPath("race_a.txt"), err_b = TempPath("race_b.txt");
  int gate[2];
  EXPECT_EQ(pipe(gate), 0);
  const pid_t a = Spawn(Words(args), err_a, gate[0]), b = Spawn(Words(args), err_b, gate[0]);
  EXPECT_EQ(write(gate[1], "go", 2), 2);
  close(gate[0]);
  close(gate[1]);
  const int status_a = Wait(a), status_b = Wait(b);
  return {{status_a, ReadText(err_a)}, {status_b, ReadText(err_b)}};
}

/// Checks a race of two sweeps on one folder: one ran (exit 0), the other was refused in one
/// line (exit 2) holding one of `refusals`; returns the index of the refusal seen (-1 if none).
int ExpectOneRanOneRefused(const std::vector<Racer>& racers,
                           const std::vector<std::string>& refusals) {
  int ran = 0, seen = -1;
  for (const Racer& r : racers) {
    EXPECT_TRUE(r.status == 0 || r.status == 2) << r.status << ": " << r.err;
    if (r.status == 0) ++ran;
    if (r.status != 2) continue;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (size_t i = 0; i < refusals.size(); ++i) {
      if (r.err.find(refusals[i]) != std::string::npos) seen = static_cast<int>(i);
    }
    EXPECT_GE(seen, 0) << r.err;
  }
  EXPECT_EQ(ran, 1) << racers[0].err << racers[1].err;
  return seen;
}

TEST(Hardening, ConcurrentResumesOfOneFolderAreRefusedByItsLock) {
  const std::string reference = FinishedSweep("race_reference");
  const std::string expected = ReadText(reference + "/trials.csv");
  // A folder that holds only the manifest: every trial is still to run.
  const std::string empty = TempPath("race_empty");
  fs::create_directories(empty);
  fs::copy(reference + "/manifest.json", empty + "/manifest.json");
  // Many tries of two resumes started together (8: ~10 s; before the lock both "completed" and
  // trials.csv could hold duplicated rows). The one that starts second after the first ended
  // finds nothing to do and succeeds too.
  int refused = 0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const std::string dir = Copy(empty, "race_dir");
    const std::vector<Racer> racers = RunTwoAtOnce(kSmall + " --resume --out " + dir);
    for (const Racer& r : racers) {
      EXPECT_TRUE(r.status == 0 || r.status == 2) << r.status << ": " << r.err;
      if (r.status == 2) {
        ++refused;
        EXPECT_NE(r.err.find("is in use by another viomc process"), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      }
    }
    EXPECT_TRUE(racers[0].status == 0 || racers[1].status == 0) << "one of them must run";
    EXPECT_EQ(ReadText(dir + "/trials.csv"), expected) << "attempt " << attempt;
  }
  EXPECT_GE(refused, 1) << "in 8 tries the two resumes never overlapped";
}

TEST(Hardening, ConcurrentSweepsCreatingOneNewFolderRunOnce) {
  // Two sweeps started together on a folder that does not exist yet: when both find it missing,
  // each builds it in its own staging folder and the second to rename its staging folder into
  // place is refused (before: exit 1, "cannot move ... Directory not empty"); one that starts
  // after the other created the folder is told it holds another sweep. Both find it missing in
  // about 1 try of 4 (measured: 7 and 9 of 30), so 30 tries of a 0.5 s sweep (~12 s) all but
  // surely (0.75^30 = 2e-4) see it at least once.
  const std::string sweep = ReplaceFirst(kSmall, "--duration 2", "--duration 0.5");
  const std::string expected =
      ReadText(FinishedSweepOf(sweep, "new_race_reference") + "/trials.csv");
  int collided = 0;
  for (int attempt = 0; attempt < 30; ++attempt) {
    const std::string dir = TempPath("new_race_dir");
    const int seen =
        ExpectOneRanOneRefused(RunTwoAtOnce(sweep + " --out " + dir),
                               {"(it created the folder meanwhile)", "holds another sweep"});
    collided += seen == 0;
    EXPECT_EQ(ReadText(dir + "/trials.csv"), expected) << "attempt " << attempt;
    EXPECT_TRUE(HiddenSiblings(dir).empty()) << "attempt " << attempt;
  }
  std::printf("both found the folder missing in %d of 30 tries\n", collided);
  EXPECT_GE(collided, 1) << "in 30 tries the two sweeps never both found the folder missing";
}

TEST(Hardening, EditedOrCutCheckpointsAreRefused) {
  const std::string done = FinishedSweep("edited_done");
  const std::string state = "/state/setting-100.txt";
  const std::string text = ReadText(done + state);
  const size_t rows = text.find("\nrows ");
  ASSERT_NE(rows, std::string::npos);
  const size_t row = text.find('\n', rows + 1) + 1;  // the first row
  const std::string first_row = text.substr(row, text.find('\n', row) - row + 1);
  const size_t digit = first_row.find_first_of("123456789", first_row.find(",0,") + 3);
  std::string changed_row = first_row;
  changed_row[digit] = changed_row[digit] == '9' ? '8' : changed_row[digit] + 1;
  // Edits that still parse: before the checksum each passed unnoticed into trials.csv.
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"a metric digit changed", ReplaceFirst(text, first_row, changed_row)},
      {"a row duplicated", ReplaceFirst(ReplaceFirst(text, "\nrows 2\n", "\nrows 3\n"), first_row,
                                        first_row + first_row)},
      {"cut after the rows (as the checksum line)",
       text.substr(0, text.find("\nsums ")) + "\nsums ekf 0\nend\n"},
  };
  for (const auto& [what, edited] : edits) {
    const std::string dir = Copy(done, "edited_dir");
    WriteText(dir + state, edited);
    ExpectRefused(RunViomc(kSmall + " --resume --out " + dir), dir + state + ": ", what);
    ExpectRefused(RunViomc("merge --out " + TempPath("edited_merged") + " " + dir),
                  dir + state + ": ", what);
    EXPECT_FALSE(fs::exists(TempPath("edited_merged")));
  }
}

// ---- 3. Names from files used as paths --------------------------------------------------------

TEST(Hardening, NamesReadFromAManifestMustBeSafe) {
  const std::string done = FinishedSweep("names_done");
  const std::string escape = TempPath("escaped");  // where "../escaped" would have written
  const std::vector<std::pair<std::string, std::string>> names = {
      {"tiny-noise-p1", "../escaped"},
      {"tiny-noise-p1", "a,b"},
      {"tiny-noise-p1", "a\\nb"},
      {"tiny-noise-p1", ".hidden"},
      {"tiny-noise-p1", ""},
      {"\"estimators\": [\n    \"ekf\"", "\"estimators\": [\n    \"../ekf\""},
      {"tiny-noise-p1", std::string(65, 'x')},
  };
  for (const auto& [from, to] : names) {
    const std::string dir = Copy(done, "names_dir");
    Edit(dir + "/manifest.json", from, to);
    const std::string merged = TempPath("names_merged");
    ExpectRefused(RunViomc("merge --out " + merged + " " + dir), "manifest.json: ", to);
    ExpectRefused(RunViomc(kSmall + " --resume --out " + dir), "manifest.json: ", to);
    ExpectRefused(RunViomc("report --in " + dir + " --out " + TempPath("names_report")),
                  "manifest.json: ", to);
    EXPECT_FALSE(fs::exists(merged));
    EXPECT_FALSE(fs::exists(escape)) << to;
    EXPECT_FALSE(fs::exists(TempPath("names_report")));
  }
}

// ---- 4. Bad input accepted --------------------------------------------------------------------

/// A TUM file of n poses at 10 Hz along x.
void WriteTum(const std::string& path, int n, const std::string& last_x = "") {
  std::string text;
  for (int i = 0; i < n; ++i) {
    const std::string x = i == n - 1 && !last_x.empty() ? last_x : std::to_string(0.1 * i);
    text += std::to_string(0.1 * i) + " " + x + " 0 0 0 0 0 1\n";
  }
  WriteText(path, text);
}

TEST(Hardening, BadInputIsRefusedByEveryCommand) {
  const std::string out = TempPath("bad_out");
  const std::string gt = TempPath("bad_gt.tum"), est = TempPath("bad_est.tum");
  WriteTum(gt, 30);
  WriteTum(est, 30);
  const std::string eval = "eval --groundtruth " + gt + " --estimate " + est;
  // Stray positional arguments, before ignored by every command.
  for (const std::string& command :
       {"simulate --out " + out, "run --out " + out, eval, "excitation --scenario " + out,
        kSmall + " --out " + out, "bound --out " + out,
        "report --in " + out + " --out " + TempPath("bad_report")}) {
    ExpectRefused(RunViomc(command + " stray"), "unexpected argument 'stray'", command);
    EXPECT_FALSE(fs::exists(out));
  }
  // --config that is a folder or missing; before a folder was ignored.
  ExpectRefused(
      RunViomc("simulate --config " + fs::temp_directory_path().string() + " --out " + out),
      "--config: ", "a folder");
  ExpectRefused(RunViomc("simulate --config " + TempPath("missing.ini") + " --out " + out),
                "--config: ", "missing");
  // eval: a frame distance beyond the integer range wrapped into zero-length pairs.
  ExpectRefused(RunViomc(eval + " --delta 1e30 --delta-unit f"), "--delta", "--delta 1e30 f");
  ExpectRefused(RunViomc(eval + " --delta 1e300 --delta-unit m"), "--delta", "--delta 1e300 m");
  // Overflowing coordinates gave inf / -nan metrics.
  WriteTum(est, 30, "1e300");
  ExpectRefused(RunViomc(eval), est + ":30: tx '1e300' is beyond 1e9 m", "1e300 m");
  // excitation: stamps that do not step uniformly, or go back; an infinite window.
  const std::string scenario = TempPath("bad_scenario");
  ASSERT_EQ(RunViomc("simulate --duration 2 --out " + scenario).exit_code, 0);
  const std::string csv = scenario + "/groundtruth.csv";
  const std::string original = ReadText(csv);
  ExpectRefused(RunViomc("excitation --scenario " + scenario + " --window inf"), "--window",
                "inf window");
  ExpectRefused(RunViomc("excitation --scenario " + scenario + " --hop 1e300"), "--hop",
                "1e300 hop");
  Edit(csv, "\n25000000,", "\n25000001,");
  ExpectRefused(RunViomc("excitation --scenario " + scenario), "groundtruth.csv: ", "uneven");
  WriteText(csv, ReplaceFirst(original, "\n25000000,", "\n1,"));
  ExpectRefused(RunViomc("excitation --scenario " + scenario), "groundtruth.csv:", "backwards");
  // merge of shards written by different program versions took the first one's silently.
  const std::string s0 = FinishedSweep("bad_s0", " --num-shards 2 --shard 0");
  const std::string s1 = FinishedSweep("bad_s1", " --num-shards 2 --shard 1");
  const std::string manifest = ReadText(s1 + "/manifest.json");
  const std::smatch version = [&] {
    std::smatch m;
    std::regex_search(manifest, m, std::regex("\"version\": \"([^\"]*)\""));
    return m;
  }();
  ASSERT_EQ(version.size(), 2u);
  Edit(s1 + "/manifest.json", "\"version\": \"" + version[1].str() + "\"",
       "\"version\": \"0.0.1\"");
  ExpectRefused(RunViomc("merge --out " + out + " " + s0 + " " + s1), "written by viomc 0.0.1",
                "versions");
  EXPECT_FALSE(fs::exists(out));
  // A manifest's trial count is bounded before any work.
  Edit(s1 + "/manifest.json", "\"trials\": 2", "\"trials\": 2000000000");
  ExpectRefused(RunViomc("merge --out " + out + " " + s0 + " " + s1),
                "manifest.json: trials must be", "2e9 trials");
  ExpectRefused(RunViomc("report --in " + s1 + " --out " + out), "manifest.json: trials must be",
                "2e9 trials");
  EXPECT_FALSE(fs::exists(out));
}

// ---- 5. Leftovers -----------------------------------------------------------------------------

TEST(Hardening, NothingIsLeftBehind) {
  // A trailing slash on --out: before, the work ended in "cannot move ... Directory not empty".
  const std::string scenario = TempPath("slash_scenario"), sweep = TempPath("slash_sweep");
  ASSERT_EQ(RunViomc("simulate --duration 2 --out " + scenario + "/").exit_code, 0);
  EXPECT_TRUE(fs::is_regular_file(scenario + "/groundtruth.tum"));
  const RunResult r = RunViomc(kSmall + " --out " + sweep + "/");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(sweep + "/summary.csv"));
  EXPECT_TRUE(HiddenSiblings(scenario).empty());
  EXPECT_TRUE(HiddenSiblings(sweep).empty());

  // A failing report leaves neither its folder nor the parents it made for it.
  const std::string parents = TempPath("report_parents");
  const RunResult report =
      RunViomc("report --in " + sweep + " --out " + parents + "/a/b --python /bin/false");
  EXPECT_EQ(report.exit_code, 1) << report.err;
  EXPECT_FALSE(fs::exists(parents)) << report.err;

  // Staging folders of killed processes are removed by the next command on the same folder;
  // those of a live process (this one) are kept.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  Wait(child);  // its pid now names no process
  const std::string target = TempPath("stale");
  const std::string stale =
      fs::path(target).parent_path() / (".stale.partial-" + std::to_string(child));
  const std::string live =
      fs::path(target).parent_path() / (".stale.partial-" + std::to_string(getpid()));
  fs::create_directories(stale + "/state");
  fs::create_directories(live);
  ASSERT_EQ(RunViomc("simulate --duration 2 --out " + target).exit_code, 0);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  fs::remove_all(live);

  // A manifest error names manifest.json.
  const std::string broken = Copy(sweep, "broken_manifest");
  Edit(broken + "/manifest.json", "\"duration\": \"2\"", "\"duration\": \"two\"");
  ExpectRefused(RunViomc("report --in " + broken + " --out " + TempPath("broken_report")),
                broken + "/manifest.json: ", "a bad duration");
  WriteText(broken + "/manifest.json", "{\"program\": ");
  ExpectRefused(RunViomc("report --in " + broken + " --out " + TempPath("broken_report")),
                broken + "/manifest.json: ", "cut JSON");
}

// ---- 6. Non-finite numbers in outputs ---------------------------------------------------------

/// True when a CSV text holds a field spelled nan or inf (any sign).
bool HoldsNonFinite(const std::string& csv) {
  return std::regex_search(csv, std::regex("(^|[,\\n])-?(nan|inf)([,\\n]|$)"));
}

TEST(Hardening, DivergedTrialsWriteTheirReasonAndNoNonFiniteNumber) {
  // An assumed noise of 1 px x 150 is beyond what the EKF accepts: the first setting's trials
  // throw and are recorded as diverged; position-error divergences stop the others early.
  const std::string dir = FinishedSweep("nonfinite", " --assumed-sigma-scale 150");
  const std::string trials = ReadText(dir + "/trials.csv");
  const std::string summary = ReadText(dir + "/summary.csv");
  EXPECT_FALSE(HoldsNonFinite(trials)) << trials;
  EXPECT_FALSE(HoldsNonFinite(summary)) << summary;
  EXPECT_FALSE(HoldsNonFinite(ReadText(dir + "/timings.csv")));
  // The failed rows: the metrics empty, the divergence and its reason there.
  EXPECT_NE(trials.find("100,tiny-noise-p1,1,0,0,1,ekf,0,0,,,,"), std::string::npos) << trials;
  EXPECT_NE(trials.find(",1,exception: "), std::string::npos) << trials;

  const std::string run = TempPath("nonfinite_run");
  ASSERT_EQ(RunViomc("run --duration 2 --divergence-position 1e-4 --out " + run).exit_code, 0);
  EXPECT_FALSE(HoldsNonFinite(ReadText(run + "/states.csv")));
}

/// The comma-separated fields of one line.
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

/// The lines of a text.
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(Hardening, ANonFiniteCovarianceIsWrittenAsEmptyFieldsAtTheFrameWhereItDiverged) {
  // A prior velocity std of 1e154 m/s is in range (any positive number is) and squares to 1e308,
  // the edge of the double range: started at the truth, the EKF's propagation overflows its
  // covariance to inf within 1.4 s while its state stays finite, a real "non-finite covariance"
  // divergence (before issue 19, states.csv's last row held inf and -nan).
  const std::string huge = " --start-state truth --prior-velocity-std 1e154";
  const std::string run = TempPath("nonfinite_cov_run");
  const RunResult r = RunViomc("run --duration 2" + huge + " --out " + run);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string metrics = ReadText(run + "/metrics.json");
  EXPECT_NE(metrics.find("\"diverged_reason\": \"non-finite covariance\""), std::string::npos)
      << metrics;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(metrics, m, std::regex("\"frames\": ([0-9]+)"))) << metrics;
  const size_t frames = std::stoul(m[1].str());
  const std::vector<std::string> rows = Lines(ReadText(run + "/states.csv"));
  ASSERT_EQ(rows.size(), frames + 1) << "a header and one row per recorded frame";
  ASSERT_LT(frames, 51u) << "the 2 s trial (51 frames) must stop early";
  EXPECT_FALSE(HoldsNonFinite(ReadText(run + "/states.csv")));
  // Columns: timestamp_ns, 16 state values, then the 120 covariance entries.
  for (size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = Fields(rows[i]);
    ASSERT_EQ(f.size(), 1u + 16u + 120u) << "row " << i;
    const bool last = i + 1 == rows.size();
    size_t empty = 0;
    for (size_t c = 1; c < f.size(); ++c) {
      if (f[c].empty()) {
        ++empty;
        EXPECT_GT(c, 16u) << "the state is finite: only covariance fields may be empty";
      }
    }
    if (last) {
      EXPECT_GT(empty, 0u) << "the diverged frame's covariance";
      // The frame it diverged at is the last recorded one, number frames - 1 (25 Hz from 0).
      EXPECT_EQ(f[0], std::to_string((frames - 1) * 40000000ull));
    } else {
      EXPECT_EQ(empty, 0u) << "row " << i << " of " << frames;
    }
  }
  // The same divergence in a sweep: trials.csv and summary.csv hold the reason, the frames and
  // empty metrics, never nan or inf, and the summary lines on the terminal say "-" for them.
  const std::string dir = TempPath("nonfinite_cov_sweep");
  const RunResult sweep = RunViomc(kSmall + huge + " --out " + dir);
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  EXPECT_FALSE(std::regex_search(sweep.out, std::regex("\\b(nan|inf)\\b"))) << sweep.out;
  EXPECT_NE(sweep.out.find("mean ATE - m"), std::string::npos) << sweep.out;
  const std::string trials = ReadText(dir + "/trials.csv");
  EXPECT_FALSE(HoldsNonFinite(trials)) << trials;
  EXPECT_FALSE(HoldsNonFinite(ReadText(dir + "/summary.csv")));
  const std::vector<std::string> lines = Lines(trials);
  ASSERT_EQ(lines.size(), 1u + 6u);
  const std::vector<std::string> header = Fields(lines[0]);
  const size_t frames_column = std::find(header.begin(), header.end(), "frames") - header.begin();
  const size_t ate_column =
      std::find(header.begin(), header.end(), "ate_se3_rmse") - header.begin();
  ASSERT_LT(frames_column, header.size());
  ASSERT_LT(ate_column, header.size());
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = Fields(lines[i]);
    ASSERT_EQ(f.size(), header.size()) << lines[i];
    EXPECT_EQ(f.back(), "non-finite covariance") << lines[i];
    EXPECT_EQ(f[ate_column], "") << lines[i];
    const long recorded = std::stol(f[frames_column]);
    EXPECT_GT(recorded, 1) << lines[i];
    EXPECT_LT(recorded, 51) << lines[i];
  }
}

TEST(Hardening, ADivergingSmootherLeavesNoCeresLogOnStderr) {
  // A prior gyro bias std of 1e10 rad/s (in range) makes the smoother's first window so badly
  // conditioned that Ceres' dense Cholesky fails: Ceres then logs warnings ("Linear solver
  // failure") and an error ("Terminating: ...") through glog, which viomc keeps off the
  // terminal; the trial is a recorded divergence, and stderr stays empty.
  const std::string run = TempPath("swf_diverged");
  const RunResult r =
      RunViomc("run --estimator swf --duration 2 --prior-gyro-bias-std 1e10 --out " + run);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(ReadText(run + "/metrics.json").find("\"diverged\": true"), std::string::npos);
  EXPECT_EQ(r.err, "");
  const std::string sweep = TempPath("swf_diverged_sweep");
  const RunResult s = RunViomc(
      "sweep --preset tiny --estimators swf --trials 2 --duration 2 --progress quiet "
      "--prior-gyro-bias-std 1e10 --out " +
      sweep);
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_NE(ReadText(sweep + "/trials.csv").find(",1,"), std::string::npos);
  EXPECT_EQ(s.err, "");
}

// ---- 7. Messages cut --------------------------------------------------------------------------

TEST(Hardening, MessagesCutOverLongInputs) {
  const std::string ini = TempPath("long.ini"), tum = TempPath("long.tum");
  WriteText(ini, "duration = " + std::string(4 << 20, '7') + "x\n");
  std::string huge_field(5 << 20, '1');
  huge_field += "x";
  WriteTum(tum, 3);
  WriteText(tum, ReadText(tum) + "0.3 " + huge_field + " 0 0 0 0 0 1\n");
  const std::string out = TempPath("long_out");
  const std::vector<std::string> commands = {
      "simulate --config " + ini + " --out " + out,
      "eval --groundtruth " + tum + " --estimate " + tum,
      "simulate --duration " + std::string(100000, '9') + "x --out " + out,
  };
  for (const std::string& command : commands) {
    const RunResult r = RunViomc(command);
    EXPECT_EQ(r.exit_code, 2) << command.substr(0, 80);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err.substr(0, 300);
    EXPECT_LT(r.err.size(), 700u) << r.err.substr(0, 300);
  }
}

}  // namespace
}  // namespace viomc::experiments
