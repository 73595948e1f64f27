#include "services/planner/plan/itinerary.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "services/base/error.h"
#include "services/base/random.h"
#include "services/planner/plan/nearest_neighbours.h"

namespace seek::plan {
namespace {

// Improvements smaller than this (m) are not worth a move: they are rounding.
constexpr double kMinimumGain = 1e-12;

// The path as an array with node 0 (the start) fixed at position 0. Every move is a sequence
// of reversals of position ranges >= 1, so the start never moves.
class OpenPathSolver {
 public:
  OpenPathSolver(const Eigen::MatrixXd& points, const Eigen::VectorXd& start, int neighbours)
      : n_(static_cast<int>(points.rows()) + 1), d_(static_cast<int>(points.cols())) {
    Eigen::MatrixXd nodes(n_, d_);
    nodes.row(0) = start.transpose();
    nodes.bottomRows(n_ - 1) = points;
    coordinates_.resize(static_cast<size_t>(n_) * static_cast<size_t>(d_));
    for (int i = 0; i < n_; ++i) {
      for (int j = 0; j < d_; ++j) coordinates_[static_cast<size_t>(i * d_ + j)] = nodes(i, j);
    }
    lists_ = nearest_neighbours(nodes, neighbours);
    candidate_distance_.resize(lists_.neighbours.size());
    for (int a = 0; a < n_; ++a) {
      for (int r = 0; r < lists_.k; ++r) {
        candidate_distance_[static_cast<size_t>(a * lists_.k + r)] = distance(a, lists_.of(a)[r]);
      }
    }
    path_.resize(static_cast<size_t>(n_));
    position_.resize(static_cast<size_t>(n_));
    queued_.assign(static_cast<size_t>(n_), false);
  }

  double distance(int a, int b) const {
    const double* pa = coordinates_.data() + static_cast<size_t>(a * d_);
    const double* pb = coordinates_.data() + static_cast<size_t>(b * d_);
    double sum = 0;
    for (int j = 0; j < d_; ++j) sum += (pa[j] - pb[j]) * (pa[j] - pb[j]);
    return std::sqrt(sum);
  }

  // Greedy nearest neighbour from the start, through the candidate lists where they have an
  // unvisited point, else a scan of all unvisited points.
  void build_nearest_neighbour_path() {
    std::vector<bool> visited(static_cast<size_t>(n_), false);
    int current = 0;
    visited[0] = true;
    path_[0] = 0;
    for (int at = 1; at < n_; ++at) {
      int next = -1;
      const int* candidates = lists_.of(current);
      for (int r = 0; r < lists_.k; ++r) {
        if (!visited[static_cast<size_t>(candidates[r])]) {
          next = candidates[r];
          break;
        }
      }
      if (next < 0) {
        double best = std::numeric_limits<double>::infinity();
        for (int c = 1; c < n_; ++c) {
          if (visited[static_cast<size_t>(c)]) continue;
          const double dist = distance(current, c);
          if (dist < best) {
            best = dist;
            next = c;
          }
        }
      }
      visited[static_cast<size_t>(next)] = true;
      path_[static_cast<size_t>(at)] = next;
      current = next;
    }
    for (int i = 0; i < n_; ++i) position_[static_cast<size_t>(path_[static_cast<size_t>(i)])] = i;
    length_ = exact_length();
  }

  double exact_length() const {
    double sum = 0;
    for (int i = 0; i + 1 < n_; ++i) sum += distance(at(i), at(i + 1));
    return sum;
  }

  // Local search until no candidate move improves: nodes wait in a queue (don't-look bits).
  void local_search() {
    while (!queue_.empty()) {
      const int a = queue_.front();
      queue_.pop_front();
      queued_[static_cast<size_t>(a)] = false;
      while (improve_two_opt(a) || improve_or_opt(a)) {
      }
    }
  }

  void queue_all() {
    for (int i = 0; i < n_; ++i) push(at(i));
  }

  // Iterated local search: a segment swap within a window, repaired; kept when shorter.
  void iterate(int kicks, int window, Random& random, const CancellationCheck& cancelled) {
    if (n_ < 5 || kicks <= 0) return;
    accepted_ = path_;
    double accepted_length = length_;
    for (int kick = 0; kick < kicks; ++kick) {
      if ((kick & 255) == 0) throw_if_cancelled(cancelled);
      dirty_low_ = n_;
      dirty_high_ = -1;
      segment_swap(random, window);
      local_search();
      if (length_ < accepted_length - kMinimumGain) {
        accepted_length = length_;
        for (int i = dirty_low_; i <= dirty_high_; ++i)
          accepted_[static_cast<size_t>(i)] = path_[static_cast<size_t>(i)];
      } else {
        for (int i = dirty_low_; i <= dirty_high_; ++i) {
          path_[static_cast<size_t>(i)] = accepted_[static_cast<size_t>(i)];
          position_[static_cast<size_t>(path_[static_cast<size_t>(i)])] = i;
        }
        length_ = accepted_length;
      }
    }
  }

  Itinerary result() const {
    Itinerary out;
    out.order.reserve(static_cast<size_t>(n_ - 1));
    for (int i = 1; i < n_; ++i) out.order.push_back(at(i) - 1);
    out.length = exact_length();
    return out;
  }

 private:
  int at(int position) const { return path_[static_cast<size_t>(position)]; }
  const double* candidate_distances(int a) const {
    return candidate_distance_.data() + static_cast<size_t>(a) * static_cast<size_t>(lists_.k);
  }
  int pos(int node) const { return position_[static_cast<size_t>(node)]; }
  int last() const { return n_ - 1; }

  void push(int node) {
    if (!queued_[static_cast<size_t>(node)]) {
      queued_[static_cast<size_t>(node)] = true;
      queue_.push_back(node);
    }
  }

  void push_around(int position) {
    for (int p = std::max(0, position - 1); p <= std::min(last(), position + 1); ++p) push(at(p));
  }

  // Reverses path positions [i, j], 1 <= i <= j.
  void reverse(int i, int j) {
    SEEK_DEBUG_ASSERT(i >= 1 && j <= last());
    if (i >= j) return;
    dirty_low_ = std::min(dirty_low_, i);
    dirty_high_ = std::max(dirty_high_, j);
    for (; i < j; ++i, --j) {
      std::swap(path_[static_cast<size_t>(i)], path_[static_cast<size_t>(j)]);
      position_[static_cast<size_t>(at(i))] = i;
      position_[static_cast<size_t>(at(j))] = j;
    }
  }

  // Edge from position p to p+1, 0 past the free end.
  double edge(int p) const { return p < last() ? distance(at(p), at(p + 1)) : 0.0; }

  // Replace edges (x, x+1) and (y, y+1), x < y, by (x, y) and (x+1, y+1): reverse [x+1, y].
  void apply_two_opt(int x, int y, double gain) {
    reverse(x + 1, y);
    length_ -= gain;
    push_around(x);
    push_around(x + 1);
    push_around(y);
    push_around(y + 1 <= last() ? y + 1 : y);
  }

  bool improve_two_opt(int a) {
    const int i = pos(a);
    const int* candidates = lists_.of(a);
    const double* candidate_distance = candidate_distances(a);
    // a keeps its predecessor; its successor edge goes: new edge (a, c) with c's successor edge.
    if (i < last()) {
      const double removed = edge(i);
      for (int r = 0; r < lists_.k; ++r) {
        const int c = candidates[r];
        const double added = candidate_distance[r];
        if (added >= removed - kMinimumGain) break;
        const int j = pos(c);
        if (j == i + 1) continue;
        const int x = std::min(i, j), y = std::max(i, j);
        const double tail = y < last() ? distance(at(x + 1), at(y + 1)) : 0.0;
        const double gain = removed + edge(j) - added - tail;
        if (gain > kMinimumGain) {
          apply_two_opt(x, y, gain);
          return true;
        }
      }
    }
    // a's predecessor edge goes: new edge (a, c) with c's predecessor edge.
    if (i >= 1) {
      const double removed = distance(at(i - 1), a);
      for (int r = 0; r < lists_.k; ++r) {
        const int c = candidates[r];
        const double added = candidate_distance[r];
        if (added >= removed - kMinimumGain) break;
        const int j = pos(c);
        if (j == 0 || j == i - 1) continue;
        const int x = std::min(i, j) - 1, y = std::max(i, j) - 1;
        const double gain = removed + distance(at(j - 1), c) - added - distance(at(x), at(y));
        if (gain > kMinimumGain) {
          apply_two_opt(x, y, gain);
          return true;
        }
      }
    }
    // a is the free end: join it to c and drop c's successor edge (reverse the suffix).
    if (i == last()) {
      for (int r = 0; r < lists_.k; ++r) {
        const int c = candidates[r];
        const int j = pos(c);
        if (j >= i - 1) continue;
        const double gain = edge(j) - candidate_distance[r];
        if (gain > kMinimumGain) {
          apply_two_opt(j, last(), gain);
          return true;
        }
      }
    }
    return false;
  }

  // Moves positions [s, e] to between positions q and q+1 (q outside [s-1, e]), first element
  // next to position q when `forward`, else reversed.
  void move_segment(int s, int e, int q, bool forward) {
    const int length = e - s + 1;
    if (q > e) {
      // [S][M] -> [M][S'], M = [e+1, q]
      const int middle = q - e;
      reverse(s, q);
      reverse(s, s + middle - 1);
      if (forward) reverse(s + middle, q);
    } else {
      // [M][S] -> [S'][M], M = [q+1, s-1]
      reverse(q + 1, e);
      reverse(q + 1 + length, e);
      if (forward) reverse(q + 1, q + length);
    }
  }

  bool improve_or_opt(int a) {
    const int i = pos(a);
    if (i == 0) return false;
    for (int length = 1; length <= 3; ++length) {
      for (int side = 0; side < 2; ++side) {
        // The segment [s, e] has a at its start (side 0) or its end (side 1).
        const int s = side == 0 ? i : i - length + 1;
        const int e = s + length - 1;
        if (s < 1 || e > last() || (side == 1 && length == 1)) continue;
        const int first = at(s), end_node = at(e);
        const int before = at(s - 1);
        const bool has_after = e < last();
        const int after = has_after ? at(e + 1) : -1;
        const double removal_gain =
            distance(before, first) +
            (has_after ? distance(end_node, after) - distance(before, after) : 0.0);
        if (removal_gain <= kMinimumGain) continue;
        const int* candidates = lists_.of(a);
        const double* candidate_distance = candidate_distances(a);
        for (int r = 0; r < lists_.k; ++r) {
          const int c = candidates[r];
          if (candidate_distance[r] >= removal_gain - kMinimumGain) break;
          const int j = pos(c);
          if (j >= s && j <= e) continue;
          // Insert so that a meets c: on the edge (c, succ c) or the edge (pred c, c).
          for (int q : {j, j - 1}) {
            if (q < 0 || (q >= s - 1 && q <= e)) continue;
            const int u = at(q);
            const bool has_v = q < last();
            const int v = has_v ? at(q + 1) : -1;
            const bool a_meets_u = q == j;  // c is u
            // a is the segment's first element (side 0) or its last (side 1); the other end
            // meets the other side of the insertion edge.
            const int other_end = side == 0 ? end_node : first;
            double cost;
            if (a_meets_u) {
              cost =
                  candidate_distance[r] + (has_v ? distance(other_end, v) - distance(u, v) : 0.0);
            } else {
              cost = distance(u, other_end) + candidate_distance[r] - distance(u, c);
            }
            // The first element meets u when a is first and meets u, or a is last and meets v.
            const bool forward = (side == 0) == a_meets_u;
            const double gain = removal_gain - cost;
            if (gain > kMinimumGain) {
              move_segment(s, e, q, forward);
              length_ -= gain;
              push(a);
              push(before);
              push(first);
              push(end_node);
              push(u);
              if (has_v) push(v);
              if (has_after) push(after);
              return true;
            }
          }
        }
      }
    }
    return false;
  }

  // Swaps two adjacent segments [a, b) and [b, c) starting at a random position: A B C D ->
  // A C B D, which no single 2-opt or Or-opt move undoes.
  void segment_swap(Random& random, int window) {
    const int span = std::min(window, (n_ - 1) / 2);
    const int first_length = 1 + static_cast<int>(random.below(static_cast<std::uint64_t>(span)));
    const int second_length = 1 + static_cast<int>(random.below(static_cast<std::uint64_t>(span)));
    const int room = n_ - first_length - second_length;  // positions 1 .. room are valid starts
    const int a = 1 + static_cast<int>(random.below(static_cast<std::uint64_t>(room)));
    const int b = a + first_length;
    const int c = b + second_length;  // exclusive
    const double before = distance(at(a - 1), at(a)) + distance(at(b - 1), at(b)) +
                          (c <= last() ? distance(at(c - 1), at(c)) : 0.0);
    reverse(a, c - 1);
    reverse(a, a + second_length - 1);
    reverse(a + second_length, c - 1);
    const int m = a + second_length;  // where B now begins
    const double after = distance(at(a - 1), at(a)) + distance(at(m - 1), at(m)) +
                         (c <= last() ? distance(at(c - 1), at(c)) : 0.0);
    length_ += after - before;
    for (int p : {a - 1, a, m - 1, m, c - 1}) push(at(p));
    if (c <= last()) push(at(c));
  }

  int n_;
  int d_;
  std::vector<double> coordinates_;
  NeighbourLists lists_;
  std::vector<double> candidate_distance_;  // distance(a, lists_.of(a)[r])
  std::vector<int> path_;
  std::vector<int> position_;
  std::vector<int> accepted_;
  std::vector<bool> queued_;
  std::deque<int> queue_;
  double length_ = 0;
  int dirty_low_ = 0;
  int dirty_high_ = -1;
};

}  // namespace

// One kick per point: each kick repairs a few path positions, so the relative gain of a kick
// budget depends on kicks / n. Measured on 500 uniform points (tests/bench/plan_bench.cpp):
// local search alone ends ~4 % above the best of long runs, n kicks ~1.5 %, 8 n kicks ~0.7 %.
int default_kicks(int points) { return std::max(200, points); }

double itinerary_length(const Eigen::MatrixXd& points, const Eigen::VectorXd& start,
                        const std::vector<int>& order) {
  double sum = 0;
  Eigen::VectorXd previous = start;
  for (int index : order) {
    sum += (points.row(index).transpose() - previous).norm();
    previous = points.row(index).transpose();
  }
  return sum;
}

Itinerary shortest_open_itinerary(const Eigen::MatrixXd& points, const Eigen::VectorXd& start,
                                  const ItineraryOptions& options,
                                  const CancellationCheck& cancelled) {
  SEEK_CHECK(start.size() == points.cols());
  if (points.rows() == 0) return {};
  OpenPathSolver solver(points, start, options.neighbours);
  solver.build_nearest_neighbour_path();
  solver.queue_all();
  solver.local_search();
  throw_if_cancelled(cancelled);
  Random random(options.seed);
  solver.iterate(options.kicks, options.kick_window, random, cancelled);

  return solver.result();
}

}  // namespace seek::plan
