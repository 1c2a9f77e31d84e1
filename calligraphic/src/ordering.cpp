#include "caligo/calligraphic/ordering.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace caligo::calligraphic {

namespace {
constexpr int kNeighbours = 8;
constexpr double kEpsilon = 1e-15;  // seconds: a move must gain more than rounding
}  // namespace

// Every array the ordering of a field uses, kept from field to field: a frame loop then touches
// no fresh memory (page faults on fresh memory cost more than the ordering itself).
struct BeamOrderer::Scratch {
  // Nodes: 0 is the park position, 1..n the points.
  std::vector<double> x, y;
  // Grid.
  std::vector<int> cell_start, cell_count, items, slot, cell_of;
  // Neighbour lists, nearest first, and their costs; the ids they were found for, and for how
  // many calls they have served (0: not to be reused).
  std::vector<std::array<int, kNeighbours>> nb;
  std::vector<std::uint32_t> list_ids;
  int lists_age = 0;
  std::vector<std::array<double, kNeighbours>> nb_cost;
  // Tour.
  std::vector<int> at, pos;
  std::vector<double> edge;
  // Improver and constructions.
  std::vector<int> queue;
  std::vector<char> flag;
  std::vector<std::uint64_t> keys;
};

namespace {

using Scratch = BeamOrderer::Scratch;

double distance2(const Scratch& s, int a, int b) {
  const double dx = s.x[a] - s.x[b], dy = s.y[a] - s.y[b];
  return dx * dx + dy * dy;
}

// The slew table as its affine pieces. A concave table (slopes falling, as for a beam that
// accelerates and then cruises) is the minimum of its pieces: no search, no branch. Any other
// table is searched.
class SlewCost {
 public:
  SlewCost(const CalligraphicProjector& p, const Scratch& s) : s_(s) {
    for (std::size_t i = 1; i < p.slew.size(); ++i) {
      const auto& [x0, y0] = p.slew[i - 1];
      const auto& [x1, y1] = p.slew[i];
      ends_.push_back(x1);
      slope_.push_back((y1 - y0) / (x1 - x0));
      base_.push_back(y0 - slope_.back() * x0);
      if (i > 1 && slope_.back() > slope_[slope_.size() - 2]) concave_ = false;
    }
    ends_.back() = std::numeric_limits<double>::infinity();  // the last slope carries on
  }
  [[nodiscard]] double of_distance(double d) const {
    if (concave_) {
      double v = base_[0] + slope_[0] * d;
      for (std::size_t i = 1; i < base_.size(); ++i) v = std::min(v, base_[i] + slope_[i] * d);
      return v;
    }
    std::size_t i = 0;
    while (d > ends_[i]) ++i;
    return base_[i] + slope_[i] * d;
  }
  [[nodiscard]] double operator()(int a, int b) const {
    return of_distance(std::sqrt(distance2(s_, a, b)));
  }

 private:
  const Scratch& s_;
  std::vector<double> ends_, base_, slope_;
  bool concave_ = true;
};

// A uniform grid over the nodes' bounding box, about two nodes a cell, in the scratch arrays.
class Grid {
 public:
  explicit Grid(Scratch& s) : s_(s) {
    const int n = static_cast<int>(s.x.size());
    x0_ = *std::min_element(s.x.begin(), s.x.end());
    y0_ = *std::min_element(s.y.begin(), s.y.end());
    const double w = *std::max_element(s.x.begin(), s.x.end()) - x0_;
    const double h = *std::max_element(s.y.begin(), s.y.end()) - y0_;
    side_ = std::max(1, static_cast<int>(std::sqrt(n / 2.0)));
    cell_ = std::max({w, h, 1e-9}) / side_ * (1.0 + 1e-12);
    s.cell_start.assign(side_ * side_ + 1, 0);
    s.cell_of.resize(n);
    for (int i = 0; i < n; ++i) ++s.cell_start[(s.cell_of[i] = cy(i) * side_ + cx(i)) + 1];
    for (int c = 0; c < side_ * side_; ++c) s.cell_start[c + 1] += s.cell_start[c];
    s.cell_count.assign(side_ * side_, 0);
    s.items.resize(n);
    s.slot.resize(n);
    for (int i = 0; i < n; ++i) {
      const int c = s.cell_of[i];
      s.slot[i] = s.cell_start[c] + s.cell_count[c]++;
      s.items[s.slot[i]] = i;
    }
  }
  [[nodiscard]] int cx(int i) const {
    return std::min(side_ - 1, static_cast<int>((s_.x[i] - x0_) / cell_));
  }
  [[nodiscard]] int cy(int i) const {
    return std::min(side_ - 1, static_cast<int>((s_.y[i] - y0_) / cell_));
  }
  [[nodiscard]] int side() const { return side_; }
  [[nodiscard]] double cell() const { return cell_; }
  // How far node i lies inside its cell from the nearest side: the square of ring r around its
  // cell then reaches at least r cells plus this.
  [[nodiscard]] double inside(int i) const {
    const double fx = s_.x[i] - x0_ - cx(i) * cell_, fy = s_.y[i] - y0_ - cy(i) * cell_;
    return std::min(std::min(fx, cell_ - fx), std::min(fy, cell_ - fy));
  }
  // Calls f(node) for the nodes in cell (gx, gy), when it exists.
  template <class F>
  void visit(int gx, int gy, F&& f) const {
    if (gx < 0 || gy < 0 || gx >= side_ || gy >= side_) return;
    const int c = gy * side_ + gx;
    for (int k = s_.cell_start[c], e = s_.cell_start[c] + s_.cell_count[c]; k < e; ++k) {
      f(s_.items[k]);
    }
  }
  // Calls f for every cell on the square ring at Chebyshev distance r around (gx, gy).
  template <class F>
  void ring(int gx, int gy, int r, F&& f) const {
    if (r == 0) return visit(gx, gy, f);
    for (int d = -r; d <= r; ++d) {
      visit(gx + d, gy - r, f);
      visit(gx + d, gy + r, f);
    }
    for (int d = -r + 1; d <= r - 1; ++d) {
      visit(gx - r, gy + d, f);
      visit(gx + r, gy + d, f);
    }
  }
  void remove(int i) {
    const int c = s_.cell_of[i];
    const int last = s_.cell_start[c] + --s_.cell_count[c];
    const int moved = s_.items[last];
    s_.items[s_.slot[i]] = moved;
    s_.slot[moved] = s_.slot[i];
    s_.items[last] = i;
    s_.slot[i] = last;
  }

 private:
  Scratch& s_;
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  int side_ = 1;
};

// Keeps the k smallest (d, j) pairs seen, sorted: an insertion into at most eight.
struct Nearest {
  std::array<double, kNeighbours> dist;
  std::array<int, kNeighbours> who;
  int found = 0;
  void offer(double d, int j, int k) {
    if (found == k && !(d < dist[k - 1] || (d == dist[k - 1] && j < who[k - 1]))) return;
    int q = found < k ? found++ : k - 1;
    while (q > 0 && (d < dist[q - 1] || (d == dist[q - 1] && j < who[q - 1]))) {
      dist[q] = dist[q - 1], who[q] = who[q - 1];
      --q;
    }
    dist[q] = d, who[q] = j;
  }
};

// The k nearest other nodes of every node, nearest first (ties by index), into s.nb: rings of
// grid cells around the node's cell until the k-th nearest lies within the searched square.
// (Gathering a 5 × 5 block once per cell measured slower here.)
void neighbour_lists(Scratch& s, const Grid& grid, int k) {
  const int n = static_cast<int>(s.x.size());
  s.nb.resize(n);
  for (int i = 0; i < n; ++i) {
    Nearest best;
    const int gx = grid.cx(i), gy = grid.cy(i);
    const double inside = grid.inside(i);
    for (int r = 0; r < 2 * grid.side(); ++r) {
      grid.ring(gx, gy, r, [&](int j) {
        if (j != i) best.offer(distance2(s, i, j), j, k);  // squared: same order, no root
      });
      const double reach = r * grid.cell() + inside;
      if (best.found == k && best.dist[k - 1] <= reach * reach) break;
    }
    s.nb[i].fill(-1);
    for (int q = 0; q < best.found; ++q) s.nb[i][q] = best.who[q];
  }
}

// The tour as an array with each node's position, and the cost of the edge leaving each
// position (kept through reversals, so the improver reads tour edges instead of recomputing them).
class Tour {
 public:
  // s.at holds the order on entry.
  Tour(Scratch& s, const SlewCost& cost) : s_(s), cost_(cost), n_(static_cast<int>(s.at.size())) {
    s.pos.resize(n_);
    for (int i = 0; i < n_; ++i) s.pos[s.at[i]] = i;
    s.edge.resize(n_);
    for (int i = 0; i < n_; ++i) s.edge[i] = cost(s.at[i], s.at[next_pos(i)]);
  }
  [[nodiscard]] int size() const { return n_; }
  [[nodiscard]] int node_at(int p) const { return s_.at[p]; }
  [[nodiscard]] int position(int a) const { return s_.pos[a]; }
  [[nodiscard]] int next_pos(int p) const { return p + 1 == n_ ? 0 : p + 1; }
  [[nodiscard]] int prev_pos(int p) const { return p == 0 ? n_ - 1 : p - 1; }
  [[nodiscard]] int succ(int a) const { return s_.at[next_pos(s_.pos[a])]; }
  [[nodiscard]] int pred(int a) const { return s_.at[prev_pos(s_.pos[a])]; }
  [[nodiscard]] double succ_cost(int a) const { return s_.edge[s_.pos[a]]; }
  [[nodiscard]] double pred_cost(int a) const { return s_.edge[prev_pos(s_.pos[a])]; }

  // Reverses the path from a forward to b; the shorter of it and its complement (the same cycle).
  void reverse_path(int a, int b) {
    int i = s_.pos[a], j = s_.pos[b];
    int len = j - i;
    if (len < 0) len += n_;
    ++len;
    if (2 * len > n_) {
      const int ni = next_pos(j), nj = prev_pos(i);
      i = ni, j = nj;
      len = n_ - len;
    }
    const int first = i, last = j;
    for (int k = 0; k < len / 2; ++k) {
      const int u = s_.at[i], v = s_.at[j];
      s_.at[i] = v, s_.pos[v] = i, s_.at[j] = u, s_.pos[u] = j;
      i = next_pos(i), j = prev_pos(j);
    }
    // The len - 1 edges inside the path (positions first .. last - 1) run backwards now.
    int ei = first, ej = prev_pos(last);
    for (int k = 0; k < (len - 1) / 2; ++k) {
      std::swap(s_.edge[ei], s_.edge[ej]);
      ei = next_pos(ei), ej = prev_pos(ej);
    }
    // The two edges at its ends are new.
    const int before = prev_pos(first);
    s_.edge[before] = cost_(s_.at[before], s_.at[first]);
    s_.edge[last] = cost_(s_.at[last], s_.at[next_pos(last)]);
  }
  // Replaces edges {a, b}, {c, d} by {a, c}, {b, d}; b next to a and d next to c in one sense.
  void move2(int a, int b, int c, int d) {
    if (succ(a) == b) {
      reverse_path(b, c);  // a b ... c d → a c ... b d
    } else {
      reverse_path(a, d);  // b a ... d c → b d ... a c
    }
  }
  // Whether x lies on the forward path of `len` nodes from s.
  [[nodiscard]] bool within(int s, int len, int x) const {
    int d = s_.pos[x] - s_.pos[s];
    if (d < 0) d += n_;
    return d < len;
  }

 private:
  Scratch& s_;
  const SlewCost& cost_;
  int n_;
};

// 2-opt and Or-opt over the neighbour lists, with a queue of nodes to look at (don't-look
// bits): a node leaves the queue when no move around it gains, and re-enters when a move
// touches it.
class Improver {
 public:
  Improver(Scratch& s, Tour& tour, const SlewCost& cost) : s_(s), t_(tour), cost_(cost) {
    const int n = tour.size();
    s.queue.clear();
    for (int p = 0; p < n; ++p) s.queue.push_back(tour.node_at(p));
    s.flag.assign(n, 1);
    s.nb_cost.resize(n);
    for (int a = 0; a < n; ++a) {
      for (int m = 0; m < kNeighbours; ++m) {
        const int c = s.nb[a][m];
        s.nb_cost[a][m] = c < 0 ? 0.0 : cost(a, c);
      }
    }
  }

  int run() {
    int moves = 0;
    std::size_t head = 0;
    while (head < s_.queue.size()) {
      const int a = s_.queue[head++];
      s_.flag[a] = 0;
      if (head > 4096 && head * 2 > s_.queue.size()) {  // keep the queue's memory bounded
        s_.queue.erase(s_.queue.begin(), s_.queue.begin() + static_cast<std::ptrdiff_t>(head));
        head = 0;
      }
      while (two_opt(a) || or_opt(a)) {
        ++moves;
        if (moves > 50 * t_.size()) return moves;  // a guard; convergence comes long before
      }
    }
    return moves;
  }

 private:
  void push(int a) {
    if (!s_.flag[a]) s_.flag[a] = 1, s_.queue.push_back(a);
  }

  bool two_opt(int a) {
    for (int dir = 0; dir < 2; ++dir) {
      const int b = dir == 0 ? t_.succ(a) : t_.pred(a);
      const double ab = dir == 0 ? t_.succ_cost(a) : t_.pred_cost(a);
      for (int m = 0; m < kNeighbours; ++m) {
        const int c = s_.nb[a][m];
        if (c < 0) break;
        const double ac = s_.nb_cost[a][m];
        if (ac >= ab) break;
        const int d = dir == 0 ? t_.succ(c) : t_.pred(c);
        if (c == b || d == a) continue;
        const double cd = dir == 0 ? t_.succ_cost(c) : t_.pred_cost(c);
        const double delta = ac + cost_(b, d) - ab - cd;
        if (delta < -kEpsilon) {
          t_.move2(a, b, c, d);
          push(a), push(b), push(c), push(d);
          return true;
        }
      }
    }
    return false;
  }

  // Moves the segment of 1..3 nodes that starts at a (forward) between two neighbouring nodes
  // elsewhere, either way round.
  bool or_opt(int a) {
    for (int len = 1; len <= 3; ++len) {
      if (len + 3 > t_.size()) break;
      const int s1 = a;
      int s2 = a;
      for (int k = 1; k < len; ++k) s2 = t_.succ(s2);
      const int p = t_.pred(s1), nx = t_.succ(s2);
      const double removal = t_.pred_cost(s1) + t_.succ_cost(s2) - cost_(p, nx);
      if (removal <= kEpsilon) continue;
      for (int end = 0; end < 2; ++end) {
        const int anchor = end == 0 ? s1 : s2;
        for (int m = 0; m < kNeighbours; ++m) {
          const int c = s_.nb[anchor][m];
          if (c < 0) break;
          if (s_.nb_cost[anchor][m] >= removal) break;
          if (t_.within(s1, len, c)) continue;
          for (int side = 0; side < 2; ++side) {
            const int u = side == 0 ? c : t_.pred(c);
            const int v = side == 0 ? t_.succ(c) : c;
            if (t_.within(s1, len, u) || t_.within(s1, len, v)) continue;  // the removal spot
            const double uv = t_.succ_cost(u);
            const double forward = cost_(u, s1) + cost_(s2, v) - uv;   // u s1..s2 v
            const double reversed = cost_(u, s2) + cost_(s1, v) - uv;  // u s2..s1 v
            if (std::min(forward, reversed) < removal - kEpsilon) {
              move_segment(p, s1, s2, nx, u, v, forward < reversed);
              push(p), push(nx), push(s1), push(s2), push(u), push(v);
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  // p s1..s2 n ... u v  →  p n ... u [s1..s2 or s2..s1] v, by two or three 2-opt moves. u, v
  // were taken in tour order (v = succ(u)), on the path from n round to p.
  void move_segment(int p, int s1, int s2, int n, int u, int v, bool keep_direction) {
    t_.move2(p, s1, u, v);                       // p u ... n s2..s1 v
    if (u != n) t_.move2(p, u, n, s2);           // p n ... u s2..s1 v
    if (keep_direction) t_.move2(u, s2, s1, v);  // p n ... u s1..s2 v
  }

  Scratch& s_;
  Tour& t_;
  const SlewCost& cost_;
};

// The tour from the park node, as indices into the points, its cost summed afresh.
OrderingResult result_of(const Tour& t, const SlewCost& cost, int moves) {
  OrderingResult r;
  r.order.reserve(t.size() - 1);
  int p = t.position(0);
  for (int k = 0; k < t.size(); ++k, p = t.next_pos(p)) {
    r.slew_s += cost(t.node_at(p), t.node_at(t.next_pos(p)));
    if (t.node_at(p) != 0) r.order.push_back(static_cast<std::uint32_t>(t.node_at(p) - 1));
  }
  r.improving_moves = moves;
  return r;
}

// Nearest neighbour from the park node into s.at: the nearest unvisited node among the current
// one's neighbour list when there is one, else a ring search of the grid, from which visited
// nodes are removed.
void nearest_neighbour_tour(Scratch& s, Grid& grid) {
  const int n = static_cast<int>(s.x.size());
  s.at.assign(1, 0);
  grid.remove(0);
  s.flag.assign(n, 0);
  s.flag[0] = 1;
  int at = 0;
  for (int step = 1; step < n; ++step) {
    int best = -1;
    for (int c : s.nb[at]) {  // nearest first: the first unvisited one is the nearest unvisited
      if (c < 0) break;
      if (!s.flag[c]) {
        best = c;
        break;
      }
    }
    if (best < 0) {
      double best_d = std::numeric_limits<double>::infinity();
      const int gx = grid.cx(at), gy = grid.cy(at);
      for (int r = 0; r < 2 * grid.side() + 1; ++r) {
        grid.ring(gx, gy, r, [&](int j) {
          const double d = distance2(s, at, j);
          if (d < best_d || (d == best_d && j < best)) best_d = d, best = j;
        });
        if (best >= 0 && best_d <= (r * grid.cell()) * (r * grid.cell())) break;
      }
    }
    grid.remove(best);
    s.flag[best] = 1;
    s.at.push_back(best);
    at = best;
  }
}

// Position along a Hilbert curve over a 2^16 × 2^16 grid of the deflection square.
std::uint64_t hilbert_index(double x, double y) {
  constexpr std::uint32_t kSide = 1u << 16;
  const auto cell = [](double v) {
    return static_cast<std::uint32_t>(std::clamp((v + 1.0) / 2.0, 0.0, 1.0) * (kSide - 1));
  };
  std::uint32_t hx = cell(x), hy = cell(y);
  std::uint64_t d = 0;
  for (std::uint32_t q = kSide / 2; q > 0; q /= 2) {
    const std::uint32_t rx = (hx & q) ? 1 : 0, ry = (hy & q) ? 1 : 0;
    d += static_cast<std::uint64_t>(q) * q * ((3 * rx) ^ ry);
    if (ry == 0) {  // rotate the quadrant
      if (rx == 1) hx = kSide - 1 - hx, hy = kSide - 1 - hy;
      std::swap(hx, hy);
    }
  }
  return d;
}

// The construction the improver starts from, into s.at: the park node, then the points along a
// Hilbert curve — about as good a start for 2-opt and Or-opt as nearest neighbour, for one sort.
// Keys: the curve position (32 bits) above the node index (up to 2^32 nodes), so ties go by index.
void space_filling_tour(Scratch& s) {
  const int n = static_cast<int>(s.x.size());
  s.keys.resize(n - 1);
  for (int i = 1; i < n; ++i) {
    s.keys[i - 1] = (hilbert_index(s.x[i], s.y[i]) << 32) | static_cast<std::uint32_t>(i);
  }
  std::sort(s.keys.begin(), s.keys.end());
  s.at.assign(1, 0);
  for (std::uint64_t k : s.keys) s.at.push_back(static_cast<int>(k & 0xffffffffu));
}

void load_points(Scratch& s, std::span<const Deflection> points) {
  s.x.resize(points.size() + 1);
  s.y.resize(points.size() + 1);
  s.x[0] = s.y[0] = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y)) {
      throw std::invalid_argument("beam ordering: a point's deflection is not finite");
    }
    s.x[i + 1] = points[i].x, s.y[i + 1] = points[i].y;
  }
}

}  // namespace

BeamOrderer::BeamOrderer(const CalligraphicProjector& projector)
    : projector_(projector), scratch_(std::make_unique<Scratch>()) {}
BeamOrderer::~BeamOrderer() = default;
BeamOrderer::BeamOrderer(BeamOrderer&&) noexcept = default;

double BeamOrderer::tour_slew_s(std::span<const Deflection> points,
                                std::span<const std::uint32_t> order) const {
  Scratch& s = *scratch_;
  load_points(s, points);
  const SlewCost cost(projector_, s);
  double total = 0.0;
  int prev = 0;
  for (std::uint32_t i : order) {
    if (i >= points.size()) throw std::invalid_argument("beam ordering: index out of range");
    total += cost(prev, static_cast<int>(i) + 1);
    prev = static_cast<int>(i) + 1;
  }
  return total + cost(prev, 0);
}

OrderingResult BeamOrderer::nearest_neighbour(std::span<const Deflection> points) const {
  Scratch& s = *scratch_;
  load_points(s, points);
  const SlewCost cost(projector_, s);
  const int n = static_cast<int>(s.x.size());
  Grid grid(s);
  neighbour_lists(s, grid, std::min(kNeighbours, n - 1));
  if (n > 1) {
    nearest_neighbour_tour(s, grid);
  } else {
    s.at.assign(1, 0);
  }
  const Tour t(s, cost);
  return result_of(t, cost, 0);
}

OrderingResult BeamOrderer::order(std::span<const Deflection> points,
                                  std::span<const std::uint32_t> seed,
                                  std::span<const std::uint32_t> ids) const {
  Scratch& s = *scratch_;
  load_points(s, points);
  const SlewCost cost(projector_, s);
  const int n = static_cast<int>(s.x.size());
  if (seed.empty()) {
    space_filling_tour(s);
  } else {
    if (seed.size() != points.size()) {
      throw std::invalid_argument("beam ordering: the seed must order every point once");
    }
    s.flag.assign(n, 0);
    s.at.assign(1, 0);
    for (std::uint32_t i : seed) {
      if (i >= points.size() || s.flag[i + 1]) {
        throw std::invalid_argument("beam ordering: the seed must order every point once");
      }
      s.flag[i + 1] = 1;
      s.at.push_back(static_cast<int>(i) + 1);
    }
  }
  Tour t(s, cost);
  int moves = 0;
  if (!ids.empty() && ids.size() != points.size()) {
    throw std::invalid_argument("beam ordering: one id per point");
  }
  if (n >= 5) {
    const bool same_lights =
        !ids.empty() && s.lists_age > 0 && s.lists_age < kNeighbourListFields &&
        std::equal(ids.begin(), ids.end(), s.list_ids.begin(), s.list_ids.end());
    if (same_lights) {
      ++s.lists_age;
    } else {
      const Grid grid(s);
      neighbour_lists(s, grid, std::min(kNeighbours, n - 1));
      s.list_ids.assign(ids.begin(), ids.end());
      s.lists_age = ids.empty() ? 0 : 1;
    }
    Improver improver(s, t, cost);
    moves = improver.run();
  }
  return result_of(t, cost, moves);
}

}  // namespace caligo::calligraphic
