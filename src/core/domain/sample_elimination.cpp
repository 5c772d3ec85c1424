// Sample elimination of Poisson-disk sets (sampling.hpp, detail::eliminate_samples).
#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include "sampling.hpp"

namespace hot::detail {

namespace {

// The candidates' crowding weights (Yuksel's, alpha 8, from every candidate and fixed point within R = 2 r_max)
// and each candidate's neighbours among the candidates (candidate i's from near_start[i] in `near`).
struct Crowding {
  std::vector<double> weight;
  std::vector<std::pair<int, double>> near;
  std::vector<size_t> near_start;
};
template <class CrowdingOf>
Crowding crowding_weights(const std::vector<double>& candidates, const std::vector<double>& fixed, int dim, double R,
                          const CrowdingOf& crowding) {
  const int m = int(candidates.size() / size_t(dim)), nf = int(fixed.size() / size_t(dim));
  auto point = [&](int k) {
    return k < m ? candidates.data() + size_t(k) * size_t(dim) : fixed.data() + size_t(k - m) * size_t(dim);
  };
  auto cell = [&](const double* p, int c) { return static_cast<long long>(std::floor(p[c] / R)); };
  auto key = [&](long long x, long long y, long long z) {
    return ((x & 0x1FFFFF) << 42) | ((y & 0x1FFFFF) << 21) | (z & 0x1FFFFF);
  };
  // the points by grid cell of side R (each cell's in increasing index: the sums below add in that order),
  // a cell's range found by its key
  std::vector<std::pair<long long, int>> keyed(size_t(m + nf));
  for (int k = 0; k < m + nf; ++k) {
    const double* p = point(k);
    keyed[size_t(k)] = {key(cell(p, 0), cell(p, 1), dim == 3 ? cell(p, 2) : 0), k};
  }
  std::sort(keyed.begin(), keyed.end());
  std::unordered_map<long long, std::pair<int, int>> cells;
  cells.reserve(keyed.size());
  for (int a = 0, b = 0; a < int(keyed.size()); a = b) {
    for (b = a + 1; b < int(keyed.size()) && keyed[size_t(b)].first == keyed[size_t(a)].first;) ++b;
    cells.emplace(keyed[size_t(a)].first, std::make_pair(a, b));
  }
  // neighbours of every candidate within R (candidates only: the fixed points' share is constant), candidate i's
  // from near_start[i] in one array
  Crowding out;
  std::vector<std::pair<int, double>>& near = out.near;
  std::vector<size_t>& near_start = out.near_start;
  std::vector<double>& weight = out.weight;
  near_start.assign(size_t(m) + 1, 0);
  near.reserve(size_t(m) * 32);
  weight.assign(size_t(m), 0.0);
  for (int i = 0; i < m; ++i) {
    const double* p = point(i);
    const long long cx = cell(p, 0), cy = cell(p, 1), cz = dim == 3 ? cell(p, 2) : 0;
    for (long long x = cx - 1; x <= cx + 1; ++x)
      for (long long y = cy - 1; y <= cy + 1; ++y)
        for (long long z = cz - (dim == 3); z <= cz + (dim == 3); ++z) {
          const auto found = cells.find(key(x, y, z));
          if (found == cells.end()) continue;
          for (int e = found->second.first; e < found->second.second; ++e) {
            const int j = keyed[size_t(e)].second;
            if (j == i) continue;
            const double* q = point(j);
            double d2 = 0;
            for (int c = 0; c < dim; ++c) d2 += (p[c] - q[c]) * (p[c] - q[c]);
            if (d2 >= R * R) continue;
            const double dist = std::sqrt(d2);
            weight[size_t(i)] += crowding(dist);
            if (j < m) near.emplace_back(j, dist);
          }
        }
    near_start[size_t(i) + 1] = near.size();
  }
  return out;
}

}  // namespace

std::vector<int> eliminate_samples(const std::vector<double>& candidates, const std::vector<double>& fixed, int dim,
                                   int keep, double r_max) {
  const int m = int(candidates.size() / size_t(dim));
  std::vector<int> out;
  if (keep >= m || !(r_max > 0)) {
    for (int i = 0; i < m; ++i) out.push_back(i);
    return out;
  }
  if (keep <= 0) return out;
  // Yuksel's parameters: alpha = 8, r_min = r_max (1 - (keep / m)^1.5) 0.65
  const double R = 2 * r_max, r_min = r_max * (1 - std::pow(double(keep) / m, 1.5)) * 0.65;
  auto crowding = [&](double dist) {
    const double t = 1 - std::max(dist, 2 * r_min) / R;
    const double t2 = t * t, t4 = t2 * t2;
    return t4 * t4;
  };
  Crowding c = crowding_weights(candidates, fixed, dim, R, crowding);
  std::vector<double>& weight = c.weight;
  const std::vector<std::pair<int, double>>& near = c.near;
  const std::vector<size_t>& near_start = c.near_start;
  // a max-heap with lazy deletion: an entry is current when its weight is the candidate's weight now
  using Entry = std::pair<double, int>;
  auto lower = [](const Entry& a, const Entry& b) {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(lower)> heap(lower);
  for (int i = 0; i < m; ++i) heap.push(Entry{weight[size_t(i)], i});
  std::vector<char> removed(size_t(m), 0);
  int left = m;
  while (left > keep && !heap.empty()) {
    const auto [w, i] = heap.top();
    heap.pop();
    if (removed[size_t(i)] || w != weight[size_t(i)]) continue;
    removed[size_t(i)] = 1;
    --left;
    for (size_t e = near_start[size_t(i)]; e < near_start[size_t(i) + 1]; ++e) {
      const auto [j, dist] = near[e];
      if (removed[size_t(j)]) continue;
      weight[size_t(j)] -= crowding(dist);
      heap.push(Entry{weight[size_t(j)], j});
    }
  }
  for (int i = 0; i < m; ++i)
    if (!removed[size_t(i)]) out.push_back(i);
  return out;
}

}  // namespace hot::detail
