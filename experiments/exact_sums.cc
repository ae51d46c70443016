#include "experiments/exact_sums.h"

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "core/text_io.h"

namespace viomc::experiments {

using core::InvalidInput;

Fixed ToFixed(double x) {
  const double clamped = std::clamp(x, -kFixedTermLimit, kFixedTermLimit);
  return static_cast<Fixed>(std::round(std::ldexp(clamped, kFixedFractionBits)));
}

double FromFixed(Fixed f) { return std::ldexp(static_cast<double>(f), -kFixedFractionBits); }

std::string FixedToText(Fixed f) {
  const bool negative = f < 0;
  unsigned __int128 u =
      negative ? -static_cast<unsigned __int128>(f) : static_cast<unsigned __int128>(f);
  std::string digits;
  do {
    digits += static_cast<char>('0' + static_cast<int>(u % 10));
    u /= 10;
  } while (u != 0);
  if (negative) digits += '-';
  return std::string(digits.rbegin(), digits.rend());
}

Fixed FixedFromText(const std::string& text, const std::string& where) {
  size_t i = 0;
  const bool negative = !text.empty() && text[0] == '-';
  if (negative) i = 1;
  if (i >= text.size() || text.size() - i > 39) {
    throw InvalidInput(where + ": '" + text + "' is not a 128-bit integer");
  }
  unsigned __int128 u = 0;
  for (; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9') {
      throw InvalidInput(where + ": '" + text + "' is not a 128-bit integer");
    }
    u = u * 10 + static_cast<unsigned>(text[i] - '0');
  }
  return negative ? -static_cast<Fixed>(u) : static_cast<Fixed>(u);
}

std::string FrameSumsText(const FrameSums& s) {
  std::string line;
  core::AppendNumber(&line, static_cast<long long>(s.error_count));
  for (const Fixed& v : s.sum_eeT) line += ',' + FixedToText(v);
  line += ',';
  core::AppendNumber(&line, static_cast<long long>(s.nees_count));
  line += ',' + FixedToText(s.sum_nees_pose) + ',' + FixedToText(s.sum_nees_state);
  return line;
}

FrameSums ParseFrameSums(const std::string& line, const std::string& where) {
  const auto f = core::SplitFields(line, ',');
  if (f.size() != 49) throw InvalidInput(where + ": a frame needs 49 fields");
  FrameSums s;
  s.error_count = core::ParseInteger(f[0], where, "count");
  for (int i = 0; i < 45; ++i) s.sum_eeT[i] = FixedFromText(std::string(f[1 + i]), where);
  s.nees_count = core::ParseInteger(f[46], where, "NEES count");
  s.sum_nees_pose = FixedFromText(std::string(f[47]), where);
  s.sum_nees_state = FixedFromText(std::string(f[48]), where);
  return s;
}

ExactSums ExactSums::OfTrial(const std::vector<evaluation::Vec9>& errors,
                             const std::vector<evaluation::Nees>& nees) {
  ExactSums s;
  s.frames.resize(errors.size());
  for (size_t t = 0; t < errors.size(); ++t) {
    FrameSums& f = s.frames[t];
    if (errors[t].allFinite()) {
      f.error_count = 1;
      int k = 0;
      for (int r = 0; r < 9; ++r) {
        for (int c = r; c < 9; ++c) f.sum_eeT[k++] = ToFixed(errors[t][r] * errors[t][c]);
      }
    }
    if (t < nees.size() && std::isfinite(nees[t].pose) && std::isfinite(nees[t].state)) {
      f.nees_count = 1;
      f.sum_nees_pose = ToFixed(nees[t].pose);
      f.sum_nees_state = ToFixed(nees[t].state);
    }
  }
  return s;
}

void ExactSums::Add(const ExactSums& other) {
  if (frames.size() < other.frames.size()) frames.resize(other.frames.size());
  for (size_t t = 0; t < other.frames.size(); ++t) {
    FrameSums& a = frames[t];
    const FrameSums& b = other.frames[t];
    a.error_count += b.error_count;
    for (int k = 0; k < 45; ++k) a.sum_eeT[k] += b.sum_eeT[k];
    a.nees_count += b.nees_count;
    a.sum_nees_pose += b.sum_nees_pose;
    a.sum_nees_state += b.sum_nees_state;
  }
}

evaluation::ErrorMomentSums ExactSums::ToErrorMoments() const {
  evaluation::ErrorMomentSums m;
  for (const FrameSums& f : frames) {
    m.count.push_back(f.error_count);
    evaluation::Mat9 S;
    int k = 0;
    for (int r = 0; r < 9; ++r) {
      for (int c = r; c < 9; ++c) S(r, c) = S(c, r) = FromFixed(f.sum_eeT[k++]);
    }
    m.sum_eeT.push_back(S);
  }
  return m;
}

evaluation::NeesSums ExactSums::ToNeesSums() const {
  evaluation::NeesSums n;
  for (const FrameSums& f : frames) {
    n.count.push_back(f.nees_count);
    n.sum_pose.push_back(FromFixed(f.sum_nees_pose));
    n.sum_state.push_back(FromFixed(f.sum_nees_state));
  }
  return n;
}

bool ExactSums::operator==(const ExactSums& other) const {
  if (frames.size() != other.frames.size()) return false;
  for (size_t t = 0; t < frames.size(); ++t) {
    const FrameSums& a = frames[t];
    const FrameSums& b = other.frames[t];
    if (a.error_count != b.error_count || a.sum_eeT != b.sum_eeT || a.nees_count != b.nees_count ||
        a.sum_nees_pose != b.sum_nees_pose || a.sum_nees_state != b.sum_nees_state) {
      return false;
    }
  }
  return true;
}

}  // namespace viomc::experiments
