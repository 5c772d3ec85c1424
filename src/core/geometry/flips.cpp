// Bistellar flips towards the regular triangulation (include/hot/core/regularity.hpp, flip_to_regular).
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "hot/core/regularity.hpp"
#include "regularity_tests.hpp"

namespace hot {

namespace {

template <int D>
class Flipper {
 public:
  static constexpr int S = D + 1;
  using Simplex = std::array<int, S>;
  using Facet = std::array<int, D>;  // sorted

  Flipper(std::span<const double> x, std::span<const double> w, std::vector<int>& simplices,
          std::vector<int>& neighbors, const ExactTests* exact)
      : tests_{x, w}, exact_(exact), T_(simplices), N_(neighbors) {}

  FlipResult run(int max_flips) {
    FlipResult out;
    if (!peel_inverted_hull_simplices()) {
      out.stop = FlipResult::Stop::inverted;
      return out;
    }
    queue_irregular();
    std::vector<int> stuck;
    for (int flips_at_last_retry = -1;;) {
      while (!stack_.empty()) {
        const int t = stack_.back();
        stack_.pop_back();
        queued_[size_t(t)] = 0;
        if (!alive_[size_t(t)]) continue;
        const FlipResult::Stop stop = visit(t, max_flips, out.flips, stuck);
        if (stop != FlipResult::Stop::done) {
          out.stop = stop;
          return out;
        }
      }
      if (stuck.empty() || out.flips == flips_at_last_retry) break;
      flips_at_last_retry = out.flips;  // the facets not flippable then, again now that others flipped
      for (int t : stuck)
        if (alive_[size_t(t)]) push(t);
      stuck.clear();
    }
    if (!stuck.empty()) {
      out.stop = FlipResult::Stop::stuck;
      return out;
    }
    compact();
    std::vector<char> used(tests_.x.size() / size_t(D), 0);
    for (int v : T_) used[size_t(v)] = 1;
    // a vertex in no simplex: hidden before, it may have to come back
    out.stop = std::find(used.begin(), used.end(), 0) != used.end() ? FlipResult::Stop::stuck : FlipResult::Stop::done;
    return out;
  }

 private:
  // Every simplex positively oriented: flips cannot mend an inverted one, but one on the hull (a flat simplex
  // there, whose vertex crossed its hull facet) is peeled off, and the hull's notches are filled by the flips.
  bool peel_inverted_hull_simplices() {
    const int m = count();
    std::vector<char> inverted(size_t(m), 0);
    tbb::parallel_for(tbb::blocked_range<int>(0, m, 1024), [&](const tbb::blocked_range<int>& r) {
      for (int t = r.begin(); t < r.end(); ++t) inverted[size_t(t)] = orientation(simplex(t)) <= 0;
    });
    alive_.assign(size_t(m), 1);
    queued_.assign(size_t(m), 0);
    for (bool peeled = true; peeled;) {
      peeled = false;
      for (int t = 0; t < m; ++t)
        if (alive_[size_t(t)] && inverted[size_t(t)] && on_hull(t)) peel(t), peeled = true;
    }
    for (int t = 0; t < m; ++t)
      if (alive_[size_t(t)] && inverted[size_t(t)]) return false;
    return true;
  }

  // The simplices with an interior facet that is not strictly regular or a hull ridge not strictly convex, found
  // in parallel, onto the stack in order.
  void queue_irregular() {
    const int m = count();
    std::vector<char> bad(size_t(m), 0);
    tbb::parallel_for(tbb::blocked_range<int>(0, m, 1024), [&](const tbb::blocked_range<int>& r) {
      for (int t = r.begin(); t < r.end(); ++t)
        for (int a = 0; a < S && !bad[size_t(t)] && alive_[size_t(t)]; ++a) {
          const int u = neighbor(t, a);
          if (u >= 0 && u > t) bad[size_t(t)] = power_side(simplex(t), opposite(t, u)) <= 0;
          for (int omit = 0; omit < S && u < 0 && !bad[size_t(t)]; ++omit)
            bad[size_t(t)] = omit != a && hull_ridge_side(t, a, omit).side <= 0;
        }
    });
    for (int t = m - 1; t >= 0; --t)
      if (bad[size_t(t)]) push(t);
  }

  // t's facets and hull ridges in turn, up to the first that fails its test: flipped (or filled), then t is done
  // (its new simplices are on the stack); not flippable now: onto `stuck`, and the next. Returns `done` unless the
  // flips must stop.
  FlipResult::Stop visit(int t, int max_flips, int& flips, std::vector<int>& stuck) {
    // the outcome of one flip: 1 flipped, 0 not flippable now, -1 a test within round-off of zero
    const auto took = [&](int outcome, bool& finished) {
      if (outcome > 0) ++flips, finished = true;
      if (outcome == 0) stuck.push_back(t);
      return outcome < 0 ? FlipResult::Stop::degenerate : FlipResult::Stop::done;
    };
    bool finished = false;
    for (int a = 0; a < S && !finished; ++a) {
      const int u = neighbor(t, a);
      if (u < 0) {
        for (int omit = 0; omit < S && !finished; ++omit) {
          if (omit == a) continue;
          const Ridge ridge = hull_ridge_side(t, a, omit);
          if (ridge.side > 0) continue;
          if (ridge.side == 0 || ridge.side == kFolded) return FlipResult::Stop::degenerate;  // coplanar hull facets
          if (flips >= max_flips) return FlipResult::Stop::too_many;
          if (took(cover_reflex_ridge(t, a, omit, ridge.next), finished) != FlipResult::Stop::done)
            return FlipResult::Stop::degenerate;
        }
        continue;
      }
      const int side = power_side(simplex(t), opposite(t, u));
      if (side > 0) continue;
      if (side == 0) return FlipResult::Stop::degenerate;  // an exact tie: CGAL's perturbation decides
      if (flips >= max_flips) return FlipResult::Stop::too_many;
      if (took(flip(t, a, u), finished) != FlipResult::Stop::done) return FlipResult::Stop::degenerate;
    }
    return FlipResult::Stop::done;
  }

  detail::RegularityTests<D> tests_;
  const ExactTests* exact_;
  std::vector<int>& T_;
  std::vector<int>& N_;
  std::vector<char> alive_, queued_;
  std::vector<int> stack_, free_;

  // The floating-point tests, and the exact ones where those are within their margin of zero.
  int orientation(const int* v) const {
    const int o = tests_.orientation(v);
    if (o != 0 || !exact_) return o;
    const double* p[S];
    for (int a = 0; a < S; ++a) p[a] = tests_.point(v[a]);
    return exact_->orientation(D, p);
  }
  // (v positively oriented) The floating-point test's margin holds for a well-shaped simplex; a nearly flat one
  // (volume below 1e-4 of the product of its edges from v[0]) has an ill-conditioned orthocentre, and goes to the
  // exact test.
  int power_side(const int* v, int q) const {
    const int o = tests_.power_side(v, q);
    if ((o != 0 && !nearly_flat(v)) || !exact_) return o;
    const double* p[S];
    double w[S];
    for (int a = 0; a < S; ++a) p[a] = tests_.point(v[a]), w[a] = tests_.weight(v[a]);
    return exact_->power_side(D, p, w, tests_.point(q), tests_.weight(q));
  }
  bool nearly_flat(const int* v) const {
    const double* p0 = tests_.point(v[0]);
    double e[D][D], scale = 1;
    for (int a = 1; a <= D; ++a) {
      double l2 = 0;
      for (int c = 0; c < D; ++c) {
        e[a - 1][c] = tests_.point(v[a])[c] - p0[c];
        l2 += e[a - 1][c] * e[a - 1][c];
      }
      scale *= std::sqrt(l2);
    }
    double det;
    if constexpr (D == 2)
      det = e[0][0] * e[1][1] - e[0][1] * e[1][0];
    else
      det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) - e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
            e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    return !(std::abs(det) >= 1e-4 * scale);
  }
  // (v positively oriented) the side of s of v's facet opposite a: the orientation of v with s for v[a] (a
  // determinant, whose margin holds however thin the facet is)
  int facet_side(const int* v, int a, int s) const {
    Simplex u;
    std::copy_n(v, S, u.begin());
    u[size_t(a)] = s;
    return orientation(u.data());
  }

  int count() const { return int(T_.size() / size_t(S)); }
  const int* simplex(int t) const { return T_.data() + size_t(t) * S; }
  int neighbor(int t, int a) const { return N_[size_t(t) * S + size_t(a)]; }
  bool has(int t, int v) const {
    for (int a = 0; a < S; ++a)
      if (simplex(t)[a] == v) return true;
    return false;
  }
  int local(int t, int v) const {
    for (int a = 0; a < S; ++a)
      if (simplex(t)[a] == v) return a;
    return -1;
  }
  // the vertex of u that is not in t (u a neighbour of t)
  int opposite(int t, int u) const {
    for (int a = 0; a < S; ++a)
      if (!has(t, simplex(u)[a])) return simplex(u)[a];
    return -1;
  }
  void push(int t) {
    if (queued_[size_t(t)]) return;
    queued_[size_t(t)] = 1;
    stack_.push_back(t);
  }
  static Facet facet_of(const Simplex& v, int a) {
    Facet f{};
    for (int b = 0, k = 0; b < S; ++b)
      if (b != a) f[size_t(k++)] = v[size_t(b)];
    std::sort(f.begin(), f.end());
    return f;
  }
  Simplex simplex_at(int t) const {
    Simplex v;
    std::copy_n(simplex(t), S, v.begin());
    return v;
  }
  // v positively oriented by swapping its first two vertices when it is negatively oriented; false when its
  // orientation is within round-off of zero.
  bool orient(Simplex& v) const {
    const int o = orientation(v.data());
    if (o == 0) return false;
    if (o < 0) std::swap(v[0], v[1]);
    return true;
  }

  bool on_hull(int t) const {
    for (int a = 0; a < S; ++a)
      if (neighbor(t, a) < 0) return true;
    return false;
  }
  // Removes simplex t (on the hull): the facets behind it become hull facets.
  void peel(int t) {
    for (int a = 0; a < S; ++a) {
      const int u = neighbor(t, a);
      if (u < 0) continue;
      for (int b = 0; b < S; ++b)
        if (N_[size_t(u) * S + size_t(b)] == t) N_[size_t(u) * S + size_t(b)] = -1;
    }
    alive_[size_t(t)] = 0;
  }

  // Replaces the simplices `gone` (adjacent, the region of a flip) by `made` (positively oriented, the same
  // region), linking neighbours across the region's outer facets and among the new simplices; pushes the new
  // simplices and their outer neighbours for checking.
  template <size_t G, size_t M>
  void replace(const std::array<int, G>& gone, const std::array<Simplex, M>& made) {
    struct Outer {
      Facet facet;
      int across;  // the simplex beyond (or -1 on the hull)
    };
    std::array<Outer, G * S> outer{};
    size_t n_outer = 0;
    for (int g : gone) {
      const Simplex v = simplex_at(g);
      for (int a = 0; a < S; ++a) {
        const int nb = neighbor(g, a);
        if (std::find(gone.begin(), gone.end(), nb) != gone.end()) continue;
        outer[n_outer++] = Outer{facet_of(v, a), nb};
      }
    }
    std::array<int, M> id{};
    for (size_t k = 0; k < M; ++k) {
      if (k < G) {
        id[k] = gone[k];
      } else {
        id[k] = count();
        T_.resize(T_.size() + S);
        N_.resize(N_.size() + S, -1);
        alive_.push_back(1);
        queued_.push_back(0);
      }
    }
    for (size_t k = M; k < G; ++k) alive_[size_t(gone[k])] = 0;
    for (size_t k = 0; k < M; ++k) std::copy_n(made[k].begin(), S, T_.begin() + long(size_t(id[k]) * S));
    for (size_t k = 0; k < M; ++k)
      for (int a = 0; a < S; ++a) {
        const Facet f = facet_of(made[k], a);
        int across = -2;
        for (size_t o = 0; o < n_outer && across == -2; ++o)
          if (outer[o].facet == f) across = outer[o].across;
        if (across != -2) {
          N_[size_t(id[k]) * S + size_t(a)] = across;
          if (across >= 0) {
            for (int b = 0; b < S; ++b)
              if (std::find(f.begin(), f.end(), simplex(across)[b]) == f.end())
                N_[size_t(across) * S + size_t(b)] = id[k];
            push(across);
          }
          continue;
        }
        for (size_t j = 0; j < M; ++j)
          if (j != k)
            for (int b = 0; b < S; ++b)
              if (facet_of(made[j], b) == f) N_[size_t(id[k]) * S + size_t(a)] = id[j];
      }
    for (size_t k = 0; k < M; ++k) push(id[k]);
  }

  static constexpr int kFolded = -2;
  struct Ridge {
    int side = 1;  // of the next hull facet's far vertex: 1 convex, 0 flat, -1 strictly reflex, kFolded
    detail::HullNeighbor next;
  };
  // The hull ridge of hull facet (t, a) that omits t's local vertex `omit`, and whether it is reflex.
  Ridge hull_ridge_side(int t, int a, int omit) const {
    Ridge out;
    out.next = detail::adjacent_hull_facet<D>(T_, N_, t, a, omit);
    if (out.next.far < 0) {
      out.side = kFolded;
      return out;
    }
    out.side = facet_side(simplex(t), a, out.next.far);
    if (out.side != 0) return out;
    // Coplanar hull facets: flat when the next one continues across the ridge (its far vertex and t's vertex off
    // the ridge strictly on either side of the plane through the ridge and t's inner vertex), else folded.
    Simplex u = simplex_at(t);
    u[size_t(a)] = simplex(t)[omit];
    u[size_t(omit)] = simplex(t)[a];  // (ridge, inner vertex, t's vertex off the ridge): an odd permutation of t
    const int mine = orientation(u.data());
    u[size_t(a)] = out.next.far;
    const int theirs = orientation(u.data());
    if (mine == 0 || theirs == 0 || mine == theirs) out.side = kFolded;
    return out;
  }

  // A hull ridge strictly reflex (the points moved out of convex position there): the simplex of t's hull facet
  // (t, a) and the next hull facet's far vertex fills the notch (a 2-3 flip with the point at infinity; in 2D a
  // 2-1 one). 1: added; 0: one of its new hull facets is a hull facet already (a 3-2 flip at infinity is due);
  // -1: within round-off of flat.
  int cover_reflex_ridge(int t, int a, int omit, const detail::HullNeighbor& next) {
    const int far = next.far;
    for (int other = 0; other < S; ++other)  // the new hull facets through t's other ridges
      if (other != a && other != omit && detail::adjacent_hull_facet<D>(T_, N_, t, a, other).far == far) return 0;
    Simplex v = simplex_at(t);
    v[size_t(a)] = far;  // t's hull facet and the far vertex
    if (!orient(v)) return -1;
    const int id = count();
    T_.insert(T_.end(), v.begin(), v.end());
    N_.resize(N_.size() + S, -1);
    alive_.push_back(1);
    queued_.push_back(0);
    const int across_next = simplex(t)[omit];  // what the facet glued to the next hull facet's simplex omits
    for (int b = 0; b < S; ++b) {
      if (v[size_t(b)] == far) N_[size_t(id) * S + size_t(b)] = t;
      if (v[size_t(b)] == across_next) N_[size_t(id) * S + size_t(b)] = next.simplex;
    }
    N_[size_t(t) * S + size_t(a)] = id;
    N_[size_t(next.simplex) * S + size_t(next.slot)] = id;
    push(id);
    push(t);
    push(next.simplex);
    return 1;
  }

  // Flips the facet of t opposite its local vertex a (u across it, not strictly regular). 1: flipped; 0: not
  // flippable in this configuration; -1: a test within round-off of zero.
  int flip(int t, int a, int u) {
    const int d = simplex(t)[a], e = opposite(t, u);
    if constexpr (D == 2) {
      const int f0 = simplex(t)[(a + 1) % 3], f1 = simplex(t)[(a + 2) % 3];
      // the quadrilateral d f0 e f1 is strictly convex when f0 and f1 are strictly on either side of d e
      const int s0 = orientation(std::array<int, 3>{d, e, f0}.data());
      const int s1 = orientation(std::array<int, 3>{d, e, f1}.data());
      if (s0 == 0 || s1 == 0) return -1;
      if (s0 == s1) return 0;
      std::array<Simplex, 2> made{Simplex{d, e, f0}, Simplex{d, e, f1}};
      for (Simplex& v : made)
        if (!orient(v)) return -1;
      replace(std::array<int, 2>{t, u}, made);
      return 1;
    } else {
      std::array<int, 3> f{};
      for (int b = 0, k = 0; b < 4; ++b)
        if (b != a) f[size_t(k++)] = simplex(t)[b];
      // outside[k]: the line d e passes strictly beyond the facet's edge opposite f[k]
      std::array<int, 3> outside{};
      for (int k = 0; k < 3; ++k) {
        const int fi = f[size_t((k + 1) % 3)], fj = f[size_t((k + 2) % 3)];
        const int se = orientation(std::array<int, 4>{fi, fj, d, e}.data());
        const int sk = orientation(std::array<int, 4>{fi, fj, d, f[size_t(k)]}.data());
        if (se == 0 || sk == 0) return -1;
        outside[size_t(k)] = se != sk;
      }
      const int n_out = outside[0] + outside[1] + outside[2];
      if (n_out == 0) {  // 2-3: the segment d e crosses the facet
        std::array<Simplex, 3> made{};
        for (int k = 0; k < 3; ++k) {
          made[size_t(k)] = Simplex{f[size_t((k + 1) % 3)], f[size_t((k + 2) % 3)], d, e};
          if (!orient(made[size_t(k)])) return -1;
        }
        replace(std::array<int, 2>{t, u}, made);
        return 1;
      }
      if (n_out != 1) return 0;
      // 3-2: the line d e passes beyond the edge fi fj; flippable when that edge has exactly three simplices
      const int k = outside[0] ? 0 : outside[1] ? 1 : 2;
      const int fk = f[size_t(k)], fi = f[size_t((k + 1) % 3)], fj = f[size_t((k + 2) % 3)];
      const int w = neighbor(t, local(t, fk));
      if (w < 0 || w != neighbor(u, local(u, fk)) || !has(w, e)) return 0;
      std::array<Simplex, 2> made{Simplex{fi, fk, d, e}, Simplex{fj, fk, d, e}};
      for (Simplex& v : made)
        if (!orient(v)) return -1;
      replace(std::array<int, 3>{t, u, w}, made);
      return 1;
    }
  }

  // Drops the slots of removed simplices, renumbering the neighbours.
  void compact() {
    const int m = count();
    std::vector<int> rank(size_t(m), -1);
    int kept = 0;
    for (int t = 0; t < m; ++t)
      if (alive_[size_t(t)]) rank[size_t(t)] = kept++;
    for (int t = 0; t < m; ++t) {
      if (!alive_[size_t(t)]) continue;
      const size_t to = size_t(rank[size_t(t)]) * S, from = size_t(t) * S;
      for (int a = 0; a < S; ++a) {
        T_[to + size_t(a)] = T_[from + size_t(a)];
        const int nb = N_[from + size_t(a)];
        N_[to + size_t(a)] = nb < 0 ? -1 : rank[size_t(nb)];
      }
    }
    T_.resize(size_t(kept) * S);
    N_.resize(size_t(kept) * S);
  }
};

}  // namespace

FlipResult flip_to_regular(int dim, std::span<const double> positions, std::span<const double> weights,
                           std::vector<int>& simplices, std::vector<int>& neighbors, int max_flips,
                           const ExactTests* exact) {
  if (neighbors.size() != simplices.size()) return {};
  if (dim == 2) return Flipper<2>(positions, weights, simplices, neighbors, exact).run(max_flips);
  if (dim == 3) return Flipper<3>(positions, weights, simplices, neighbors, exact).run(max_flips);
  return {};
}

}  // namespace hot
