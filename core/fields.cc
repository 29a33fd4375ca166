#include "core/fields.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace adt {

std::string FieldInfo::RangeText() const {
  const bool has_min = std::isfinite(min);
  const bool has_max = std::isfinite(max);
  if (!has_min && !has_max) return "";
  std::ostringstream os;
  if (has_min && has_max) {
    os << (min_exclusive ? "(" : "[") << min << ", " << max << (max_exclusive ? ")" : "]");
  } else if (has_min) {
    os << (min_exclusive ? "> " : ">= ") << min;
  } else {
    os << (max_exclusive ? "< " : "<= ") << max;
  }
  return os.str();
}

int EditDistance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string ClosestMatch(std::string_view key, const std::vector<std::string>& candidates) {
  std::string best;
  int best_distance = 1 << 30;
  for (const auto& c : candidates) {
    const int d = EditDistance(key, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // A typo changes a few characters; beyond a third of the key it is a different word.
  const int allowed = std::max<int>(2, static_cast<int>(key.size()) / 3);
  return best_distance <= allowed ? best : std::string();
}

}  // namespace adt
