/// A seeded mutation fuzz test of the readers of files a user or a damaged disk may hand viomc:
/// TUM trajectories, EuRoC and viomc ground-truth CSV, checkpoints, manifests and the variant
/// syntax of INI files. Each input of the corpus (tests/experiments/fuzz_corpus/) is mutated a
/// fixed number of times (byte flips, insertions, deletions, duplicated and cut lines, numbers made
/// huge or not numbers) by a seeded generator; every mutant must either parse or throw
/// core::InvalidInput whose message is one line naming the file. Under the sanitizer build
/// (.ci/run) this also checks that no mutant reads out of bounds or overflows. The budget is fixed
/// (kMutants per input) so a run takes a few seconds, and a failure names its seed and mutant to
/// replay.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/tum_io.h"
#include "estimators/variant.h"
#include "experiments/checkpoint.h"
#include "experiments/manifest.h"
#include "simulation/scenario_folder.h"
#include "simulation/scenario_io.h"
#include "tests/testing/files.h"

#ifndef VIOMC_FUZZ_CORPUS
#error "VIOMC_FUZZ_CORPUS must name tests/experiments/fuzz_corpus"
#endif

namespace viomc::experiments {
namespace {

namespace fs = std::filesystem;
constexpr int kMutants = 1000;  // per corpus file: 8.5 s in all in Release (docs/testing.md)

/// One mutation of `text` drawn from `rng`.
std::string Mutate(std::string text, std::mt19937_64& rng) {
  auto pick = [&](size_t n) { return n == 0 ? 0 : static_cast<size_t>(rng() % n); };
  static const std::vector<std::string> kTokens = {"",
                                                   "-",
                                                   "nan",
                                                   "-nan",
                                                   "inf",
                                                   "1e308",
                                                   "-1e308",
                                                   "1e999",
                                                   "99999999999999999999",
                                                   "0x10",
                                                   ",",
                                                   ",,",
                                                   "\n",
                                                   "\r\n",
                                                   " ",
                                                   "\t",
                                                   "#",
                                                   "\"",
                                                   "\\",
                                                   "{",
                                                   "}",
                                                   "[",
                                                   "]",
                                                   "..",
                                                   "../",
                                                   "/",
                                                   "\xEF\xBB\xBF",
                                                   std::string(1, '\0'),
                                                   std::string(300, '7'),
                                                   "end",
                                                   "sums ekf 99999999"};
  const int edits = 1 + static_cast<int>(pick(4));
  for (int e = 0; e < edits; ++e) {
    const size_t at = pick(text.size() + 1);
    switch (pick(7)) {
      case 0:  // flip a byte
        if (!text.empty()) text[std::min(at, text.size() - 1)] ^= static_cast<char>(1 + pick(255));
        break;
      case 1:  // insert a token
        text.insert(at, kTokens[pick(kTokens.size())]);
        break;
      case 2:  // delete a run
        text.erase(at, pick(40));
        break;
      case 3: {  // duplicate a line
        const size_t begin = text.rfind('\n', at == 0 ? 0 : at - 1);
        const size_t start = begin == std::string::npos ? 0 : begin + 1;
        const size_t end = text.find('\n', start);
        const std::string line =
            text.substr(start, end == std::string::npos ? end : end - start + 1);
        text.insert(start, line);
        break;
      }
      case 4:  // cut the text
        text.resize(at);
        break;
      case 5: {  // replace a number by a token
        const size_t digit = text.find_first_of("0123456789", at);
        if (digit == std::string::npos) break;
        const size_t end = text.find_first_not_of("0123456789.e-+", digit);
        text.replace(digit, (end == std::string::npos ? text.size() : end) - digit,
                     kTokens[pick(kTokens.size())]);
        break;
      }
      default:  // swap two lines' order: stamps backwards, sections out of order
      {
        const size_t a = text.find('\n', at);
        if (a == std::string::npos) break;
        const size_t b = text.find('\n', a + 1);
        if (b == std::string::npos) break;
        const std::string next = text.substr(a + 1, b - a);
        text.erase(a + 1, b - a);
        const size_t before = text.rfind('\n', a == 0 ? 0 : a - 1);
        text.insert(before == std::string::npos ? 0 : before + 1, next);
      } break;
    }
  }
  return text;
}

/// Feeds `mutants` mutants of the corpus file `name` to `parse` (which throws on bad input).
void Fuzz(const std::string& name, uint64_t seed,
          const std::function<void(const std::string& text, const std::string& where)>& parse,
          int mutants = kMutants) {
  const std::string original = testing::ReadText(fs::path(VIOMC_FUZZ_CORPUS) / name);
  ASSERT_FALSE(original.empty()) << name;
  ASSERT_NO_THROW(parse(original, name)) << name << " of the corpus must parse";
  std::mt19937_64 rng(seed);
  int refused = 0;
  for (int i = 0; i < mutants; ++i) {
    const std::string mutant = Mutate(original, rng);
    try {
      parse(mutant, name);
    } catch (const core::InvalidInput& e) {
      ++refused;
      const std::string message = e.what();
      EXPECT_EQ(message.find('\n'), std::string::npos)
          << name << " mutant " << i << " (seed " << seed << "): " << message.substr(0, 200);
      EXPECT_EQ(message.rfind(name, 0), 0u)
          << name << " mutant " << i << " (seed " << seed << "): " << message.substr(0, 200);
      EXPECT_LT(message.size(), 1000u) << name << " mutant " << i;
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << " mutant " << i << " (seed " << seed << ") threw " << e.what();
    }
  }
  EXPECT_GT(refused, mutants / 10) << name << ": the mutations should break many inputs";
}

TEST(ReaderFuzz, Tum) {
  Fuzz("estimate.tum", 1,
       [](const std::string& text, const std::string& where) { core::ParseTum(text, where); });
}

TEST(ReaderFuzz, EurocGroundTruth) {
  Fuzz("euroc_groundtruth.csv", 6, [](const std::string& text, const std::string& where) {
    core::ParseEurocGroundTruth(text, where);
  });
}

TEST(ReaderFuzz, GroundTruthCsv) {
  const fs::path dir = fs::temp_directory_path() / ("viomc_fuzz_" + std::to_string(getpid()));
  fs::create_directories(dir);
  Fuzz("groundtruth.csv", 2, [&](const std::string& text, const std::string& where) {
    const std::string path = (dir / where).string();
    std::ofstream(path, std::ios::binary) << text;
    try {
      simulation::ReadGroundTruthCsv(path);
    } catch (const core::InvalidInput& e) {
      // The reader names the full path; the test checks that it names the file.
      const std::string message = e.what();
      if (message.rfind(path, 0) != 0) throw;
      throw core::InvalidInput(where + message.substr(path.size()));
    }
  });
  fs::remove_all(dir);
}

TEST(ReaderFuzz, ScenarioFolder) {
  // Each file of a 32-tick noise-free folder (3 frames of 4 tracks) mutated in turn (200 mutants
  // each, 3.9 s in all on /tmp of the shared machine, 0.2 s on tmpfs), the others
  // as they are; the reader names the folder's path, which the check below replaces by the
  // mutated file's corpus name (the message may name another file: a shorter imu.csv makes the
  // ground truth's row count wrong).
  const fs::path corpus = fs::path(VIOMC_FUZZ_CORPUS) / "scenario";
  const fs::path dir =
      fs::temp_directory_path() / ("viomc_fuzz_scenario_" + std::to_string(getpid()));
  uint64_t seed = 6;
  for (const char* file :
       {"imu.csv", "tracks.csv", "camera.yaml", "imu.yaml", "groundtruth_exact.csv"}) {
    fs::remove_all(dir);
    fs::copy(corpus, dir);
    Fuzz(
        std::string("scenario/") + file, seed++,
        [&](const std::string& text, const std::string& where) {
          std::ofstream(dir / file, std::ios::binary | std::ios::trunc) << text;
          try {
            simulation::ReadScenarioFolder(dir.string());
          } catch (const core::InvalidInput& e) {
            const std::string message = e.what();
            if (message.rfind(dir.string(), 0) != 0) throw;
            throw core::InvalidInput(where + ": " + message.substr(dir.string().size()));
          }
        },
        kMutants / 5);  // five files: the budget of one, each mutant written to disk
  }
  fs::remove_all(dir);
}

TEST(ReaderFuzz, Checkpoint) {
  Fuzz("setting-100.txt", 3,
       [](const std::string& text, const std::string& where) { ParseSettingResults(text, where); });
}

TEST(ReaderFuzz, Manifest) {
  Fuzz("manifest.json", 4,
       [](const std::string& text, const std::string& where) { Manifest::FromJson(text, where); });
}

TEST(ReaderFuzz, IniVariantLines) {
  // The values of `variant = ...` lines of an INI file, one per line of the corpus file.
  Fuzz("variants.txt", 5, [](const std::string& text, const std::string& where) {
    std::istringstream in(text);
    int number = 0;
    for (std::string line; std::getline(in, line);) {
      ++number;
      try {
        estimators::ParseVariant(line);
      } catch (const core::InvalidInput& e) {
        throw core::InvalidInput(where + ":" + std::to_string(number) + ": " + e.what());
      }
    }
  });
}

}  // namespace
}  // namespace viomc::experiments
